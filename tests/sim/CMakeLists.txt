tracer_add_test(world_test SOURCES world_test.cc LIBS tracer::sim)
tracer_add_test(terrain_probe_test SOURCES terrain_probe_test.cc LIBS tracer::sim)
tracer_add_test(sim_bench_test SOURCES sim_bench_test.cc LIBS tracer::sim)
tracer_add_test(ground_material_test SOURCES ground_material_test.cc LIBS tracer::sim)
