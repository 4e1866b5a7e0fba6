// srp_phat: with the head's two microphones it must agree with gcc_phat window by window; with the
// 4-microphone square it must find far-field sources all around, behind the head included. Truth is
// the analytic plane-wave delay of each microphone.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "array_geometry.hpp"
#include "audio_test_support.hpp"
#include "percept/angles.hpp"
#include "percept/harness.hpp"
#include "pipeline_runner.hpp"

namespace percept {
namespace {

using testing::Audio;
using ::testing::HasSubstr;

const std::string kArrays = std::string(PERCEPT_SOURCE_DIR) + "/config/arrays/";

class SrpPhat : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { setenv("PERCEPT_PLUGIN_PATH", PERCEPT_PLUGIN_DIR, 1); }
};

std::vector<DirectionEstimate> run_node(const std::string& type, const Audio& a, std::map<std::string, std::string> params) {
  NodeHarness h(type, std::move(params));
  testing::feed_windows(h, a, 1024, 512);
  h.run();
  return h.values<DirectionEstimate>("direction");
}

// Head-frame azimuth difference, wrapped to [0, 180].
double angular_error(double a, double b) { return std::fabs(wrap_deg(a - b)); }

TEST_F(SrpPhat, WithTheHeadsTwoMicrophonesItAgreesWithGccPhatWindowByWindow) {
  const auto noise = testing::gaussian(32768, 0.1, 11);
  double worst_broadside = 0;
  for (double theta = 5.0; theta < 180.0; theta += 10.0) {
    const Audio a = testing::pair_from(noise, theta);
    const auto srp = run_node("srp_phat", a, {{"geometry", kArrays + "robot_head.yaml"}});
    const auto gcc = run_node("gcc_phat", a, {{"interpolation", "16"}});
    ASSERT_EQ(srp.size(), gcc.size());
    double worst_pair = 0, worst_truth = 0;
    for (std::size_t k = 0; k < srp.size(); ++k) {
      worst_pair = std::max(worst_pair, std::fabs(srp[k].azimuth_head_deg - gcc[k].azimuth_head_deg));
      worst_truth = std::max(worst_truth, std::fabs(srp[k].azimuth_head_deg - theta));
      EXPECT_GE(srp[k].azimuth_head_deg, 0.0);
      EXPECT_LE(srp[k].azimuth_head_deg, 180.0);
    }
    // Both maximize the same band-limited correlation: SRP exactly, GCC on a 1/16-sample grid with a
    // parabola. Near the axis arccos magnifies the remaining lag difference.
    const bool broadside = theta >= 35 && theta <= 145;
    EXPECT_LE(worst_pair, broadside ? 0.2 : 1.5) << "θ = " << theta;
    EXPECT_LE(worst_truth, broadside ? 0.5 : 2.0) << "θ = " << theta;
    if (broadside) worst_broadside = std::max(worst_broadside, worst_pair);
  }
  RecordProperty("worst_srp_vs_gcc_deg_35_145", std::to_string(worst_broadside));
}

// The signals of a plane wave from `azimuth_deg` at microphones `positions` (head frame, metres).
Audio plane_wave(const std::vector<float>& source, double azimuth_deg, const std::vector<std::array<double, 2>>& positions) {
  Audio a;
  const double ux = std::cos(azimuth_deg * M_PI / 180.0), uy = std::sin(azimuth_deg * M_PI / 180.0);
  for (const auto& p : positions) a.channels.push_back(testing::delayed(source, -(p[0] * ux + p[1] * uy) / 343.0 * a.rate));
  return a;
}

TEST_F(SrpPhat, TheSquareArrayFindsSourcesAllAroundIncludingBehind) {
  // config/arrays/square_4.yaml, written out here as the truth.
  const std::vector<std::array<double, 2>> square = {{-0.0675, 0.0675}, {0.0675, 0.0675}, {0.0675, -0.0675}, {-0.0675, -0.0675}};
  const auto noise = testing::gaussian(16384, 0.1, 12);
  double worst = 0;
  for (double azimuth = -175.0; azimuth <= 180.0; azimuth += 20.0) {
    const auto est = run_node("srp_phat", plane_wave(noise, azimuth, square), {{"geometry", kArrays + "square_4.yaml"}});
    ASSERT_FALSE(est.empty());
    for (const auto& d : est) {
      EXPECT_GT(d.azimuth_head_deg, -180.0);
      EXPECT_LE(d.azimuth_head_deg, 180.0);
      worst = std::max(worst, angular_error(d.azimuth_head_deg, azimuth));
      EXPECT_GT(d.confidence, 0.5) << "a clean plane wave correlates well on every pair";
    }
  }
  EXPECT_LE(worst, 0.5) << "worst azimuth error over 18 directions all around";
  RecordProperty("square_4_worst_error_deg", std::to_string(worst));
}

TEST_F(SrpPhat, ALinearArrayReportsTheFrontMirrorOfASourceBehind) {
  // Documented behaviour: two microphones cannot tell θ from −θ, so a source behind at −60° (300°)
  // reads as 60°.
  const std::vector<std::array<double, 2>> head = {{-0.0675, 0.0}, {0.0675, 0.0}};
  const auto est =
      run_node("srp_phat", plane_wave(testing::gaussian(16384, 0.1, 13), -60.0, head), {{"geometry", kArrays + "robot_head.yaml"}});
  ASSERT_FALSE(est.empty());
  for (const auto& d : est) EXPECT_NEAR(d.azimuth_head_deg, 60.0, 0.5);
}

TEST_F(SrpPhat, ShippedGeometriesReadAsDocumented) {
  const auto head = audio::load_array_geometry(kArrays + "robot_head.yaml");
  ASSERT_EQ(head.size(), 2);
  EXPECT_EQ(head.microphones[0].name, "left");
  EXPECT_DOUBLE_EQ(head.microphones[0].position[0], -0.0675);
  EXPECT_DOUBLE_EQ(head.distance(0, 1), 0.135);
  EXPECT_TRUE(head.is_linear_along_x());
  const auto square = audio::load_array_geometry(kArrays + "square_4.yaml");
  ASSERT_EQ(square.size(), 4);
  EXPECT_FALSE(square.is_linear());
  EXPECT_EQ(square.microphones[1].name, "front_right") << "the simulator's preset order";
  EXPECT_NEAR(square.distance(0, 1), 0.135, 1e-12);
  EXPECT_NEAR(square.distance(0, 2), 0.135 * std::sqrt(2.0), 1e-12);
}

TEST_F(SrpPhat, BadGeometriesAreClearErrors) {
  auto dir = testing::fresh_temp_dir("geometry");
  auto expect_error = [&](const std::string& name, const std::string& yaml, const std::string& what) {
    if (!yaml.empty()) std::ofstream(dir / name) << yaml;
    try {
      audio::load_array_geometry((dir / name).string());
      ADD_FAILURE() << name << ": expected an error containing: " << what;
    } catch (const std::runtime_error& e) {
      EXPECT_THAT(e.what(), HasSubstr(what)) << name;
    }
  };
  expect_error("missing.yaml", "", "cannot open the array geometry");
  expect_error("one.yaml", "microphones:\n  - {name: a, position: [0, 0, 0]}\n", "at least 2 microphones, this one has 1");
  expect_error("same.yaml", "microphones:\n  - {name: a, position: [0.1, 0, 0]}\n  - {name: b, position: [0.1, 0, 0]}\n",
               "same.yaml:3:5: microphones 0 (a) and 1 (b) are at the same position");
  expect_error("short.yaml", "microphones:\n  - {name: a, position: [0.1]}\n  - {name: b, position: [0, 0]}\n",
               "microphone 0 (a) needs `position: [x, y]`");
  expect_error("text.yaml", "microphones:\n  - {name: a, position: [0, zero]}\n  - {name: b, position: [0, 1]}\n",
               "coordinate 'zero' is not a number");
  expect_error("list.yaml", "- 1\n- 2\n", "a map with a `microphones` list");
  expect_error("none.yaml", "name: x\n", "missing `microphones:`");
}

TEST_F(SrpPhat, ChannelsThatDoNotMatchTheGeometryAreAClearError) {
  NodeHarness h("srp_phat", {{"geometry", kArrays + "square_4.yaml"}});
  h.feed("frames", 0, testing::frame_of(testing::pair_from(testing::gaussian(2048, 0.1, 1), 90), 0, 1024));
  try {
    h.run();
    FAIL();
  } catch (const RunError& e) {
    EXPECT_THAT(e.what(), HasSubstr("frames have 2 channels, the geometry 'square_4' has 4 microphones"));
  }
}

}  // namespace
}  // namespace percept
