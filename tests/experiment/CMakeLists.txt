tracer_add_test(spec_test SOURCES spec_test.cc json_params_test.cc context_generator_test.cc LIBS tracer_experiment)
tracer_add_test(runner_test SOURCES runner_test.cc LIBS tracer_experiment)
add_dependencies(runner_test tracer_plugin_anchor tracer_plugin_none tracer_plugin_constant tracer_plugin_joint_pd)
add_dependencies(spec_test tracer tracer_plugin_policy tracer_plugin_identity tracer_plugin_anchor tracer_plugin_none tracer_plugin_constant tracer_plugin_joint_pd)
# The fixture plugin segfaults on purpose and the test expects the worker to
# die of SIGSEGV; under -DTRACER_SANITIZE=ON, ASan would catch the signal and
# exit(1) instead. handle_segv=0 keeps the production behaviour (ignored
# without ASan).
tracer_add_test(faults_test SOURCES faults_test.cc LIBS tracer_experiment ENV "ASAN_OPTIONS=handle_segv=0")
target_compile_definitions(faults_test PRIVATE FIXTURE_PLUGIN_DIR="${CMAKE_BINARY_DIR}/tests/fixture_plugins")
add_dependencies(faults_test fixture_faulty_strategy tracer_plugin_anchor tracer_plugin_none tracer_plugin_joint_pd)
tracer_add_test(kill_resume_test SOURCES kill_resume_test.cc LIBS tracer_store tracer_model)
target_compile_definitions(kill_resume_test PRIVATE FIXTURE_PLUGIN_DIR="${CMAKE_BINARY_DIR}/tests/fixture_plugins")
# The sweep it kills: `tracer run`'s library calls with a commit window
# held open (the test hook lives in this executable, not in the store).
add_executable(kill_resume_runner kill_resume_runner.cc)
target_link_libraries(kill_resume_runner PRIVATE tracer_experiment)
set_target_properties(kill_resume_runner PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_dependencies(kill_resume_test kill_resume_runner tracer tracer_plugin_anchor tracer_plugin_none tracer_plugin_constant
  tracer_plugin_nmpc fixture_faulty_strategy)
tracer_add_test(baseline_test SOURCES baseline_test.cc LIBS tracer_experiment)
add_dependencies(baseline_test tracer tracer_plugin_anchor tracer_plugin_none tracer_plugin_constant tracer_plugin_joint_pd tracer_plugin_policy tracer_plugin_identity)
tracer_add_test(shard_merge_test SOURCES shard_merge_test.cc LIBS tracer_experiment)
target_compile_definitions(shard_merge_test PRIVATE FIXTURE_PLUGIN_DIR="${CMAKE_BINARY_DIR}/tests/fixture_plugins")
add_dependencies(shard_merge_test tracer_plugin_anchor tracer_plugin_none tracer_plugin_constant tracer_plugin_nmpc
  fixture_faulty_strategy)

# Simulation faults. The world clips torques to the URDF effort limits, so the
# exploding-velocity case needs a robot whose limits are absurd: the Go2 with
# every effort limit at 10^6 N*m, generated here from the shipped model.
file(READ ${CMAKE_SOURCE_DIR}/experiments/robots/go2.urdf _go2_urdf)
string(REGEX REPLACE "effort=\"[0-9.]+\"" "effort=\"1000000\"" _go2_absurd "${_go2_urdf}")
file(WRITE ${CMAKE_BINARY_DIR}/tests/fixtures/go2_absurd_effort.urdf "${_go2_absurd}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/experiments/robots/go2.urdf)
tracer_add_test(sim_faults_test SOURCES sim_faults_test.cc LIBS tracer_experiment)
target_compile_definitions(sim_faults_test PRIVATE FIXTURE_PLUGIN_DIR="${CMAKE_BINARY_DIR}/tests/fixture_plugins"
  ABSURD_ROBOT_URDF="${CMAKE_BINARY_DIR}/tests/fixtures/go2_absurd_effort.urdf")
add_dependencies(sim_faults_test fixture_wild_execution fixture_solver_stub_execution tracer_plugin_anchor tracer_plugin_none tracer_plugin_constant
  tracer_plugin_joint_pd)

tracer_add_test(shipped_artifacts_test SOURCES shipped_artifacts_test.cc LIBS tracer_experiment)
add_dependencies(shipped_artifacts_test tracer_plugin_anchor tracer_plugin_none tracer_plugin_constant tracer_plugin_policy tracer_plugin_identity
  tracer_plugin_nmpc)

# The heterogeneous study's splits: disjoint, every family in each.
tracer_add_test(study_splits_test SOURCES study_splits_test.cc LIBS tracer_experiment tracer::analysis)
add_dependencies(study_splits_test tracer_plugin_anchor tracer_plugin_none tracer_plugin_constant tracer_plugin_policy
  tracer_plugin_identity tracer_plugin_nmpc tracer_plugin_history tracer_plugin_calibrated)

tracer_add_test(golden_rows_test SOURCES golden_rows_test.cc LIBS tracer_experiment)
add_dependencies(golden_rows_test tracer_plugin_anchor tracer_plugin_none tracer_plugin_constant tracer_plugin_policy tracer_plugin_identity
  tracer_plugin_nmpc)

tracer_add_test(identity_test SOURCES identity_test.cc LIBS tracer_experiment)
add_dependencies(identity_test tracer_plugin_anchor tracer_plugin_none tracer_plugin_constant tracer_plugin_joint_pd)
tracer_add_test(signals_test SOURCES signals_test.cc LIBS tracer_experiment)
target_compile_definitions(signals_test PRIVATE FIXTURE_PLUGIN_DIR="${CMAKE_BINARY_DIR}/tests/fixture_plugins")
add_dependencies(signals_test fixture_signal_strategy tracer_plugin_anchor tracer_plugin_none tracer_plugin_joint_pd)
