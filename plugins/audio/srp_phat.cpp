// SRP-PHAT direction of arrival for an array of any number of microphones (DiBiase et al. 2001; the
// issue's extension of algorithms.md §A1 to bigger arrays): per window, the PHAT-weighted
// correlations of every pair summed at the time differences of each far-field direction of a
// horizontal grid; the direction of the largest sum, refined between grid points, is the azimuth.
// The geometry comes from a file (config/arrays/*.yaml); channel c is microphone c. A linear array
// cannot tell a direction from its mirror image about its axis, so for one along x (the robot head)
// the search covers 0–180° only, as gcc_phat's arccos does; with two microphones the two agree.
#include <fmt/format.h>

#include <memory>

#include "array_geometry.hpp"
#include "frame_checks.hpp"
#include "percept/angles.hpp"
#include "percept/node.hpp"
#include "percept/plugin.hpp"
#include "steered_response.hpp"

namespace percept::audio {

class SrpPhat final : public Node {
 public:
  static constexpr Input<AudioFrame> kFrames{"frames", "windows with one channel per microphone of the geometry"};
  static constexpr Output<DirectionEstimate> kDirection{"direction", "azimuth of the largest steered response, one per window"};
  static NodeContract contract() {
    return NodeContract("srp_phat", "direction of arrival by steered response power (SRP-PHAT) for any microphone array")
        .input(kFrames)
        .output(kDirection)
        .param(ParamSpec::existing_file("geometry", "microphone positions in the head frame (YAML, e.g. config/arrays/robot_head.yaml)"))
        .param(ParamSpec::choice("azimuth_range", {"auto", "front", "full"},
                                 "search 0–180° (front) or 0–360° (full); auto: front for a linear array along x, else full")
                   .defaults_to("auto"))
        .param(
            ParamSpec::real("resolution", "step of the direction grid before refinement").defaults_to(1.0).range(0.01, 45).in_unit("deg"))
        .param(
            ParamSpec::choice("weighting", {"phat", "none", "scot", "roth", "phat_beta"}, "cross-spectrum weighting").defaults_to("phat"))
        .param(ParamSpec::real("beta", "PHAT-β exponent").defaults_to(0.7).range(0, 1))
        .param(ParamSpec::choice("window_function", {"hann", "hamming", "rect"}, "taper applied to each window").defaults_to("hann"))
        .param(ParamSpec::real("min_freq", "lowest frequency used").defaults_to(0.0).at_least(0).in_unit("Hz"))
        .param(ParamSpec::real("max_freq", "highest frequency used; 0: Nyquist").defaults_to(0.0).at_least(0).in_unit("Hz"))
        .param(ParamSpec::integer("interpolation", "zero-padding factor of the correlations the grid is searched on")
                   .defaults_to(4)
                   .range(1, 64))
        .param(ParamSpec::real("speed_of_sound", "speed of sound").defaults_to(343.0).range(300, 400).in_unit("m/s"));
  }

  void open(Context& ctx) override {
    const std::string path = ctx.param<std::string>("geometry");
    try {
      geometry_ = load_array_geometry(path);
    } catch (const std::runtime_error& e) {
      ctx.fail(e.what());
    }
    const std::string range = ctx.param<std::string>("azimuth_range");
    options_.front_only = range == "front" || (range == "auto" && geometry_.is_linear_along_x());
    if (range == "auto" && geometry_.is_linear() && !geometry_.is_linear_along_x())
      ctx.warn(
          fmt::format("'{}' is a linear array not along the head's x axis: directions mirrored about its axis are indistinguishable, "
                      "so about half of the 0–360° estimates are mirror images",
                      path));
    options_.resolution_deg = ctx.param<double>("resolution");
    options_.speed_of_sound = ctx.param<double>("speed_of_sound");
    options_.gcc.weighting = weighting_from_name(ctx.param<std::string>("weighting"));
    options_.gcc.beta = ctx.param<double>("beta");
    options_.gcc.window = ctx.param<std::string>("window_function");
    options_.gcc.min_freq_hz = ctx.param<double>("min_freq");
    options_.gcc.max_freq_hz = ctx.param<double>("max_freq");
    options_.gcc.interpolation = ctx.param<int>("interpolation");
  }

  void process(Context& ctx) override {
    const AudioFrame& f = ctx.require(kFrames);
    if (f.channels != geometry_.size())
      ctx.fail(fmt::format("frames have {} channels, the geometry '{}' has {} microphones (channel c is microphone c)", f.channels,
                           geometry_.name, geometry_.size()));
    format_.check(ctx, f);
    check_finite(ctx, f);
    if (!srp_) {
      try {
        srp_ = std::make_unique<SteeredResponse>(geometry_, static_cast<int>(f.frames()), f.sample_rate, options_);
      } catch (const std::invalid_argument& e) {
        ctx.fail(e.what());
      }
    }
    std::vector<std::span<const float>> channels;
    for (int c = 0; c < f.channels; ++c) channels.push_back(f.channel(c));
    const SrpEstimate e = srp_->locate(channels, ns_to_seconds(ctx.timestamp()));
    DirectionEstimate d;
    // Directions behind the head (full range) read as negative: (−180°, 180°], as body-frame azimuths do.
    d.azimuth_head_deg = options_.front_only ? e.azimuth_deg : wrap_deg(e.azimuth_deg);
    d.confidence = std::clamp(e.power, 0.0, 1.0);
    d.evidence = "audio";
    ctx.emit(kDirection, ctx.timestamp(), d);
  }

 private:
  ArrayGeometry geometry_;
  SrpOptions options_;
  FrameFormat format_;
  std::unique_ptr<SteeredResponse> srp_;
};

PERCEPT_REGISTER_NODE(SrpPhat);

}  // namespace percept::audio
