# Deliberately broken plugins, built outside the registry's search path.
set(FIXTURE_PLUGIN_DIR ${CMAKE_BINARY_DIR}/tests/fixture_plugins)
set(_fixtures no_symbol abi_too_new size_mismatch wrong_layer old_interface duplicate_name throwing_ctor good_strategy
  faulty_strategy wild_execution solver_stub_execution crashing_policy counting_interaction signal_strategy)
foreach(f ${_fixtures})
  add_library(fixture_${f} MODULE ${CMAKE_SOURCE_DIR}/tests/fixtures/plugins/${f}.cc)
  target_link_libraries(fixture_${f} PRIVATE tracer_core)
  set_target_properties(fixture_${f} PROPERTIES PREFIX "" OUTPUT_NAME "tracer_${f}"
    LIBRARY_OUTPUT_DIRECTORY ${FIXTURE_PLUGIN_DIR} CXX_VISIBILITY_PRESET hidden)
  list(APPEND _fixture_targets fixture_${f})
endforeach()

target_link_libraries(fixture_solver_stub_execution PRIVATE tracer_model)
target_link_libraries(fixture_crashing_policy PRIVATE tracer_learning)

tracer_add_test(registry_test SOURCES registry_test.cc LIBS tracer_plugin)
target_compile_definitions(registry_test PRIVATE FIXTURE_PLUGIN_DIR="${FIXTURE_PLUGIN_DIR}")
add_dependencies(registry_test ${_fixture_targets} tracer_plugin_anchor tracer_plugin_none tracer_plugin_constant)
