// The microphones of a simulated scene as a live source: the scene's audio (exactly the samples that
// `percept simulate` writes to audio.wav for the same scene and seed) in frames of `window` samples
// every `hop` samples, stamped at their first sample on simulated time, framed like wav_source so
// either can feed the same pipeline. The whole scene is rendered in open(); the head pan input that
// makes the microphones follow a turning head comes with the closed-loop simulator (issue 6).
#include <fmt/format.h>

#include "percept/node.hpp"
#include "percept/plugin.hpp"
#include "scene/scene_parser.hpp"
#include "scene/simulation.hpp"

namespace percept::sim {

class SimMicrophones final : public Node {
 public:
  static constexpr Output<AudioFrame> kFrames{"frames", "windows of `window` samples every `hop` samples, channel order of the scene"};
  static NodeContract contract() {
    return NodeContract("sim_microphones", "renders a scene file's microphone signals on simulated time (as `percept simulate` would)")
        .output(kFrames)
        .param(ParamSpec::path("scene", "the scene file (docs/scenes.md)"))
        .param(ParamSpec::integer("seed", "random seed of the noise; -1: the scene's own `seed`").defaults_to(-1).at_least(-1))
        .param(ParamSpec::integer("window", "samples per frame").defaults_to(1024).range(1, 1 << 22))
        .param(ParamSpec::integer("hop", "samples between frame starts; 0: the window").defaults_to(512).range(0, 1 << 22));
  }

  void open(Context& ctx) override {
    window_ = ctx.param<int>("window");
    hop_ = ctx.param<int>("hop");
    if (hop_ == 0) hop_ = window_;
    const std::string path = ctx.param<std::string>("scene");
    try {
      const scene::Scene s = scene::read_scene(path);
      const auto seed = ctx.param<std::int64_t>("seed");
      sim_ = scene::simulate(s, seed < 0 ? s.seed : static_cast<std::uint64_t>(seed));
      for (const auto& n : s.microphones.names) names_.push_back(n);
    } catch (const scene::InvalidScene& e) {
      ctx.fail(fmt::format("the scene '{}' cannot be simulated:\n{}", path, e.what()));
    } catch (const std::exception& e) {
      ctx.fail(fmt::format("simulating '{}' failed: {}", path, e.what()));
    }
    if (sim_.samples() < static_cast<std::size_t>(window_))
      ctx.fail(fmt::format("the scene '{}' lasts {} samples, fewer than one window of {}", path, sim_.samples(), window_));
  }

  void process(Context& ctx) override {
    const std::size_t total = sim_.samples(), window = static_cast<std::size_t>(window_);
    const auto first = static_cast<std::size_t>(next_first_);
    if (first + window > total) return ctx.stop();  // whole windows only, as wav_source
    AudioFrame f;
    f.sample_rate = sim_.sample_rate;
    f.channels = static_cast<int>(sim_.audio.size());
    f.first_sample = next_first_;
    f.channel_names = names_;
    f.samples.resize(window * sim_.audio.size());
    for (std::size_t c = 0; c < sim_.audio.size(); ++c)
      std::copy_n(sim_.audio[c].begin() + static_cast<std::ptrdiff_t>(first), window,
                  f.samples.begin() + static_cast<std::ptrdiff_t>(c * window));
    const Timestamp t = static_cast<Timestamp>((static_cast<__int128>(next_first_) * kNanosPerSecond) / sim_.sample_rate);
    ctx.emit(kFrames, t, std::move(f));
    next_first_ += hop_;
    ctx.set_progress(std::min(1.0, static_cast<double>(next_first_) / static_cast<double>(total)));
  }

 private:
  int window_ = 1024, hop_ = 512;
  std::int64_t next_first_ = 0;
  scene::Simulation sim_;
  std::vector<std::string> names_;
};

PERCEPT_REGISTER_NODE(SimMicrophones);

}  // namespace percept::sim
