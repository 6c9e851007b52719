# One target per subfolder; dependencies form a DAG:
#   tracer_core (common + layers, shared: one vtable per interface)
#   tracer_model  -> tracer_core          (robot model, terrain; no Bullet)
#   tracer_plugin -> tracer_core          (registry, host side)
#   tracer_sim    -> tracer_model         (the only Bullet code)
#   tracer_store  -> tracer_core          (the only sqlite3.h code)
#   tracer_interaction -> tracer_core     (Interaction model; its fitting -> tracer_store)
#   tracer_calibration -> tracer_model    (regret model of the Objective; its fitting -> tracer_store)
#   tracer_experiment -> all of the above (specs, episode loop, runner)
#   tracer (CLI)  -> tracer_experiment, tracer_analysis
foreach(dir common records model plugin sim store trial fit interaction calibration experiment learning submit)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
# core/cli is added from the top level after analysis/, which it links.
