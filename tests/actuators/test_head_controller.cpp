// head_controller through the harness: the goal current pan + gain·(θ̂ − 90°) reached by a profile
// within the rate and acceleration limits, each hold reason (no evidence, low confidence, dead band,
// a moving period), the final hold on close, and the period check.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "percept/harness.hpp"

namespace percept::actuators {
namespace {

using ::testing::HasSubstr;

FusedEstimate estimate(double azimuth, double confidence = 0.6, const std::string& evidence = "both") {
  FusedEstimate e;
  e.azimuth_head_deg = azimuth;
  e.bin = std::clamp(static_cast<int>(azimuth / 10.0), 0, 17);
  e.confidence = confidence;
  e.evidence = evidence;
  return e;
}

struct ControlRun {
  std::vector<std::pair<double, double>> commands;  // t, pan
  std::vector<Event> decisions;
};

// Pans at 100 Hz over [0, seconds] from `pan(t)`, estimates at 1, 2, ... s.
ControlRun control(const std::vector<FusedEstimate>& estimates, const std::function<double(double)>& pan, double seconds,
                   std::map<std::string, std::string> params = {}) {
  setenv("PERCEPT_PLUGIN_PATH", PERCEPT_PLUGIN_DIR, 1);
  NodeHarness h("head_controller", std::move(params));
  for (int k = 0; k <= static_cast<int>(std::lround(seconds * 100)); ++k)
    h.feed("pan", seconds_to_ns(k / 100.0), HeadCommand{pan(k / 100.0), 0.0, 90.0});
  for (std::size_t i = 0; i < estimates.size(); ++i) h.feed("estimate", seconds_to_ns(static_cast<double>(i + 1)), estimates[i]);
  h.run();
  ControlRun r;
  for (const auto& p : h.outputs("command"))
    r.commands.emplace_back(static_cast<double>(p.timestamp()) * 1e-9, p.get<HeadCommand>().pan_deg);
  r.decisions = h.values<Event>("decision");
  return r;
}

TEST(HeadController, SteersToCurrentPanPlusAzimuthOffsetWithinRateAndAccelerationLimits) {
  const ControlRun r = control(
      {estimate(55.0)}, [](double) { return 10.0; }, 1.5);
  ASSERT_GE(r.decisions.size(), 1u);
  EXPECT_EQ(r.decisions[0].name, "steer");
  EXPECT_THAT(r.decisions[0].detail, HasSubstr("goal -25.0"));
  // 20 setpoints from 1.1 s to 2.05 s, then the final hold.
  ASSERT_EQ(r.commands.size(), 21u);
  EXPECT_NEAR(r.commands.front().first, 1.1, 1e-9);
  double v_prev = 0, p_prev = 10.0;
  for (std::size_t k = 0; k + 1 < r.commands.size(); ++k) {
    const double v = (r.commands[k].second - p_prev) / 0.05;
    EXPECT_LE(std::fabs(v), 60.0 + 1e-6) << "setpoint " << k;
    EXPECT_LE(std::fabs(v - v_prev), 180.0 * 0.05 + 1e-6) << "setpoint " << k;
    EXPECT_GE(r.commands[k].second, -25.0 - 1e-9) << "never beyond the goal";
    v_prev = v;
    p_prev = r.commands[k].second;
  }
  // 35° at 60°/s with 180°/s² ramps takes 35/60 + 1/3 s ≈ 0.92 s: the goal is reached in the period.
  EXPECT_NEAR(r.commands[r.commands.size() - 2].second, -25.0, 1e-9);
  EXPECT_NEAR(r.commands.back().second, 10.0, 1e-9) << "the final hold is the last measured pan";
}

TEST(HeadController, GainScalesTheTurn) {
  const ControlRun r = control({estimate(50.0)}, [](double) { return 0.0; }, 1.5, {{"gain", "0.5"}});
  EXPECT_THAT(r.decisions.at(0).detail, HasSubstr("goal -20.0"));
}

TEST(HeadController, CorrectionsWithinTheFineBandUseTheFineGain) {
  // 12° off (inside the 15° fine band): half of it; 20° off: all of it.
  EXPECT_THAT(control(
                  {estimate(102.0)}, [](double) { return -25.0; }, 1.5)
                  .decisions.at(0)
                  .detail,
              HasSubstr("goal -19.0"));
  EXPECT_THAT(control(
                  {estimate(110.0)}, [](double) { return -25.0; }, 1.5)
                  .decisions.at(0)
                  .detail,
              HasSubstr("goal -5.0"));
}

TEST(HeadController, HoldsWithoutEvidenceWithLowConfidenceAndInTheDeadBand) {
  FusedEstimate none;
  const ControlRun r = control(
      {none, estimate(40.0, 0.1), estimate(93.0)}, [](double) { return 5.0; }, 3.5);
  ASSERT_EQ(r.decisions.size(), 4u);
  EXPECT_EQ(r.decisions[0].name, "hold");
  EXPECT_THAT(r.decisions[0].detail, HasSubstr("no evidence"));
  EXPECT_THAT(r.decisions[1].detail, HasSubstr("confidence 0.10 < 0.20"));
  EXPECT_THAT(r.decisions[2].detail, HasSubstr("dead band"));
  EXPECT_THAT(r.decisions[3].detail, HasSubstr("final hold"));
  for (const auto& [t, pan] : r.commands) EXPECT_EQ(pan, 5.0) << "held at t = " << t;
}

TEST(HeadController, HoldsWhenThePanChangedByMoreThanFiveDegreesDuringThePeriod) {
  // The pan sweeps 8° during the second period [1, 2): that period's estimate is not used.
  auto pan = [](double t) { return t < 1.0 ? 0.0 : t < 2.0 ? 8.0 * (t - 1.0) : 8.0; };
  const ControlRun r = control({estimate(90.0), estimate(30.0), estimate(90.0)}, pan, 3.5);
  ASSERT_GE(r.decisions.size(), 3u);
  EXPECT_THAT(r.decisions[1].detail, HasSubstr("moving"));
  EXPECT_THAT(r.decisions[2].detail, HasSubstr("dead band"));
}

TEST(HeadController, EstimateOffThePeriodGridNamesThePeriodParameter) {
  setenv("PERCEPT_PLUGIN_PATH", PERCEPT_PLUGIN_DIR, 1);
  NodeHarness h("head_controller", {{"period", "2.0"}});
  h.feed("pan", 0, HeadCommand{});
  h.feed("estimate", seconds_to_ns(1.0), estimate(60.0));
  try {
    h.run();
    FAIL() << "an estimate at 1 s with a 2-s period must stop the run";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("`period`"));
    EXPECT_THAT(e.what(), HasSubstr("head_controller"));
  }
}

}  // namespace
}  // namespace percept::actuators
