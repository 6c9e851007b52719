# tracer_records: what one episode leaves behind (the decision and episode
# records and their field tables) and the codec the worker pool sends them
# with. Below the store (which maps them to rows) and the trial engine
# (which fills them); knows neither SQL nor processes.
add_library(tracer_records STATIC records.cc role.cc record_fields.cc record_codec.cc)
target_link_libraries(tracer_records PUBLIC tracer_core PRIVATE nlohmann_json::nlohmann_json)
