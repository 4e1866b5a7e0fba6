// The scene simulator's plugin family: sources that bring simulated scenes and their ground truth
// into pipelines (plugins/sim/README.md).
#include "percept/plugin.hpp"

PERCEPT_PLUGIN_LIBRARY("percept_sim", "0.1.0");
