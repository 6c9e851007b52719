# tracer_model: robot model (URDF as data), kinematics and terrain. No Bullet:
# controllers and planners link this without pulling in the physics engine.
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)

add_library(tracer_model SHARED
  robot_model.cc
  robot_meshes.cc
  urdf_reader.cc
  urdf_preprocess.cc
  urdf_body_tree.cc
  urdf_model_assembly.cc
  perlin_noise.cc
  perturbation.cc
  terrain.cc
  stored_context.cc
  rotation.cc)
add_library(tracer::model ALIAS tracer_model)
target_link_libraries(tracer_model
  PUBLIC tracer::core Eigen3::Eigen
  # urdfdom's own header includes <tinyxml.h>; we also read our <tracer>
  # extension and <capsule> geometry with it (urdfdom knows neither).
  PRIVATE PkgConfig::URDFDOM PkgConfig::TINYXML)
set_target_properties(tracer_model PROPERTIES EXPORT_NAME model)
