// A message type of this plugin, not of the core: the level of one audio frame. It is recordable
// because loudness.cpp registers a serializer for it under its MessageType name.
#pragma once

#include "percept/message_type.hpp"

namespace loudness {

struct Loudness {
  double rms_dbfs = -120.0;
  double peak = 0.0;  // largest absolute sample

  void describe(percept::FieldWriter& w) const {
    w.begin_record();
    w.field("rms_dbfs", rms_dbfs);
    w.field("peak", peak);
  }
};

}  // namespace loudness

PERCEPT_MESSAGE_TYPE(loudness::Loudness, "Loudness", "RMS level (dBFS) and peak of an audio frame");
