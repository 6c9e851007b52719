# tracer_sim: the only code that includes Bullet (float64 build). Its public
# headers (world.h, sim_bench.h) expose no Bullet types; bullet_scene.h is
# internal to this folder.
add_library(tracer_sim STATIC
  bullet_scene.cc
  world.cc
  world_scene.cc
  sim_bench.cc)
add_library(tracer::sim ALIAS tracer_sim)
target_link_libraries(tracer_sim
  PUBLIC tracer::model
  PRIVATE PkgConfig::BULLET)
set_target_properties(tracer_sim PROPERTIES EXPORT_NAME sim)

# The test probe (a sphere dropped on the ground Bullet builds, to check the
# terrain model against the physics): Bullet code, so it lives here, but it
# is built only with the tests and linked only by them.
if(TRACER_BUILD_TESTS)
  add_library(tracer_sim_probe STATIC terrain_probe.cc)
  target_link_libraries(tracer_sim_probe PUBLIC tracer_sim PRIVATE PkgConfig::BULLET)
endif()
