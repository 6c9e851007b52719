tracer_add_test(sim_test SOURCES world_test.cc terrain_probe_test.cc sim_bench_test.cc ground_material_test.cc
  LIBS tracer_sim_probe)

# Standing benchmark per terrain family (or a context file), not registered
# with ctest and not built by default: cmake --build build --target
# sim_bench_tool, then build/tests/sim_bench_tool --help.
add_executable(sim_bench_tool EXCLUDE_FROM_ALL sim_bench_tool.cc)
target_link_libraries(sim_bench_tool PRIVATE tracer::sim tracer::experiment)
target_compile_definitions(sim_bench_tool PRIVATE TRACER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_target_properties(sim_bench_tool PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
