# tracer_learning: the learned high-level policy (network + file format) and
# its training (ARS). The `policy` Strategy plugin and `tracer train` link it.
add_library(tracer_learning STATIC policy_network.cc ars.cc)
add_library(tracer::learning ALIAS tracer_learning)
target_link_libraries(tracer_learning PUBLIC tracer_core tracer_model nlohmann_json::nlohmann_json)

# The trainer runs episodes, so it sits above tracer_experiment; kept out of
# tracer_learning so that the policy plugin does not link the simulator.
add_library(tracer_training STATIC trainer.cc ars_training.cc rollouts.cc)
target_link_libraries(tracer_training PUBLIC tracer_learning tracer_experiment)
target_compile_definitions(tracer_training PRIVATE TRACER_GIT_COMMIT="${TRACER_GIT_COMMIT}")
