# Fast tests of one piece each (labels: unit), and simulations asserting physics
# (labels: physics). Slow scenarios are labelled slow and left out of the default run.

mixsph_test(test_kernel unit test_kernel.cpp)
mixsph_test(test_parallel unit test_parallel.cpp)
mixsph_test(test_neighbors unit test_neighbors.cpp)
mixsph_test(test_forces unit test_forces.cpp)
mixsph_test(test_transport unit test_transport.cpp)
mixsph_test(test_transport_carry unit test_transport_carry.cpp)
mixsph_test(test_transport_scenes physics test_transport_scenes.cpp)
# The same scenes at full length (20,000 steps of the three-phase dam break, minutes).
mixsph_test(test_transport_scenes_full slow test_transport_scenes.cpp)
target_compile_definitions(test_transport_scenes_full PRIVATE MIXSPH_FULL_LENGTH)
mixsph_test(test_drag unit test_drag.cpp)
mixsph_test(test_physics physics test_physics.cpp)
mixsph_test(test_scene unit test_scene.cpp)
mixsph_test(test_cli unit test_cli.cpp)
add_dependencies(test_cli mixsph)
mixsph_test(test_output unit test_output.cpp)
# Checkpoints, resume, signals, the folder's lock, failing disks: the program run as a user runs it.
mixsph_test(test_checkpoint unit test_checkpoint.cpp)
add_dependencies(test_checkpoint mixsph)
# 100,000 steps of a three-phase scene: volume and memory over a long run (minutes).
mixsph_test(test_soak slow test_soak.cpp)
mixsph_test(test_energy physics test_energy.cpp)
mixsph_test(test_walls physics test_walls.cpp)
mixsph_test(test_incompressible physics test_incompressible.cpp)
mixsph_test(test_initial_fluid unit test_initial_fluid.cpp)
mixsph_test(test_geometry unit test_geometry.cpp)
mixsph_test(test_scene_shapes physics test_scene_shapes.cpp)
# The filled glass and bunny watched for 2 s instead of 0.3 s.
mixsph_test(test_scene_shapes_full slow test_scene_shapes.cpp)
target_compile_definitions(test_scene_shapes_full PRIVATE MIXSPH_FULL_LENGTH)
mixsph_test(test_moving_walls physics test_moving_walls.cpp)
mixsph_test(test_sources physics test_sources.cpp)
mixsph_test(test_control physics test_control.cpp)
add_dependencies(test_control mixsph)

# Fuzzing of the scene loader and --set: mutated copies of every shipped scene must load or fail
# with an InputError (docs/fuzzing.md; MIXSPH_FUZZ_ITERATIONS sets the count).
mixsph_test(test_scene_fuzz unit test_scene_fuzz.cpp)
