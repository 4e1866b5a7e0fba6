// The voice-energy gate (algorithms.md §A2; seed 000 §4.3): the ambient noise floor is the mean
// energy of the windows in the first `calibration` seconds; afterwards a window passes when its
// energy exceeds that floor by `margin_db` (or, in absolute mode, exceeds `level_db` dBFS). The gate
// stays closed during calibration, so every recording must open with silence (conventions.md).
#include <fmt/format.h>

#include <cmath>

#include "frame_checks.hpp"
#include "percept/node.hpp"
#include "percept/plugin.hpp"

namespace percept::audio {

class EnergyGate final : public Node {
 public:
  static constexpr Input<AudioFrame> kFrames{"frames", "audio windows"};
  static constexpr Output<Flag> kVoice{"voice", "true when the window is loud enough to be a voice"};
  static NodeContract contract() {
    return NodeContract("energy_gate", "voice activity from energy above a calibrated noise floor")
        .input(kFrames)
        .output(kVoice)
        .param(ParamSpec::choice("mode", {"relative", "absolute"}, "threshold above the calibrated floor, or a fixed level")
                   .defaults_to("relative"))
        .param(ParamSpec::real("calibration", "initial period that measures the noise floor").defaults_to(1.0).greater_than(0).in_unit("s"))
        .param(ParamSpec::real("margin_db", "relative mode: energy above the floor that opens the gate")
                   .defaults_to(10.0)
                   .range(0, 80)
                   .in_unit("dB"))
        .param(ParamSpec::real("level_db", "absolute mode: energy that opens the gate").defaults_to(-40.0).range(-160, 0).in_unit("dBFS"));
  }

  void open(Context& ctx) override {
    absolute_ = ctx.param<std::string>("mode") == "absolute";
    calibration_end_ = seconds_to_ns(ctx.param<double>("calibration"));
    margin_db_ = ctx.param<double>("margin_db");
    level_db_ = ctx.param<double>("level_db");
  }

  void process(Context& ctx) override {
    const AudioFrame& f = ctx.require(kFrames);
    const double db = energy_db(f);
    // One NaN would make the floor NaN and close the gate for good. The squares of finite floats sum
    // to a finite double (at most 2^256 each), so a non-finite energy is exactly a non-finite sample:
    // the separate pass over the samples runs only then, to name it.
    if (!std::isfinite(db)) check_finite(ctx, f);
    bool open = false;
    if (absolute_) {
      open = db > level_db_;
    } else if (ctx.timestamp() < calibration_end_) {
      floor_energy_ += std::pow(10.0, db / 10.0);
      ++calibration_windows_;
    } else {
      if (calibration_windows_ == 0)
        ctx.fail(fmt::format("no window started within the first {} s, so the noise floor was never measured",
                             format_seconds(calibration_end_)));
      const double floor_db = 10.0 * std::log10(floor_energy_ / static_cast<double>(calibration_windows_));
      open = db > floor_db + margin_db_;
    }
    ctx.emit(kVoice, ctx.timestamp(), Flag{open});
  }

  // Mean square over every channel, in dB relative to full scale (a full-scale square wave is 0 dB).
  // Summed in eight double lanes: the loop runs on every window, and one running sum would keep it
  // scalar and latency-bound.
  static double energy_db(const AudioFrame& f) {
    constexpr std::size_t kLanes = 8;
    double lane[kLanes] = {};
    const float* x = f.samples.data();
    const std::size_t n = f.samples.size();
    std::size_t i = 0;
    for (; i + kLanes <= n; i += kLanes)
      for (std::size_t j = 0; j < kLanes; ++j) lane[j] += static_cast<double>(x[i + j]) * x[i + j];
    double sum = 0;
    for (; i < n; ++i) sum += static_cast<double>(x[i]) * x[i];
    for (double v : lane) sum += v;
    const double mean = sum / static_cast<double>(std::max<std::size_t>(1, n));
    return 10.0 * std::log10(mean + 1e-20);
  }

 private:
  bool absolute_ = false;
  Timestamp calibration_end_ = 0;
  double margin_db_ = 10, level_db_ = -40, floor_energy_ = 0;
  std::int64_t calibration_windows_ = 0;
};

PERCEPT_REGISTER_NODE(EnergyGate);

}  // namespace percept::audio
