// The shipped pipelines/ksera_localization.yaml, run by the real executor with the built plugins on
// a synthetic ceiling recording with known answers (synthetic_ceiling.hpp): the person's filter
// converges and tracks the blob within a few pixels, never sits on the moving robot, and the robot's
// filter finds the robot's heading from its commanded motion. The shape network is first trained by
// shape_nn_trainer on a different synthetic recording (another floor, start and phase).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "pipeline_runner.hpp"
#include "synthetic_ceiling.hpp"
#include "tracking/mot_file.hpp"
#include "tracking/shape_network.hpp"

namespace percept::testing {
namespace {

constexpr int kConvergedBy = 30;  // frames (2 s at 15 fps)

Graph graph_of_file(const std::filesystem::path& pipeline, const std::map<std::string, std::string>& variables,
                    const std::string& variant = "") {
  PipelineRequest request;
  request.path = pipeline;
  request.variables = variables;
  request.variant = variant;
  LoadedPipeline loaded = load_pipeline(request);
  return build_graph(loaded.file.name, loaded.nodes, test_registry());
}

class KseraLocalization : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    setenv("PERCEPT_PLUGIN_PATH", PERCEPT_PLUGIN_DIR, 1);
    root_ = fresh_temp_dir("ksera");
    SyntheticCeiling train;
    train.seed = 31;
    train.person_phase = 2.0;
    train.robot_start = {240, 60, 3.5};
    train.frames = 150;
    train.write(root_ / "train");
    scene_.write(root_ / "test");
    scene_.pinhole().save(root_ / "test" / "robot_camera.yaml");
    // shape_nn_trainer on the training recording.
    std::ofstream(root_ / "train.yaml")
        << "pipeline: train_shape_nn\nnodes:\n"
           "  video: {type: video_source, params: {source: \"${input}/ceiling.avi\", timestamps: fps, fps: 15, live: \"no\"}}\n"
           "  truth: {type: mot_source, params: {path: \"${input}/gt.txt\", fps: 15}}\n"
           "  trainer: {type: shape_nn_trainer, inputs: {image: video.image, truth: truth.tracks}, params: {path: \"${out}/shape_nn.yml\", "
           "patch: 32, every: 2}}\n";
    Graph g = graph_of_file(root_ / "train.yaml", {{"input", (root_ / "train").string()}, {"out", root_.string()}});
    Executor(g, {}).run();
  }
  static void TearDownTestSuite() { std::filesystem::remove_all(root_); }

  static std::filesystem::path run(const std::string& variant) {
    auto out = root_ / ("out_" + (variant.empty() ? std::string("base") : variant));
    std::filesystem::create_directories(out);
    Graph g = graph_of_file(std::filesystem::path(PERCEPT_SOURCE_DIR) / "pipelines" / "ksera_localization.yaml",
                            {{"input", (root_ / "test").string()},
                             {"out", out.string()},
                             {"camera", ""},  // the synthetic robot's speed is in pixels per second
                             {"robot_camera", (root_ / "test" / "robot_camera.yaml").string()},
                             {"robot_template", std::string(PERCEPT_SOURCE_DIR) + "/config/ksera/robot_top.png"},
                             {"robot_template_width", std::to_string(SyntheticCeiling::kRobotTemplateWidth)},
                             {"model", (root_ / "shape_nn.yml").string()},
                             {"patch", "32"},
                             {"nn_patch", "32"},  // as trained above
                             {"box", "32"},
                             {"match_rule", "iou"}},  // no camera: the tracks have no floor points
                            variant);
    Executor(g, {}).run();
    return out;
  }

  static inline std::filesystem::path root_;
  static inline SyntheticCeiling scene_;
};

// Pixel error of the person's track per frame (frames without a track: +inf).
std::vector<double> person_errors(const std::filesystem::path& out, const SyntheticCeiling& scene) {
  std::vector<double> error(static_cast<std::size_t>(scene.frames), std::numeric_limits<double>::infinity());
  for (const auto& row : tracking::read_mot_file((out / "tracks.txt").string())) {
    const auto truth = scene.person_at((row.frame - 1) / scene.fps);
    error[static_cast<std::size_t>(row.frame - 1)] =
        std::hypot(row.box.x + row.box.width / 2 - truth.u, row.box.y + row.box.height / 2 - truth.v);
  }
  return error;
}

// The person walks 4.2 px per frame; the seed's random walk has no velocity, so the estimate trails
// the blob by a few pixels while it walks (measured: 6.9 px on average with Sigma-Pi; the blob is
// 20 x 32 px). The product variant follows closer (the measurement is in README.md).
TEST_F(KseraLocalization, PersonFilterConvergesWithinThirtyFramesAndStaysWithinTenPixels) {
  const auto out = run("");
  const auto error = person_errors(out, scene_);
  double sum = 0, worst = 0;
  for (int k = kConvergedBy; k < scene_.frames; ++k) {
    ASSERT_TRUE(std::isfinite(error[static_cast<std::size_t>(k)])) << "no person track in frame " << k + 1;
    sum += error[static_cast<std::size_t>(k)];
    worst = std::max(worst, error[static_cast<std::size_t>(k)]);
  }
  const double mean = sum / (scene_.frames - kConvergedBy);
  EXPECT_LT(mean, 10.0) << "mean error over frames " << kConvergedBy + 1 << "-" << scene_.frames;
  EXPECT_LT(worst, 25.0);
  const std::string metrics = read_file(out / "clear_mot.json");
  EXPECT_NE(metrics.find("\"rule\""), std::string::npos) << metrics;
}

// The product of the four activations is sharper than eq. 4's sum of terms: the posterior narrows
// on the blob and the walk's lag shrinks (measured: 3.5 px).
TEST_F(KseraLocalization, ProductVariantTracksWithinFivePixelsOnAverage) {
  const auto error = person_errors(run("product"), scene_);
  double sum = 0;
  for (int k = kConvergedBy; k < scene_.frames; ++k) {
    ASSERT_TRUE(std::isfinite(error[static_cast<std::size_t>(k)])) << "no person track in frame " << k + 1;
    sum += error[static_cast<std::size_t>(k)];
  }
  EXPECT_LT(sum / (scene_.frames - kConvergedBy), 5.0);
}

TEST_F(KseraLocalization, PersonTrackNeverSitsOnTheMovingRobot) {
  const auto out = run("");
  const auto robot = scene_.robot_path();
  int tracked = 0;
  for (const auto& row : tracking::read_mot_file((out / "tracks.txt").string())) {
    const auto& r = robot[static_cast<std::size_t>(row.frame - 1)];
    const double to_robot = std::hypot(row.box.x + row.box.width / 2 - r.u, row.box.y + row.box.height / 2 - r.v);
    EXPECT_GT(to_robot, 12.0) << "frame " << row.frame << ": the person's track is on the robot";
    ++tracked;
  }
  EXPECT_GT(tracked, scene_.frames / 2);
}

// `percept compare` on a tracking pipeline: CLEAR MOT counts pooled per variant, and a report to open.
TEST_F(KseraLocalization, CompareOfTrackerVariantsWritesTablesAndAReport) {
  scene_.write(root_ / "data" / "test" / "r1");
  const auto out = root_ / "cmp";
  const std::string command =
      "cd '" + root_.string() + "' && PERCEPT_PLUGIN_PATH='" + PERCEPT_PLUGIN_DIR + "' '" + PERCEPT_CLI + "' compare '" +
      PERCEPT_SOURCE_DIR + "/pipelines/ksera_localization.yaml' --variants motion_only,product" +
      " --dataset data --out cmp --set camera= --set model=shape_nn.yml --set patch=32 --set nn_patch=32 --set box=32" +
      " --set match_rule=iou --set robot_camera='" + (root_ / "test" / "robot_camera.yaml").string() +
      "' --set robot_template_width=" + std::to_string(SyntheticCeiling::kRobotTemplateWidth) + " --set robot_template='" +
      PERCEPT_SOURCE_DIR + "/config/ksera/robot_top.png'" + " > cmp.log 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << read_file(root_ / "cmp.log");
  EXPECT_NE(read_file(out / "compare.md").find("| motion_only |"), std::string::npos);
  EXPECT_NE(read_file(out / "compare.csv").find("mota,product,all,1,"), std::string::npos) << read_file(out / "compare.csv");
  EXPECT_NE(read_file(out / "report.html").find("data:image/png;base64,"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(out / "mota.png"));
}

TEST_F(KseraLocalization, RobotFilterRecoversItsHeadingFromCommandedMotion) {
  const auto out = run("");
  const auto robot = scene_.robot_path();
  // robot_pose.csv (csv_sink of pf_update.pose): t, x, y, heading, frame.
  const auto lines = read_lines(out / "robot_pose.csv");
  ASSERT_GT(lines.size(), static_cast<std::size_t>(scene_.frames / 2));
  int checked = 0;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    std::stringstream row(lines[i]);
    std::string t, x, y, heading;
    std::getline(row, t, ',');
    std::getline(row, x, ',');
    std::getline(row, y, ',');
    std::getline(row, heading, ',');
    const int k = static_cast<int>(std::lround(std::stod(t) * scene_.fps));
    if (k < 45) continue;
    const auto& r = robot[static_cast<std::size_t>(k)];
    EXPECT_LT(std::hypot(std::stod(x) - r.u, std::stod(y) - r.v), 6.0) << "frame " << k + 1;
    EXPECT_LT(std::fabs(std::remainder(std::stod(heading) - r.heading, 2 * std::numbers::pi)), 15 * std::numbers::pi / 180)
        << "frame " << k + 1 << ": heading " << heading << " rad, true " << r.heading;
    ++checked;
  }
  EXPECT_GT(checked, 30);
}

// shape_nn_trainer takes negatives beside each person, so its network's score peaks on the person,
// not somewhere near them; on frames of the test recording (another floor, start and phase), the
// person's centre outscores points a patch away (the 32-px patch holds half the person there) and
// reaches the cue's detect_threshold of 0.5.
TEST_F(KseraLocalization, TrainedShapeNetworkScoresThePersonAboveTheFloorBesideThem) {
  const auto network = tracking::load_shape_network(root_ / "shape_nn.yml");
  const cv::Mat floor = scene_.floor();
  const auto robot = scene_.robot_path();
  const cv::Point2d nadir((scene_.width - 1) / 2.0, (scene_.height - 1) / 2.0);
  int frames = 0, peaked = 0, detected = 0;
  for (int k = 0; k < scene_.frames; k += 3) {
    const cv::Mat frame = scene_.render(k, floor, robot);
    const auto p = scene_.person_at(k / scene_.fps);
    std::vector<cv::Point2d> centres{{p.u, p.v}};
    for (int a = 0; a < 8; ++a)
      centres.emplace_back(p.u + 32 * std::cos(a * std::numbers::pi / 4), p.v + 32 * std::sin(a * std::numbers::pi / 4));
    const auto s = tracking::score_patches(*network, tracking::shape_features(tracking::prepare_for_shapes(frame, 32), centres, 32, nadir));
    ++frames;
    peaked += *std::max_element(s.begin() + 1, s.end()) < s[0];
    detected += s[0] >= 0.5;
  }
  EXPECT_GT(peaked, frames * 8 / 10) << peaked << " of " << frames << " frames";
  EXPECT_GT(detected, frames * 8 / 10) << detected << " of " << frames << " frames";
}

}  // namespace
}  // namespace percept::testing
