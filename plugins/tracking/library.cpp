// The tracking plugin family: MOTChallenge files in and out, and CLEAR MOT evaluation.
#include "percept/plugin.hpp"

PERCEPT_PLUGIN_LIBRARY("percept_tracking", "0.1.0");
