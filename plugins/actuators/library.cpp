// The actuators plugin family (issue 9): the head controller that turns the robot head toward the
// fused speaker azimuth, a simulated pan joint that closes the loop in simulation, a driver node
// for real pan/tilt heads, and the pointing-error table for evaluating a following run.
#include "percept/plugin.hpp"

PERCEPT_PLUGIN_LIBRARY("percept_actuators", "0.1.0");
