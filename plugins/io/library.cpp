// The io plugin family: generic sources, sinks and stream utilities.
#include "percept/plugin.hpp"

PERCEPT_PLUGIN_LIBRARY("percept_io", "0.1.0");
