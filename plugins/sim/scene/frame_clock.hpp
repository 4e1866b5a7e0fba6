// When a simulated camera's frames are captured (conventions.md "Time"): frame k at k/fps from the
// start of the recording, rounded to the nanosecond, and how many frames a recording holds. Whole
// frame rates are computed in integers so that every camera and the nodes agree to the nanosecond.
#pragma once

#include <cmath>
#include <cstdint>

#include "percept/time.hpp"

namespace percept::scene {

inline Timestamp frame_time_ns(std::int64_t k, double fps) {
  if (fps == std::floor(fps)) {
    const auto f = static_cast<std::int64_t>(fps);
    return (k * kNanosPerSecond * 2 + f) / (2 * f);  // k/fps exactly, rounded
  }
  return static_cast<Timestamp>(std::llround(static_cast<double>(k) * 1e9 / fps));
}

// The frames k with k/fps < duration.
inline std::int64_t frame_count_for(double duration, double fps) {
  std::int64_t n = 0;
  const Timestamp end = seconds_to_ns(duration);
  while (frame_time_ns(n, fps) < end) ++n;
  return n;
}

}  // namespace percept::scene
