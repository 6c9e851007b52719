add_library(tracer_store STATIC sqlite.cc schema.cc views.cc result_store.cc merge.cc)
add_library(tracer::store ALIAS tracer_store)
target_link_libraries(tracer_store PUBLIC tracer_core tracer_records PRIVATE SQLite::SQLite3)
