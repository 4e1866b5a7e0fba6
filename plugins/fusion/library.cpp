// The fusion plugin family: the rules that combine the audio and visual angle histograms of the
// speaker localizer into one estimate per period (algorithms.md §A5), and the trainer of their
// likelihood tables (§A6).
#include "percept/plugin.hpp"

PERCEPT_PLUGIN_LIBRARY("percept_fusion", "0.1.0");
