# Scene simulator: the shared FFT (core/dsp) and the room acoustics (plugins/sim/acoustics).
percept_test(test_acoustics unit
  test_dsp.cpp
  test_acoustics.cpp
  test_renderer.cpp)
target_link_libraries(test_acoustics PRIVATE percept_acoustics)

# Seconds of RIR generation: the T60 sweep.
percept_test(test_acoustics_accuracy accuracy
  test_acoustics_accuracy.cpp)
target_link_libraries(test_acoustics_accuracy PRIVATE percept_acoustics)

# Scene files, the simulator's signals, `percept simulate` and the percept_sim nodes.
percept_test(test_scene unit
  test_scene_parser.cpp
  test_scene_signals.cpp
  test_dataset_paths.cpp)
target_link_libraries(test_scene PRIVATE percept_scene)
percept_test(test_scene_simulation integration
  test_scene_simulation.cpp
  test_sim_nodes.cpp)
target_link_libraries(test_scene_simulation PRIVATE percept_scene)
add_dependencies(test_scene_simulation percept_sim)

# Builds the quick audio data set three times: tens of seconds.
percept_test(test_audio_dataset accuracy
  test_audio_dataset.cpp)
target_link_libraries(test_audio_dataset PRIVATE percept_scene)
add_dependencies(test_audio_dataset percept_sim)

# The head camera: geometry, lighting, occlusion, determinism, scene errors, OpenCV's Haar detector.
percept_test(test_head_camera integration
  test_head_camera.cpp)
target_link_libraries(test_head_camera PRIVATE percept_scene fmt::fmt opencv_objdetect opencv_videoio)
add_dependencies(test_head_camera percept_sim)

# The ceiling camera: geometry against a hand-computed pinhole, the robot's arcs, gt.txt boxes, the
# fish-eye calibration, determinism, sim_ceiling_camera against `percept simulate`, the closed loop.
percept_test(test_ceiling_camera integration
  test_ceiling_camera.cpp)
target_link_libraries(test_ceiling_camera PRIVATE percept_scene fmt::fmt opencv_videoio)
add_dependencies(test_ceiling_camera percept_sim)
