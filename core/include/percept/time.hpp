// Time in Percept: int64 nanoseconds from the start of a recording (files) or from a monotonic
// clock (devices). See docs/conventions.md, "Time".
#pragma once

#include <cstdint>
#include <limits>
#include <string>

namespace percept {

using Timestamp = std::int64_t;  // nanoseconds

inline constexpr Timestamp kNanosPerSecond = 1'000'000'000;
// No packet is ever stamped at or after kTimestampMax: a stream whose bound reaches it has ended.
inline constexpr Timestamp kTimestampMax = std::numeric_limits<Timestamp>::max();
inline constexpr Timestamp kTimestampMin = std::numeric_limits<Timestamp>::min();

// The largest magnitude of seconds that converts to a Timestamp without overflow (parameters in
// seconds are checked against it; parameter.cpp).
inline constexpr double kLargestSeconds = 9.2e9;

constexpr Timestamp seconds_to_ns(double s) { return static_cast<Timestamp>(s * 1e9 + (s >= 0 ? 0.5 : -0.5)); }
constexpr double ns_to_seconds(Timestamp t) { return static_cast<double>(t) * 1e-9; }

// The time of sample `index` of a stream of `rate` samples per second (sample 0 at t = 0), rounded
// toward zero. Whole seconds and the rest are scaled apart: index × 10⁹ would overflow 64 bits after
// 6.4 days at 16 kHz.
constexpr Timestamp sample_time(std::int64_t index, std::int64_t rate) {
  return index / rate * kNanosPerSecond + index % rate * kNanosPerSecond / rate;
}

// a + b and a - b for a span b >= 0, held at the ends of the range instead of overflowing.
constexpr Timestamp saturating_add(Timestamp a, Timestamp b) { return a > kTimestampMax - b ? kTimestampMax : a + b; }
constexpr Timestamp saturating_sub(Timestamp a, Timestamp b) { return a < kTimestampMin + b ? kTimestampMin : a - b; }

// Exact decimal seconds ("1.25", "0.000000001"): no rounding, so text outputs are reproducible.
std::string format_seconds(Timestamp t);

}  // namespace percept
