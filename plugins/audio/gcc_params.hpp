// The parameters of the pair estimators built on Gcc (`gcc_phat`, `gcc_block`): declared once so the
// two nodes, swapped for one another by a pipeline variant, take the same names, defaults and ranges.
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "array_geometry.hpp"
#include "gcc.hpp"
#include "percept/node.hpp"

namespace percept::audio {

struct PairGeometry {
  double mic_distance = 0.135;    // m, between microphones 0 and 1
  double speed_of_sound = 343.0;  // m/s
  double max_lag = 0.0;           // samples; 0: the physical limit d/c
  // +1 when channel 0 is the left microphone (conventions.md), −1 when a geometry puts it on the right:
  // the lag's sign, and with it the azimuth, is mirrored.
  double lag_sign = 1.0;
  std::optional<ArrayGeometry> array;  // when `geometry` is set: every pair's own distance bounds its lag

  // The largest |lag| in samples at `rate` worth searching for pair (i, j): `max_lag` when set, else
  // the pair's d/c; a pair other than (0, 1) without a geometry may lie anywhere, so its whole window.
  double lag_limit(int i, int j, int rate) const {
    if (max_lag > 0) return max_lag;
    if (i == 0 && j == 1) return mic_distance / speed_of_sound * rate;
    if (array && j < array->size()) return array->distance(i, j) / speed_of_sound * rate;
    return std::numeric_limits<double>::infinity();
  }
};

inline NodeContract& declare_gcc_params(NodeContract& c) {
  return c
      .param(ParamSpec::choice("weighting", {"phat", "none", "scot", "roth", "phat_beta"}, "cross-spectrum weighting").defaults_to("phat"))
      .param(ParamSpec::real("beta", "PHAT-β exponent").defaults_to(0.7).range(0, 1))
      .param(ParamSpec::real("psd_smoothing", "SCOT, ROTH: forgetting factor of the auto-spectra averaged over windows; 0: this window's")
                 .defaults_to(0.9)
                 .range(0, 0.999))
      .param(ParamSpec::choice("window_function", {"hann", "hamming", "rect"}, "taper applied to each window").defaults_to("hann"))
      .param(ParamSpec::real("min_freq", "lowest frequency used").defaults_to(0.0).at_least(0).in_unit("Hz"))
      .param(ParamSpec::real("max_freq", "highest frequency used; 0: Nyquist").defaults_to(0.0).at_least(0).in_unit("Hz"))
      .param(
          ParamSpec::integer("interpolation", "interpolation factor of the correlation, as zero padding (lag resolution 1/factor sample)")
              .defaults_to(16)
              .range(1, 64))
      .param(ParamSpec::real("outer_peak_ratio",
                             "a local maximum two or more samples farther from lag 0 than the highest peak, and at least this fraction of "
                             "its height, is the direct path (reflections from nearer broadside stack into the highest one; gcc.hpp); "
                             "0: the highest peak")
                 .defaults_to(0.0)
                 .range(0, 1))
      .param(ParamSpec::real("onset_t60",
                             "each frequency bin counts with the share of its power above the tail the earlier windows left, decaying "
                             "60 dB in this time (the direct sound precedes its reflections; gcc.hpp); 0: every bin")
                 .defaults_to(0.0)
                 .range(0, 10)
                 .in_unit("s"))
      .param(ParamSpec::real("mic_distance", "distance between microphones 0 and 1").defaults_to(0.135).greater_than(0).in_unit("m"))
      .param(
          ParamSpec::existing_file("geometry",
                                   "microphone positions (a recording's microphones.yaml or config/arrays/*.yaml): when set, the distance "
                                   "between microphones 0 and 1 comes from it and mic_distance is ignored")
              .defaults_to(std::string()))
      .param(ParamSpec::real("speed_of_sound", "speed of sound").defaults_to(343.0).range(300, 400).in_unit("m/s"))
      .param(
          ParamSpec::real("max_lag", "largest |lag| searched; 0: the physical limit d/c").defaults_to(0.0).at_least(0).in_unit("samples"));
}

inline GccOptions gcc_options_from(const Context& ctx) {
  GccOptions o;
  o.weighting = weighting_from_name(ctx.param<std::string>("weighting"));
  o.beta = ctx.param<double>("beta");
  o.psd_smoothing = ctx.param<double>("psd_smoothing");
  o.window = ctx.param<std::string>("window_function");
  o.min_freq_hz = ctx.param<double>("min_freq");
  o.max_freq_hz = ctx.param<double>("max_freq");
  o.interpolation = ctx.param<int>("interpolation");
  o.outer_peak_ratio = ctx.param<double>("outer_peak_ratio");
  o.onset_t60 = ctx.param<double>("onset_t60");
  return o;
}

inline PairGeometry pair_geometry_from(Context& ctx) {
  PairGeometry pair;
  pair.mic_distance = ctx.param<double>("mic_distance");
  pair.speed_of_sound = ctx.param<double>("speed_of_sound");
  pair.max_lag = ctx.param<double>("max_lag");
  if (const std::string path = ctx.param<std::string>("geometry"); !path.empty()) {
    try {
      pair.array = load_array_geometry(path);
    } catch (const std::runtime_error& e) {
      ctx.fail(fmt::format("parameter 'geometry': {}", e.what()));
    }
    const auto& p0 = pair.array->microphones[0].position;
    const auto& p1 = pair.array->microphones[1].position;
    // The azimuth is the angle from the head's x axis (conventions.md); a pair along another axis
    // measures the angle from its own, which no fixed mapping turns into the head's. Its time
    // differences are still right, so the node runs, and says so.
    const double dx = p1[0] - p0[0], across = std::hypot(p1[1] - p0[1], p1[2] - p0[2]);
    if (across > 0.02 * std::fabs(dx))
      ctx.warn(
          fmt::format("parameter 'geometry': microphones 0 and 1 of '{}' are at ({}, {}, {}) and ({}, {}, {}) m, not along the "
                      "head's x axis, so output 'direction' is the angle from their own axis, not the head's azimuth "
                      "(conventions.md); srp_phat gives the azimuth of any layout",
                      path, p0[0], p0[1], p0[2], p1[0], p1[1], p1[2]));
    pair.mic_distance = pair.array->distance(0, 1);
    pair.lag_sign = dx < 0 ? -1.0 : 1.0;
  }
  return pair;
}

}  // namespace percept::audio
