// The audio plugin family: audio sources, direction-of-arrival estimators, the energy gate and the
// DoA histogram of the speaker localizer (algorithms.md §A1–A3).
#include "percept/plugin.hpp"

PERCEPT_PLUGIN_LIBRARY("percept_audio", "0.1.0");
