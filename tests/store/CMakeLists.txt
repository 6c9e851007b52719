tracer_add_test(store_test SOURCES store_test.cc LIBS tracer_store SQLite::SQLite3)
