#include "scene/scene_parser.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "percept/runtime/yaml_reader.hpp"
#include "scene/image_library.hpp"
#include "scene/lighting.hpp"

namespace percept::scene {

namespace fs = std::filesystem;

namespace {

// yaml-cpp's non-const operator[] mutates documents (platform-facts.md): every node here is const.
using Yaml = const YAML::Node;

// A person placed by a floor point alone ([x, y], ceiling scenes): the mouth of someone 1.7 m tall.
constexpr double kFloorPlacedMouthHeight = 1.5;

class SceneParser {
 public:
  SceneParser(const fs::path& path, Diagnostics& diag) : r_(path.string(), diag), diag_(diag), base_(path.parent_path()) {}

  Scene parse(Scene scene) {
    const std::optional<YAML::Node> root = r_.load("scene file");
    if (!root) return scene;
    const std::set<std::string> allowed = {"scene",          "doc",    "seed",      "duration",    "sample_rate",   "speed_of_sound",
                                           "sample_format",  "room",   "head",      "microphones", "people",        "noise",
                                           "conditions",     "camera", "lighting",  "background",  "clutter",       "occluders",
                                           "ceiling_camera", "floor",  "furniture", "robot",       "light_switches"};
    if (!r_.check_map(*root, "", allowed, "the scene")) return scene;
    Yaml& top = *root;
    ceiling_ = static_cast<bool>(top["ceiling_camera"]);
    scene.name = scene.path.stem().string();
    if (Yaml n = top["scene"]) scene.name = r_.scalar(n, "scene", "`scene`").value_or(scene.name);
    if (Yaml d = top["doc"]) scene.doc = r_.scalar(d, "doc", "`doc`").value_or("");
    if (Yaml s = top["seed"]) {
      if (auto v = r_.integer(s, "seed", "`seed`")) {
        if (*v < 0)
          r_.error(s, "seed", fmt::format("seed must be 0 or more, got {}", *v));
        else
          scene.seed = static_cast<std::uint64_t>(*v);
      }
    }
    if (Yaml d = top["duration"]) {
      scene.duration = positive(d, "duration", "the duration (s)");
      if (scene.duration && *scene.duration > kMaxSceneSeconds)
        r_.error(d, "duration", fmt::format("a scene may last at most {} s", kMaxSceneSeconds), "split it into several scenes");
    }
    if (Yaml s = top["sample_rate"]) {
      if (auto v = r_.integer(s, "sample_rate", "the sample rate (Hz)")) {
        if (*v < 8000 || *v > 96000)
          r_.error(s, "sample_rate", fmt::format("the sample rate must be within 8000-96000 Hz, got {}", *v));
        else
          scene.sample_rate = static_cast<int>(*v);
      }
    }
    if (Yaml c = top["speed_of_sound"]) {
      // Air from −50 °C to +125 °C, the range gcc_phat and srp_phat accept; far outside it the RIRs
      // grow without bound (or to nothing).
      const auto v = r_.real(c, "speed_of_sound", "the speed of sound (m/s)");
      if (v && !(*v >= 300 && *v <= 400))
        r_.error(c, "speed_of_sound", fmt::format("the speed of sound must be within 300-400 m/s (air), got {}", *v),
                 "343 is air at 20 °C");
      else if (v)
        scene.speed_of_sound = *v;
    }
    speed_of_sound_ = scene.speed_of_sound;
    if (Yaml f = top["sample_format"]) {
      auto v = choice(f, "sample_format", "the sample format", {"float32", "pcm16"});
      if (v) scene.format = *v == "pcm16" ? SampleFormat::kPcm16 : SampleFormat::kFloat32;
    }
    Yaml head = top["head"];
    // A ceiling scene may go without the robot head: then it has no microphones and no sound.
    scene.has_head = head || !ceiling_;
    has_head_ = scene.has_head;
    Yaml room = top["room"];
    if (!room)
      r_.error(top, "", "the scene has no `room`", "add `room: {size: [6, 5, 3], t60: 0.4}`");
    else
      room_ok_ = parse_room(room, scene.room, scene.has_head);
    if (!head && !ceiling_)
      r_.error(top, "", "the scene has no `head`", "add `head: {position: [x, y, z], yaw: 0}`: the robot head the microphones sit on");
    else if (head)
      head_ok_ = parse_head(head, scene.head);
    head_ = scene.head;
    if (!scene.has_head) {
      for (const char* key : {"microphones", "noise", "camera"})
        if (Yaml x = top[key])
          r_.error(x, key, fmt::format("`{}` belongs to the robot head, and this ceiling scene has no `head`", key),
                   "add `head: {position: [x, y, z]}` to simulate sound and the head camera too");
      if (!top["duration"]) r_.error(top, "", "a scene without sound needs a `duration`", "add `duration: <seconds>`");
    }
    scene.microphones.preset = "robot_head";
    scene.microphones.where = head ? r_.at(head, "head") : r_.at(top, "");  // where the presets put them
    if (scene.has_head) {
      if (Yaml m = top["microphones"]) parse_microphones(m, scene.microphones);
      if (scene.microphones.positions.empty() && scene.microphones.preset == "robot_head") apply_preset(scene.microphones, 0.135);
      if (head_ok_) check_microphones(scene);
    } else {
      scene.microphones.preset.clear();
    }

    if (Yaml people = top["people"]) parse_people(people, scene);
    if (Yaml noise = top["noise"]; noise && scene.has_head) parse_noise(noise, scene);
    parse_visuals(top, scene);
    parse_ceiling(top, scene);
    if (Yaml c = top["conditions"]; c && r_.check_map(c, "conditions", {}, "`conditions`"))
      for (const auto& [key, value] : YamlReader::entries(c))
        if (auto v = r_.scalar(value, "conditions." + key.Scalar(), "a condition")) scene.conditions[key.Scalar()] = *v;
    check_speakers(scene);
    return scene;
  }

 private:
  std::optional<double> positive(Yaml& node, const std::string& path, const std::string& what) {
    auto v = r_.real(node, path, what);
    if (v && *v <= 0) {
      r_.error(node, path, fmt::format("{} must be greater than 0, got {}", what, *v));
      return std::nullopt;
    }
    return v;
  }
  std::optional<double> at_least(Yaml& node, const std::string& path, const std::string& what, double lo) {
    auto v = r_.real(node, path, what);
    if (v && *v < lo) {
      r_.error(node, path, fmt::format("{} must be {} or more, got {}", what, lo, *v));
      return std::nullopt;
    }
    return v;
  }
  std::optional<std::string> choice(Yaml& node, const std::string& path, const std::string& what, const std::vector<std::string>& options) {
    auto v = r_.scalar(node, path, what);
    if (!v) return std::nullopt;
    if (std::find(options.begin(), options.end(), *v) != options.end()) return v;
    std::string hint = did_you_mean(*v, options);
    r_.error(node, path, fmt::format("unknown {} '{}'{}", what, *v, hint.empty() ? "" : "; " + hint),
             fmt::format("use one of: {}", fmt::join(options, ", ")));
    return std::nullopt;
  }
  std::optional<Vec3> vec3(Yaml& node, const std::string& path, const std::string& what) {
    auto v = r_.reals(node, path, what, 3);
    if (!v) return std::nullopt;
    return Vec3{(*v)[0], (*v)[1], (*v)[2]};
  }
  fs::path file(Yaml& node, const std::string& path, const std::string& what) {
    auto v = r_.scalar(node, path, what);
    if (!v) return {};
    if (v->empty()) {
      r_.error(node, path, fmt::format("{} is an empty path", what), "name a file (relative paths are from the scene file's folder)");
      return {};
    }
    fs::path p(*v);
    return p.is_absolute() ? p : base_ / p;
  }

  bool inside(const Vec3& p) const {
    return p.x >= 0 && p.y >= 0 && p.z >= 0 && p.x <= room_size_.x && p.y <= room_size_.y && p.z <= room_size_.z;
  }
  void require_inside(const Vec3& p, Yaml& node, const std::string& path, const std::string& what) {
    if (!room_ok_ || inside(p)) return;
    r_.error(node, path,
             fmt::format("{} at ({:.3f}, {:.3f}, {:.3f}) m is outside the room of {} × {} × {} m", what, p.x, p.y, p.z, room_size_.x,
                         room_size_.y, room_size_.z),
             what == "the head" ? std::string("room coordinates run from a corner at the origin to `room.size`")
                                : "room coordinates run from a corner at the origin to `room.size`; or place it relative to the head "
                                  "with {azimuth: <deg>, distance: <m>}");
  }

  // `acoustic`: the scene has sound, so the room needs its T60 or absorption.
  bool parse_room(Yaml& room, RoomSpec& out, bool acoustic) {
    out.where = r_.at(room, "room");
    if (!r_.check_map(room, "room", {"size", "t60", "absorption", "t60_formula", "max_order", "high_pass"}, "`room`")) return false;
    bool ok = true;
    Yaml size = room["size"];
    if (!size) {
      r_.error(room, "room", "the room has no `size`", "add `size: [Lx, Ly, Lz]` in metres");
      ok = false;
    } else if (auto v = vec3(size, "room.size", "the room size")) {
      out.size = *v;
      if (v->x <= 0 || v->y <= 0 || v->z <= 0) {
        r_.error(size, "room.size", "every room dimension must be greater than 0");
        ok = false;
      }
    } else {
      ok = false;
    }
    Yaml t60 = room["t60"], absorption = room["absorption"];
    if (t60 && absorption) {
      r_.error(absorption, "room.absorption", "give either `t60` or `absorption`, not both",
               "keep `t60` to have the walls' absorption computed from it, or `absorption` to set it");
    } else if (t60) {
      auto v = r_.real(t60, "room.t60", "the T60 (s)");
      if (v && (*v < 0 || *v > 5))
        r_.error(t60, "room.t60", fmt::format("the T60 must be within 0-5 s, got {}", *v), "0 is anechoic");
      else if (v)
        out.t60 = *v;
    } else if (absorption) {
      out.absorption = parse_absorption(absorption);
    } else if (acoustic) {
      r_.error(room, "room", "the room has neither `t60` nor `absorption`",
               "add `t60: 0.4` (seconds; 0 is anechoic) or `absorption: 0.3` (energy absorbed per reflection)");
    }
    if (Yaml f = room["t60_formula"]) {
      if (!t60) r_.error(f, "room.t60_formula", "`t60_formula` applies only with `t60`");
      if (auto v = choice(f, "room.t60_formula", "T60 formula", {"sabine", "eyring", "image_lattice"}))
        out.formula = *v == "sabine"   ? acoustics::T60Formula::kSabine
                      : *v == "eyring" ? acoustics::T60Formula::kEyring
                                       : acoustics::T60Formula::kImageLattice;
    }
    if (Yaml m = room["max_order"]) {
      if (auto v = r_.integer(m, "room.max_order", "the maximum reflection order")) {
        if (*v < -1 || *v > 200)
          r_.error(m, "room.max_order", fmt::format("max_order must be within -1-200, got {}", *v), "-1 means every image within the RIR");
        else
          out.max_order = static_cast<int>(*v);
      }
    }
    if (Yaml h = room["high_pass"]) out.high_pass = r_.boolean(h, "room.high_pass", "`high_pass`").value_or(true);
    if (ok) room_size_ = out.size;
    if (ok && out.t60 && *out.t60 > 0) {
      try {
        (void)out.shoebox(speed_of_sound_);
      } catch (const std::invalid_argument& e) {
        r_.error(t60, "room.t60", e.what(), "choose a longer T60 or t60_formula: image_lattice");
      }
    }
    if (ok && out.absorption) {
      // The same 5-s bound as `t60`: walls that barely absorb make a reverberation that never
      // (or only after minutes of rendering) dies away.
      const double t = acoustics::ShoeboxRoom::from_absorption(out.size, *out.absorption)
                           .predicted_t60(acoustics::T60Formula::kImageLattice, speed_of_sound_);
      if (!(t <= 5.0))
        r_.error(absorption, "room.absorption",
                 std::isfinite(t) ? fmt::format("these walls give a T60 of {:.1f} s; at most 5 s can be rendered", t)
                                  : "these walls never let the sound die away (an axis with no absorption at either end)",
                 "absorb more, or give `t60` instead");
    }
    return ok;
  }

  std::optional<std::array<double, 6>> parse_absorption(Yaml& node) {
    const std::string path = "room.absorption";
    std::array<double, 6> a{};
    auto check = [&](Yaml& n, const std::string& p) -> std::optional<double> {
      auto v = r_.real(n, p, "an absorption");
      if (v && (*v < 0 || *v > 1)) {
        r_.error(n, p, fmt::format("an absorption must be within 0-1 (the fraction of energy a wall absorbs), got {}", *v));
        return std::nullopt;
      }
      return v;
    };
    if (node.IsScalar()) {
      auto v = check(node, path);
      if (!v) return std::nullopt;
      a.fill(*v);
      return a;
    }
    const std::vector<std::string> walls = {"x0", "x1", "y0", "y1", "floor", "ceiling"};
    if (node.IsMap()) {
      if (!r_.check_map(node, path, {walls.begin(), walls.end()}, "`absorption`")) return std::nullopt;
      bool ok = true;
      for (std::size_t w = 0; w < walls.size(); ++w) {
        Yaml v = node[walls[w]];
        if (!v) {
          r_.error(node, path, fmt::format("the absorption of wall '{}' is missing", walls[w]),
                   "give all six: x0, x1, y0, y1, floor, ceiling");
          ok = false;
          continue;
        }
        auto x = check(v, path + "." + walls[w]);
        ok = ok && x.has_value();
        a[w] = x.value_or(0);
      }
      if (!ok) return std::nullopt;
      return a;
    }
    r_.error(node, path, "`absorption` must be a number or a map of the six walls (x0, x1, y0, y1, floor, ceiling)");
    return std::nullopt;
  }

  bool parse_head(Yaml& head, HeadPose& out) {
    if (!r_.check_map(head, "head", {"position", "yaw", "pan"}, "`head`")) return false;
    Yaml p = head["position"];
    bool ok = true;
    if (!p) {
      r_.error(head, "head", "the head has no `position`", "add `position: [x, y, z]`, the head centre in the room");
      ok = false;
    } else if (auto v = vec3(p, "head.position", "the head position")) {
      out.position = *v;
      require_inside(*v, p, "head.position", "the head");
      ok = !room_ok_ || inside(*v);
    } else {
      ok = false;
    }
    if (Yaml y = head["yaw"]) out.yaw_deg = r_.real(y, "head.yaw", "the head yaw (deg)").value_or(0.0);
    if (Yaml y = head["pan"]) {
      out.pan_deg = r_.real(y, "head.pan", "the head pan (deg)").value_or(0.0);
      if (std::fabs(out.pan_deg) > 180) {
        r_.error(y, "head.pan", fmt::format("the head pan must be within -180-180 deg, got {}", out.pan_deg),
                 "positive turns the head left");
        out.pan_deg = 0;
      }
    }
    return ok;
  }

  static void apply_preset(MicrophoneSpec& m, double spacing) {
    const double h = spacing / 2;
    if (m.preset == "robot_head") {
      m.positions = {{-h, 0, 0}, {h, 0, 0}};  // conventions.md: channel 0 is the left microphone
      m.names = {"left", "right"};
    } else {
      // Channels 0 and 1 are the front pair (left, right), so two-microphone estimators work on them.
      m.positions = {{-h, h, 0}, {h, h, 0}, {h, -h, 0}, {-h, -h, 0}};
      m.names = {"front_left", "front_right", "back_right", "back_left"};
    }
  }

  void parse_microphones(Yaml& node, MicrophoneSpec& out) {
    out.where = r_.at(node, "microphones");
    if (!r_.check_map(node, "microphones", {"preset", "spacing", "positions", "names"}, "`microphones`")) return;
    Yaml preset = node["preset"], positions = node["positions"];
    if (preset && positions) {
      r_.error(positions, "microphones.positions", "give either a `preset` or `positions`, not both");
      return;
    }
    if (positions) {
      out.preset.clear();
      if (!positions.IsSequence() || positions.size() == 0) {
        r_.error(positions, "microphones.positions", "`positions` must be a list of [x, y, z] in the head frame (m)");
        return;
      }
      for (std::size_t i = 0; i < positions.size(); ++i) {
        Yaml item = positions[i];
        if (auto v = vec3(item, YamlReader::join("microphones.positions", i), "a microphone position")) out.positions.push_back(*v);
      }
      if (Yaml names = node["names"]) {
        if (!names.IsSequence() || names.size() != positions.size())
          r_.error(names, "microphones.names", fmt::format("`names` must be a list of {} names, one per position", positions.size()));
        else
          for (std::size_t i = 0; i < names.size(); ++i) {
            Yaml n = names[i];
            out.names.push_back(r_.scalar(n, YamlReader::join("microphones.names", i), "a microphone name").value_or(""));
          }
      }
      if (out.names.empty())
        for (std::size_t i = 0; i < out.positions.size(); ++i)
          out.names.push_back(out.positions.size() == 2 ? (i == 0 ? "left" : "right") : fmt::format("ch{}", i));
      if (Yaml s = node["spacing"]) r_.error(s, "microphones.spacing", "`spacing` applies only to a preset");
      return;
    }
    if (Yaml n = node["names"]) r_.error(n, "microphones.names", "`names` applies only to explicit `positions`");
    if (preset) out.preset = choice(preset, "microphones.preset", "microphone preset", {"robot_head", "square_4"}).value_or("robot_head");
    double spacing = 0.135;
    if (Yaml s = node["spacing"]) spacing = positive(s, "microphones.spacing", "the microphone spacing (m)").value_or(spacing);
    apply_preset(out, spacing);
  }

  void check_microphones(const Scene& scene) {
    const auto& m = scene.microphones;
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
      const Vec3 p = scene.head.to_room(m.positions[i]);
      if (room_ok_ && !inside(p))
        diag_.error(m.where,
                    fmt::format("microphone {} ('{}') at ({:.3f}, {:.3f}, {:.3f}) m is outside the room", i, m.names[i], p.x, p.y, p.z),
                    "move the head further from the walls");
      for (std::size_t j = 0; j < i; ++j)
        if (acoustics::distance(m.positions[i], m.positions[j]) < 1e-3)
          diag_.error(m.where, fmt::format("microphones {} and {} are at the same place", j, i));
    }
  }

  // A room position, or {azimuth, distance, height} relative to the head (mouth at the
  // microphones' height unless `height` says otherwise).
  std::optional<Vec3> placement(Yaml& node, const std::string& path, const std::string& what) {
    if (node.IsMap()) {
      if (!r_.check_map(node, path, {"azimuth", "distance", "height"}, what)) return std::nullopt;
      Yaml az = node["azimuth"], dist = node["distance"];
      if (!az || !dist) {
        r_.error(node, path, fmt::format("{} relative to the head needs `azimuth` (deg) and `distance` (m)", what));
        return std::nullopt;
      }
      auto a = r_.real(az, path + ".azimuth", "the azimuth (deg)");
      auto d = positive(dist, path + ".distance", "the distance (m)");
      double h = 0;
      if (Yaml hh = node["height"]) h = r_.real(hh, path + ".height", "the height above the head centre (m)").value_or(0.0);
      if (!has_head_ && a && d) {
        r_.error(node, path, fmt::format("{} is placed relative to the head, but the scene has no `head`", what),
                 "give a floor point [x, y] or a room point [x, y, z] (m)");
        return std::nullopt;
      }
      if (!a || !d || !head_ok_) return std::nullopt;
      const Vec3 p = head_.to_room(head_point(*a, *d, h));
      require_inside(p, node, path, what);
      return p;
    }
    if (ceiling_ && node.IsSequence() && node.size() == 2) {
      auto xy = r_.reals(node, path, what, 2);
      if (!xy) return std::nullopt;
      const Vec3 p{(*xy)[0], (*xy)[1], kFloorPlacedMouthHeight};
      require_inside(p, node, path, what);
      return p;
    }
    auto v = vec3(node, path, what);
    if (v) require_inside(*v, node, path, what);
    return v;
  }

  void parse_people(Yaml& people, Scene& scene) {
    if (!people.IsSequence()) {
      r_.error(people, "people", "`people` must be a list of people", "write each person as `- name: ...` under `people:`");
      return;
    }
    for (std::size_t i = 0; i < people.size(); ++i) {
      Yaml node = people[i];
      const std::string path = YamlReader::join("people", i);
      Person p;
      p.where = r_.at(node, path);
      p.name = fmt::format("person{}", i);
      if (!r_.check_map(node, path,
                        {"name", "target", "position", "trajectory", "utterances", "level_db", "espeak", "appearance", "posture", "facing"},
                        "a person")) {
        scene.visuals.appearance.emplace_back();
        continue;
      }
      if (Yaml n = node["name"]) p.name = r_.scalar(n, path + ".name", "`name`").value_or(p.name);
      if (Yaml t = node["target"]) p.target = r_.boolean(t, path + ".target", "`target`").value_or(false);
      if (Yaml l = node["level_db"]) p.level_db = r_.real(l, path + ".level_db", "the speech level (dB)").value_or(p.level_db);
      WaypointPose pose;
      parse_pose(node, path, pose);
      Yaml position = node["position"], trajectory = node["trajectory"];
      if (position && trajectory) {
        r_.error(trajectory, path + ".trajectory", "give either `position` (standing still) or `trajectory`, not both");
      } else if (position) {
        if (auto v = placement(position, path + ".position", "the person's mouth"))
          p.trajectory.push_back({0.0, *v, pose, r_.at(position, path)});
      } else if (trajectory) {
        parse_trajectory(trajectory, path + ".trajectory", pose, p);
      } else {
        r_.error(node, path, fmt::format("person '{}' has neither `position` nor `trajectory`", p.name),
                 "add `position: [x, y, z]` or `position: {azimuth: 60, distance: 1.5}`");
      }
      Voice defaults;
      if (Yaml e = node["espeak"]) parse_espeak(e, path + ".espeak", defaults);
      if (Yaml u = node["utterances"]) {
        if (scene.has_head)
          parse_utterances(u, path + ".utterances", defaults, p);
        else if (!(u.IsSequence() && u.size() == 0))  // an empty list says "silent"; anything else is a mistake
          r_.error(u, path + ".utterances", "nobody hears an utterance: this ceiling scene has no `head` (microphones)",
                   "add `head: {position: [x, y, z]}`, or remove the utterances");
      }
      Appearance look;
      look.where = p.where;
      if (Yaml a = node["appearance"]) parse_appearance(a, path + ".appearance", look);
      scene.visuals.appearance.push_back(look);
      scene.people.push_back(std::move(p));
    }
  }

  // `posture` (standing | sitting) and `facing` (deg, room frame) of a person or a waypoint.
  void parse_pose(Yaml& node, const std::string& path, WaypointPose& pose) {
    if (Yaml x = node["posture"]) {
      if (!ceiling_) r_.error(x, path + ".posture", "`posture` is what the ceiling camera sees; the scene has no `ceiling_camera`");
      if (auto v = choice(x, path + ".posture", "posture", {"standing", "sitting"}))
        pose.posture = *v == "sitting" ? Posture::kSitting : Posture::kStanding;
    }
    if (Yaml x = node["facing"]) {
      if (!ceiling_) r_.error(x, path + ".facing", "`facing` is what the ceiling camera sees; the scene has no `ceiling_camera`");
      if (auto v = r_.real(x, path + ".facing", "the facing direction (deg, 0 along +x, counter-clockwise)")) pose.facing_deg = *v;
    }
  }

  void parse_trajectory(Yaml& node, const std::string& path, const WaypointPose& defaults, Person& p) {
    if (!node.IsSequence() || node.size() == 0) {
      r_.error(node, path, "`trajectory` must be a list of timed waypoints", "write `- {t: 0, position: [x, y, z]}` for each");
      return;
    }
    for (std::size_t i = 0; i < node.size(); ++i) {
      Yaml w = node[i];
      const std::string wpath = YamlReader::join(path, i);
      if (!r_.check_map(w, wpath, {"t", "position", "posture", "facing"}, "a waypoint")) continue;
      Yaml t = w["t"], pos = w["position"];
      if (!t || !pos) {
        r_.error(w, wpath, "a waypoint needs `t` (s) and `position`");
        continue;
      }
      auto tv = at_least(t, wpath + ".t", "the waypoint time (s)", 0.0);
      auto pv = placement(pos, wpath + ".position", "the waypoint");
      if (!tv || !pv) continue;
      if (!p.trajectory.empty() && !(*tv > p.trajectory.back().t)) {
        r_.error(t, wpath + ".t", fmt::format("waypoint times must increase, but {} s follows {} s", *tv, p.trajectory.back().t));
        continue;
      }
      WaypointPose pose = defaults;
      parse_pose(w, wpath, pose);
      p.trajectory.push_back({*tv, *pv, pose, r_.at(w, wpath)});
    }
  }

  void parse_espeak(Yaml& node, const std::string& path, Voice& v) {
    if (r_.check_map(node, path, {"voice", "speed", "pitch"}, "espeak-ng settings")) espeak_keys(node, path, v);
  }
  // `voice`, `speed` and `pitch` of espeak-ng, in a person's `espeak:` map or in an utterance.
  void espeak_keys(Yaml& node, const std::string& path, Voice& v) {
    if (Yaml x = node["voice"]) v.espeak_voice = r_.scalar(x, path + ".voice", "the espeak-ng voice").value_or(v.espeak_voice);
    if (Yaml x = node["speed"])
      v.espeak_speed = bounded_int(x, path + ".speed", "the speaking rate (words per minute)", 80, 450, v.espeak_speed);
    if (Yaml x = node["pitch"]) v.espeak_pitch = bounded_int(x, path + ".pitch", "the pitch", 0, 99, v.espeak_pitch);
  }

  int bounded_int(Yaml& node, const std::string& path, const std::string& what, int lo, int hi, int fallback) {
    auto v = r_.integer(node, path, what);
    if (!v) return fallback;
    if (*v < lo || *v > hi) {
      r_.error(node, path, fmt::format("{} must be within {}-{}, got {}", what, lo, hi, *v));
      return fallback;
    }
    return static_cast<int>(*v);
  }

  void parse_utterances(Yaml& node, const std::string& path, const Voice& defaults, Person& p) {
    if (!node.IsSequence()) {
      r_.error(node, path, "`utterances` must be a list", "write `- {start: 1.5, file: speech.wav}` or `- {start: 1.5, text: \"Hello\"}`");
      return;
    }
    for (std::size_t i = 0; i < node.size(); ++i) {
      Yaml u = node[i];
      const std::string upath = YamlReader::join(path, i);
      if (!r_.check_map(u, upath, {"start", "duration", "file", "text", "voice", "speed", "pitch"}, "an utterance")) continue;
      Utterance out;
      out.where = r_.at(u, upath);
      out.voice = defaults;
      out.voice.where = out.where;
      Yaml start = u["start"], f = u["file"], text = u["text"];
      if (!start) {
        r_.error(u, upath, "an utterance needs `start` (s)", "the time of its first voiced sample");
        continue;
      }
      auto s = at_least(start, upath + ".start", "the start (s)", 0.0);
      if (!s) continue;
      if (*s >= kMaxSceneSeconds) {
        r_.error(start, upath + ".start", fmt::format("the utterance starts at {} s; a scene lasts at most {} s", *s, kMaxSceneSeconds),
                 "split it into several scenes");
        continue;
      }
      out.start = *s;
      if (Yaml d = u["duration"]) {
        out.duration = positive(d, upath + ".duration", "the duration (s)");
        // Shorter than one analysis frame, an utterance is no speech to localize (nor to set an SNR by).
        if (out.duration && *out.duration < 0.01)
          r_.error(d, upath + ".duration", fmt::format("an utterance must last at least 0.01 s, got {}", *out.duration));
      }
      if (f && text) {
        r_.error(text, upath + ".text", "give either `file` or `text`, not both");
        continue;
      }
      if (f) {
        out.voice.file = file(f, upath + ".file", "the voice file");
        for (const char* key : {"voice", "speed", "pitch"})
          if (Yaml x = u[key]) r_.error(x, upath + "." + key, fmt::format("`{}` applies only to `text` (espeak-ng)", key));
      } else if (text) {
        out.voice.text = r_.scalar(text, upath + ".text", "the text").value_or("");
        if (out.voice.text.empty()) r_.error(text, upath + ".text", "the text is empty");
        espeak_keys(u, upath, out.voice);
      } else {
        r_.error(u, upath, "an utterance needs `file` (a mono recording) or `text` (spoken by espeak-ng)");
        continue;
      }
      out.voice.where = out.where;
      p.utterances.push_back(std::move(out));
    }
    for (std::size_t i = 1; i < p.utterances.size(); ++i)
      if (p.utterances[i].start <= p.utterances[i - 1].start)
        diag_.error(p.utterances[i].where, fmt::format("utterances of '{}' must be in time order, but {} s follows {} s", p.name,
                                                       p.utterances[i].start, p.utterances[i - 1].start));
  }

  void parse_noise(Yaml& noise, Scene& scene) {
    if (!noise.IsSequence()) {
      r_.error(noise, "noise", "`noise` must be a list of noise sources", "write each as `- {type: sensor, snr_db: 30}`");
      return;
    }
    for (std::size_t i = 0; i < noise.size(); ++i) {
      Yaml node = noise[i];
      const std::string path = YamlReader::join("noise", i);
      NoiseSpec n;
      n.where = r_.at(node, path);
      if (!node.IsMap()) {
        r_.error(node, path, "a noise source must be a map", "write it as `- {type: sensor, snr_db: 30}`");
        continue;
      }
      Yaml type = node["type"];
      if (!type) {
        r_.error(node, path, "a noise source needs a `type`", "one of: point, diffuse, sensor, babble");
        continue;
      }
      auto kind = choice(type, path + ".type", "noise type", {"point", "diffuse", "sensor", "babble"});
      if (!kind) continue;
      std::set<std::string> allowed = {"type", "name", "snr_db", "level_db"};
      if (*kind == "point") {
        n.kind = NoiseKind::kPoint;
        allowed.insert({"file", "position", "offset"});
      } else if (*kind == "diffuse") {
        n.kind = NoiseKind::kDiffuse;
        allowed.insert({"spectrum", "field"});
      } else if (*kind == "babble") {
        n.kind = NoiseKind::kBabble;
        allowed.insert({"talkers", "files"});
      } else {
        n.kind = NoiseKind::kSensor;
      }
      if (!r_.check_map(node, path, allowed, fmt::format("a {} noise source", *kind))) continue;
      n.name = fmt::format("{}{}", *kind, i);
      if (Yaml x = node["name"]) n.name = r_.scalar(x, path + ".name", "`name`").value_or(n.name);
      Yaml snr = node["snr_db"], level = node["level_db"];
      if (snr && level)
        r_.error(level, path + ".level_db", "give either `snr_db` or `level_db`, not both");
      else if (snr)
        n.snr_db = r_.real(snr, path + ".snr_db", "the SNR (dB)");
      else if (level)
        n.level_db = r_.real(level, path + ".level_db", "the level (dB re full scale)");
      else
        r_.error(node, path, fmt::format("noise source '{}' needs `snr_db` or `level_db`", n.name),
                 "`snr_db` sets its level against the target's speech at the microphones (conventions.md)");
      if (n.kind == NoiseKind::kPoint) {
        Yaml f = node["file"], pos = node["position"];
        if (!f)
          r_.error(node, path, "a point noise source needs `file`", "e.g. `file: ../../../shared/data/audio/noise/doing_the_dishes.wav`");
        else
          n.file = file(f, path + ".file", "the noise recording");
        if (!pos)
          r_.error(node, path, "a point noise source needs `position`");
        else if (auto v = placement(pos, path + ".position", "the noise source"))
          n.position = *v;
        if (Yaml o = node["offset"]) {
          if (o.IsScalar() && o.Scalar() == "random")
            n.random_offset = true;
          else
            n.offset = at_least(o, path + ".offset", "the offset into the recording (s)", 0.0).value_or(0.0);
          if (n.offset > kMaxSceneSeconds) {
            r_.error(o, path + ".offset", fmt::format("the offset must be at most {} s, got {}", kMaxSceneSeconds, n.offset));
            n.offset = 0;
          }
        }
      } else if (n.kind == NoiseKind::kDiffuse) {
        if (Yaml s = node["spectrum"]) n.spectrum = choice(s, path + ".spectrum", "noise spectrum", {"white", "pink"}).value_or(n.spectrum);
        if (Yaml f = node["field"]) n.field = choice(f, path + ".field", "diffuse field", {"spherical", "cylindrical"}).value_or(n.field);
      } else if (n.kind == NoiseKind::kBabble) {
        if (Yaml t = node["talkers"]) n.talkers = bounded_int(t, path + ".talkers", "the number of talkers", 1, 64, n.talkers);
        Yaml files = node["files"];
        if (!files || !files.IsSequence() || files.size() == 0) {
          r_.error(files ? files : node, path + ".files", "babble needs `files`: a list of speech recordings the talkers say");
        } else {
          for (std::size_t k = 0; k < files.size(); ++k) {
            Yaml item = files[k];
            fs::path f = file(item, YamlReader::join(path + ".files", k), "a speech recording");
            if (!f.empty()) n.files.push_back(f);
          }
        }
      }
      scene.noise.push_back(std::move(n));
    }
  }

  void check_speakers(const Scene& scene) {
    int targets = 0;
    for (const auto& p : scene.people) targets += p.target ? 1 : 0;
    if (targets > 1)
      for (const auto& p : scene.people)
        if (p.target) diag_.error(p.where, fmt::format("more than one person is the `target` ('{}')", p.name), "mark exactly one person");
    const Person* target = scene.target();
    if (target != nullptr && !target->utterances.empty() && target->utterances.front().start < kLeadingSilence)
      diag_.error(target->utterances.front().where,
                  fmt::format("the target speaker '{}' starts speaking at {} s; every recording opens with at least {} s in which the "
                              "target is silent (conventions.md)",
                              target->name, target->utterances.front().start, kLeadingSilence),
                  fmt::format("start the first utterance at {} s or later", kLeadingSilence));
    const bool speaks = target != nullptr && !target->utterances.empty();
    for (const auto& n : scene.noise)
      if (n.snr_db && !speaks)
        diag_.error(n.where, fmt::format("noise source '{}' sets `snr_db`, but no target speaker speaks in this scene", n.name),
                    "an SNR is relative to the target's speech: add a person with utterances, or use `level_db`");
    if (!head_ok_ || !room_ok_) return;
    const auto mics = scene.microphone_positions();
    auto too_close = [&](const Vec3& a, const Vec3& b) {
      for (const auto& m : mics) {
        // The distance from m to the segment a-b.
        const Vec3 ab{b.x - a.x, b.y - a.y, b.z - a.z}, am{m.x - a.x, m.y - a.y, m.z - a.z};
        const double len2 = ab.x * ab.x + ab.y * ab.y + ab.z * ab.z;
        const double u = len2 > 0 ? std::clamp((am.x * ab.x + am.y * ab.y + am.z * ab.z) / len2, 0.0, 1.0) : 0.0;
        const Vec3 q{a.x + u * ab.x, a.y + u * ab.y, a.z + u * ab.z};
        if (acoustics::distance(q, m) < kMinDistance) return true;
      }
      return false;
    };
    for (const auto& p : scene.people)
      for (std::size_t i = 0; i < p.trajectory.size(); ++i) {
        const Vec3& a = p.trajectory[i].position;
        const Vec3& b = i + 1 < p.trajectory.size() ? p.trajectory[i + 1].position : a;
        if (too_close(a, b))
          diag_.error(p.trajectory[i].where, fmt::format("'{}' comes closer than {} m to a microphone", p.name, kMinDistance),
                      "keep people and sources away from the head");
      }
    for (const auto& n : scene.noise)
      if (n.kind == NoiseKind::kPoint && too_close(n.position, n.position))
        diag_.error(n.where, fmt::format("noise source '{}' is closer than {} m to a microphone", n.name, kMinDistance));
  }

  // --- The head camera and what it sees (visual.hpp, docs/scenes.md) ---

  std::optional<double> bounded(Yaml& node, const std::string& path, const std::string& what, double lo, double hi) {
    auto v = r_.real(node, path, what);
    if (v && (*v < lo || *v > hi)) {
      r_.error(node, path, fmt::format("{} must be within {}-{}, got {}", what, lo, hi, *v));
      return std::nullopt;
    }
    return v;
  }

  void parse_visuals(Yaml& top, Scene& scene) {
    Visuals& v = scene.visuals;
    if (Yaml c = top["camera"]) parse_camera(c, v);
    v.lighting = lighting_preset("day");
    v.lighting.where = r_.at(top, "");
    if (Yaml l = top["lighting"]) parse_lighting(l, v.lighting, "lighting");
    if (Yaml b = top["background"]) parse_background(b, v.background);
    if (Yaml c = top["clutter"]) parse_clutter(c, v.clutter);
    if (Yaml o = top["occluders"]) parse_occluders(o, scene);
    const bool visual = (top["lighting"] && !ceiling_) || top["background"] || top["clutter"] || top["occluders"];
    if (visual && !v.camera)
      r_.error(top, "", "the scene sets up what the head camera sees but has no `camera`",
               "add `camera: {image_size: [640, 480], fps: 30}`");
  }

  void parse_camera(Yaml& node, Visuals& v) {
    CameraSpec c;
    c.where = r_.at(node, "camera");
    if (node.IsScalar() && node.Scalar() == "head") {
      v.camera = c;
      return;
    }
    if (!r_.check_map(node, "camera", {"image_size", "fps", "horizontal_fov", "intrinsics", "position"}, "`camera`")) return;
    if (Yaml s = node["image_size"]) {
      if (auto size = r_.reals(s, "camera.image_size", "the image size [width, height]", 2)) {
        if ((*size)[0] < 16 || (*size)[1] < 16 || (*size)[0] > 4096 || (*size)[1] > 4096 || (*size)[0] != std::floor((*size)[0]) ||
            (*size)[1] != std::floor((*size)[1]))
          r_.error(s, "camera.image_size", "the image size must be whole pixels within 16-4096", "e.g. [640, 480]");
        else {
          c.width = static_cast<int>((*size)[0]);
          c.height = static_cast<int>((*size)[1]);
        }
      }
    }
    if (Yaml f = node["fps"]) c.fps = bounded(f, "camera.fps", "the frame rate (Hz)", 1, 120).value_or(c.fps);
    Yaml fov = node["horizontal_fov"], k = node["intrinsics"];
    if (fov && k) {
      r_.error(k, "camera.intrinsics", "give either `horizontal_fov` or `intrinsics`, not both");
    } else if (fov) {
      c.horizontal_fov_deg =
          bounded(fov, "camera.horizontal_fov", "the horizontal field of view (deg)", 5, 170).value_or(c.horizontal_fov_deg);
    } else if (k) {
      if (r_.check_map(k, "camera.intrinsics", {"fx", "fy", "cx", "cy"}, "`intrinsics`")) {
        std::array<double, 4> x{};
        bool ok = true;
        const char* keys[] = {"fx", "fy", "cx", "cy"};
        for (int i = 0; i < 4; ++i) {
          Yaml e = k[keys[i]];
          if (!e) {
            r_.error(k, "camera.intrinsics", fmt::format("`intrinsics` needs `{}`", keys[i]), "give fx, fy, cx, cy in pixels");
            ok = false;
            continue;
          }
          auto val = i < 2 ? positive(e, fmt::format("camera.intrinsics.{}", keys[i]), fmt::format("{} (px)", keys[i]))
                           : r_.real(e, fmt::format("camera.intrinsics.{}", keys[i]), fmt::format("{} (px)", keys[i]));
          ok = ok && val.has_value();
          x[static_cast<std::size_t>(i)] = val.value_or(0);
        }
        if (ok) c.intrinsics = x;
      }
    }
    if (Yaml p = node["position"])
      if (auto pos = vec3(p, "camera.position", "the camera's position in the head frame (m)")) c.position = *pos;
    v.camera = c;
  }

  void parse_lighting(Yaml& node, LightingSpec& out, const std::string& path) {
    if (node.IsScalar()) {
      if (auto p = choice(node, path, "lighting preset", {"day", "night", "custom"})) {
        out = lighting_preset(*p);
        out.where = r_.at(node, path);
      }
      return;
    }
    if (!r_.check_map(node, path, {"preset", "illumination", "gain", "colour_temperature", "window", "noise", "blur"}, "`lighting`"))
      return;
    std::string preset = "day";
    if (Yaml p = node["preset"]) preset = choice(p, path + ".preset", "lighting preset", {"day", "night", "custom"}).value_or(preset);
    out = lighting_preset(preset);
    out.where = r_.at(node, path);
    if (Yaml x = node["illumination"])
      out.illumination = bounded(x, path + ".illumination", "the illumination (relative to day)", 0.01, 4).value_or(out.illumination);
    if (Yaml x = node["gain"]) out.gain = bounded(x, path + ".gain", "the camera gain", 0.1, 16).value_or(out.gain);
    if (Yaml x = node["colour_temperature"])
      out.colour_temperature_k =
          bounded(x, path + ".colour_temperature", "the colour temperature (K)", 1500, 15000).value_or(out.colour_temperature_k);
    if (Yaml x = node["noise"])
      out.noise_sigma = bounded(x, path + ".noise", "the sensor noise (8-bit levels)", 0, 64).value_or(out.noise_sigma);
    if (Yaml x = node["blur"]) out.blur_sigma = bounded(x, path + ".blur", "the blur (px)", 0, 20).value_or(out.blur_sigma);
    if (Yaml w = node["window"]) {
      if (w.IsScalar() && (w.Scalar() == "none" || w.Scalar() == "false")) {
        out.window.reset();
      } else if (r_.check_map(w, path + ".window", {"azimuth", "width", "elevation", "strength", "spread"}, "`window`")) {
        WindowSpec ws = out.window.value_or(WindowSpec{});
        if (Yaml x = w["azimuth"])
          ws.azimuth_deg = r_.real(x, path + ".window.azimuth", "the window's azimuth (deg)").value_or(ws.azimuth_deg);
        if (Yaml x = w["width"])
          ws.width_deg = bounded(x, path + ".window.width", "the window's width (deg)", 1, 180).value_or(ws.width_deg);
        if (Yaml x = w["elevation"]) {
          if (auto e = r_.reals(x, path + ".window.elevation", "the window's elevation range [low, high] (deg)", 2)) {
            if ((*e)[0] >= (*e)[1])
              r_.error(x, path + ".window.elevation", "the window's elevation range must be [low, high] with low < high");
            else {
              ws.elevation_low_deg = (*e)[0];
              ws.elevation_high_deg = (*e)[1];
            }
          }
        }
        if (Yaml x = w["strength"])
          ws.strength = bounded(x, path + ".window.strength", "the window light's strength", 0, 10).value_or(ws.strength);
        if (Yaml x = w["spread"])
          ws.spread_deg = bounded(x, path + ".window.spread", "the window light's spread (deg)", 1, 180).value_or(ws.spread_deg);
        out.window = ws;
      }
    }
  }

  void parse_background(Yaml& node, BackgroundSpec& out) {
    const std::string path = "background";
    out.where = r_.at(node, path);
    Yaml image = node.IsMap() ? node["image"] : node;
    if (node.IsMap()) {
      if (!r_.check_map(node, path, {"image", "azimuth", "span"}, "`background`")) return;
      if (Yaml a = node["azimuth"])
        out.azimuth_deg = r_.real(a, path + ".azimuth", "the background's azimuth (deg)").value_or(out.azimuth_deg);
      if (Yaml sp = node["span"]) out.span_deg = bounded(sp, path + ".span", "the background's span (deg)", 10, 360).value_or(out.span_deg);
      if (!image) return;
    }
    const std::string ipath = node.IsMap() ? path + ".image" : path;
    auto name = r_.scalar(image, ipath, "the background image");
    if (!name) return;
    const auto names = background_names();
    if (std::find(names.begin(), names.end(), *name) != names.end()) {
      out.image = *name;
      return;
    }
    const bool looks_like_file = name->find('/') != std::string::npos || name->find('.') != std::string::npos;
    if (!looks_like_file) {
      std::string hint = did_you_mean(*name, names);
      r_.error(image, ipath, fmt::format("unknown background '{}'{}", *name, hint.empty() ? "" : "; " + hint),
               fmt::format("use one of: {}; or a photo file", fmt::join(names, ", ")));
      return;
    }
    out.image = *name;
    out.file = file(image, ipath, "the background image");
    if (out.file.empty()) return;
    if (!fs::exists(out.file))
      r_.error(image, ipath, fmt::format("the background image '{}' does not exist", out.file.string()));
    else if (!cv::haveImageReader(out.file.string()))
      r_.error(image, ipath, fmt::format("'{}' is not an image OpenCV can read", out.file.string()), "give a PNG or JPEG photo");
  }

  std::optional<std::string> texture(Yaml& node, const std::string& path) { return choice(node, path, "texture", texture_names()); }

  void parse_clutter(Yaml& node, ClutterSpec& out) {
    out.where = r_.at(node, "clutter");
    if (node.IsMap()) {
      if (!r_.check_map(node, "clutter", {"count", "objects"}, "`clutter`")) return;
      if (Yaml c = node["count"]) out.count = bounded_int(c, "clutter.count", "the number of random objects", 0, 100, 0);
      if (Yaml o = node["objects"]) parse_clutter_objects(o, "clutter.objects", out);
      return;
    }
    parse_clutter_objects(node, "clutter", out);
  }

  void parse_clutter_objects(Yaml& node, const std::string& path, ClutterSpec& out) {
    if (!node.IsSequence()) {
      r_.error(node, path, "clutter objects must be a list",
               "write `- {shape: box, position: {azimuth: 70, distance: 2}, size: [0.4, 0.3]}`");
      return;
    }
    for (std::size_t i = 0; i < node.size(); ++i) {
      Yaml o = node[i];
      const std::string opath = YamlReader::join(path, i);
      if (!r_.check_map(o, opath, {"shape", "position", "size", "texture"}, "a clutter object")) continue;
      ClutterObject c;
      c.where = r_.at(o, opath);
      if (Yaml s = o["shape"]) {
        if (auto v = choice(s, opath + ".shape", "clutter shape", {"box", "round"}))
          c.shape = *v == "round" ? ClutterShape::kRound : ClutterShape::kBox;
      }
      Yaml pos = o["position"];
      if (!pos) {
        r_.error(o, opath, "a clutter object needs `position` (its bottom centre)",
                 "e.g. `position: {azimuth: 70, distance: 2, height: -1.2}`");
        continue;
      }
      auto p = placement(pos, opath + ".position", "the clutter object");
      if (!p) continue;
      c.position = *p;
      if (Yaml sz = o["size"]) {
        if (auto v = r_.reals(sz, opath + ".size", "the size [width, height] (m)", 2)) {
          if ((*v)[0] <= 0 || (*v)[1] <= 0 || (*v)[0] > 5 || (*v)[1] > 5)
            r_.error(sz, opath + ".size", "a clutter object's width and height must be within 0-5 m");
          else {
            c.width = (*v)[0];
            c.height = (*v)[1];
          }
        }
      }
      if (Yaml t = o["texture"]) c.texture = texture(t, opath + ".texture").value_or(c.texture);
      out.objects.push_back(c);
    }
  }

  void parse_occluders(Yaml& node, Scene& scene) {
    if (!node.IsSequence()) {
      r_.error(node, "occluders", "`occluders` must be a list", "write `- {person: alice, fraction: 0.45, side: left}`");
      return;
    }
    for (std::size_t i = 0; i < node.size(); ++i) {
      Yaml o = node[i];
      const std::string path = YamlReader::join("occluders", i);
      if (!r_.check_map(o, path, {"person", "fraction", "side", "texture"}, "an occluder")) continue;
      OccluderSpec spec;
      spec.where = r_.at(o, path);
      Yaml who = o["person"];
      if (!who) {
        r_.error(o, path, "an occluder needs `person`: whose face it covers");
        continue;
      }
      auto name = r_.scalar(who, path + ".person", "the person's name");
      if (!name) continue;
      std::vector<std::string> names;
      for (const auto& p : scene.people) names.push_back(p.name);
      if (std::find(names.begin(), names.end(), *name) == names.end()) {
        std::string hint = did_you_mean(*name, names);
        r_.error(who, path + ".person", fmt::format("no person is named '{}'{}", *name, hint.empty() ? "" : "; " + hint),
                 names.empty() ? std::string("add the person under `people`") : fmt::format("people: {}", fmt::join(names, ", ")));
        continue;
      }
      spec.person = *name;
      if (Yaml f = o["fraction"]) {
        auto v = bounded(f, path + ".fraction", "the fraction of the face covered", 0.05, 0.95);
        if (!v) continue;
        spec.fraction = *v;
      }
      if (Yaml s = o["side"]) {
        auto v = choice(s, path + ".side", "occluder side", {"left", "right", "top", "bottom"});
        if (!v) continue;
        spec.side = *v == "left"    ? OccluderSide::kLeft
                    : *v == "right" ? OccluderSide::kRight
                    : *v == "top"   ? OccluderSide::kTop
                                    : OccluderSide::kBottom;
      }
      if (Yaml t = o["texture"]) spec.texture = texture(t, path + ".texture").value_or(spec.texture);
      scene.visuals.occluders.push_back(spec);
    }
  }

  void parse_appearance(Yaml& node, const std::string& path, Appearance& out) {
    if (!r_.check_map(node, path, {"face", "skin_tone", "clothing", "height"}, "`appearance`")) return;
    if (Yaml f = node["face"]) {
      const auto ids = face_ids();
      if (auto v = r_.scalar(f, path + ".face", "the face")) {
        if (std::find(ids.begin(), ids.end(), *v) == ids.end()) {
          std::string hint = did_you_mean(*v, ids);
          r_.error(f, path + ".face", fmt::format("unknown face '{}'{}", *v, hint.empty() ? "" : "; " + hint),
                   fmt::format("use one of: {}", fmt::join(ids, ", ")));
        } else {
          out.face = *v;
        }
      }
    }
    if (Yaml t = node["skin_tone"]) out.skin_tone = bounded_int(t, path + ".skin_tone", "the skin tone (0 light - 4 dark)", 0, 4, -1);
    if (Yaml c = node["clothing"]) {
      if (auto v = r_.reals(c, path + ".clothing", "the clothing colour [r, g, b] (0-255)", 3)) {
        if (std::any_of(v->begin(), v->end(), [](double x) { return x < 0 || x > 255; }))
          r_.error(c, path + ".clothing", "a clothing colour is [r, g, b] with each within 0-255");
        else
          out.clothing = std::array<int, 3>{static_cast<int>((*v)[0]), static_cast<int>((*v)[1]), static_cast<int>((*v)[2])};
      }
    }
    if (Yaml h = node["height"]) out.height_m = bounded(h, path + ".height", "the body height (m)", 0.5, 2.5).value_or(0.0);
  }

  // --- The ceiling camera and what it sees (ceiling.hpp, docs/scenes.md "Ceiling scenes") ---

  std::optional<std::array<double, 2>> floor_point(Yaml& node, const std::string& path, const std::string& what) {
    auto v = r_.reals(node, path, what + " [x, y] (m)", 2);
    if (!v) return std::nullopt;
    if (room_ok_ && ((*v)[0] < 0 || (*v)[1] < 0 || (*v)[0] > room_size_.x || (*v)[1] > room_size_.y)) {
      r_.error(node, path,
               fmt::format("{} at ({:.3f}, {:.3f}) m is outside the room's floor of {} × {} m", what, (*v)[0], (*v)[1], room_size_.x,
                           room_size_.y),
               "floor coordinates run from a corner at the origin to `room.size`");
      return std::nullopt;
    }
    return std::array<double, 2>{(*v)[0], (*v)[1]};
  }

  std::optional<std::array<int, 3>> colour(Yaml& node, const std::string& path, const std::string& what) {
    auto v = r_.reals(node, path, what + " [r, g, b] (0-255)", 3);
    if (!v) return std::nullopt;
    if (std::any_of(v->begin(), v->end(), [](double x) { return x < 0 || x > 255; })) {
      r_.error(node, path, fmt::format("{} is [r, g, b] with each within 0-255", what));
      return std::nullopt;
    }
    return std::array<int, 3>{static_cast<int>((*v)[0]), static_cast<int>((*v)[1]), static_cast<int>((*v)[2])};
  }

  void parse_ceiling(Yaml& top, Scene& scene) {
    Yaml cam = top["ceiling_camera"];
    if (!cam) {
      for (const char* key : {"floor", "furniture", "robot", "light_switches"})
        if (Yaml x = top[key])
          r_.error(x, key, fmt::format("`{}` is what the ceiling camera sees, but the scene has no `ceiling_camera`", key),
                   "add `ceiling_camera: {image_size: [640, 480], fps: 15, height: 2.9}`");
      return;
    }
    CeilingScene c;
    parse_ceiling_camera(cam, c.camera);
    c.floor.where = r_.at(top, "");
    if (Yaml f = top["floor"]) parse_floor(f, c.floor);
    if (Yaml f = top["furniture"]) parse_furniture(f, c);
    if (Yaml r = top["robot"]) parse_robot(r, c);
    if (Yaml l = top["light_switches"]) parse_light_switches(l, c);
    // Everyone must stay below the lens (with room for the head's top to be seen).
    for (std::size_t i = 0; i < scene.people.size(); ++i) {
      const Person& p = scene.people[i];
      const double height = i < scene.visuals.appearance.size() && scene.visuals.appearance[i].height_m > 0
                                ? scene.visuals.appearance[i].height_m
                            : p.trajectory.empty() ? 0.0
                                                   : p.trajectory.front().position.z + 0.2;
      if (height > c.camera.height - 0.3)
        diag_.error(
            p.where,
            fmt::format("'{}' is {:.2f} m tall, too tall for the ceiling camera {} m above the floor", p.name, height, c.camera.height),
            "people must stay at least 0.3 m below the lens: mount the camera higher or make the person shorter");
    }
    scene.ceiling = std::move(c);
  }

  void parse_ceiling_camera(Yaml& node, CeilingCameraSpec& c) {
    const std::string path = "ceiling_camera";
    c.where = r_.at(node, path);
    if (!r_.check_map(node, path, {"image_size", "fps", "height", "position", "horizontal_fov", "intrinsics", "fisheye"},
                      "`ceiling_camera`"))
      return;
    if (Yaml s = node["image_size"]) {
      if (auto size = r_.reals(s, path + ".image_size", "the image size [width, height]", 2)) {
        if ((*size)[0] < 16 || (*size)[1] < 16 || (*size)[0] > 4096 || (*size)[1] > 4096 || (*size)[0] != std::floor((*size)[0]) ||
            (*size)[1] != std::floor((*size)[1]))
          r_.error(s, path + ".image_size", "the image size must be whole pixels within 16-4096", "e.g. [640, 480]");
        else {
          c.width = static_cast<int>((*size)[0]);
          c.height_px = static_cast<int>((*size)[1]);
        }
      }
    }
    if (Yaml f = node["fps"]) c.fps = bounded(f, path + ".fps", "the frame rate (Hz)", 1, 120).value_or(c.fps);
    if (room_ok_) c.height = std::min(c.height, room_size_.z);
    if (Yaml h = node["height"]) {
      if (auto v = bounded(h, path + ".height", "the lens's height above the floor (m)", 1.0, 10.0)) {
        if (room_ok_ && *v > room_size_.z)
          r_.error(h, path + ".height", fmt::format("the ceiling camera at {} m is above the room's ceiling ({} m)", *v, room_size_.z),
                   "mount it at most at `room.size`'s height");
        else
          c.height = *v;
      }
    }
    if (Yaml p = node["position"]) c.position = floor_point(p, path + ".position", "the floor point below the lens");
    Yaml fov = node["horizontal_fov"], k = node["intrinsics"];
    if (fov && k) {
      r_.error(k, path + ".intrinsics", "give either `horizontal_fov` or `intrinsics`, not both");
    } else if (fov) {
      c.horizontal_fov_deg =
          bounded(fov, path + ".horizontal_fov", "the horizontal field of view (deg)", 5, 170).value_or(c.horizontal_fov_deg);
    } else if (k && r_.check_map(k, path + ".intrinsics", {"fx", "fy", "cx", "cy"}, "`intrinsics`")) {
      std::array<double, 4> x{};
      bool ok = true;
      const char* keys[] = {"fx", "fy", "cx", "cy"};
      for (int i = 0; i < 4; ++i) {
        Yaml e = k[keys[i]];
        const std::string kpath = fmt::format("{}.intrinsics.{}", path, keys[i]);
        if (!e) {
          r_.error(k, path + ".intrinsics", fmt::format("`intrinsics` needs `{}`", keys[i]), "give fx, fy, cx, cy in pixels");
          ok = false;
          continue;
        }
        auto val = i < 2 ? positive(e, kpath, fmt::format("{} (px)", keys[i])) : r_.real(e, kpath, fmt::format("{} (px)", keys[i]));
        ok = ok && val.has_value();
        x[static_cast<std::size_t>(i)] = val.value_or(0);
      }
      if (ok) c.intrinsics = x;
    }
    if (Yaml f = node["fisheye"]) {
      if (auto v = r_.reals(f, path + ".fisheye", "the fisheye coefficients [k1, k2, k3, k4]", 4)) {
        if (std::any_of(v->begin(), v->end(), [](double x) { return std::fabs(x) > 1.0; }))
          r_.error(f, path + ".fisheye", "fisheye coefficients must be within -1-1", "e.g. [-0.05, 0.002, 0, 0] (OpenCV's fisheye model)");
        else
          c.fisheye = std::array<double, 4>{(*v)[0], (*v)[1], (*v)[2], (*v)[3]};
      }
    }
  }

  // A shipped texture or background photo (image_library.hpp) for the floor.
  void parse_floor(Yaml& node, FloorSpec& out) {
    out.where = r_.at(node, "floor");
    if (!r_.check_map(node, "floor", {"texture", "tile"}, "`floor`")) return;
    if (Yaml t = node["texture"]) {
      std::vector<std::string> names = texture_names();
      for (const auto& b : background_names())
        if (std::find(names.begin(), names.end(), b) == names.end()) names.push_back(b);
      out.texture = choice(t, "floor.texture", "floor texture", names).value_or(out.texture);
    }
    if (Yaml t = node["tile"]) out.tile = bounded(t, "floor.tile", "the floor tile's width (m)", 0.05, 20).value_or(out.tile);
  }

  void parse_furniture(Yaml& node, CeilingScene& c) {
    if (!node.IsSequence()) {
      r_.error(node, "furniture", "`furniture` must be a list",
               "write `- {name: table, position: [2, 3], size: [1.2, 0.8], height: 0.75}`");
      return;
    }
    for (std::size_t i = 0; i < node.size(); ++i) {
      Yaml f = node[i];
      const std::string path = YamlReader::join("furniture", i);
      if (!r_.check_map(f, path, {"name", "shape", "position", "yaw", "size", "height", "colour", "moves"}, "a piece of furniture"))
        continue;
      FurnitureSpec spec;
      spec.where = r_.at(f, path);
      spec.name = fmt::format("furniture{}", i);
      if (Yaml n = f["name"]) spec.name = r_.scalar(n, path + ".name", "`name`").value_or(spec.name);
      if (Yaml s = f["shape"])
        if (auto v = choice(s, path + ".shape", "furniture shape", {"box", "round"}))
          spec.shape = *v == "round" ? FurnitureShape::kRound : FurnitureShape::kBox;
      Yaml pos = f["position"];
      if (!pos) {
        r_.error(f, path, fmt::format("furniture '{}' needs `position`: the floor point of its centre", spec.name),
                 "e.g. `position: [2, 3]`");
        continue;
      }
      FurniturePlacement first;
      first.where = r_.at(pos, path + ".position");
      if (auto p = floor_point(pos, path + ".position", "the furniture")) {
        first.x = (*p)[0];
        first.y = (*p)[1];
      } else {
        continue;
      }
      if (Yaml y = f["yaw"]) first.yaw_deg = r_.real(y, path + ".yaw", "the yaw (deg)").value_or(0.0);
      spec.placements.push_back(first);
      if (Yaml sz = f["size"]) {
        if (auto v = r_.reals(sz, path + ".size", "the size [length, width] (m)", 2)) {
          if ((*v)[0] <= 0 || (*v)[1] <= 0 || (*v)[0] > 10 || (*v)[1] > 10)
            r_.error(sz, path + ".size", "a piece of furniture's length and width must be within 0-10 m");
          else {
            spec.length = (*v)[0];
            spec.width = (*v)[1];
          }
        }
      }
      if (Yaml h = f["height"]) {
        spec.height = bounded(h, path + ".height", "the furniture's height (m)", 0.01, 2.5).value_or(spec.height);
        if (spec.height > c.camera.height - 0.3)
          r_.error(h, path + ".height",
                   fmt::format("furniture {} m tall reaches too close to the ceiling camera at {} m", spec.height, c.camera.height));
      }
      if (Yaml col = f["colour"]) spec.colour = colour(col, path + ".colour", "the furniture's colour").value_or(spec.colour);
      if (Yaml moves = f["moves"]) {
        if (!moves.IsSequence()) {
          r_.error(moves, path + ".moves", "`moves` must be a list", "write `- {t: 20, position: [4, 1], yaw: 90}`");
        } else {
          for (std::size_t k = 0; k < moves.size(); ++k) {
            Yaml m = moves[k];
            const std::string mpath = YamlReader::join(path + ".moves", k);
            if (!r_.check_map(m, mpath, {"t", "position", "yaw"}, "a move")) continue;
            Yaml t = m["t"];
            if (!t) {
              r_.error(m, mpath, "a move needs `t` (s): when the furniture stands at its new place");
              continue;
            }
            FurniturePlacement next = spec.placements.back();
            next.where = r_.at(m, mpath);
            auto tv = at_least(t, mpath + ".t", "the move's time (s)", 0.0);
            if (!tv) continue;
            if (!(*tv > spec.placements.back().t)) {
              r_.error(t, mpath + ".t",
                       fmt::format("moves must be in time order after 0 s, but {} s follows {} s", *tv, spec.placements.back().t));
              continue;
            }
            next.t = *tv;
            if (Yaml p = m["position"]) {
              auto xy = floor_point(p, mpath + ".position", "the furniture");
              if (!xy) continue;
              next.x = (*xy)[0];
              next.y = (*xy)[1];
            }
            if (Yaml y = m["yaw"]) next.yaw_deg = r_.real(y, mpath + ".yaw", "the yaw (deg)").value_or(next.yaw_deg);
            spec.placements.push_back(next);
          }
        }
      }
      c.furniture.push_back(std::move(spec));
    }
  }

  void parse_robot(Yaml& node, CeilingScene& c) {
    const std::string path = "robot";
    RobotSpec r;
    r.where = r_.at(node, path);
    if (!r_.check_map(node, path, {"start", "radius", "height", "commands"}, "`robot`")) return;
    Yaml start = node["start"];
    if (!start) {
      r_.error(node, path, "the robot needs a `start`",
               "add `start: {x: 1, y: 1, heading: 0}` (m, deg) or `start: {u: 100, v: 380, heading: 0}` (px)");
      return;
    }
    if (!r_.check_map(start, path + ".start", {"x", "y", "u", "v", "heading"}, "the robot's start")) return;
    const bool floor = start["x"] || start["y"], pixel = start["u"] || start["v"];
    if (floor == pixel) {
      r_.error(start, path + ".start", "the robot's start needs either `x` and `y` (floor, m) or `u` and `v` (image, px)");
      return;
    }
    const char* a = floor ? "x" : "u";
    const char* b = floor ? "y" : "v";
    Yaml na = start[a], nb = start[b];
    if (!na || !nb) {
      r_.error(start, path + ".start", fmt::format("the robot's start needs both `{}` and `{}`", a, b));
      return;
    }
    auto va = r_.real(na, fmt::format("{}.start.{}", path, a), fmt::format("`{}`", a));
    auto vb = r_.real(nb, fmt::format("{}.start.{}", path, b), fmt::format("`{}`", b));
    if (!va || !vb) return;
    if (floor) {
      if (room_ok_ && (*va < 0 || *vb < 0 || *va > room_size_.x || *vb > room_size_.y)) {
        r_.error(
            start, path + ".start",
            fmt::format("the robot's start ({}, {}) m is outside the room's floor of {} × {} m", *va, *vb, room_size_.x, room_size_.y));
        return;
      }
      r.start_floor = std::array<double, 2>{*va, *vb};
    } else {
      if (*va < 0 || *vb < 0 || *va > c.camera.width - 1 || *vb > c.camera.height_px - 1) {
        r_.error(
            start, path + ".start",
            fmt::format("the robot's start pixel ({}, {}) is outside the {} × {} image", *va, *vb, c.camera.width, c.camera.height_px));
        return;
      }
      r.start_pixel = std::array<double, 2>{*va, *vb};
    }
    if (Yaml h = start["heading"]) r.heading_deg = r_.real(h, path + ".start.heading", "the heading (deg)").value_or(0.0);
    if (Yaml x = node["radius"]) r.radius = bounded(x, path + ".radius", "the robot's radius (m)", 0.05, 1.0).value_or(r.radius);
    if (Yaml x = node["height"]) {
      r.height = bounded(x, path + ".height", "the robot's height (m)", 0.05, 2.0).value_or(r.height);
      if (r.height > c.camera.height - 0.3)
        r_.error(x, path + ".height",
                 fmt::format("a robot {} m tall reaches too close to the ceiling camera at {} m", r.height, c.camera.height));
    }
    if (Yaml cmds = node["commands"]) {
      if (!cmds.IsSequence()) {
        r_.error(cmds, path + ".commands", "`commands` must be a list", "write `- {t: 0, speed: 0.2, turn_rate: 0}` (m/s, rad/s)");
      } else {
        for (std::size_t i = 0; i < cmds.size(); ++i) {
          Yaml cmd = cmds[i];
          const std::string cpath = YamlReader::join(path + ".commands", i);
          if (!r_.check_map(cmd, cpath, {"t", "speed", "turn_rate"}, "a velocity command")) continue;
          Yaml t = cmd["t"];
          if (!t) {
            r_.error(cmd, cpath, "a velocity command needs `t` (s): when it takes effect");
            continue;
          }
          RobotCommand rc;
          rc.where = r_.at(cmd, cpath);
          auto tv = at_least(t, cpath + ".t", "the command's time (s)", 0.0);
          if (!tv) continue;
          if (!r.commands.empty() && !(*tv > r.commands.back().t)) {
            r_.error(t, cpath + ".t", fmt::format("command times must increase, but {} s follows {} s", *tv, r.commands.back().t));
            continue;
          }
          rc.t = *tv;
          if (Yaml s = cmd["speed"]) rc.speed = bounded(s, cpath + ".speed", "the forward speed (m/s)", -2, 2).value_or(0.0);
          if (Yaml w = cmd["turn_rate"])
            rc.turn_rate = bounded(w, cpath + ".turn_rate", "the turn rate (rad/s, positive turns left)", -6.3, 6.3).value_or(0.0);
          r.commands.push_back(rc);
        }
      }
    }
    c.robot = r;
  }

  void parse_light_switches(Yaml& node, CeilingScene& c) {
    if (!node.IsSequence()) {
      r_.error(node, "light_switches", "`light_switches` must be a list", "write `- {t: 20, lighting: night}`");
      return;
    }
    for (std::size_t i = 0; i < node.size(); ++i) {
      Yaml s = node[i];
      const std::string path = YamlReader::join("light_switches", i);
      if (!r_.check_map(s, path, {"t", "lighting"}, "a light switch")) continue;
      Yaml t = s["t"], l = s["lighting"];
      if (!t || !l) {
        r_.error(s, path, "a light switch needs `t` (s) and `lighting` (as the scene's `lighting`)", "e.g. `- {t: 20, lighting: night}`");
        continue;
      }
      LightSwitch ls;
      ls.where = r_.at(s, path);
      auto tv = positive(t, path + ".t", "the switch's time (s)");
      if (!tv) continue;
      if (!c.light_switches.empty() && !(*tv > c.light_switches.back().t)) {
        r_.error(t, path + ".t",
                 fmt::format("light switches must be in time order, but {} s follows {} s", *tv, c.light_switches.back().t));
        continue;
      }
      ls.t = *tv;
      ls.lighting = lighting_preset("day");
      parse_lighting(l, ls.lighting, path + ".lighting");
      c.light_switches.push_back(ls);
    }
  }

  static constexpr double kMinDistance = 0.1;

  YamlReader r_;
  Diagnostics& diag_;
  fs::path base_;
  bool room_ok_ = false, head_ok_ = false;
  bool ceiling_ = false;  // the scene has a `ceiling_camera`
  bool has_head_ = true;  // the scene has a `head` (sound)
  double speed_of_sound_ = acoustics::kSpeedOfSound;
  Vec3 room_size_;
  HeadPose head_;
};

}  // namespace

Scene read_scene(const fs::path& path, Diagnostics& diag) {
  Scene scene;
  scene.path = path;
  std::ifstream in(path, std::ios::binary);
  if (in) {
    std::stringstream ss;
    ss << in.rdbuf();
    scene.text = ss.str();
  }
  return SceneParser(path, diag).parse(std::move(scene));
}

Scene read_scene(const fs::path& path) {
  Diagnostics diag;
  Scene scene = read_scene(path, diag);
  if (!diag.empty()) throw InvalidScene(std::move(diag));
  return scene;
}

}  // namespace percept::scene
