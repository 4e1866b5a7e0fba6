// The microphones of a simulated scene as a live source: the scene's audio in frames of `window`
// samples every `hop` samples, stamped at their first sample on simulated time, framed like
// wav_source so either can feed the same pipeline. Left alone (no `head_pan` connected, `pan` 0) it
// emits exactly the samples `percept simulate` writes to audio.wav for the same scene and seed.
//
// Closed loop (issue 9): `head_pan` is a control input (a back-edge from the head joint, sim_head),
// and the microphones turn with the head. Each frame is rendered just before it is emitted, with
// the microphones at the latest pan reported before the frame's first sample: every person's speech
// goes through the acoustics renderer's block-wise RIR updates and cross-fades (StreamingRender,
// acoustics/renderer.hpp), the moving microphones being the same relative geometry as a moving
// source. The turning head's sound is the scene's mix with each person's sound at the scene's pan
// replaced by their sound at the current pan; both renderings go through the same code, so at an
// unchanged pan the difference is exactly zero and the samples are exactly `percept simulate`'s.
// Point and babble noise sources keep the scene's pan (they are rendered once with the mix); diffuse
// and sensor noise do not depend on the head's direction.
#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "acoustics/renderer.hpp"
#include "head_pan.hpp"
#include "percept/node.hpp"
#include "percept/plugin.hpp"
#include "scene/audio_file.hpp"
#include "scene/scene_parser.hpp"
#include "scene/simulation.hpp"
#include "scene/voices.hpp"
#include "scene_node_errors.hpp"

namespace percept::sim {

namespace {

// A person's dry speech along the whole scene, exactly as scene::simulate() builds it.
std::vector<float> dry_speech(const scene::Person& p, int rate, std::size_t samples) {
  std::vector<float> dry(samples, 0.0f);
  for (const auto& u : p.utterances) {
    const std::vector<float> x = scene::load_utterance(u, rate);
    const double gain = 4.0 * std::numbers::pi * std::pow(10.0, p.level_db / 20.0) / std::max(1e-12, scene::rms(x));
    const auto first = static_cast<std::size_t>(std::llround(u.start * rate));
    for (std::size_t k = 0; k < x.size() && first + k < samples; ++k) dry[first + k] += static_cast<float>(gain * x[k]);
  }
  return dry;
}

}  // namespace

class SimMicrophones final : public Node {
 public:
  static constexpr Input<HeadCommand> kPan{"head_pan", "the head's current pan (pan_deg, positive to the left), through a back-edge"};
  static constexpr Output<AudioFrame> kFrames{"frames", "windows of `window` samples every `hop` samples, channel order of the scene"};
  // An optional control input: a harness or pipeline that leaves it unconnected gets the still head
  // (its initial value), exactly the recording `percept simulate` writes.
  static PortSpec optional_control(const Input<HeadCommand>& port) {
    PortSpec spec{port.name, message_type<HeadCommand>().name, port.doc, true, {}, {}};
    spec.initial = [] { return Packet::make<HeadCommand>(kTimestampMin, HeadCommand{}); };
    return spec;
  }
  static NodeContract contract() {
    return NodeContract("sim_microphones", "renders a scene file's microphone signals on simulated time (as `percept simulate` would)")
        .source()
        .add_input(optional_control(kPan))
        .output(kFrames)
        .param(ParamSpec::existing_file("scene", "the scene file (docs/scenes.md)"))
        .param(ParamSpec::integer("seed", "random seed of the noise; -1: the scene's own `seed`").defaults_to(-1).at_least(-1))
        .param(ParamSpec::integer("window", "samples per frame").defaults_to(1024).range(1, 1 << 22))
        .param(ParamSpec::integer("hop", "samples between frame starts; 0: the window").defaults_to(512).range(0, 1 << 22))
        .param(ParamSpec::real("pan",
                               "head pan offset, positive to the left, added to the scene's `head.pan`, or with `head_pan` connected to "
                               "that absolute pan (start sim_head's `initial_pan` at the scene's `head.pan`)")
                   .defaults_to(0.0)
                   .range(-180.0, 180.0)
                   .in_unit("deg"));
  }

  void open(Context& ctx) override {
    window_ = ctx.param<int>("window");
    hop_ = ctx.param<int>("hop");
    if (hop_ == 0) hop_ = window_;
    pan_offset_ = ctx.param<double>("pan");
    const std::string path = ctx.param<std::string>("scene");
    open_scene(ctx, path, "simulating", [&] {
      scene_ = scene::read_scene(path);
      const auto seed = ctx.param<std::int64_t>("seed");
      sim_ = scene::simulate(scene_, seed < 0 ? scene_.seed : static_cast<std::uint64_t>(seed));
      for (const auto& n : scene_.microphones.names) names_.push_back(n);
      if (ctx.connected(kPan.name) || pan_offset_ != 0.0) prepare_following();
    });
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
    const double pan = reported_pan(ctx, kPan, scene_.head.pan_deg, first_pan_seen_);
    if (!people_.empty()) render_following(first + window, pan_offset_ + pan);
    for (std::size_t c = 0; c < sim_.audio.size(); ++c)
      for (std::size_t i = 0; i < window; ++i) f.samples[c * window + i] = sample(c, first + i);
    const Timestamp t = sample_time(next_first_, sim_.sample_rate);
    ctx.emit(kFrames, t, std::move(f));
    next_first_ += hop_;
    // The next frame reads the pan reported strictly before its first sample.
    ctx.advance_bound(kFrames.name, sample_time(next_first_, sim_.sample_rate));
    ctx.set_progress(std::min(1.0, static_cast<double>(next_first_) / static_cast<double>(total)));
  }

 private:
  bool first_pan_seen_ = false;
  struct PersonStreams {
    acoustics::Trajectory path;
    acoustics::StreamingRender at_scene_pan, turning;
  };

  void prepare_following() {
    acoustics::RirConfig rir;  // as scene::simulate() configures it
    rir.sample_rate = scene_.sample_rate;
    rir.speed_of_sound = scene_.speed_of_sound;
    rir.max_order = scene_.room.max_order;
    rir.high_pass = scene_.room.high_pass;
    renderer_ = std::make_unique<acoustics::MovingSourceRenderer>(sim_.room, rir);
    const std::size_t mics = sim_.microphones.size();
    for (const auto& p : scene_.people) {
      if (p.utterances.empty()) continue;
      std::vector<double> times;
      std::vector<acoustics::Vec3> points;
      for (const auto& w : p.trajectory) {
        times.push_back(w.t);
        points.push_back(w.position);
      }
      std::vector<float> dry = dry_speech(p, sim_.sample_rate, sim_.samples());
      people_.push_back(std::make_unique<PersonStreams>(PersonStreams{acoustics::Trajectory(std::move(times), std::move(points)),
                                                                      acoustics::StreamingRender(*renderer_, dry, mics),
                                                                      acoustics::StreamingRender(*renderer_, std::move(dry), mics)}));
    }
  }

  // Renders every person up to sample `n` with the microphones at the absolute `pan` (deg, on the
  // body) from the first anchor not rendered yet on.
  void render_following(std::size_t n, double pan) {
    const scene::HeadPose turned = scene_.head.panned(pan);
    std::vector<acoustics::Vec3> turned_mics;
    for (const auto& p : scene_.microphones.positions) turned_mics.push_back(turned.to_room(p));
    for (auto& person : people_) {
      const acoustics::Trajectory& path = person->path;
      person->at_scene_pan.render_until(n, [&](double t) { return acoustics::Placement{path.at(t), sim_.microphones}; });
      person->turning.render_until(n, [&](double t) { return acoustics::Placement{path.at(t), turned_mics}; });
    }
  }

  float sample(std::size_t c, std::size_t i) const {
    const float mixed = sim_.audio[c][i];
    if (people_.empty()) return mixed;
    float change = 0.0f;
    for (const auto& person : people_) change += person->turning.sample(c, i) - person->at_scene_pan.sample(c, i);
    return change == 0.0f ? mixed : scene::quantize(mixed + change, scene_.format);
  }

  int window_ = 1024, hop_ = 512;
  double pan_offset_ = 0.0;
  std::int64_t next_first_ = 0;
  scene::Scene scene_;
  scene::Simulation sim_;
  std::vector<std::string> names_;
  std::unique_ptr<acoustics::MovingSourceRenderer> renderer_;
  std::vector<std::unique_ptr<PersonStreams>> people_;
};

PERCEPT_REGISTER_NODE(SimMicrophones);

}  // namespace percept::sim
