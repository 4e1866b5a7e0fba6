#include "scene/ksera_dataset.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <optional>

#include "scene/dataset_runner.hpp"
#include "scene/image_library.hpp"
#include "scene/json_writer.hpp"
#include "scene/random.hpp"
#include "scene/robot_motion.hpp"

namespace percept::scene {

namespace fs = std::filesystem;

namespace {

struct Split {
  const char* name;
  std::vector<std::string> floors;
  // Target clothing; the distracter wears the next colour, close in hue (the hard case of issue 6).
  std::vector<std::array<int, 3>> clothing;
};

const std::vector<Split>& splits() {
  static const std::vector<Split> kSplits = {
      {"train", {"board", "leaves", "blox"}, {{40, 70, 150}, {170, 30, 40}, {30, 120, 60}}},
      {"val", {"aloe", "stuff"}, {{200, 170, 60}, {110, 60, 140}}},
      {"test", {"rubberwhale", "building", "fruits"}, {{60, 150, 170}, {200, 120, 80}, {90, 90, 95}}},
  };
  return kSplits;
}

std::string num(double v) { return fmt::format("{}", std::round(v * 1000) / 1000); }

// A colour of the same hue family: each channel moved by up to 20 levels.
std::array<int, 3> close_in_hue(const std::array<int, 3>& c, Rng& rng) {
  std::array<int, 3> out{};
  for (std::size_t i = 0; i < 3; ++i) out[i] = std::clamp(c[i] + static_cast<int>(rng.uniform(5, 20)), 0, 255);
  return out;
}

// What num() writes: every number of a generated scene has 1 ms or 1 mm resolution, so the plans
// below are made with rounded numbers, and the scene file says exactly what was planned.
double milli(double v) { return std::round(v * 1000) / 1000; }
double milli_up(double v) { return std::ceil(v * 1000 - 1e-6) / 1000; }
double milli_down(double v) { return std::floor(v * 1000 + 1e-6) / 1000; }

struct Spot {
  double x = 0, y = 0;
};

// A walk between random points at least 0.8 m from the walls, at 0.4-0.7 m/s, with pauses, over
// [t0, t1]; its waypoints go to `out`, their times strictly increasing. Without `to`, the leg under
// way at t1 stops where the walker has got to then. With `to`, the walk heads there to arrive at t1
// (the caller writes that waypoint): a leg or a pause is taken only if the walker can still get
// there in time at 0.55 m/s, and then it waits and walks over. Between two waypoints a walker is
// never faster than 0.7 m/s, rounding included: a leg's time is rounded up, a cut leg's way short.
void walk(Rng& rng, double lx, double ly, double t0, double t1, const std::string& indent, std::string& out,
          std::optional<Spot> to = std::nullopt) {
  t0 = milli(t0), t1 = milli(t1);
  if (to) to = Spot{milli(to->x), milli(to->y)};
  double x = milli(rng.uniform(0.8, lx - 0.8)), y = milli(rng.uniform(0.8, ly - 0.8)), t = t0;
  const auto distance_to = [](const Spot& s, double px, double py) { return std::hypot(s.x - px, s.y - py); };
  if (to && distance_to(*to, x, y) > 0.69 * (t1 - t0)) {  // too far to start from: start nearer
    const double f = std::max(0.0, 0.69 * (t1 - t0) - 0.002) / distance_to(*to, x, y);
    x = milli(to->x + f * (x - to->x)), y = milli(to->y + f * (y - to->y));
  }
  const auto waypoint = [&] { out += fmt::format("{}- {{t: {}, position: [{}, {}]}}\n", indent, num(t), num(x), num(y)); };
  waypoint();
  while (t < t1) {
    const double nx = milli(rng.uniform(0.8, lx - 0.8)), ny = milli(rng.uniform(0.8, ly - 0.8));
    const double d = std::hypot(nx - x, ny - y), speed = rng.uniform(0.4, 0.7);
    const double leg = std::max(0.5, d / speed);
    if (to && t + leg + distance_to(*to, nx, ny) / 0.55 > t1) break;
    if (t + leg <= t1) {
      x = nx, y = ny, t = milli_up(t + leg);
    } else {  // cut at t1, 2 mm short so that rounding the position cannot make it faster
      const double way = std::max(0.0, std::min(d, speed * (t1 - t)) - 0.002);
      if (way > 0 && d > 0) x = milli(x + way / d * (nx - x)), y = milli(y + way / d * (ny - y));
      t = t1;
    }
    waypoint();
    if (t < t1 && rng.uniform() < 0.3) {
      const double pause = rng.uniform(1.0, 3.0);
      if (to && t + pause + distance_to(*to, x, y) / 0.55 > t1) continue;
      t = std::min(t1, milli(t + pause));
      waypoint();
    }
  }
  if (!to) return;
  const double leave = milli_down(t1 - distance_to(*to, x, y) / 0.55);
  if (leave > t) {  // wait, then walk over at 0.55 m/s (faster, never beyond 0.69, only from the start)
    t = leave;
    waypoint();
  }
}

// The robot's velocity schedule: from a corner, six random commands; one that would take it within
// `margin` of a wall is a turn on the spot instead (speed 0), as a robot stops before an obstacle.
// The trial drives the commands as the scene file rounds them, switched at the times it writes.
std::string robot_schedule(Rng& rng, double lx, double ly, double duration, double margin) {
  const double heading_deg = milli(rng.uniform(20, 70));
  std::string out = fmt::format("robot:\n  start: {{x: 0.7, y: 0.7, heading: {}}}\n  commands:\n", num(heading_deg));
  RobotMotion motion({0.0, 0.7, 0.7, heading_deg * std::numbers::pi / 180.0});
  for (int k = 0; k < 6; ++k) {
    const double c = milli(k * duration / 6), next = k == 5 ? duration : milli((k + 1) * duration / 6);
    double speed = milli(rng.uniform(0.0, 0.12));
    const double turn = milli(rng.uniform(-0.15, 0.15));
    RobotMotion trial = motion;
    for (double t = c; t < next && speed > 0; t += 0.05) {
      trial.advance(std::min(next, t + 0.05), speed, turn);
      const RobotState& s = trial.state();
      if (s.x < margin || s.y < margin || s.x > lx - margin || s.y > ly - margin) speed = 0;
    }
    motion.advance(next, speed, turn);
    out += fmt::format("    - {{t: {}, speed: {}, turn_rate: {}}}\n", num(c), num(speed), num(turn));
  }
  return out;
}

}  // namespace

const std::vector<std::string>& ksera_scenarios() {
  static const std::vector<std::string> kScenarios = {"person_moving",      "moving_and_sitting", "environment_changed",
                                                      "light_change_night", "light_change_day",   "distracter"};
  return kScenarios;
}

KseraDatasetSummary make_ksera_dataset(const KseraDatasetOptions& options) {
  for (const auto& s : splits())
    for (const auto& f : s.floors) {
      const auto t = texture_names();
      if (std::find(t.begin(), t.end(), f) != t.end())
        (void)load_texture(f);
      else
        (void)load_background(f);
    }
  struct Planned {
    std::string split, name, scenario, floor;
    fs::path dir;
    std::string text;
    double duration = 0;
  };
  std::vector<Planned> plan;
  const int repeats = options.quick ? 1 : 3;
  const double duration = options.quick ? 4.0 : 60.0;
  for (const auto& split : splits()) {
    const std::string sname = split.name;
    std::size_t index = 0;
    for (const auto& scenario : ksera_scenarios())
      for (int rep = 0; rep < repeats; ++rep, ++index) {
        Rng rng(derive_seed(options.seed, fmt::format("dataset/ksera/{}/{}", sname, index)));
        Planned p;
        p.split = sname;
        p.scenario = scenario;
        p.name = fmt::format("{:03d}_{}", index, scenario);
        p.dir = options.out / sname / p.name;
        p.duration = duration;
        p.floor = split.floors[rng.below(split.floors.size())];
        const double lx = rng.uniform(5.0, 7.0), ly = rng.uniform(4.0, 5.5), lz = rng.uniform(2.7, 3.1);
        const double lens = lz - 0.05;
        const auto clothing = split.clothing[rng.below(split.clothing.size())];
        const double height = rng.uniform(1.55, 1.85);
        // Fisheye focal length so that the floor fills the image's height.
        const double fx = (options.quick ? 120.0 : 240.0) / std::atan(std::hypot(lx, ly) / 2 / lens) * 0.8;
        std::string t;
        t += fmt::format("# Generated by `percept simulate --dataset ksera --seed {}{}`: split {}, recording {}, scenario {}.\n",
                         options.seed, options.quick ? " --quick" : "", sname, index, scenario);
        t += "# `percept simulate scene.yaml --out DIR` remakes the recording.\n";
        t += fmt::format("scene: {}/{}\nseed: {}\nduration: {}\n", sname, p.name, rng.below(1ULL << 31), num(duration));
        t += fmt::format("room: {{size: [{}, {}, {}]}}\n", num(lx), num(ly), num(lz));
        t += fmt::format(
            "ceiling_camera: {{image_size: [{}], fps: 15, height: {}, intrinsics: {{fx: {}, fy: {}, cx: {}, cy: {}}}, fisheye: [0, 0, 0, "
            "0]}}\n",
            options.quick ? "320, 240" : "640, 480", num(lens), num(fx), num(fx), options.quick ? "159.5" : "319.5",
            options.quick ? "119.5" : "239.5");
        t += fmt::format("floor: {{texture: {}, tile: {}}}\n", p.floor, num(rng.uniform(0.8, 1.6)));
        const bool night = scenario == "light_change_night";
        t += fmt::format("lighting: {}\n", night ? "night" : "day");
        if (night)
          t += fmt::format(
              "light_switches:\n  - {{t: {}, lighting: {{preset: night, illumination: 0.06, noise: 6}}}}\n  - {{t: {}, lighting: night}}\n",
              num(duration / 3), num(2 * duration / 3));
        if (scenario == "light_change_day")
          t +=
              fmt::format("light_switches:\n  - {{t: {}, lighting: {{preset: custom, illumination: 0.6}}}}\n  - {{t: {}, lighting: day}}\n",
                          num(duration * 0.4), num(duration * 0.75));
        // Furniture along the walls; the environment scenario moves two pieces twice.
        const double chair_x = lx - 0.7, chair_y = ly - 0.7;
        t += "furniture:\n";
        t += fmt::format("  - {{name: table, position: [{}, {}], size: [1.2, 0.8], height: 0.74, colour: [150, 105, 65]{}}}\n", num(1.3),
                         num(ly - 1.2),
                         scenario == "environment_changed"
                             ? fmt::format(", moves: [{{t: {}, position: [{}, {}], yaw: 30}}, {{t: {}, position: [{}, {}], yaw: 90}}]",
                                           num(duration / 3), num(lx / 2), num(ly - 0.9), num(2 * duration / 3), num(1.0), num(ly / 2))
                             : "");
        t += fmt::format("  - {{name: sofa, position: [{}, 0.6], size: [1.9, 0.8], height: 0.45, colour: [70, 90, 120]}}\n", num(lx - 1.5));
        t += fmt::format("  - {{name: armchair, position: [{}, {}], size: [0.8, 0.8], height: 0.45, colour: [120, 60, 50]{}}}\n",
                         num(chair_x), num(chair_y),
                         scenario == "environment_changed"
                             ? fmt::format(", moves: [{{t: {}, position: [{}, {}], yaw: 70}}, {{t: {}, position: [{}, 0.7]}}]",
                                           num(duration / 3), num(lx - 0.6), num(ly / 2), num(2 * duration / 3), num(lx / 2))
                             : "");
        t += "people:\n";
        t += fmt::format("  - name: target\n    target: true\n    appearance: {{clothing: [{}, {}, {}], height: {}}}\n    trajectory:\n",
                         clothing[0], clothing[1], clothing[2], num(height));
        if (scenario == "moving_and_sitting") {
          // Walk, reach the armchair at 30% of the recording, sit down, stand up at 70%, walk off.
          const double arrive = duration * 0.3, up = duration * 0.7, change = std::min(1.5, duration * 0.1);
          walk(rng, lx, ly, 0, arrive, "      ", t, Spot{chair_x - 0.1, chair_y - 0.1});
          t += fmt::format("      - {{t: {}, position: [{}, {}], facing: 225}}\n", num(arrive), num(chair_x - 0.1), num(chair_y - 0.1));
          t += fmt::format("      - {{t: {}, position: [{}, {}], facing: 225, posture: sitting}}\n", num(arrive + change),
                           num(chair_x - 0.1), num(chair_y - 0.1));
          t += fmt::format("      - {{t: {}, position: [{}, {}], facing: 225, posture: sitting}}\n", num(up), num(chair_x - 0.1),
                           num(chair_y - 0.1));
          t +=
              fmt::format("      - {{t: {}, position: [{}, {}], facing: 225}}\n", num(up + change), num(chair_x - 0.1), num(chair_y - 0.1));
          // Off toward the middle of the room at 0.55 m/s, as far as the recording lasts.
          const double sx = chair_x - 0.1, sy = chair_y - 0.1, off = std::hypot(lx / 2 - sx, ly / 2 - sy);
          const double f = std::min(1.0, 0.55 * (duration - up - change) / off);
          t += fmt::format("      - {{t: {}, position: [{}, {}]}}\n", num(duration), num(sx + f * (lx / 2 - sx)),
                           num(sy + f * (ly / 2 - sy)));
        } else {
          walk(rng, lx, ly, 0, duration, "      ", t);
        }
        if (scenario == "distracter") {
          const auto other = close_in_hue(clothing, rng);
          t += fmt::format("  - name: distracter\n    appearance: {{clothing: [{}, {}, {}], height: {}}}\n    trajectory:\n", other[0],
                           other[1], other[2], num(rng.uniform(1.55, 1.85)));
          walk(rng, lx, ly, 0, duration, "      ", t);
        }
        // The robot (radius 0.2 m) stays 0.4 m from the walls.
        t += robot_schedule(rng, lx, ly, duration, 0.4);
        t += fmt::format("conditions: {{split: {}, scenario: {}, floor: {}, lighting: {}}}\n", sname, scenario, p.floor,
                         night ? "night" : "day");
        p.text = std::move(t);
        plan.push_back(std::move(p));
      }
  }
  std::vector<PlannedRecording> recordings;
  for (const auto& p : plan) recordings.push_back({p.dir, p.text});
  simulate_planned(recordings, options.jobs, options.progress);

  KseraDatasetSummary summary;
  std::string index = "split,recording,scenario,floor,duration_s\n";
  for (const auto& p : plan) {
    index += fmt::format("{},{},{},{},{}\n", p.split, p.name, p.scenario, p.floor, num(p.duration));
    summary.seconds += p.duration;
  }
  summary.recordings = plan.size();
  std::ofstream(options.out / "index.csv", std::ios::binary | std::ios::trunc) << index;
  JsonWriter j;
  j.begin_object();
  j.value("dataset", "ksera");
  j.value("seed", options.seed);
  j.value("quick", options.quick);
  j.value("recordings", static_cast<int>(summary.recordings));
  j.value("seconds", summary.seconds);
  j.strings("scenarios", ksera_scenarios());
  j.begin_object("splits");
  for (const auto& s : splits()) j.strings(s.name, s.floors);
  j.end_object();
  j.end_object();
  std::ofstream(options.out / "dataset.json", std::ios::binary | std::ios::trunc) << j.str();
  return summary;
}

}  // namespace percept::scene
