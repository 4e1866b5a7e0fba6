# The actuators family: the joint and the profile against their analytic responses, the controller's
# decisions and pointing_error's rows through the harness, the TCP driver and head_device against a fake peer on loopback
# (unit); the closed-loop following pipeline over scripted scenes and SIGINT (integration).
percept_test(test_actuators unit
  test_sim_head.cpp
  test_head_controller.cpp
  test_head_device.cpp
  test_pointing_error.cpp)
target_include_directories(test_actuators PRIVATE ${PROJECT_SOURCE_DIR}/plugins/actuators)
target_link_libraries(test_actuators PRIVATE percept_pan_tilt fmt::fmt)
add_dependencies(test_actuators percept_actuators)

percept_test(test_speaker_following integration
  test_sim_microphones_follow.cpp
  test_speaker_following.cpp)
target_link_libraries(test_speaker_following PRIVATE percept_scene fmt::fmt)
add_dependencies(test_speaker_following percept_actuators percept_sim percept_audio percept_vision percept_fusion)
