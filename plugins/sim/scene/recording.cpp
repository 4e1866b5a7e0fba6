#include "scene/recording.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "acoustics/renderer.hpp"
#include "percept/text_quoting.hpp"
#include "scene/audio_file.hpp"
#include "scene/ceiling_video.hpp"
#include "scene/json_writer.hpp"
#include "scene/scene_parser.hpp"
#include "scene/truth.hpp"

namespace percept::scene {

namespace fs = std::filesystem;

namespace {

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw std::runtime_error(fmt::format("cannot write '{}'", path.string()));
}

// Four decimals: measured values carry no more meaning, and the text stays short.
double round4(double v) { return std::isfinite(v) ? std::round(v * 1e4) / 1e4 : v; }
std::vector<double> round4(std::vector<double> v) {
  for (double& x : v) x = round4(x);
  return v;
}

std::string yaml_number(double v) {
  const double x = std::fabs(v) < 5e-10 ? 0.0 : v;
  return fmt::format("{}", std::round(x * 1e9) / 1e9);
}
// A name as a YAML scalar: plain when that reads back as the same text, else double-quoted (a JSON
// string is a valid YAML one), so that "left, front}" or "right: x" cannot break the file.
std::string yaml_text(const std::string& name) {
  std::string lower;
  for (char c : name) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  // Words a YAML reader takes for a null or a boolean.
  const bool reserved = lower == "null" || lower == "true" || lower == "false" || lower == "yes" || lower == "no" || lower == "on" ||
                        lower == "off" || lower == "y" || lower == "n";
  const bool plain = !name.empty() && !reserved && std::isalpha(static_cast<unsigned char>(name.front())) != 0 &&
                     std::all_of(name.begin(), name.end(), [](char c) {
                       return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-' || c == '.';
                     });
  return plain ? name : json_quote(name);
}

std::string yaml_vec(const Vec3& v) { return fmt::format("[{}, {}, {}]", yaml_number(v.x), yaml_number(v.y), yaml_number(v.z)); }

enum class LightingView { kHead, kCeiling };

// The lighting fields of conditions.json; the head camera's window is placed in the body frame and
// spans elevations, the ceiling camera's only has a direction.
void lighting_conditions(JsonWriter& j, const LightingSpec& l, LightingView view) {
  j.value("preset", l.preset);
  j.value("illumination", l.illumination);
  j.value("gain", l.gain);
  j.value("colour_temperature_k", l.colour_temperature_k);
  if (l.window) {
    j.begin_object("window");
    j.value(view == LightingView::kHead ? "azimuth_body_deg" : "azimuth_deg", l.window->azimuth_deg);
    j.value("width_deg", l.window->width_deg);
    if (view == LightingView::kHead) j.numbers("elevation_deg", {l.window->elevation_low_deg, l.window->elevation_high_deg});
    j.value("strength", l.window->strength);
    j.end_object();
  } else {
    j.null("window");
  }
  j.value("noise_sigma", l.noise_sigma);
  j.value("blur_sigma_px", l.blur_sigma);
}

// The head camera's conditions: fixed by the scene before anything is tuned on them (issue 6), and
// what the rendered frames measured.
void visual_conditions(JsonWriter& j, const Scene& scene, const VideoReport& video) {
  const Visuals& v = scene.visuals;
  j.begin_object("camera");
  j.numbers("image_size", {static_cast<double>(video.width), static_cast<double>(video.height)});
  j.value("fps", video.fps);
  j.value("horizontal_fov_deg", round4(HeadCameraRenderer::camera_model(*v.camera).horizontal_fov_deg()));
  j.value("frames", video.frames);
  j.end_object();
  j.begin_object("lighting");
  lighting_conditions(j, v.lighting, LightingView::kHead);
  j.value("mean_luminance", round4(video.mean_luminance));
  j.value("saturated_fraction", round4(video.saturated));
  j.end_object();
  j.begin_object("background");
  j.value("image", v.background.image);
  j.value("azimuth_body_deg", v.background.azimuth_deg);
  j.value("span_deg", v.background.span_deg);
  j.end_object();
  j.begin_object("clutter");
  j.value("objects", static_cast<int>(video.clutter.size()));
  j.value("random", v.clutter.count);
  j.end_object();
  j.begin_array("occlusion");
  for (std::size_t o = 0; o < v.occluders.size(); ++o) {
    j.begin_object();
    j.value("person", v.occluders[o].person);
    j.value("fraction", v.occluders[o].fraction);
    j.value("side", to_string(v.occluders[o].side));
    j.value("measured_fraction", round4(o < video.occluded.size() ? video.occluded[o] : 0.0));
    j.end_object();
  }
  j.end_array();
  j.begin_array("appearance");
  for (std::size_t i = 0; i < video.appearance.size() && i < scene.people.size(); ++i) {
    const auto& a = video.appearance[i];
    j.begin_object();
    j.value("person", scene.people[i].name);
    j.value("id", static_cast<int>(i + 1));
    j.value("face", a.face);
    j.value("skin_tone", a.skin_tone);
    j.numbers("clothing_rgb", {static_cast<double>(a.clothing[0]), static_cast<double>(a.clothing[1]), static_cast<double>(a.clothing[2])});
    j.end_object();
  }
  j.end_array();
  j.value("target_in_view_fraction", round4(video.target_in_view));
}

// Hue (degrees on OpenCV's 0-360 scale) of an RGB colour.
double hue_deg(const std::array<int, 3>& rgb) {
  const double r = rgb[0] / 255.0, g = rgb[1] / 255.0, b = rgb[2] / 255.0;
  const double hi = std::max({r, g, b}), lo = std::min({r, g, b}), d = hi - lo;
  if (d <= 0) return 0;
  double h = hi == r ? std::fmod((g - b) / d, 6.0) : hi == g ? (b - r) / d + 2 : (r - g) / d + 4;
  h *= 60;
  return h < 0 ? h + 360 : h;
}

// The ceiling camera's conditions: fixed by the scene before anything is tuned on them (issue 6),
// and what the rendered frames measured.
void ceiling_conditions(JsonWriter& j, const Scene& scene, const CeilingVideoReport& video) {
  const CeilingScene& c = *scene.ceiling;
  j.begin_object("ceiling_camera");
  j.numbers("image_size", {static_cast<double>(video.width), static_cast<double>(video.height)});
  j.value("fps", video.fps);
  j.value("height_m", c.camera.height);
  j.value("horizontal_fov_deg", round4(CeilingCameraRenderer::camera_model(c.camera, scene.room.size).horizontal_fov_deg()));
  j.value("fisheye", c.camera.fisheye.has_value());
  j.value("frames", video.frames);
  j.end_object();
  j.begin_object("floor");
  j.value("texture", c.floor.texture);
  j.value("tile_m", c.floor.tile);
  j.end_object();
  j.begin_object("ceiling_lighting");
  lighting_conditions(j, scene.visuals.lighting, LightingView::kCeiling);
  j.begin_array("switches");
  for (const auto& s : c.light_switches) {
    j.begin_object();
    j.value("t", s.t);
    lighting_conditions(j, s.lighting, LightingView::kCeiling);
    j.end_object();
  }
  j.end_array();
  j.numbers("mean_luminance", round4(video.luminance_by_lighting));
  j.value("saturated_fraction", round4(video.saturated));
  j.end_object();
  int moved = 0;
  for (const auto& f : c.furniture) moved += f.placements.size() > 1 ? 1 : 0;
  j.begin_object("furniture");
  j.value("pieces", static_cast<int>(c.furniture.size()));
  j.value("moved", moved);
  j.end_object();
  j.begin_array("tracked_people");
  std::optional<double> target_hue;
  for (const auto& l : video.looks)
    if (l.target) target_hue = hue_deg(l.clothing);
  for (const auto& l : video.looks) {
    j.begin_object();
    j.value("id", l.id);
    j.value("name", l.name);
    j.value("role", l.target ? "target" : "distracter");
    j.numbers("clothing_rgb", {static_cast<double>(l.clothing[0]), static_cast<double>(l.clothing[1]), static_cast<double>(l.clothing[2])});
    j.value("height_m", l.height_m);
    if (!l.target && target_hue) {
      const double d = std::fabs(hue_deg(l.clothing) - *target_hue);
      j.value("clothing_hue_difference_deg", round4(std::min(d, 360 - d)));
    }
    j.end_object();
  }
  j.end_array();
  j.value("target_visible_fraction", round4(video.target_visible));
  if (c.robot) {
    j.begin_object("robot");
    j.value("id", kRobotId);
    j.value("radius_m", c.robot->radius);
    j.value("height_m", c.robot->height);
    j.value("commands", static_cast<int>(c.robot->commands.size()));
    j.value("travelled_m", round4(video.robot_travelled_m));
    j.value("pixels_per_metre", round4(video.robot_pixels_per_metre));
    j.end_object();
  } else {
    j.null("robot");
  }
}

}  // namespace

std::string microphones_yaml(const Scene& scene, const Simulation& sim) {
  const auto& m = scene.microphones;
  std::string out =
      "# Microphone geometry of this recording, written by `percept simulate`. Positions are in the head frame\n"
      "# (conventions.md: x to the right, y ahead, z up; metres from the head centre); room_position in the room frame.\n";
  out += fmt::format("sample_rate: {}\nspeed_of_sound: {}\nchannels: {}\n", sim.sample_rate, yaml_number(scene.speed_of_sound),
                     m.positions.size());
  if (m.positions.size() >= 2)
    out += fmt::format("distance: {}  # between channels 0 and 1\n", yaml_number(acoustics::distance(m.positions[0], m.positions[1])));
  out += fmt::format("preset: {}\n", m.preset.empty() ? "custom" : m.preset);
  out += fmt::format("head: {{position: {}, yaw_deg: {}, pan_deg: {}}}\n", yaml_vec(scene.head.position), yaml_number(scene.head.yaw_deg),
                     yaml_number(scene.head.pan_deg));
  out += "microphones:\n";
  for (std::size_t i = 0; i < m.positions.size(); ++i)
    out += fmt::format("  - {{channel: {}, name: {}, position: {}, room_position: {}}}\n", i, yaml_text(m.names[i]),
                       yaml_vec(m.positions[i]), yaml_vec(sim.microphones[i]));
  return out;
}

std::string conditions_json(const Scene& scene, const Simulation& sim, std::uint64_t seed, const VideoReport* video,
                            const CeilingVideoReport* ceiling) {
  JsonWriter j;
  j.begin_object();
  j.value("scene", scene.name);
  if (!scene.doc.empty()) j.value("doc", scene.doc);
  j.value("seed", seed);
  j.value("duration_s", sim.duration);
  j.value("audio", scene.has_audio());
  if (!scene.has_audio()) {
    j.begin_object("room");
    j.numbers("size_m", {scene.room.size.x, scene.room.size.y, scene.room.size.z});
    j.end_object();
    j.value("people", static_cast<int>(scene.people.size()));
    if (ceiling != nullptr) ceiling_conditions(j, scene, *ceiling);
    j.begin_object("conditions");
    for (const auto& [k, v] : scene.conditions) j.value(k, v);
    j.end_object();
    j.end_object();
    return j.str();
  }
  j.value("sample_rate", sim.sample_rate);
  j.value("channels", static_cast<int>(sim.microphones.size()));
  j.value("sample_format", to_string(scene.format));
  j.value("microphones", scene.microphones.preset.empty() ? "custom" : scene.microphones.preset);
  const double lattice = sim.room.predicted_t60(acoustics::T60Formula::kImageLattice, scene.speed_of_sound);
  j.value("t60_s", scene.room.t60 ? *scene.room.t60 : round4(lattice));
  if (const auto snr = requested_snr_db(scene))
    j.value("snr_db", round4(*snr));
  else
    j.null("snr_db");
  j.numbers("snr_measured_db", round4(sim.snr_measured_db()));
  j.begin_object("room");
  j.numbers("size_m", {sim.room.size.x, sim.room.size.y, sim.room.size.z});
  if (scene.room.t60) j.value("t60_formula", to_string(scene.room.formula));
  std::vector<double> absorption;
  for (int w = 0; w < 6; ++w) absorption.push_back(round4(sim.room.absorption(static_cast<acoustics::Wall>(w))));
  j.numbers("absorption", absorption);
  j.begin_object("t60_predicted_s");
  for (auto f : {acoustics::T60Formula::kSabine, acoustics::T60Formula::kEyring, acoustics::T60Formula::kImageLattice})
    j.value(to_string(f), round4(sim.room.predicted_t60(f, scene.speed_of_sound)));
  j.end_object();
  j.value("max_order", scene.room.max_order);
  j.end_object();
  if (const Person* target = scene.target()) {
    j.begin_object("speaker");
    j.value("name", target->name);
    const Vec3 first = scene.head.to_head(target->trajectory.front().position);
    j.value("azimuth_head_deg", round4(azimuth_deg(first)));
    j.value("elevation_head_deg", round4(elevation_deg(first)));
    j.value("distance_m", round4(std::sqrt(first.x * first.x + first.y * first.y + first.z * first.z)));
    j.value("moving", target->trajectory.size() > 1);
    j.value("level_db", target->level_db);
    double speaking = 0;
    for (const auto& i : sim.speaking) speaking += i.end - i.begin;
    j.value("utterances", static_cast<int>(sim.speaking.size()));
    j.value("speaking_s", round4(speaking));
    j.end_object();
  }
  j.value("people", static_cast<int>(scene.people.size()));
  j.begin_array("noise");
  for (const auto& n : sim.noise) {
    j.begin_object();
    j.value("name", n.name);
    j.value("type", to_string(n.kind));
    if (n.snr_db) j.value("snr_db", *n.snr_db);
    if (n.level_db) j.value("level_db", *n.level_db);
    if (n.offset_s) j.value("offset_s", round4(*n.offset_s));
    j.numbers("snr_measured_db", round4(n.snr_measured_db));
    j.end_object();
  }
  j.end_array();
  j.value("head_pan_deg", scene.head.pan_deg);
  if (video != nullptr) visual_conditions(j, scene, *video);
  if (ceiling != nullptr) ceiling_conditions(j, scene, *ceiling);
  j.begin_object("conditions");
  for (const auto& [k, v] : scene.conditions) j.value(k, v);
  j.end_object();
  j.end_object();
  return j.str();
}

namespace {

// The files go to a hidden folder beside `dir` and are moved in only once all are written: a
// simulation that is interrupted or fails leaves no folder that looks like a recording (truth.csv
// comes long before video.avi is complete), and `scripts/demo.sh` would reuse it.
fs::path staging_folder_of(const fs::path& dir) {
  // Beside where the folder really is (a symbolic link to another disk included), so that the files
  // are renamed in, never copied.
  fs::path d = fs::weakly_canonical(fs::absolute(dir)).lexically_normal();
  if (!d.has_filename()) d = d.parent_path();
  return d.parent_path() / ("." + d.filename().string() + ".part");
}

// Every file a recording may hold (conventions.md, "Recording folders"). A scene simulated into a
// folder that holds an earlier recording replaces it: the earlier one's files that the new scene
// does not write (its video, when the new scene has no camera) would otherwise pass for the new one's.
constexpr const char* kRecordingFiles[] = {"audio.wav",          "microphones.yaml", "truth.csv",           "video.avi", "faces.csv",
                                           "head_camera.yaml",   "ceiling.avi",      "ceiling_camera.yaml", "gt.txt",    "robot_pose.csv",
                                           "robot_commands.csv", "conditions.json",  "scene.yaml"};

void move_files_into(const fs::path& from, const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(fmt::format("cannot create the output folder '{}': {}", dir.string(), ec.message()));
  // Only over an earlier recording (the simulator's: it has conditions.json); a folder of the user's
  // own keeps every file the new scene does not write.
  if (fs::exists(dir / "conditions.json"))
    for (const char* name : kRecordingFiles)
      if (!fs::exists(from / name)) {
        fs::remove(dir / name, ec);
        if (ec)
          throw std::runtime_error(fmt::format("cannot remove '{}' of the earlier recording: {}", (dir / name).string(), ec.message()));
      }
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(from)) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    fs::rename(f, dir / f.filename(), ec);
    if (ec) throw std::runtime_error(fmt::format("cannot move '{}' into '{}': {}", f.string(), dir.string(), ec.message()));
  }
  fs::remove(from, ec);
}

// Removes the staging folder unless the recording was moved out of it: a failed simulation leaves
// nothing behind (an interrupted one leaves a hidden folder, which `percept train` and `compare` skip).
class StagingFolder {
 public:
  explicit StagingFolder(fs::path dir) : dir_(std::move(dir)) {}
  StagingFolder(const StagingFolder&) = delete;
  StagingFolder& operator=(const StagingFolder&) = delete;
  ~StagingFolder() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  const fs::path& path() const { return dir_; }

 private:
  fs::path dir_;
};

}  // namespace

void remove_recording_files(const fs::path& dir) {
  for (const char* name : kRecordingFiles) {
    std::error_code ec;
    fs::remove(dir / name, ec);
    if (ec) throw std::runtime_error(fmt::format("cannot remove '{}' of the earlier recording: {}", (dir / name).string(), ec.message()));
  }
}

void write_recording(const Scene& scene, const Simulation& sim, std::uint64_t seed, const fs::path& out) {
  const StagingFolder staging(staging_folder_of(out));
  const fs::path& dir = staging.path();
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(fmt::format("cannot create the output folder '{}': {}", dir.string(), ec.message()));
  // A scene without sound (a ceiling scene with no head) has no audio.wav, microphones.yaml or
  // truth.csv: there is no speaker to localize.
  if (scene.has_audio()) {
    write_wav(dir / "audio.wav", sim.audio, sim.sample_rate, scene.format);
    write_file(dir / "microphones.yaml", microphones_yaml(scene, sim));
    write_file(dir / "truth.csv", format_truth_csv(truth_rows(scene, sim)));
  }
  std::optional<VideoReport> video;
  if (scene.visuals.camera) video = write_head_video(scene, seed, sim.duration, dir);
  std::optional<CeilingVideoReport> ceiling;
  if (scene.ceiling) ceiling = write_ceiling_video(scene, seed, sim.duration, dir);
  write_file(dir / "conditions.json", conditions_json(scene, sim, seed, video ? &*video : nullptr, ceiling ? &*ceiling : nullptr));
  write_file(dir / "scene.yaml", scene.text);
  move_files_into(dir, out);
}

Simulation simulate_recording(const fs::path& scene_file, const fs::path& dir, std::optional<std::uint64_t> seed) {
  const Scene scene = read_scene(scene_file);
  const std::uint64_t s = seed.value_or(scene.seed);
  Simulation sim = simulate(scene, s);
  write_recording(scene, sim, s, dir);
  return sim;
}

}  // namespace percept::scene
