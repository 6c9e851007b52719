# tracer_sim: the only code that includes Bullet (float64 build). Its public
# headers (world.h, terrain_probe.h, sim_bench.h) expose no Bullet types;
# bullet_scene.h is internal to this folder.
add_library(tracer_sim STATIC
  bullet_scene.cc
  world.cc
  world_scene.cc
  terrain_probe.cc
  sim_bench.cc)
add_library(tracer::sim ALIAS tracer_sim)
target_link_libraries(tracer_sim
  PUBLIC tracer::model
  PRIVATE PkgConfig::BULLET)
set_target_properties(tracer_sim PROPERTIES EXPORT_NAME sim)
