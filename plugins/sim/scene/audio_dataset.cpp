#include "scene/audio_dataset.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>

#include "scene/audio_file.hpp"
#include "scene/dataset_runner.hpp"
#include "scene/head.hpp"
#include "scene/json_writer.hpp"
#include "scene/random.hpp"
#include "scene/recording.hpp"
#include "scene/voices.hpp"

namespace percept::scene {

namespace fs = std::filesystem;

namespace {

// Two utterances per split, one of each CMU ARCTIC talker: no sentence is in two splits.
const std::vector<std::vector<std::string>> kUtterances = {
    {"cmu_arctic_us_aew_a0001.wav", "cmu_arctic_us_axb_a0004.wav"},
    {"cmu_arctic_us_aew_a0002.wav", "cmu_arctic_us_axb_a0005.wav"},
    {"cmu_arctic_us_aew_a0003.wav", "cmu_arctic_us_axb_a0006.wav"},
};
const char* const kNoiseFile = "doing_the_dishes.wav";
// Where each split's stretch of the noise recording begins and ends, as fractions of its length.
constexpr double kNoiseSegments[] = {0.0, 0.58, 0.79, 1.0};
constexpr int kRoomsPerSplit = 4;
constexpr double kSpeakerLevelDb = -30.0;
// Shares of the noise power: the dishes, diffuse noise, sensor noise.
constexpr double kShares[] = {0.5, 0.3, 0.2};

struct Room {
  Vec3 size;
};

struct Planned {
  std::string split, name;
  fs::path dir;
  std::string scene_text;
  double t60 = 0, snr = 0, azimuth = 0, distance = 0, duration = 0;
  int room = 0;
  std::string utterance;
};

std::string num(double v) { return fmt::format("{}", std::round(v * 1e4) / 1e4); }
std::string vec(const Vec3& v) { return fmt::format("[{}, {}, {}]", num(v.x), num(v.y), num(v.z)); }

bool inside(const Vec3& p, const Vec3& size, double margin) {
  return p.x >= margin && p.y >= margin && p.x <= size.x - margin && p.y <= size.y - margin && p.z > 0.1 && p.z < size.z - 0.1;
}

// The bin-centre azimuths a cell gets. Full: all 18. Quick: one off-axis and two within 35-145°,
// rotated from cell to cell so that every split still covers most angles.
std::vector<double> angles_for(std::size_t cell, bool quick, int split) {
  std::vector<double> out;
  if (!quick) {
    for (int b = 0; b < 18; ++b) out.push_back(5.0 + 10.0 * b);
    return out;
  }
  static const double central[] = {35, 45, 55, 65, 75, 85, 95, 105, 115, 125, 135, 145};
  static const double axis[] = {5, 15, 25, 155, 165, 175};
  const std::size_t k = cell + static_cast<std::size_t>(split) * 5;
  out.push_back(central[k % 12]);
  if (split == 2) {  // test: the table of issue 5 needs more angles per cell than training does
    out.push_back(central[(k + 6) % 12]);
    out.push_back(axis[k % 6]);
  }
  return out;
}

}  // namespace

AudioDatasetSummary make_audio_dataset(const AudioDatasetOptions& options) {
  const fs::path speech = options.data / "audio" / "speech", noise = options.data / "audio" / "noise" / kNoiseFile;
  auto require = [&](const fs::path& p) {
    if (!fs::exists(p))
      throw std::runtime_error(
          fmt::format("the audio data set needs '{}', which does not exist; pass the shared data folder with --data DIR "
                      "(../shared/data/README.md)",
                      p.string()));
  };
  require(noise);
  for (const auto& split : kUtterances)
    for (const auto& u : split) require(speech / u);

  // Utterance lengths after trimming, so that each scene's duration fits its words.
  std::map<std::string, double> length;
  for (const auto& split : kUtterances)
    for (const auto& u : split) {
      Utterance utt;
      utt.voice.file = speech / u;
      length[u] = static_cast<double>(load_utterance(utt, 16000).size()) / 16000.0;
    }
  const MonoAudio dishes_audio = read_mono(noise);
  const double noise_seconds = static_cast<double>(dishes_audio.samples.size()) / dishes_audio.sample_rate;

  std::vector<Planned> plan;
  for (int s = 0; s < 3; ++s) {
    const std::string split = kDatasetSplits[s];
    Rng rooms_rng(derive_seed(options.seed, "dataset/audio/" + split + "/rooms"));
    std::vector<Room> rooms;
    for (int r = 0; r < kRoomsPerSplit; ++r)
      rooms.push_back({{rooms_rng.uniform(4.0, 8.0), rooms_rng.uniform(3.5, 7.0), rooms_rng.uniform(2.5, 3.3)}});
    std::size_t index = 0, cell = 0;
    for (double t60 : kDatasetT60s)
      for (double snr : kDatasetSnrs) {
        for (double azimuth : angles_for(cell, options.quick, s)) {
          Rng rng(derive_seed(options.seed, fmt::format("dataset/audio/{}/{}", split, index)));
          Planned p;
          p.split = split;
          p.t60 = t60;
          p.snr = snr;
          p.azimuth = azimuth;
          p.room = static_cast<int>(index % kRoomsPerSplit);
          const Vec3 size = rooms[static_cast<std::size_t>(p.room)].size;
          p.name = fmt::format("t60_{:03d}_snr_{:02d}_az_{:03d}", static_cast<int>(std::lround(t60 * 100)), static_cast<int>(snr),
                               static_cast<int>(azimuth));
          p.dir = options.out / split / p.name;
          HeadPose head;
          Vec3 mouth;
          bool placed = false;
          for (int attempt = 0; attempt < 1000 && !placed; ++attempt) {
            head.position = {rng.uniform(1.0, size.x - 1.0), rng.uniform(1.0, size.y - 1.0), rng.uniform(1.0, 1.3)};
            head.yaw_deg = rng.uniform(0.0, 360.0);
            p.distance = rng.uniform(1.0, 2.5);
            mouth = head.to_room(head_point(azimuth, p.distance, 0.0));
            placed = inside(mouth, size, 0.5);
          }
          if (!placed) throw std::runtime_error(fmt::format("cannot place the speaker of {}/{} in its room", split, p.name));
          const auto& choices = kUtterances[static_cast<std::size_t>(s)];
          p.utterance = choices[rng.below(choices.size())];
          const double start = 1.0 + rng.uniform(0.25, 0.75);
          p.duration = std::ceil((start + length[p.utterance] + 0.5) * 10.0) / 10.0;
          Vec3 dishes;
          placed = false;
          for (int attempt = 0; attempt < 1000 && !placed; ++attempt) {
            dishes = {rng.uniform(0.5, size.x - 0.5), rng.uniform(0.5, size.y - 0.5), rng.uniform(0.8, 1.2)};
            placed = std::hypot(dishes.x - head.position.x, dishes.y - head.position.y) >= 1.0;
          }
          if (!placed) throw std::runtime_error(fmt::format("cannot place the noise source of {}/{} in its room", split, p.name));
          const std::uint64_t scene_seed = rng.below(1ULL << 31);
          // The stretch of the noise recording this split may use, in seconds.
          const double seg_begin = kNoiseSegments[s] * noise_seconds, seg_end = kNoiseSegments[s + 1] * noise_seconds;
          const double offset = seg_begin + rng.uniform(0.0, std::max(0.0, seg_end - seg_begin - p.duration));
          std::string t;
          t += fmt::format("# Generated by `percept simulate --dataset audio --seed {}{}`: split {}, recording {}.\n", options.seed,
                           options.quick ? " --quick" : "", split, index);
          t += "# Paths are relative to this file; `percept simulate scene.yaml --out DIR` remakes the recording.\n";
          t += fmt::format("scene: {}/{}\nseed: {}\nduration: {}\nsample_rate: 16000\n", split, p.name, scene_seed, num(p.duration));
          t += fmt::format("room: {{size: {}, t60: {}, t60_formula: image_lattice}}\n", vec(size), num(t60));
          t += fmt::format("head: {{position: {}, yaw: {}}}\nmicrophones: {{preset: robot_head}}\n", vec(head.position), num(head.yaw_deg));
          t += "people:\n  - name: speaker\n    target: true\n";
          t += fmt::format("    position: {{azimuth: {}, distance: {}}}\n", num(azimuth), num(p.distance));
          t += fmt::format("    level_db: {}\n    utterances:\n      - {{start: {}, file: {}}}\n", num(kSpeakerLevelDb), num(start),
                           path_from_to(speech / p.utterance, p.dir));
          const double snr_dishes = snr - 10.0 * std::log10(kShares[0]), snr_diffuse = snr - 10.0 * std::log10(kShares[1]),
                       snr_sensor = snr - 10.0 * std::log10(kShares[2]);
          t += "noise:\n";
          t += fmt::format("  - {{type: point, name: dishes, file: {}, position: {}, offset: {}, snr_db: {}}}\n",
                           path_from_to(noise, p.dir), vec(dishes), num(offset), num(snr_dishes));
          t += fmt::format("  - {{type: diffuse, name: diffuse, spectrum: pink, snr_db: {}}}\n", num(snr_diffuse));
          t += fmt::format("  - {{type: sensor, name: sensor, snr_db: {}}}\n", num(snr_sensor));
          t += fmt::format("conditions: {{split: {}, t60_s: {}, snr_db: {}, azimuth_deg: {}, room: {}-{}}}\n", split, num(t60), num(snr),
                           num(azimuth), split, p.room);
          p.scene_text = std::move(t);
          plan.push_back(std::move(p));
          ++index;
        }
        ++cell;
      }
  }

  std::vector<PlannedRecording> recordings;
  for (const auto& p : plan) recordings.push_back({p.dir, p.scene_text});
  simulate_planned(recordings, options.jobs, options.progress);

  AudioDatasetSummary summary;
  std::string index = "split,recording,t60_s,snr_db,azimuth_deg,distance_m,room,utterance,duration_s\n";
  for (const auto& p : plan) {
    index += fmt::format("{},{},{},{},{},{},{}-{},{},{}\n", p.split, p.name, num(p.t60), num(p.snr), num(p.azimuth), num(p.distance),
                         p.split, p.room, p.utterance, num(p.duration));
    summary.audio_seconds += p.duration;
  }
  summary.recordings = plan.size();
  std::ofstream(options.out / "index.csv", std::ios::binary | std::ios::trunc) << index;
  JsonWriter j;
  j.begin_object();
  j.value("dataset", "audio");
  j.value("seed", options.seed);
  j.value("quick", options.quick);
  j.value("recordings", static_cast<int>(summary.recordings));
  j.value("audio_s", std::round(summary.audio_seconds * 10) / 10);
  j.numbers("t60_s", {std::begin(kDatasetT60s), std::end(kDatasetT60s)});
  j.numbers("snr_db", {std::begin(kDatasetSnrs), std::end(kDatasetSnrs)});
  j.begin_object("splits");
  for (int s = 0; s < 3; ++s) {
    j.begin_object(kDatasetSplits[s]);
    j.strings("utterances", kUtterances[static_cast<std::size_t>(s)]);
    j.numbers("noise_segment_s",
              {std::round(kNoiseSegments[s] * noise_seconds * 10) / 10, std::round(kNoiseSegments[s + 1] * noise_seconds * 10) / 10});
    j.value("rooms", kRoomsPerSplit);
    j.end_object();
  }
  j.end_object();
  j.end_object();
  std::ofstream(options.out / "dataset.json", std::ios::binary | std::ios::trunc) << j.str();
  return summary;
}

}  // namespace percept::scene
