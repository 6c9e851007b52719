# tracer_submit: `tracer submit slurm` — job arrays (or a local xargs script)
# running a sweep, a training population or the counterfactual episodes of
# a diagnosis as shards. The script templates
# live in templates/ and are compiled in.
tracer_embed_text(HEADER ${CMAKE_BINARY_DIR}/generated/core/submit/templates.h NAMESPACE tracer::submit::templates
  FILES templates/header.sh templates/merge_function.sh templates/array_header.sbatch templates/array.sbatch
        templates/merge.sbatch templates/submit.sh templates/run_local.sh templates/train_functions.sh
        templates/train_evaluate.sbatch templates/train_driver.sbatch templates/train_run_local.sh
        templates/shard_sweep.sh templates/shard_diagnose.sh)
add_library(tracer_submit STATIC scripts.cc submit.cc)
target_include_directories(tracer_submit PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(tracer_submit PUBLIC tracer_experiment tracer_training fmt::fmt)
