# Scale-out (docs/scaling.md): `tracer submit slurm` script generation and
# task mapping, the local xargs mode end to end (sweeps, training, the
# diagnosis's counterfactual episodes), and the single-node Slurm
# cluster test. The last is labelled `slurm` and skipped (exit 77) unless
# TRACER_RUN_SLURM_TEST=1: it needs root, apt-get and three daemons. Run it
# with: TRACER_RUN_SLURM_TEST=1 ctest --test-dir build -L slurm --output-on-failure
set(_scaling ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME Scaling.SubmitSlurmWritesArrayScripts
  COMMAND ${_scaling}/submit_script_test.sh $<TARGET_FILE:tracer> ${CMAKE_SOURCE_DIR})
add_test(NAME Scaling.SubmitLocalShardsEqualSingleRun
  COMMAND ${_scaling}/submit_local_test.sh $<TARGET_FILE:tracer> ${CMAKE_SOURCE_DIR})
add_test(NAME Scaling.SubmitTrainingShardsEqualOneProcess
  COMMAND ${_scaling}/submit_train_test.sh $<TARGET_FILE:tracer> ${CMAKE_SOURCE_DIR})
add_test(NAME Scaling.SubmitScriptsQuoteEveryUserString
  COMMAND ${_scaling}/submit_hostile_test.sh $<TARGET_FILE:tracer> ${CMAKE_SOURCE_DIR})
add_test(NAME Scaling.SubmitDiagnosisShardsEqualOneProcess
  COMMAND ${_scaling}/submit_diagnose_test.sh $<TARGET_FILE:tracer> ${CMAKE_SOURCE_DIR})
add_test(NAME Scaling.SlurmClusterArrayEqualsSingleRun
  COMMAND ${_scaling}/slurm_cluster_test.sh $<TARGET_FILE:tracer> ${CMAKE_SOURCE_DIR})
set_tests_properties(Scaling.SubmitSlurmWritesArrayScripts Scaling.SubmitLocalShardsEqualSingleRun
  Scaling.SubmitTrainingShardsEqualOneProcess Scaling.SubmitScriptsQuoteEveryUserString
  Scaling.SubmitDiagnosisShardsEqualOneProcess PROPERTIES TIMEOUT 300 LABELS scaling)
set_tests_properties(Scaling.SlurmClusterArrayEqualsSingleRun
  PROPERTIES TIMEOUT 600 LABELS "scaling;slurm" SKIP_RETURN_CODE 77)
