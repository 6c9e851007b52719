tracer_add_test(analysis_test SOURCES stats_test.cc table1_test.cc LIBS tracer_analysis tracer_store)
