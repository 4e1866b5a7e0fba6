// sim_head against the analytic first-order response φ(t) = φ∞ + (φ0 − φ∞)·e^(−(t − t0)/τ), its rate
// and range limits, its encoder noise, and its startup interval; the setpoint profile against its
// limits.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "percept/harness.hpp"
#include "setpoint_profile.hpp"

namespace percept::actuators {
namespace {

struct Sample {
  double t, pan;
};

std::vector<Sample> run_head(const std::vector<std::pair<double, double>>& commands, std::map<std::string, std::string> params) {
  params.emplace("duration", "3.0");
  params.emplace("encoder_noise", "0");
  setenv("PERCEPT_PLUGIN_PATH", PERCEPT_PLUGIN_DIR, 1);
  NodeHarness h("sim_head", params);
  h.back_edge("command");
  for (const auto& [t, pan] : commands) h.feed("command", seconds_to_ns(t), HeadCommand{pan, 0.0, 90.0});
  h.run();
  std::vector<Sample> out;
  for (const auto& p : h.outputs("pan")) out.push_back({static_cast<double>(p.timestamp()) * 1e-9, p.get<HeadCommand>().pan_deg});
  return out;
}

TEST(SimHead, SmallStepFollowsTheAnalyticFirstOrderResponse) {
  const auto samples = run_head({{0.5, 10.0}}, {});
  ASSERT_EQ(samples.size(), 301u) << "100 Hz over 3 s, both ends included";
  for (const auto& s : samples) {
    // The command stamped 0.5 s acts on the samples after it (a back-edge: strictly before).
    const double expected = s.t <= 0.5 + 1e-9 ? 0.0 : 10.0 * (1.0 - std::exp(-(s.t - 0.5) / 0.2));
    EXPECT_NEAR(s.pan, expected, 1e-9) << "at t = " << s.t;
  }
}

TEST(SimHead, LargeStepIsRateLimitedToNinetyDegreesPerSecondThenExponential) {
  const auto samples = run_head({{0.5, 60.0}}, {});
  // Rate-limited while the linear system would be faster: (60 − φ)/τ > 90°/s, i.e. φ < 42°.
  int limited = 0;
  for (std::size_t k = 1; k < samples.size(); ++k)
    if (samples[k - 1].t >= 0.5 - 1e-9 && samples[k].pan < 40.0) {
      EXPECT_NEAR(samples[k].pan - samples[k - 1].pan, 0.9, 1e-9) << "at t = " << samples[k].t;
      ++limited;
    }
  EXPECT_GE(limited, 44);
  // After the limit lets go (φ = 42° at t = 0.5 + 42/90 s) the rest is the exponential from there.
  const double t_release = 0.5 + 42.0 / 90.0;
  for (const auto& s : samples) {
    if (s.t > t_release + 0.1) {
      EXPECT_NEAR(s.pan, 60.0 - 18.0 * std::exp(-(s.t - t_release) / 0.2), 0.35) << "at t = " << s.t;
    }
  }
  EXPECT_NEAR(samples.back().pan, 60.0, 0.01);
}

TEST(SimHead, PanStaysWithinItsRange) {
  const auto samples = run_head({{0.2, 150.0}}, {});
  for (const auto& s : samples) EXPECT_LE(s.pan, 90.0);
  // Rate-limited to 72° at 1.0 s, then 18°·e^(−(t − 1)/τ) short of the range's end.
  EXPECT_NEAR(samples.back().pan, 90.0 - 18.0 * std::exp(-2.0 / 0.2), 0.05);
}

TEST(SimHead, EncoderNoiseHasTheDeclaredSpreadAndIsRepeatable) {
  auto noisy = [] { return run_head({}, {{"encoder_noise", "0.2"}, {"duration", "20"}}); };
  const auto a = noisy(), b = noisy();
  double sum = 0, sum2 = 0;
  for (const auto& s : a) {
    sum += s.pan;
    sum2 += s.pan * s.pan;
  }
  const double n = static_cast<double>(a.size()), mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.03);
  EXPECT_NEAR(sd, 0.2, 0.01);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a[k].pan, b[k].pan) << "a fixed seed gives the same noise";
}

TEST(SimHead, HoldsItsInitialPanThroughStartup) {
  const auto samples = run_head({{0.5, 10.0}}, {{"startup", "1.1"}, {"initial_pan", "-20"}});
  for (const auto& s : samples) {
    if (s.t < 1.1 - 1e-9) {
      EXPECT_EQ(s.pan, -20.0) << "at t = " << s.t;
    }
  }
  // From the first sample after startup on the command acts.
  EXPECT_NEAR(samples.back().pan, 10.0, 0.01);
}

TEST(SetpointProfile, ReachesTheGoalWithinItsRateAndAccelerationLimitsWithoutOvershoot) {
  SetpointProfile p(60.0, 180.0);
  p.reset(0.0);
  const double dt = 0.05;
  double previous_v = 0.0, previous = 0.0;
  int steps = 0;
  while (steps < 200 && !(p.position_deg() == -50.0 && p.velocity_deg_s() == 0.0)) {
    p.step(-50.0, dt);
    ++steps;
    const double v = (p.position_deg() - previous) / dt;
    EXPECT_LE(std::fabs(v), 60.0 + 1e-9);
    EXPECT_LE(std::fabs(v - previous_v), 180.0 * dt + 1e-9) << "step " << steps;
    EXPECT_GE(p.position_deg(), -50.0) << "no overshoot";
    previous_v = v;
    previous = p.position_deg();
  }
  // A trapezoid: 1/3 s up to 60°/s, 50° − 20° at full speed (0.5 s), 1/3 s down: about 1.17 s.
  EXPECT_NEAR(steps * dt, 50.0 / 60.0 + 60.0 / 180.0, 0.15);
}

}  // namespace
}  // namespace percept::actuators
