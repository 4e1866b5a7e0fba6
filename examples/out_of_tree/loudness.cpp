// An out-of-tree plugin: one node, one message type of its own and that type's serializer, built
// with find_package(Percept) and percept_add_plugin() against an installed SDK.
#include "loudness.hpp"

#include <algorithm>
#include <cmath>

#include "percept/node.hpp"
#include "percept/plugin.hpp"
#include "percept/serialization.hpp"

namespace loudness {

using namespace percept;

// Measures each audio frame over all of its channels.
class LoudnessMeter final : public Node {
 public:
  static constexpr Input<AudioFrame> kAudio{"audio", "frames to measure"};
  static constexpr Output<Loudness> kLevel{"level", "the level of each frame"};
  static NodeContract contract() {
    return NodeContract("loudness", "measures the RMS level (dBFS) and peak of each audio frame")
        .input(kAudio)
        .output(kLevel)
        .param(ParamSpec::real("floor_db", "level reported for silence").defaults_to(-120.0).range(-300, 0).in_unit("dBFS"));
  }
  void open(Context& ctx) override { floor_db_ = ctx.param<double>("floor_db"); }
  void process(Context& ctx) override {
    const AudioFrame& frame = ctx.require(kAudio);
    double energy = 0, peak = 0;
    for (float s : frame.samples) {
      energy += static_cast<double>(s) * s;
      peak = std::max(peak, static_cast<double>(std::fabs(s)));
    }
    const double rms = std::sqrt(energy / static_cast<double>(std::max<std::size_t>(1, frame.samples.size())));
    ctx.emit(kLevel, ctx.timestamp(), Loudness{rms > 0 ? std::max(floor_db_, 20.0 * std::log10(rms)) : floor_db_, peak});
  }

 private:
  double floor_db_ = -120.0;
};

PERCEPT_REGISTER_NODE(LoudnessMeter);

// Format version 1: rms_dbfs and peak as little-endian doubles.
PERCEPT_REGISTER_SERIALIZER(
    Loudness, 1,
    [](const Loudness& m, ByteWriter& w) {
      w.f64(m.rms_dbfs);
      w.f64(m.peak);
    },
    [](ByteReader& r, std::uint32_t /*version*/) {
      return Loudness{r.f64(), r.f64()};
    });

}  // namespace loudness

PERCEPT_PLUGIN_LIBRARY("percept_loudness", "1.0.0");
