tracer_add_test(common_test SOURCES common_test.cc LIBS tracer_core)
