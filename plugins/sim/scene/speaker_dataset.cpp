#include "scene/speaker_dataset.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>

#include "scene/audio_file.hpp"
#include "scene/dataset_runner.hpp"
#include "scene/head.hpp"
#include "scene/image_library.hpp"
#include "scene/json_writer.hpp"
#include "scene/random.hpp"
#include "scene/recording.hpp"
#include "scene/voices.hpp"

namespace percept::scene {

namespace fs = std::filesystem;

namespace {

struct Split {
  const char* name;
  std::vector<std::string> utterances;
  std::vector<std::string> faces;
  std::vector<std::string> backgrounds;  // test: the five of the experiment, in order
  double noise_begin, noise_end;         // fractions of the noise recording
};

const std::vector<Split>& splits() {
  static const std::vector<Split> kSplits = {
      {"train",
       {"cmu_arctic_us_aew_a0001.wav", "cmu_arctic_us_axb_a0004.wav"},
       {"voc_2007_007763_0", "voc_2007_007763_2", "voc_2007_007763_6", "voc_2008_002079_3", "voc_2008_002079_5"},
       {"aloe", "rubberwhale", "basketball", "starry_night"},
       0.0,
       0.58},
      {"val",
       {"cmu_arctic_us_aew_a0002.wav", "cmu_arctic_us_axb_a0005.wav"},
       {"voc_2008_001322_0", "voc_2008_001322_1", "voc_2008_001322_2"},
       {"fruits", "butterfly", "box_in_scene"},
       0.58,
       0.79},
      {"test",
       {"cmu_arctic_us_aew_a0003.wav", "cmu_arctic_us_axb_a0006.wav"},
       {"voc_2008_001009_0", "voc_2008_001009_1", "astronaut", "messi"},
       {"home", "building", "stuff", "graffiti", "leuven"},
       0.79,
       1.0},
  };
  return kSplits;
}

constexpr const char* kNoiseFile = "doing_the_dishes.wav";

std::string num(double v) { return fmt::format("{}", std::round(v * 1e4) / 1e4); }
std::string vec(const Vec3& v) { return fmt::format("[{}, {}, {}]", num(v.x), num(v.y), num(v.z)); }
struct Planned {
  std::string split, name, condition;
  fs::path dir;
  std::string scene_text;
  double azimuth = 0, duration = 0;
  std::string face, background;
};

// One recording's scene. `condition` names what is hard about it.
struct Recipe {
  std::string condition = "day";
  std::string lighting = "day";
  std::string background;
  double snr = 30;  // total, dB
  bool clutter = false, occluded = false, moving = false;
  double azimuth = 90;
};

}  // namespace

const std::vector<std::string>& speaker_conditions() {
  static const std::vector<std::string> kConditions = {"day",          "night",        "background_0", "background_1", "background_2",
                                                       "background_3", "background_4", "clutter",      "occlusion",    "snr_20",
                                                       "snr_10",       "snr_00",       "moving"};
  return kConditions;
}

SpeakerDatasetSummary make_speaker_dataset(const SpeakerDatasetOptions& options) {
  const fs::path speech = options.data / "audio" / "speech", noise = options.data / "audio" / "noise" / kNoiseFile;
  auto require = [&](const fs::path& p) {
    if (!fs::exists(p))
      throw std::runtime_error(
          fmt::format("the speaker data set needs '{}', which does not exist; pass the shared data folder with --data DIR", p.string()));
  };
  require(noise);
  std::map<std::string, double> length;
  for (const auto& s : splits())
    for (const auto& u : s.utterances) {
      require(speech / u);
      Utterance utt;
      utt.voice.file = speech / u;
      length[u] = static_cast<double>(load_utterance(utt, 16000).size()) / 16000.0;
    }
  // Every photo must be there before anything is simulated.
  for (const auto& s : splits()) {
    for (const auto& f : s.faces) (void)load_face(f);
    for (const auto& b : s.backgrounds) (void)load_background(b);
  }
  const MonoAudio dishes = read_mono(noise);
  const double noise_seconds = static_cast<double>(dishes.samples.size()) / dishes.sample_rate;

  std::vector<Planned> plan;
  for (const auto& split : splits()) {
    const std::string sname = split.name;
    Rng rooms_rng(derive_seed(options.seed, "dataset/speaker/" + sname + "/rooms"));
    std::vector<Vec3> rooms;
    for (int r = 0; r < 3; ++r) rooms.push_back({rooms_rng.uniform(5.0, 8.0), rooms_rng.uniform(4.5, 7.0), rooms_rng.uniform(2.6, 3.2)});
    std::vector<Recipe> recipes;
    if (sname == "train") {
      // §A6: the speaker at each bin centre in turn, head still; day and night; five rounds, each
      // recording with a face drawn from the training faces (docs/scenes.md).
      const std::size_t people = options.quick ? 1 : split.faces.size();
      for (std::size_t f = 0; f < people; ++f)
        for (const char* light : {"day", "night"}) {
          if (options.quick && std::string(light) == "night") continue;
          for (int b = 0; b < 18; ++b) {
            Recipe r;
            r.condition = fmt::format("train_{}", light);
            r.lighting = light;
            r.background = split.backgrounds[(f + static_cast<std::size_t>(b)) % split.backgrounds.size()];
            r.azimuth = 5.0 + 10.0 * b;
            r.snr = 20;
            recipes.push_back(r);
          }
        }
    } else {
      // §A7's conditions; speakers at bin centres the camera sees (65°-115°) and, in the full set,
      // some it does not.
      static const double kInView[] = {65, 75, 85, 95, 105, 115};
      static const double kOutOfView[] = {25, 45, 135, 155};
      const int repeats = options.quick ? 1 : 4;
      std::size_t k = sname == "val" ? 3 : 0;
      for (const auto& c : speaker_conditions())
        for (int rep = 0; rep < repeats; ++rep, ++k) {
          Recipe r;
          r.condition = c;
          r.background = split.backgrounds[k % split.backgrounds.size()];
          r.azimuth = rep == 3 ? kOutOfView[k % 4] : kInView[k % 6];
          r.snr = 20;
          if (c == "night") r.lighting = "night";
          if (c.rfind("background_", 0) == 0)
            r.background = split.backgrounds[static_cast<std::size_t>(c.back() - '0') % split.backgrounds.size()];
          if (c == "clutter") r.clutter = true;
          if (c == "occlusion") r.occluded = true;
          if (c == "snr_20") r.snr = 20;
          if (c == "snr_10") r.snr = 10;
          if (c == "snr_00") r.snr = 0;
          if (c == "moving") r.moving = true;
          recipes.push_back(r);
        }
    }
    std::size_t index = 0;
    for (const auto& r : recipes) {
      Rng rng(derive_seed(options.seed, fmt::format("dataset/speaker/{}/{}", sname, index)));
      Planned p;
      p.split = sname;
      p.condition = r.condition;
      p.azimuth = r.azimuth;
      p.background = r.background;
      p.face = split.faces[options.quick && sname == "train" ? 0 : rng.below(split.faces.size())];
      p.name = fmt::format("{:03d}_{}_az_{:03d}", index, r.condition, static_cast<int>(r.azimuth));
      p.dir = options.out / sname / p.name;
      const Vec3 size = rooms[index % rooms.size()];
      // The head in the room's front half, looking into the room (+y).
      HeadPose head;
      head.position = {size.x / 2 + rng.uniform(-0.5, 0.5), rng.uniform(1.0, 1.5), rng.uniform(1.1, 1.3)};
      head.yaw_deg = 0;
      const double distance = rng.uniform(1.3, 2.4);
      const std::string utterance = split.utterances[rng.below(split.utterances.size())];
      const double start = 1.25 + rng.uniform(0.0, 0.5);
      const double cut = options.quick ? std::min(length[utterance], 1.6) : length[utterance];
      p.duration = std::ceil((start + cut + 0.4) * 10.0) / 10.0;
      const std::uint64_t scene_seed = rng.below(1ULL << 31);
      const double seg_begin = split.noise_begin * noise_seconds, seg_end = split.noise_end * noise_seconds;
      const double offset = seg_begin + rng.uniform(0.0, std::max(0.0, seg_end - seg_begin - p.duration));
      Vec3 dishes_at;
      for (int attempt = 0; attempt < 1000; ++attempt) {
        dishes_at = {rng.uniform(0.5, size.x - 0.5), rng.uniform(0.5, size.y - 0.5), rng.uniform(0.8, 1.2)};
        if (std::hypot(dishes_at.x - head.position.x, dishes_at.y - head.position.y) >= 1.0) break;
      }
      std::string t;
      t += fmt::format("# Generated by `percept simulate --dataset speaker --seed {}{}`: split {}, recording {}, condition {}.\n",
                       options.seed, options.quick ? " --quick" : "", sname, index, r.condition);
      t += "# Paths are relative to this file; `percept simulate scene.yaml --out DIR` remakes the recording.\n";
      t += fmt::format("scene: {}/{}\nseed: {}\nduration: {}\n", sname, p.name, scene_seed, num(p.duration));
      t += fmt::format("room: {{size: {}, t60: {}}}\n", vec(size), num(rng.uniform(0.3, 0.6)));
      t += fmt::format("head: {{position: {}, yaw: 0}}\nmicrophones: {{preset: robot_head}}\n", vec(head.position));
      t += options.quick ? "camera: {image_size: [320, 240], fps: 15, horizontal_fov: 60}\n"
                         : "camera: {image_size: [640, 480], fps: 30, horizontal_fov: 60}\n";
      t += fmt::format("lighting: {}\n", r.lighting);
      t += fmt::format("background: {{image: {}, azimuth: {}}}\n", r.background, num(rng.uniform(60.0, 120.0)));
      if (r.clutter) t += "clutter: {count: 8}\n";
      t += "people:\n  - name: speaker\n    target: true\n";
      if (r.moving) {
        // Walking across 40° of the view and back at a steady pace while talking.
        const double a0 = std::max(5.0, r.azimuth - 20), a1 = std::min(175.0, r.azimuth + 20);
        t += "    trajectory:\n";
        t += fmt::format("      - {{t: 0, position: {{azimuth: {}, distance: {}}}}}\n", num(a0), num(distance));
        t += fmt::format("      - {{t: {}, position: {{azimuth: {}, distance: {}}}}}\n", num(start), num(a0), num(distance));
        t += fmt::format("      - {{t: {}, position: {{azimuth: {}, distance: {}}}}}\n", num(p.duration), num(a1), num(distance));
      } else {
        t += fmt::format("    position: {{azimuth: {}, distance: {}}}\n", num(r.azimuth), num(distance));
      }
      t += fmt::format("    appearance: {{face: {}}}\n", p.face);
      t += fmt::format("    utterances:\n      - {{start: {}, file: {}{}}}\n", num(start), path_from_to(speech / utterance, p.dir),
                       options.quick ? fmt::format(", duration: {}", num(cut)) : "");
      if (r.occluded) {
        static const char* kSides[] = {"left", "right", "bottom"};
        t += fmt::format("occluders:\n  - {{person: speaker, fraction: {}, side: {}}}\n", num(rng.uniform(0.3, 0.6)), kSides[rng.below(3)]);
      }
      // The audio data set's noise mix at the recipe's SNR: dishes 50%, diffuse 30%, sensor 20%.
      t += "noise:\n";
      t += fmt::format("  - {{type: point, name: dishes, file: {}, position: {}, offset: {}, snr_db: {}}}\n", path_from_to(noise, p.dir),
                       vec(dishes_at), num(offset), num(r.snr + 3.0103));
      t += fmt::format("  - {{type: diffuse, name: diffuse, spectrum: pink, snr_db: {}}}\n", num(r.snr + 5.2288));
      t += fmt::format("  - {{type: sensor, name: sensor, snr_db: {}}}\n", num(r.snr + 6.9897));
      t += fmt::format(
          "conditions: {{split: {}, condition: {}, lighting: {}, background: {}, clutter: {}, occlusion: {}, snr_db: {}, moving: {}}}\n",
          sname, r.condition, r.lighting, r.background, r.clutter, r.occluded, num(r.snr), r.moving);
      p.scene_text = std::move(t);
      plan.push_back(std::move(p));
      ++index;
    }
  }

  std::vector<PlannedRecording> recordings;
  for (const auto& p : plan) recordings.push_back({p.dir, p.scene_text});
  simulate_planned(recordings, options.jobs, options.progress);

  SpeakerDatasetSummary summary;
  std::string index = "split,recording,condition,azimuth_deg,face,background,duration_s\n";
  for (const auto& p : plan) {
    index += fmt::format("{},{},{},{},{},{},{}\n", p.split, p.name, p.condition, num(p.azimuth), p.face, p.background, num(p.duration));
    summary.seconds += p.duration;
  }
  summary.recordings = plan.size();
  std::ofstream(options.out / "index.csv", std::ios::binary | std::ios::trunc) << index;
  JsonWriter j;
  j.begin_object();
  j.value("dataset", "speaker");
  j.value("seed", options.seed);
  j.value("quick", options.quick);
  j.value("recordings", static_cast<int>(summary.recordings));
  j.value("seconds", std::round(summary.seconds * 10) / 10);
  j.strings("conditions", speaker_conditions());
  j.begin_object("splits");
  for (const auto& s : splits()) {
    j.begin_object(s.name);
    j.strings("faces", s.faces);
    j.strings("backgrounds", s.backgrounds);
    j.strings("utterances", s.utterances);
    j.end_object();
  }
  j.end_object();
  j.end_object();
  std::ofstream(options.out / "dataset.json", std::ios::binary | std::ios::trunc) << j.str();
  return summary;
}

}  // namespace percept::scene
