tracer_add_test(store_test SOURCES store_test.cc LIBS tracer_store SQLite::SQLite3)
tracer_add_test(schema_doc_test SOURCES schema_doc_test.cc LIBS tracer_store)
