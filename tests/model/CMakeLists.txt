tracer_add_test(robot_model_test SOURCES robot_model_test.cc LIBS tracer::model)
tracer_add_test(urdf_reader_test SOURCES urdf_reader_test.cc robot_meshes_test.cc LIBS tracer::model)
tracer_add_test(terrain_test SOURCES terrain_test.cc terrain_family_test.cc LIBS tracer::model)
# Terrain contexts read from JSON the way the spec reader does (JsonParamReader).
tracer_add_test(terrain_json_test SOURCES terrain_json_test.cc LIBS tracer::model)
