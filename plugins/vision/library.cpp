// The vision plugin family: video and image-sequence sources, saliency proto-objects, visual and
// detection angle histograms through the shared camera model, the face-detector baseline and the
// annotated video of the speaker localizer (algorithms.md §A4, §A7).
#include "percept/plugin.hpp"

PERCEPT_PLUGIN_LIBRARY("percept_vision", "0.1.0");
