# Tests of the nmpc Execution plugin. The ctest-registered suites are fast;
# the full closed-loop grids live in nmpc_closed_loop_grid (see the plugin's
# README for how to run them).
if(NOT TARGET tracer_nmpc_core)
  return()
endif()

tracer_add_test(nmpc_solver_test
  SOURCES srb_dynamics_test.cc centroidal_nlp_test.cc sparse_ldlt_test.cc nmpc_solver_test.cc gait_test.cc
          foothold_swing_test.cc nmpc_controller_test.cc terrain_plan_test.cc
  LIBS tracer_nmpc_core)
target_include_directories(nmpc_solver_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} /usr/include/mumps_seq)
# Direct MUMPS calls: the LDLᵀ is checked against it on the same matrices.
target_link_libraries(nmpc_solver_test PRIVATE dmumps_seq mumps_common_seq mpiseq_seq)

# Closed loop with the simulator: a fast subset for ctest ...
tracer_add_test(nmpc_closed_loop_test SOURCES nmpc_closed_loop_test.cc LIBS tracer_nmpc_bench)
target_include_directories(nmpc_closed_loop_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# ... and the full closed-loop grids, not registered and not built by
# default (run by hand: cmake --build build --target nmpc_closed_loop_grid).
add_executable(nmpc_closed_loop_grid EXCLUDE_FROM_ALL nmpc_closed_loop_grid.cc)
target_link_libraries(nmpc_closed_loop_grid PRIVATE tracer_nmpc_bench GTest::gtest GTest::gtest_main)
target_include_directories(nmpc_closed_loop_grid PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(nmpc_closed_loop_grid PRIVATE TRACER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_target_properties(nmpc_closed_loop_grid PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
