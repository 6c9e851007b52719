tracer_add_test(analysis_test SOURCES stats_test.cc inference_test.cc table1_test.cc svg_test.cc report_test.cc experiment_test.cc capability_test.cc compare_test.cc pca_test.cc rows_test.cc strategy_test.cc diagnose_test.cc interventional_test.cc
  LIBS tracer_analysis tracer_store tracer_experiment tracer_plugin nlohmann_json::nlohmann_json)
# report_test runs a tiny real sweep (these plugins) and the `tracer` CLI;
# table1_test runs two contexts of the Table I study (policy, nmpc).
add_dependencies(analysis_test tracer tracer_plugin_anchor tracer_plugin_none tracer_plugin_constant
  tracer_plugin_joint_pd tracer_plugin_policy tracer_plugin_nmpc tracer_plugin_identity tracer_plugin_history
  tracer_plugin_steered tracer_plugin_fault_objective tracer_plugin_fault_interaction tracer_plugin_fault_strategy
  tracer_plugin_fault_execution)
