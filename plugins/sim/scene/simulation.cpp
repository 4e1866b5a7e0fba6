#include "scene/simulation.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>

#include "acoustics/renderer.hpp"
#include "scene/audio_file.hpp"
#include "scene/diffuse_noise.hpp"
#include "scene/random.hpp"
#include "scene/resample.hpp"
#include "scene/scene_parser.hpp"
#include "scene/voices.hpp"

namespace percept::scene {

namespace {

constexpr double kFourPi = 4.0 * std::numbers::pi;

double db_to_amplitude(double db) { return std::pow(10.0, db / 20.0); }

// Loads every recording and voice once, reporting failures at the scene element that names them.
class Assets {
 public:
  Assets(const Scene& scene, Diagnostics& diag) : scene_(scene), diag_(diag) {}

  const std::vector<float>* utterance(const Utterance& u) {
    const std::string key = u.voice.file.empty() ? fmt::format("espeak\x1f{}\x1f{}\x1f{}\x1f{}", u.voice.text, u.voice.espeak_voice,
                                                               u.voice.espeak_speed, u.voice.espeak_pitch)
                                                 : "file\x1f" + u.voice.file.string();
    const std::string full_key = fmt::format("{}\x1f{}", key, u.duration.value_or(-1.0));
    if (auto it = cache_.find(full_key); it != cache_.end()) return &it->second;
    try {
      return &cache_.emplace(full_key, load_utterance(u, scene_.sample_rate)).first->second;
    } catch (const std::exception& e) {
      diag_.error(u.where, e.what(), u.voice.file.empty() ? "" : "paths in a scene are relative to the scene file's folder");
      return nullptr;
    }
  }

  // A noise recording at the scene's rate, untrimmed.
  const std::vector<float>* recording(const std::filesystem::path& file, const SourceLocation& where) {
    const std::string key = "raw\x1f" + file.string();
    if (auto it = cache_.find(key); it != cache_.end()) return &it->second;
    try {
      const MonoAudio a = read_mono(file);
      return &cache_.emplace(key, resample(a.samples, a.sample_rate, scene_.sample_rate)).first->second;
    } catch (const std::exception& e) {
      diag_.error(where, e.what(), "paths in a scene are relative to the scene file's folder");
      return nullptr;
    }
  }

 private:
  const Scene& scene_;
  Diagnostics& diag_;
  std::map<std::string, std::vector<float>> cache_;
};

struct PersonSound {
  const Person* person = nullptr;
  std::vector<const std::vector<float>*> utterances;
};

std::size_t to_samples(double seconds, int rate) { return static_cast<std::size_t>(std::llround(seconds * rate)); }

// Mean of x² over the samples inside `mask` intervals.
double power_over(std::span<const float> x, const std::vector<std::pair<std::size_t, std::size_t>>& mask) {
  double sum = 0;
  std::size_t n = 0;
  for (const auto& [a, b] : mask)
    for (std::size_t i = a; i < b && i < x.size(); ++i) {
      sum += static_cast<double>(x[i]) * x[i];
      ++n;
    }
  return n > 0 ? sum / static_cast<double>(n) : 0.0;
}

std::vector<std::vector<float>> render_static(const acoustics::MovingSourceRenderer& renderer, std::span<const float> signal,
                                              const Vec3& position, const std::vector<Vec3>& mics) {
  return renderer.render(signal, acoustics::Trajectory::fixed(position), mics);
}

// Babble: `talkers` people at random places in the room (away from the walls and the head), each
// saying the recordings in a shuffled order with short pauses, looped, from a random point of the loop.
std::vector<std::vector<float>> render_babble(const NoiseSpec& n, const std::vector<const std::vector<float>*>& files, const Scene& scene,
                                              const acoustics::MovingSourceRenderer& renderer, const std::vector<Vec3>& mics,
                                              std::size_t samples, double dry_gain, Rng& rng) {
  const Vec3 size = scene.room.size;
  const int rate = scene.sample_rate;
  std::vector<std::vector<float>> out(mics.size(), std::vector<float>(samples, 0.0f));
  for (int t = 0; t < n.talkers; ++t) {
    Vec3 p;
    bool placed = false;
    const double z_hi = std::max(0.1, std::min(1.8, size.z - 0.3)), z_lo = std::min(z_hi, 1.2);
    for (int attempt = 0; attempt < 1000 && !placed; ++attempt) {
      p = {rng.uniform(std::min(0.5, size.x / 2), std::max(size.x / 2, size.x - 0.5)),
           rng.uniform(std::min(0.5, size.y / 2), std::max(size.y / 2, size.y - 0.5)), rng.uniform(z_lo, z_hi)};
      placed = std::hypot(p.x - scene.head.position.x, p.y - scene.head.position.y) >= 1.0;
    }
    if (!placed) throw std::runtime_error(fmt::format("babble '{}': the room is too small to place a talker 1 m from the head", n.name));
    std::vector<std::size_t> order(files.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.below(i)]);
    // One cycle of the loop: each recording at RMS 1, then a pause of 0.1-0.6 s.
    std::vector<float> cycle;
    for (std::size_t i : order) {
      const std::vector<float>& u = *files[i];
      const double g = 1.0 / std::max(1e-12, rms(u));
      for (float x : u) cycle.push_back(static_cast<float>(g * x));
      cycle.resize(cycle.size() + to_samples(rng.uniform(0.1, 0.6), rate), 0.0f);
    }
    const std::size_t start = rng.below(cycle.size());
    std::vector<float> dry(samples);
    for (std::size_t i = 0; i < samples; ++i) dry[i] = static_cast<float>(dry_gain * cycle[(start + i) % cycle.size()]);
    const auto y = render_static(renderer, dry, p, mics);
    for (std::size_t c = 0; c < mics.size(); ++c)
      for (std::size_t i = 0; i < samples; ++i) out[c][i] += y[c][i];
  }
  return out;
}

}  // namespace

std::vector<double> Simulation::snr_measured_db() const {
  std::vector<double> out;
  if (speaking.empty() || noise.empty()) return out;
  for (std::size_t c = 0; c < speech_power.size(); ++c)
    out.push_back(noise_power[c] > 0 ? 10.0 * std::log10(speech_power[c] / noise_power[c]) : INFINITY);
  return out;
}

std::optional<double> requested_snr_db(const Scene& scene) {
  double inverse = 0;
  bool any = false;
  for (const auto& n : scene.noise)
    if (n.snr_db) {
      inverse += std::pow(10.0, -*n.snr_db / 10.0);
      any = true;
    }
  if (!any) return std::nullopt;
  return -10.0 * std::log10(inverse);
}

Simulation simulate(const Scene& scene, std::uint64_t seed) {
  if (!scene.has_audio()) {
    // A ceiling scene without the robot head: no microphones, nothing to hear (the parser has made
    // sure the duration is given).
    Simulation silent;
    silent.sample_rate = scene.sample_rate;
    silent.duration = scene.duration.value_or(0.0);
    return silent;
  }
  Diagnostics diag;
  Assets assets(scene, diag);
  const int rate = scene.sample_rate;
  const std::string file = scene.path.string();

  // Every voice and recording first, so that all such problems are reported together.
  std::vector<PersonSound> people;
  double last_end = 0;
  SourceLocation last_words;  // the utterance that ends last
  for (const auto& p : scene.people) {
    PersonSound ps{&p, {}};
    for (std::size_t i = 0; i < p.utterances.size(); ++i) {
      const Utterance& u = p.utterances[i];
      const std::vector<float>* x = assets.utterance(u);
      ps.utterances.push_back(x);
      if (x == nullptr) continue;
      const double end = u.start + static_cast<double>(x->size()) / rate;
      if (end > last_end) last_end = end, last_words = u.where;
      if (i + 1 < p.utterances.size() && end > p.utterances[i + 1].start)
        diag.error(p.utterances[i + 1].where,
                   fmt::format("'{}' starts an utterance at {} s while the previous one ({:.3f} s long after trimming its silence) lasts "
                               "until {:.3f} s",
                               p.name, p.utterances[i + 1].start, static_cast<double>(x->size()) / rate, end),
                   "start it later, or cut the previous one with `duration:`");
    }
    people.push_back(std::move(ps));
  }
  std::vector<const std::vector<float>*> point_recordings;
  std::vector<std::vector<const std::vector<float>*>> babble_recordings;
  for (const auto& n : scene.noise) {
    point_recordings.push_back(n.kind == NoiseKind::kPoint ? assets.recording(n.file, n.where) : nullptr);
    std::vector<const std::vector<float>*> files;
    if (n.kind == NoiseKind::kBabble)
      for (const auto& f : n.files) {
        Utterance u;
        u.voice.file = f;
        u.where = n.where;
        if (const auto* x = assets.utterance(u)) files.push_back(x);
      }
    babble_recordings.push_back(std::move(files));
  }
  double duration = scene.duration.value_or(0.0);
  if (!scene.duration) {
    if (last_end <= 0 && diag.empty())  // (a voice that failed to load has been reported already)
      diag.error(SourceLocation{file, 0, 0, "duration"}, "the scene has no `duration` and no utterance to take it from",
                 "add `duration: <seconds>`");
    // A second after the last word, in tenths, and never beyond the longest scene.
    duration = std::min(kMaxSceneSeconds, std::ceil((last_end + 1.0) * 10.0) / 10.0);
    if (last_end > kMaxSceneSeconds)
      diag.error(last_words,
                 fmt::format("these words end at {:.1f} s, and the scene has no `duration`; a scene lasts at most {} s", last_end,
                             kMaxSceneSeconds),
                 "split it into several scenes");
  }
  const Person* target = scene.target();
  if (target != nullptr && diag.empty())  // (with a voice missing, the duration is a guess)
    for (const auto& u : target->utterances)
      if (u.start >= duration)
        diag.error(u.where, fmt::format("the utterance starts at {} s, after the scene's end ({} s)", u.start, duration),
                   "lengthen `duration` or remove the utterance");
  acoustics::ShoeboxRoom room;
  try {
    room = scene.room.shoebox(scene.speed_of_sound);
  } catch (const std::invalid_argument& e) {
    diag.error(scene.room.where, e.what());
  }
  if (!diag.empty()) throw InvalidScene(std::move(diag));

  Simulation sim;
  sim.sample_rate = rate;
  sim.duration = duration;
  sim.room = room;
  sim.microphones = scene.microphone_positions();
  const std::size_t samples = to_samples(duration, rate);
  const std::size_t m = sim.microphones.size();

  acoustics::RirConfig rir;
  rir.sample_rate = rate;
  rir.speed_of_sound = scene.speed_of_sound;
  rir.max_order = scene.room.max_order;
  rir.high_pass = scene.room.high_pass;
  const acoustics::MovingSourceRenderer renderer(room, rir);

  std::vector<std::vector<float>> speech(m, std::vector<float>(samples, 0.0f)), mix(m, std::vector<float>(samples, 0.0f));
  for (const auto& ps : people) {
    const Person& p = *ps.person;
    if (p.utterances.empty()) continue;
    std::vector<float> dry(samples, 0.0f);
    for (std::size_t i = 0; i < p.utterances.size(); ++i) {
      const std::vector<float>& x = *ps.utterances[i];
      const double gain = kFourPi * db_to_amplitude(p.level_db) / std::max(1e-12, rms(x));
      const std::size_t first = to_samples(p.utterances[i].start, rate);
      for (std::size_t k = 0; k < x.size() && first + k < samples; ++k) dry[first + k] += static_cast<float>(gain * x[k]);
      if (&p == target)
        sim.speaking.push_back({p.utterances[i].start, std::min(duration, p.utterances[i].start + static_cast<double>(x.size()) / rate)});
    }
    std::vector<double> times;
    std::vector<Vec3> points;
    for (const auto& w : p.trajectory) {
      times.push_back(w.t);
      points.push_back(w.position);
    }
    const auto y = renderer.render(dry, acoustics::Trajectory(times, points), sim.microphones);
    for (std::size_t c = 0; c < m; ++c)
      for (std::size_t i = 0; i < samples; ++i) {
        mix[c][i] += y[c][i];
        if (&p == target) speech[c][i] += y[c][i];
      }
  }

  std::vector<std::pair<std::size_t, std::size_t>> mask;
  for (const auto& s : sim.speaking) mask.emplace_back(to_samples(s.begin, rate), std::min(samples, to_samples(s.end, rate)));
  for (std::size_t c = 0; c < m; ++c) sim.speech_power.push_back(power_over(speech[c], mask));

  std::vector<std::vector<float>> noise_total(m, std::vector<float>(samples, 0.0f));
  for (std::size_t k = 0; k < scene.noise.size(); ++k) {
    const NoiseSpec& n = scene.noise[k];
    Rng rng(derive_seed(seed, fmt::format("noise/{}/{}", k, n.name)));
    NoiseReport report{n.name, n.kind, n.snr_db, n.level_db, {}, std::nullopt};
    std::vector<std::vector<float>> y;
    double level_gain = 1.0;  // for `level_db` of diffuse and sensor noise
    switch (n.kind) {
      case NoiseKind::kPoint: {
        const std::vector<float>& rec = *point_recordings[k];
        const std::size_t offset = n.random_offset ? rng.below(rec.size()) : to_samples(n.offset, rate) % rec.size();
        report.offset_s = static_cast<double>(offset) / rate;
        std::vector<float> dry(samples);
        for (std::size_t i = 0; i < samples; ++i) dry[i] = rec[(offset + i) % rec.size()];
        if (n.level_db) {
          const double g = kFourPi * db_to_amplitude(*n.level_db) / std::max(1e-12, rms(rec));
          for (float& x : dry) x = static_cast<float>(g * x);
        }
        y = render_static(renderer, dry, n.position, sim.microphones);
        break;
      }
      case NoiseKind::kBabble:
        y = render_babble(n, babble_recordings[k], scene, renderer, sim.microphones, samples,
                          n.level_db ? kFourPi * db_to_amplitude(*n.level_db) : 1.0, rng);
        break;
      case NoiseKind::kDiffuse:
        y = diffuse_noise(sim.microphones, samples, rate, scene.speed_of_sound,
                          n.field == "cylindrical" ? DiffuseField::kCylindrical : DiffuseField::kSpherical,
                          n.spectrum == "white" ? NoiseSpectrum::kWhite : NoiseSpectrum::kPink, rng);
        if (n.level_db) level_gain = db_to_amplitude(*n.level_db);
        break;
      case NoiseKind::kSensor:
        y.assign(m, std::vector<float>(samples));
        for (auto& ch : y)
          for (float& x : ch) x = static_cast<float>(rng.normal());
        if (n.level_db) level_gain = db_to_amplitude(*n.level_db);
        break;
    }
    std::vector<double> gains(m, level_gain);
    if (n.snr_db) {
      std::vector<double> power(m);
      for (std::size_t c = 0; c < m; ++c) power[c] = power_over(y[c], mask);
      for (std::size_t c = 0; c < m; ++c)
        if (!(sim.speech_power[c] > 0)) {
          Diagnostics silent;
          silent.error(n.where,
                       fmt::format("`snr_db` needs the speech's power, but microphone {} hears no speech while the target talks", c),
                       "give the noise a `level_db` instead, or the target a longer utterance");
          throw InvalidScene(std::move(silent));
        }
      const double ratio = std::pow(10.0, *n.snr_db / 10.0);
      for (std::size_t c = 0; c < m; ++c) gains[c] = power[c] > 0 ? std::sqrt(sim.speech_power[c] / (power[c] * ratio)) : 0.0;
    }
    for (std::size_t c = 0; c < m; ++c) {
      for (std::size_t i = 0; i < samples; ++i) {
        const auto v = static_cast<float>(gains[c] * y[c][i]);
        y[c][i] = v;
        noise_total[c][i] += v;
        mix[c][i] += v;
      }
      if (!mask.empty()) {
        const double pn = power_over(y[c], mask);
        report.snr_measured_db.push_back(pn > 0 ? 10.0 * std::log10(sim.speech_power[c] / pn) : INFINITY);
      }
    }
    sim.noise.push_back(std::move(report));
  }
  for (std::size_t c = 0; c < m; ++c) sim.noise_power.push_back(power_over(noise_total[c], mask));

  for (auto& ch : mix)
    for (float& x : ch) {
      sim.peak = std::max(sim.peak, static_cast<double>(std::fabs(x)));
      x = quantize(x, scene.format);
    }
  if (sim.peak >= 1.0)
    throw std::runtime_error(
        fmt::format("the mix of scene '{}' clips (peak {:.1f} dB re full scale)", scene.name, 20 * std::log10(sim.peak)) +
        "; lower the people's `level_db` or the noise levels");
  sim.audio = std::move(mix);
  return sim;
}

}  // namespace percept::scene
