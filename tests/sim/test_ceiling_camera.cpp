// The ceiling camera (plugins/sim/scene/ceiling_camera.hpp, KSERA seed 001): people and the robot
// land where a straight-down pinhole puts them, the robot's path under a constant command is the
// closed-form arc, gt.txt's boxes bound the pixels the objects change, a fish-eye calibration
// written to ceiling_camera.yaml maps robot_pose.csv back to the true floor point, the files are
// byte-identical for a seed, sim_ceiling_camera emits exactly the frames `percept simulate`
// compresses, a controller closing the loop through base_velocity moves the robot as integrated
// here, and bad scene input is reported at file:line:column. Expectations come from geometry
// computed here (fx = (W/2)/tan(fov/2), the principal point at the image centre), from pixel
// differences or from the equations of motion, never from the renderer's bookkeeping alone.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <set>

#include "percept/camera/camera_model.hpp"
#include "percept/messages/actuator_commands.hpp"
#include "percept/messages/pose.hpp"
#include "pipeline_runner.hpp"
#include "scene/ceiling_camera.hpp"
#include "scene/image_library.hpp"
#include "scene/recording.hpp"
#include "scene/robot_motion.hpp"
#include "scene/scene_parser.hpp"
#include "scene_test_support.hpp"

namespace percept::scene {
namespace {

namespace fs = std::filesystem;
using test_support::SceneTest;
using test_support::show;
using ::testing::HasSubstr;

constexpr double kPi = std::numbers::pi;

bool have_photos() { return fs::exists("/usr/share/doc/opencv-doc/examples/data/board.jpg"); }

#define REQUIRE_PHOTOS() \
  if (!have_photos()) GTEST_SKIP() << "opencv-doc's sample photos are absent"

// A 6 × 5 × 3.2 m room, a 640×480 camera with a 90° field of view 3 m above (3, 2.5): fx = 320,
// principal point (319.5, 239.5). Lighting without noise, blur or window, so a pixel is its albedo.
constexpr double kFx = 320.0, kCx = 319.5, kCy = 239.5, kLens = 3.0, kLensX = 3.0, kLensY = 2.5;
std::string ceiling_scene(const std::string& body, const std::string& camera_extra = "", double duration = 2.0) {
  return fmt::format(
      "scene: ceiling\nseed: 11\nduration: {}\nroom: {{size: [6, 5, 3.2]}}\n"
      "ceiling_camera: {{image_size: [640, 480], fps: 15, height: 3, horizontal_fov: 90{}}}\n"
      "floor: {{texture: board, tile: 1.5}}\nlighting: {{preset: custom, noise: 0, blur: 0}}\n{}",
      duration, camera_extra, body);
}

// The pinhole by hand: a floor point seen on the plane `h` m above the floor.
cv::Point2d pinhole(double x, double y, double h) {
  return {kCx + kFx * (x - kLensX) / (kLens - h), kCy - kFx * (y - kLensY) / (kLens - h)};
}

// The exact arc of a unicycle (x, y, heading) after `dt` at speed s, turn rate w.
struct Pose {
  double x, y, heading;
};
Pose arc(Pose p, double s, double w, double dt) {
  if (w == 0) return {p.x + s * std::cos(p.heading) * dt, p.y + s * std::sin(p.heading) * dt, p.heading};
  return {p.x + s / w * (std::sin(p.heading + w * dt) - std::sin(p.heading)),
          p.y - s / w * (std::cos(p.heading + w * dt) - std::cos(p.heading)), p.heading + w * dt};
}

// Bounding box of the pixels where two frames differ.
cv::Rect changed(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d, grey;
  cv::absdiff(a, b, d);
  cv::Mat ch[3];
  cv::split(d, ch);
  cv::max(ch[0], ch[1], grey);
  cv::max(grey, ch[2], grey);
  std::vector<cv::Point> points;
  cv::findNonZero(grey > 0, points);
  return points.empty() ? cv::Rect() : cv::boundingRect(points);
}

std::vector<std::vector<double>> read_numbers(const fs::path& p, bool header) {
  std::vector<std::vector<double>> rows;
  std::ifstream in(p);
  std::string line;
  if (header) std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

class CeilingCamera : public SceneTest {
 protected:
  Scene load(const std::string& text, const std::string& name = "scene.yaml") { return read_scene(write(name, text)); }
};

TEST_F(CeilingCamera, StandingPersonsHeadIsWhereThePinholeProjectsItsFloorPoint) {
  REQUIRE_PHOTOS();
  // Facing +y, the head seen from above is the hair, an ellipse 0.17 m across x and 0.21 m along y
  // around the point 0.02 m ahead of the floor point, kHeadBelowTop below the top; and the face, an
  // ellipse 0.11 m across and 0.07 m along 0.065 m further ahead, 0.05 m lower (it shows past the
  // hair's front edge where perspective shifts it).
  for (const auto& [x, y] : std::vector<std::pair<double, double>>{{4.0, 3.0}, {2.2, 1.8}, {3.0, 2.5}}) {
    SCOPED_TRACE(fmt::format("person at ({}, {})", x, y));
    const Scene s =
        load(ceiling_scene(fmt::format("people:\n  - {{name: p, position: [{}, {}], facing: 90, appearance: {{height: 1.7}}}}\n", x, y)));
    CeilingCameraRenderer r(s, 11);
    const CeilingFrame f = r.render(0);
    const auto& look = r.looks().at(0);
    cv::Mat head = cv::Mat::zeros(f.bgr.size(), CV_8U);
    for (const auto& rgb : {look.hair, look.skin}) {
      cv::Mat m;
      cv::inRange(f.bgr, cv::Scalar(rgb[2], rgb[1], rgb[0]), cv::Scalar(rgb[2], rgb[1], rgb[0]), m);
      head |= m;
    }
    std::vector<cv::Point> points;
    cv::findNonZero(head, points);
    ASSERT_FALSE(points.empty());
    const cv::Rect box = cv::boundingRect(points);
    const double h = 1.7 - kHeadBelowTop, hy = y + 0.02, fy = hy + 0.065;
    const double left = pinhole(x - 0.085, hy, h).x, right = pinhole(x + 0.085, hy, h).x;
    const double top = std::min(pinhole(x, hy + 0.105, h).y, pinhole(x, fy + 0.035, h - 0.05).y);
    const double bottom = std::max(pinhole(x, hy - 0.105, h).y, pinhole(x, fy - 0.035, h - 0.05).y);
    EXPECT_NEAR(box.x, left, 1.0);
    EXPECT_NEAR(box.x + box.width - 1, right, 1.0);
    EXPECT_NEAR(box.y, top, 1.0);
    EXPECT_NEAR(box.y + box.height - 1, bottom, 1.0);
    ASSERT_EQ(f.objects.size(), 1u);
    EXPECT_EQ(f.objects[0].id, kTargetId);
    EXPECT_DOUBLE_EQ(f.objects[0].x, x);
    EXPECT_DOUBLE_EQ(f.objects[0].y, y);
  }
}

TEST_F(CeilingCamera, RobotPoseFollowsTheClosedFormArcOfItsCommands) {
  REQUIRE_PHOTOS();
  // 2 s on an arc (0.3 m/s, 0.4 rad/s) from (2, 1.5) heading 30°, then 2 s straight at 0.2 m/s.
  const Scene s = load(ceiling_scene(R"(robot:
  start: {x: 2, y: 1.5, heading: 30}
  commands: [{t: 0, speed: 0.3, turn_rate: 0.4}, {t: 2, speed: 0.2, turn_rate: 0}]
)",
                                     "", 4.0));
  write_recording(s, simulate(s, 11), 11, dir_ / "rec");
  const auto poses = read_numbers(dir_ / "rec" / "robot_pose.csv", true);
  const auto commands = read_numbers(dir_ / "rec" / "robot_commands.csv", true);
  ASSERT_EQ(poses.size(), 60u) << "one row per frame of 4 s at 15 fps";
  ASSERT_EQ(commands.size(), 60u);
  const Pose start{2, 1.5, 30 * kPi / 180};
  for (std::size_t k = 0; k < poses.size(); ++k) {
    SCOPED_TRACE(fmt::format("frame {}", k));
    const double t = static_cast<double>(k) / 15.0;
    EXPECT_NEAR(poses[k][0], t, 1e-9);
    const Pose e = t <= 2 ? arc(start, 0.3, 0.4, t) : arc(arc(start, 0.3, 0.4, 2.0), 0.2, 0.0, t - 2);
    const cv::Point2d px = pinhole(e.x, e.y, 0.58);
    EXPECT_NEAR(poses[k][1], px.x, 2e-4);
    EXPECT_NEAR(poses[k][2], px.y, 2e-4);
    EXPECT_NEAR(poses[k][3], e.heading, 2e-6) << "a straight-down pinhole with square pixels keeps the floor's heading";
    EXPECT_EQ(commands[k][1], t < 2 ? 0.3 : 0.2);
    EXPECT_EQ(commands[k][2], t < 2 ? 0.4 : 0.0);
  }
  // The conventions.md update, u += s·cos ψ·dt, v −= s·sin ψ·dt (s in px/s), agrees to first order.
  const double s_px = 0.2 * kFx / (kLens - 0.58), dt = 1.0 / 15;
  EXPECT_NEAR(poses[45][1] - poses[44][1], s_px * std::cos(poses[44][3]) * dt, 1e-3);
  EXPECT_NEAR(poses[45][2] - poses[44][2], -s_px * std::sin(poses[44][3]) * dt, 1e-3);
}

TEST_F(CeilingCamera, GtBoxesBoundThePixelsEachObjectChanges) {
  REQUIRE_PHOTOS();
  // Each object alone against the empty room: the frame's changed pixels are that object's.
  const std::string empty = ceiling_scene("");
  const std::vector<std::pair<std::string, int>> cases = {
      {"people:\n  - {name: walker, target: true, trajectory: [{t: 0, position: [2.2, 1.8]}, {t: 2, position: [3.8, 3.0]}]}\n", kTargetId},
      {"people:\n  - {name: sitter, position: [4.0, 1.6], facing: 180, posture: sitting}\n", kTargetId},
      {"robot: {start: {u: 150, v: 380, heading: 45}, commands: [{t: 0, speed: 0.4, turn_rate: 0.6}]}\n", kRobotId},
  };
  CeilingCameraRenderer background(load(empty, "empty.yaml"), 11);
  std::vector<cv::Mat> empty_frames;
  for (int k = 0; k < 30; ++k) empty_frames.push_back(background.render(k).bgr);
  for (const auto& [body, id] : cases) {
    SCOPED_TRACE(body);
    const Scene s = load(ceiling_scene(body));
    write_recording(s, simulate(s, 11), 11, dir_ / "rec");
    const auto gt = read_numbers(dir_ / "rec" / "gt.txt", false);
    ASSERT_EQ(gt.size(), 30u) << "one row per frame: the object is in view throughout";
    CeilingCameraRenderer r(s, 11);
    for (int k = 0; k < 30; ++k) {
      const cv::Rect blob = changed(r.render(k).bgr, empty_frames[static_cast<std::size_t>(k)]);
      const auto& row = gt[static_cast<std::size_t>(k)];
      ASSERT_EQ(row.size(), 10u);
      EXPECT_EQ(row[0], k + 1) << "frames count from 1";
      EXPECT_EQ(row[1], id);
      EXPECT_EQ(row[6], 1) << "conf";
      // Anti-aliased edges may blend into one more pixel than the label image counts.
      EXPECT_NEAR(row[2], blob.x, 1.0) << "frame " << k;
      EXPECT_NEAR(row[3], blob.y, 1.0) << "frame " << k;
      EXPECT_NEAR(row[2] + row[4], blob.x + blob.width, 1.0) << "frame " << k;
      EXPECT_NEAR(row[3] + row[5], blob.y + blob.height, 1.0) << "frame " << k;
    }
  }
}

TEST_F(CeilingCamera, FisheyeCalibrationMapsThePoseFileBackToTheFloor) {
  REQUIRE_PHOTOS();
  const Scene s = load(ceiling_scene("robot: {start: {x: 0.8, y: 0.7, heading: 10}, commands: [{t: 0, speed: 0.5, turn_rate: 0.2}]}\n",
                                     ", fisheye: [-0.05, 0.01, 0, 0]"));
  write_recording(s, simulate(s, 11), 11, dir_ / "rec");
  const CameraModel cam = CameraModel::load(dir_ / "rec" / "ceiling_camera.yaml");
  ASSERT_EQ(cam.distortion(), LensDistortion::kFisheye);
  EXPECT_EQ(cam.mounting(), CameraMounting::kCeiling);
  EXPECT_NEAR(cam.mounting_height_m(), 3.0, 1e-9);
  const auto poses = read_numbers(dir_ / "rec" / "robot_pose.csv", true);
  ASSERT_EQ(poses.size(), 30u);
  double bent = 0;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const Pose e = arc({0.8, 0.7, 10 * kPi / 180}, 0.5, 0.2, static_cast<double>(k) / 15.0);
    const FloorPoint f = cam.floor_of({poses[k][1], poses[k][2]}, 0.58);
    EXPECT_NEAR(f.x, e.x, 1e-5) << "frame " << k;
    EXPECT_NEAR(f.y, e.y, 1e-5) << "frame " << k;
    bent = std::max(bent, std::hypot(poses[k][1] - pinhole(e.x, e.y, 0.58).x, poses[k][2] - pinhole(e.x, e.y, 0.58).y));
  }
  EXPECT_GT(bent, 5.0) << "near the corner the lens moves the robot's image several pixels from the pinhole's";
}

TEST_F(CeilingCamera, SameSeedGivesByteIdenticalFiles) {
  REQUIRE_PHOTOS();
  const fs::path scene = write("scene.yaml", ceiling_scene(R"(furniture:
  - {name: table, position: [1.5, 3.5], size: [1.2, 0.8], height: 0.75, moves: [{t: 1, position: [2, 3.6], yaw: 30}]}
people:
  - {name: a, target: true, trajectory: [{t: 0, position: [1, 1]}, {t: 2, position: [4, 3]}]}
  - {name: b, position: [5, 4], posture: sitting}
robot: {start: {x: 3, y: 1.2, heading: 90}, commands: [{t: 0, speed: 0.2, turn_rate: 0.3}]}
light_switches: [{t: 1.2, lighting: night}]
)"));
  for (const char* run : {"one", "two"}) {
    const auto r = percept(fmt::format("simulate '{}' --out '{}'", scene.string(), (dir_ / run).string()));
    ASSERT_EQ(r.code, 0) << show(r);
  }
  for (const char* file : {"ceiling.avi", "gt.txt", "robot_pose.csv", "robot_commands.csv", "ceiling_camera.yaml", "conditions.json"}) {
    const std::string a = test_support::slurp(dir_ / "one" / file);
    EXPECT_FALSE(a.empty()) << file;
    EXPECT_EQ(a, test_support::slurp(dir_ / "two" / file)) << file;
  }
  EXPECT_FALSE(fs::exists(dir_ / "one" / "audio.wav")) << "a ceiling scene without a head has no sound";
  const std::string conditions = test_support::slurp(dir_ / "one" / "conditions.json");
  EXPECT_EQ(test_support::json_field(conditions, "audio"), "false");
  EXPECT_EQ(test_support::json_field(conditions, "moved"), "1");
  // The night after the switch is 20-30% of the day's light (lighting.hpp's preset).
  const auto luminance = test_support::json_numbers(conditions, "mean_luminance");
  ASSERT_EQ(luminance.size(), 2u);
  EXPECT_GT(luminance[1] / luminance[0], 0.15);
  EXPECT_LT(luminance[1] / luminance[0], 0.35);
  // And the video says so, not only the simulator's bookkeeping: the decoded frames' mean grey level
  // after the switch against before it.
  cv::VideoCapture video((dir_ / "one" / "ceiling.avi").string());
  ASSERT_TRUE(video.isOpened());
  const double fps = video.get(cv::CAP_PROP_FPS);
  ASSERT_GT(fps, 0);
  double day = 0, night = 0;
  int day_frames = 0, night_frames = 0;
  cv::Mat frame, grey;
  for (int k = 0; video.read(frame); ++k) {
    cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
    const double t = k / fps, mean = cv::mean(grey)[0];
    if (t < 1.2) day += mean, ++day_frames;
    if (t >= 1.2 + 1.0 / fps) night += mean, ++night_frames;
  }
  ASSERT_GT(day_frames, 0);
  ASSERT_GT(night_frames, 0);
  const double decoded = (night / night_frames) / (day / day_frames);
  EXPECT_GT(decoded, 0.15);
  EXPECT_LT(decoded, 0.35);
  EXPECT_NEAR(decoded, luminance[1] / luminance[0], 0.03) << "conditions.json's luminance is the video's";
}

// A controller for the closed loop: steers the robot toward the pixel (520, 120) at 0.4 m/s,
// turning in proportion to the bearing error, and remembers what it saw and sent.
struct SteeringLog {
  std::vector<Pose2D> seen;
  std::vector<BaseVelocity> sent;
};
SteeringLog& steering_log() {
  static SteeringLog log;
  return log;
}
class TestSteering final : public Node {
 public:
  static constexpr Input<Pose2D> kPose{"pose", "the robot's pose in the image"};
  static constexpr Output<BaseVelocity> kVelocity{"velocity", "the command"};
  static NodeContract contract() { return NodeContract("test_steering", "steers toward a pixel").input(kPose).output(kVelocity); }
  void process(Context& ctx) override {
    const Pose2D& p = *ctx.get(kPose);
    const double bearing = std::atan2(-(120.0 - p.y), 520.0 - p.x);
    const double error = std::remainder(bearing - p.heading, 2 * kPi);
    const BaseVelocity v{0.4, std::clamp(2.0 * error, -1.2, 1.2)};
    steering_log().seen.push_back(p);
    steering_log().sent.push_back(v);
    ctx.emit(kVelocity, ctx.timestamp(), v);
  }
};

// Keeps what a pipeline's sim_ceiling_camera emits (NodeHarness would connect its control input,
// and the node is to run on the scene's schedule here).
struct CollectedFrames {
  std::vector<Packet> images;
  std::vector<Pose2D> poses;
};
CollectedFrames& collected() {
  static CollectedFrames frames;
  return frames;
}
class TestCollect final : public Node {
 public:
  static constexpr Input<Image> kImage{"image", "frames"};
  static constexpr Input<Pose2D> kPose{"pose", "robot poses"};
  static NodeContract contract() { return NodeContract("test_collect", "keeps frames and poses").input(kImage).input(kPose); }
  void process(Context& ctx) override {
    if (ctx.get(kImage) != nullptr) collected().images.push_back(ctx.input(kImage));
    if (const Pose2D* p = ctx.get(kPose)) collected().poses.push_back(*p);
  }
};

class SimCeilingCameraNode : public SceneTest {
 protected:
  void SetUp() override {
    SceneTest::SetUp();
    auto& registry = percept::testing::test_registry();
    if (registry.find("test_steering") == nullptr)
      registry.add(NodeFactory{TestSteering::contract(), [] { return std::unique_ptr<Node>(new TestSteering()); }});
    if (registry.find("test_collect") == nullptr)
      registry.add(NodeFactory{TestCollect::contract(), [] { return std::unique_ptr<Node>(new TestCollect()); }});
    steering_log() = {};
    collected() = {};
  }
  void run(const std::string& yaml, int threads) {
    Graph graph = percept::testing::graph_from_yaml(yaml, dir_);
    ExecutorOptions options;
    options.threads = threads;
    Executor(graph, options).run();
  }
};

TEST_F(SimCeilingCameraNode, EmitsExactlyTheFramesPerceptSimulateCompresses) {
  REQUIRE_PHOTOS();
  const fs::path scene = write("scene.yaml", ceiling_scene(R"(people:
  - {name: a, target: true, trajectory: [{t: 0, position: [1, 1]}, {t: 2, position: [4, 3]}]}
robot: {start: {x: 3, y: 1.2, heading: 90}, commands: [{t: 0, speed: 0.2, turn_rate: 0.3}, {t: 1, speed: 0.1, turn_rate: -0.5}]}
)"));
  const auto r = percept(fmt::format("simulate '{}' --seed 23 --out '{}'", scene.string(), (dir_ / "rec").string()));
  ASSERT_EQ(r.code, 0) << show(r);
  run(fmt::format(R"(pipeline: free_running
nodes:
  cam: {{type: sim_ceiling_camera, params: {{scene: "{}", seed: 23}}}}
  keep: {{type: test_collect, inputs: {{image: cam.image, pose: cam.robot_pose}}}}
)",
                  scene.string()),
      2);
  const auto& images = collected().images;
  ASSERT_EQ(images.size(), 30u);
  // The node's frames, compressed as the simulator does, are the recording's ceiling.avi byte for byte.
  const fs::path mine = dir_ / "node.avi";
  cv::VideoWriter writer(mine.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 15, cv::Size(640, 480), true);
  ASSERT_TRUE(writer.isOpened());
  cv::VideoCapture recorded((dir_ / "rec" / "ceiling.avi").string());
  for (std::size_t k = 0; k < images.size(); ++k) {
    EXPECT_EQ(images[k].timestamp(), static_cast<Timestamp>(std::llround(static_cast<double>(k) * 1e9 / 15.0)));
    const Image& im = images[k].get<Image>();
    EXPECT_EQ(im.camera_id, "ceiling");
    writer.write(im.pixels.clone());
  }
  writer.release();
  EXPECT_EQ(test_support::slurp(mine), test_support::slurp(dir_ / "rec" / "ceiling.avi"));
  // And the decoded-before-compression frames are the renderer's for that seed.
  CeilingCameraRenderer renderer(read_scene(scene), 23);
  for (std::int64_t k = 0; k < 30; k += 7) {
    const cv::Mat expected = renderer.render(k).bgr;
    for (std::int64_t j = k + 1; j < k + 7 && j < 30; ++j) (void)renderer.render(j);
    EXPECT_EQ(cv::norm(images[static_cast<std::size_t>(k)].get<Image>().pixels.clone(), expected, cv::NORM_INF), 0.0) << "frame " << k;
  }
  const auto poses = read_numbers(dir_ / "rec" / "robot_pose.csv", true);
  const auto& node_poses = collected().poses;
  ASSERT_EQ(node_poses.size(), poses.size());
  for (std::size_t k = 0; k < poses.size(); ++k) {
    EXPECT_NEAR(node_poses[k].x, poses[k][1], 1e-4);
    EXPECT_NEAR(node_poses[k].y, poses[k][2], 1e-4);
    EXPECT_NEAR(node_poses[k].heading, poses[k][3], 1e-6);
    EXPECT_EQ(node_poses[k].frame, "image");
  }
}

TEST_F(SimCeilingCameraNode, ClosedLoopMovesTheRobotAsTheCommandsIntegrate) {
  REQUIRE_PHOTOS();
  const fs::path scene = write("scene.yaml", ceiling_scene("robot: {start: {x: 1.5, y: 1.2, heading: 0}}\n", "", 4.0));
  run(fmt::format(R"(pipeline: closed_loop
nodes:
  cam:
    type: sim_ceiling_camera
    inputs: {{base_velocity: {{from: steer.velocity, back_edge: true}}}}
    params: {{scene: "{}"}}
  steer: {{type: test_steering, inputs: {{pose: cam.robot_pose}}}}
)",
                  scene.string()),
      2);
  const auto& log = steering_log();
  ASSERT_EQ(log.seen.size(), 60u);
  // Frame k shows the robot moved on from frame k − 1 for 1/15 s at the command sent at frame k − 1.
  Pose p{1.5, 1.2, 0.0};
  for (std::size_t k = 0; k < log.seen.size(); ++k) {
    if (k > 0) p = arc(p, log.sent[k - 1].speed, log.sent[k - 1].turn_rate, 1.0 / 15);
    const cv::Point2d px = pinhole(p.x, p.y, 0.58);
    ASSERT_NEAR(log.seen[k].x, px.x, 1e-6) << "frame " << k;
    ASSERT_NEAR(log.seen[k].y, px.y, 1e-6) << "frame " << k;
    ASSERT_NEAR(log.seen[k].heading, p.heading, 1e-9) << "frame " << k;
  }
  // It drove toward the goal.
  const double start_distance = std::hypot(520.0 - log.seen.front().x, 120.0 - log.seen.front().y);
  const double end_distance = std::hypot(520.0 - log.seen.back().x, 120.0 - log.seen.back().y);
  EXPECT_LT(end_distance, start_distance - 100) << "from " << start_distance << " px to " << end_distance << " px";
}

TEST_F(CeilingCamera, BadCeilingSectionsAreReportedAtFileLineColumn) {
  const std::string text = R"(scene: bad
duration: 2
room: {size: [6, 5, 2.6]}
ceiling_camera: {image_size: [640, 480], height: 3.5}
floor: {texture: bord}
furniture:
  - {name: table, size: [1, 1]}
  - {name: shelf, position: [1, 1], moves: [{t: 2, position: [9, 1]}]}
people:
  - {name: tall, position: [2, 2], appearance: {height: 2.4}}
  - {name: talker, position: {azimuth: 30, distance: 2}, utterances: [{start: 1.5, text: hello}]}
robot:
  start: {x: 1, y: 1, u: 5, heading: 0}
light_switches: [{t: 3, lighting: night}, {t: 2, lighting: day}]
)";
  Diagnostics d;
  read_scene(write("bad.yaml", text), d);
  const std::string all = d.format();
  EXPECT_THAT(all, HasSubstr("bad.yaml:4:50: error: the ceiling camera at 3.5 m is above the room's ceiling (2.6 m)"));
  EXPECT_THAT(all, HasSubstr("bad.yaml:5:18: error: unknown floor texture 'bord'; did you mean 'board'?"));
  EXPECT_THAT(all, HasSubstr("bad.yaml:7:5: error: furniture 'table' needs `position`"));
  EXPECT_THAT(all, HasSubstr("bad.yaml:8:62: error: the furniture at (9.000, 1.000) m is outside the room's floor of 6 × 5 m"));
  EXPECT_THAT(all, HasSubstr("bad.yaml:10:5: error: 'tall' is 2.40 m tall, too tall for the ceiling camera"));
  EXPECT_THAT(all, HasSubstr("bad.yaml:11:30: error: the person's mouth is placed relative to the head, but the scene has no `head`"));
  EXPECT_THAT(all, HasSubstr("bad.yaml:11:70: error: nobody hears an utterance: this ceiling scene has no `head`"));
  EXPECT_THAT(all, HasSubstr("bad.yaml:13:10: error: the robot's start needs either `x` and `y` (floor, m) or `u` and `v` (image, px)"));
  EXPECT_THAT(all, HasSubstr("bad.yaml:14:47: error: light switches must be in time order, but 2 s follows 3 s"));
  EXPECT_THAT(d.format(), HasSubstr("fix:"));
  // A ceiling section without the camera names what is missing.
  Diagnostics e;
  read_scene(
      write("nocam.yaml", "scene: x\nroom: {size: [6, 5, 3], t60: 0.3}\nhead: {position: [3, 2, 1.2]}\nrobot: {start: {x: 1, y: 1}}\n"), e);
  EXPECT_THAT(e.format(),
              HasSubstr("nocam.yaml:4:8: error: `robot` is what the ceiling camera sees, but the scene has no `ceiling_camera`"));
}

TEST_F(CeilingCamera, KseraDatasetKeepsItsSplitsApart) {
  REQUIRE_PHOTOS();
  const auto r = percept(fmt::format("simulate --dataset ksera --quick --jobs 2 --out '{}'", (dir_ / "ds").string()));
  ASSERT_EQ(r.code, 0) << show(r);
  const auto index = test_support::read_csv_columns(dir_ / "ds" / "index.csv");
  ASSERT_EQ(index.at("split").size(), 18u) << "six scenarios in each of train, val and test";
  std::map<std::string, std::set<std::string>> floors;
  std::map<std::string, std::set<std::string>> clothing;
  for (std::size_t i = 0; i < index.at("split").size(); ++i) {
    const fs::path rec = dir_ / "ds" / index.at("split")[i] / index.at("recording")[i];
    for (const char* file : {"ceiling.avi", "gt.txt", "robot_pose.csv", "robot_commands.csv", "ceiling_camera.yaml", "conditions.json"})
      EXPECT_TRUE(fs::exists(rec / file)) << rec / file;
    floors[index.at("split")[i]].insert(index.at("floor")[i]);
    const std::string conditions = test_support::slurp(rec / "conditions.json");
    clothing[index.at("split")[i]].insert(conditions.substr(conditions.find("\"clothing_rgb\""), 40));
    EXPECT_EQ(test_support::json_field(conditions, "scenario"), "\"" + index.at("scenario")[i] + "\"");
  }
  for (const char* a : {"train", "val", "test"})
    for (const char* b : {"train", "val", "test"}) {
      if (std::string(a) >= b) continue;
      for (const auto& f : floors[a]) EXPECT_FALSE(floors[b].count(f)) << a << " and " << b << " share the floor " << f;
      for (const auto& c : clothing[a]) EXPECT_FALSE(clothing[b].count(c)) << a << " and " << b << " share a target's clothing";
    }
}

// The data set's people walk at 0.4-0.7 m/s and its robot keeps 0.4 m from the walls
// (docs/scenes.md), as the simulator reads each scene file: never faster between two waypoints,
// and the robot's arcs sampled every 10 ms. (Session 26's generator squeezed the last leg of a walk
// into the time left, at up to 16 m/s, and let the robot drive through walls.)
TEST_F(CeilingCamera, KseraDatasetWalkersAndRobotMoveAsARoomAllows) {
  REQUIRE_PHOTOS();
  const auto r = percept(fmt::format("simulate --dataset ksera --quick --jobs 2 --out '{}'", (dir_ / "ds").string()));
  ASSERT_EQ(r.code, 0) << show(r);
  int recordings = 0;
  for (const auto& split : fs::directory_iterator(dir_ / "ds")) {
    if (!split.is_directory()) continue;
    for (const auto& rec : fs::directory_iterator(split.path())) {
      const Scene s = read_scene(rec.path() / "scene.yaml");
      ++recordings;
      for (const auto& person : s.people)
        for (std::size_t i = 1; i < person.trajectory.size(); ++i) {
          const auto &a = person.trajectory[i - 1], &b = person.trajectory[i];
          ASSERT_GT(b.t, a.t) << rec.path() << " " << person.name;
          const double speed = std::hypot(b.position.x - a.position.x, b.position.y - a.position.y) / (b.t - a.t);
          EXPECT_LE(speed, 0.7 + 1e-9) << rec.path() << " " << person.name << " at " << a.t << " s";
        }
      ASSERT_TRUE(s.ceiling && s.ceiling->robot && s.ceiling->robot->start_floor);
      const RobotSpec& robot = *s.ceiling->robot;
      RobotMotion motion({0.0, (*robot.start_floor)[0], (*robot.start_floor)[1], robot.heading_deg * kPi / 180.0});
      double closest = 1e9;
      for (double t = 0.01; t <= *s.duration + 1e-9; t += 0.01) {
        motion.advance(t, robot.commands);
        const RobotState& at = motion.state();
        closest = std::min({closest, at.x, at.y, s.room.size.x - at.x, s.room.size.y - at.y});
      }
      EXPECT_GE(closest, 0.4 - 1e-6) << rec.path() << ": the robot's centre came that close to a wall";
    }
  }
  EXPECT_EQ(recordings, 18);
}

TEST_F(CeilingCamera, ShippedKseraPresetsParse) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(PERCEPT_SOURCE_DIR) / "config" / "scenes")) {
    if (entry.path().filename().string().rfind("ksera_", 0) != 0) continue;
    SCOPED_TRACE(entry.path().string());
    Diagnostics d;
    const Scene s = read_scene(entry.path(), d);
    EXPECT_TRUE(d.empty()) << d.format();
    EXPECT_TRUE(s.ceiling.has_value());
    EXPECT_TRUE(s.ceiling && s.ceiling->robot.has_value());
    EXPECT_TRUE(s.conditions.count("scenario") && s.conditions.count("difficulty")) << "conditions.json names the scenario and difficulty";
    ++count;
  }
  EXPECT_GE(count, 6) << "the six KSERA scenarios of the seed's Table 1";
}

}  // namespace
}  // namespace percept::scene
