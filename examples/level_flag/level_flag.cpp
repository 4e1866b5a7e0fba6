// An example plugin, complete: one node that raises a flag when an audio frame is loud.
// The walkthrough is docs/plugin-guide.md.
#include <algorithm>
#include <cmath>

#include "percept/node.hpp"
#include "percept/plugin.hpp"

namespace example {

using namespace percept;

// Emits Flag{true} for each frame whose RMS level, over all channels, reaches `threshold_db` dBFS.
class LevelFlag final : public Node {
 public:
  static constexpr Input<AudioFrame> kAudio{"audio", "frames to measure"};
  static constexpr Output<Flag> kLoud{"loud", "true when the frame reaches the threshold"};
  static NodeContract contract() {
    return NodeContract("level_flag", "flags audio frames whose RMS level reaches a threshold")
        .input(kAudio)
        .output(kLoud)
        .param(ParamSpec::real("threshold_db", "level that counts as loud").defaults_to(-30.0).range(-120, 0).in_unit("dBFS"));
  }
  void open(Context& ctx) override { threshold_db_ = ctx.param<double>("threshold_db"); }
  void process(Context& ctx) override {
    const AudioFrame& frame = ctx.require(kAudio);
    double energy = 0;
    for (float s : frame.samples) energy += static_cast<double>(s) * s;
    const double rms = std::sqrt(energy / static_cast<double>(std::max<std::size_t>(1, frame.samples.size())));
    ctx.emit(kLoud, ctx.timestamp(), Flag{20.0 * std::log10(rms + 1e-12) >= threshold_db_});
  }

 private:
  double threshold_db_ = -30.0;
};

PERCEPT_REGISTER_NODE(LevelFlag);

}  // namespace example

PERCEPT_PLUGIN_LIBRARY("percept_example", "1.0.0");
