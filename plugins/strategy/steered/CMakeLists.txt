tracer_add_plugin(NAME steered SOURCES steered.cc LIBS nlohmann_json::nlohmann_json)
