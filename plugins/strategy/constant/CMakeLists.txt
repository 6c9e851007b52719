tracer_add_plugin(NAME constant SOURCES constant.cc LIBS nlohmann_json::nlohmann_json)
