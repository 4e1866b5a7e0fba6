# The actuators family: head control, the simulated head, the pan/tilt device driver.
# The TCP driver is a small static library so that the tests drive it against a fake peer directly.
add_library(percept_pan_tilt STATIC tcp_pan_tilt_device.cpp)
target_include_directories(percept_pan_tilt PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(percept_pan_tilt PRIVATE fmt::fmt)
set_target_properties(percept_pan_tilt PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

percept_add_plugin(percept_actuators
  SOURCES library.cpp head_controller.cpp sim_head.cpp head_device.cpp pointing_error.cpp
  LIBRARIES percept_pan_tilt fmt::fmt)
