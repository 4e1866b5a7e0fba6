// Time differences of arrival, one per microphone pair: tau > 0 when mic_b hears the sound first.
#pragma once

#include <vector>

#include "percept/message_type.hpp"

namespace percept {

struct TimeDifference {
  int mic_a = 0;
  int mic_b = 1;
  double tau_s = 0.0;
  double score = 0.0;  // peak height of the correlation
};

struct TimeDifferences {
  static constexpr bool kIsList = true;
  std::vector<TimeDifference> pairs;

  void describe(FieldWriter& w) const {
    for (const auto& p : pairs) {
      w.begin_record();
      w.field("mic_a", p.mic_a);
      w.field("mic_b", p.mic_b);
      w.field("tau_s", p.tau_s);
      w.field("score", p.score);
    }
  }
};

}  // namespace percept

PERCEPT_MESSAGE_TYPE(percept::TimeDifferences, "TimeDifferences", "per-pair time differences of arrival");
