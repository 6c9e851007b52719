# The network and its file format are a library of their own: the plugin
# and `tracer train` both link it.
add_library(tracer_policy_network STATIC policy_network.cc)
target_link_libraries(tracer_policy_network PUBLIC tracer_core nlohmann_json::nlohmann_json)
tracer_add_plugin(NAME policy SOURCES policy.cc LIBS tracer_policy_network)
