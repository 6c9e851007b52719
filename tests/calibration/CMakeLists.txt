tracer_add_test(calibration_test SOURCES calibration_test.cc LIBS tracer_calibration_fit tracer_plugin tracer_model)
add_dependencies(calibration_test tracer_plugin_calibrated)
add_test(NAME Calibration.SampledSweepFitAndReportEndToEnd
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sampled_pipeline_test.sh $<TARGET_FILE:tracer> ${CMAKE_SOURCE_DIR})
set_tests_properties(Calibration.SampledSweepFitAndReportEndToEnd PROPERTIES TIMEOUT 300 LABELS calibration)
