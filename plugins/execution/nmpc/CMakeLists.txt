# Execution plugin `nmpc`: centroidal NMPC (Ipopt) + gait + footholds +
# swing + torque mapping. See README.md.

# The LDLᵀ linear solver Ipopt loads through its Pardiso loader
# (`linear_solver pardiso`); a shared library because Ipopt dlopens it.
add_library(tracer_nmpc_ldlt SHARED pardiso_ldlt.cc sparse_ldlt.cc)
target_link_libraries(tracer_nmpc_ldlt PRIVATE tracer::core Eigen3::Eigen)
# SONAME libpardiso.so: the bare name Ipopt 3.11 dlopen()s resolves to this
# library once the plugin has loaded it by path (see ldlt_library.h).
set_target_properties(tracer_nmpc_ldlt PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON NO_SONAME ON)
target_link_options(tracer_nmpc_ldlt PRIVATE "LINKER:-soname,libpardiso.so")

# Cheap Ipopt::CpuTime/SysTime (see ipopt_clock.cc); must precede libipopt
# in every link line that has both, which tracer_nmpc_core's order ensures.
add_library(tracer_nmpc_ipopt_clock SHARED ipopt_clock.cc)
set_target_properties(tracer_nmpc_ipopt_clock PROPERTIES CXX_VISIBILITY_PRESET hidden)

# Everything else, as a static library the plugin and the tests link.
set(_nmpc_core_sources
  block_sparsity.cc
  centroidal_nlp.cc
  foothold.cc
  gait.cc
  ipopt_tnlp.cc
  ldlt_library.cc
  leg_control.cc
  nmpc_controller.cc
  nmpc_params.cc
  nmpc_solver.cc
  slip_estimator.cc
  sparse_ldlt.cc
  srb_dynamics.cc
  swing.cc
  terrain_plan.cc)
add_library(tracer_nmpc_core STATIC ${_nmpc_core_sources})
target_link_libraries(tracer_nmpc_core
  PUBLIC tracer::core tracer::model Eigen3::Eigen tracer_nmpc_ipopt_clock PkgConfig::IPOPT
  PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(tracer_nmpc_core PRIVATE
  TRACER_NMPC_LDLT_LIBRARY_PATH="$<TARGET_FILE:tracer_nmpc_ldlt>")
# Hidden like the plugin module itself: the plugin exports only its info
# symbol, not this library's (or Ipopt's inline) symbols.
set_target_properties(tracer_nmpc_core PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
add_dependencies(tracer_nmpc_core tracer_nmpc_ldlt)


# The plugin: the layer interfaces and the controller, no simulator.
tracer_add_plugin(NAME nmpc SOURCES nmpc_plugin.cc LIBS tracer_nmpc_core)

# Closed-loop walks and the benchmarks behind `tracer bench nmpc` and
# `tracer bench closed-loop`: they need the simulator, so they are a tool of
# their own (bench/), next to `tracer`, which runs it.
add_library(tracer_nmpc_bench STATIC bench/nmpc_bench.cc)
target_link_libraries(tracer_nmpc_bench PUBLIC tracer_nmpc_core tracer::sim)
add_executable(tracer-bench-nmpc bench/bench_main.cc)
target_link_libraries(tracer-bench-nmpc PRIVATE tracer_nmpc_bench fmt::fmt nlohmann_json::nlohmann_json)
install(TARGETS tracer-bench-nmpc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Installed next to libtracer_core: the plugin finds the LDLᵀ library there
# and needs the clock library through its RUNPATH.
install(TARGETS tracer_nmpc_ldlt tracer_nmpc_ipopt_clock LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
