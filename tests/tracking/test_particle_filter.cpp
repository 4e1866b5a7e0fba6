// The particle filter's parts against hand-computed values and the motion update of conventions.md
// ("Ceiling camera"), and the robot filter recovering its heading from commanded motion alone.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tracking/particle_filter.hpp"

namespace percept::tracking {
namespace {

TEST(ParticleFilter, UniformInitializationCoversTheImageWithEqualWeights) {
  ParticleRng rng(5);
  const ParticleSet set = uniform_particles(4000, {320, 240}, true, rng);
  ASSERT_EQ(set.particles.size(), 4000u);
  double mean_u = 0, mean_v = 0;
  int left_half = 0;
  for (const Particle& p : set.particles) {
    EXPECT_GE(p.x, 0);
    EXPECT_LE(p.x, 319);
    EXPECT_GE(p.y, 0);
    EXPECT_LE(p.y, 239);
    EXPECT_GT(p.heading, -std::numbers::pi - 1e-12);
    EXPECT_LE(p.heading, std::numbers::pi);
    EXPECT_DOUBLE_EQ(p.weight, 1.0 / 4000);
    mean_u += p.x / 4000;
    mean_v += p.y / 4000;
    left_half += p.x < 159.5;
  }
  // Uniform over [0, 319] x [0, 239]: means 159.5 and 119.5, standard error 92/sqrt(4000) = 1.5 px.
  EXPECT_NEAR(mean_u, 159.5, 5);
  EXPECT_NEAR(mean_v, 119.5, 4);
  EXPECT_NEAR(left_half, 2000, 150);
}

TEST(ParticleFilter, ZeroParticlesIsAnErrorNamingTheCount) {
  ParticleRng rng(1);
  try {
    uniform_particles(0, {320, 240}, false, rng);
    FAIL() << "zero particles were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("at least 1 particle, got 0"), std::string::npos) << e.what();
  }
}

TEST(ParticleFilter, SystematicResamplingCopiesEachParticleInProportionToItsWeight) {
  ParticleSet set;
  for (int i = 0; i < 8; ++i) set.particles.push_back(Particle{static_cast<double>(i), 0, 0, 0});
  // Weights k/8 for particles 0..3 with k = 4, 2, 2, 0: systematic resampling copies them exactly 4, 2, 2 and 0 times.
  const std::vector<double> w{0.5, 0.25, 0.25, 0, 0, 0, 0, 0};
  ParticleRng rng(9);
  const ParticleSet out = systematic_resample(set, w, rng);
  std::vector<int> copies(8, 0);
  for (const Particle& p : out.particles) ++copies[static_cast<std::size_t>(p.x)];
  EXPECT_EQ(copies, (std::vector<int>{4, 2, 2, 0, 0, 0, 0, 0}));
  for (const Particle& p : out.particles) EXPECT_DOUBLE_EQ(p.weight, 1.0 / 8);
}

TEST(ParticleFilter, WeightedMeanSpreadAndMassMatchHandComputedValues) {
  ParticleSet set;
  set.particles = {{10, 20, 0, 0}, {30, 20, std::numbers::pi / 2, 0}, {100, 100, 0, 0}};
  const std::vector<double> w{0.25, 0.25, 0.5};
  const Estimate e = weighted_mean(set, w, 80, 80);
  // x = 0.25*10 + 0.25*30 + 0.5*100 = 60; y = 0.25*20 + 0.25*20 + 0.5*100 = 60.
  EXPECT_DOUBLE_EQ(e.x, 60);
  EXPECT_DOUBLE_EQ(e.y, 60);
  // Circular mean of headings 0 (weight 0.75) and pi/2 (0.25): atan2(0.25, 0.75).
  EXPECT_NEAR(e.heading, std::atan2(0.25, 0.75), 1e-12);
  // Squared distances 50^2+40^2 = 4100, 30^2+40^2 = 2500, 40^2+40^2 = 3200: 0.25*4100 + 0.25*2500 + 0.5*3200 = 3250.
  EXPECT_NEAR(e.spread, std::sqrt(3250.0), 1e-9);
  // Inside 60 +- 40 on both axes: the second (offsets 30, 40) and the third (40, 40: on the edge, which
  // counts), not the first (offset 50 in x): 0.25 + 0.5.
  EXPECT_DOUBLE_EQ(e.mass_in_box, 0.75);
}

TEST(ParticleFilter, NoEvidenceWeightsBecomeUniform) {
  EXPECT_EQ(normalized_weights({0, 0, 0, 0}), (std::vector<double>{0.25, 0.25, 0.25, 0.25}));
  EXPECT_EQ(normalized_weights({1, 3, NAN, -2}), (std::vector<double>{0.25, 0.75, 0, 0}));
}

TEST(ParticleFilter, CommandedMotionFollowsTheConventionsUpdateInPixels) {
  // Heading pi/2 points up the image (v decreasing), as conventions.md's psi = atan2(-dv, du) says.
  ParticleSet set;
  set.particles = {{100, 100, std::numbers::pi / 2, 1}, {100, 100, 0, 1}};
  ParticleRng rng(1);
  commanded_motion(set, {10, 0.5, 2.0}, {0, 0}, {}, {320, 240}, rng);
  EXPECT_NEAR(set.particles[0].x, 100, 1e-9);
  EXPECT_NEAR(set.particles[0].y, 80, 1e-9);
  EXPECT_NEAR(set.particles[0].heading, std::numbers::pi / 2 + 1.0, 1e-9);
  EXPECT_NEAR(set.particles[1].x, 120, 1e-9);
  EXPECT_NEAR(set.particles[1].y, 100, 1e-9);
  EXPECT_NEAR(set.particles[1].heading, 1.0, 1e-9);
}

TEST(ParticleFilter, CommandedMotionOnTheFloorMovesByTheCameraScale) {
  // A pinhole 2.5 m above the floor with fx = 250: on the plane 0.5 m up, 1 m is 250/2 = 125 px.
  const CameraModel camera =
      CameraModel::from_intrinsics(320, 240, 250, 250, 159.5, 119.5, CameraMounting::kCeiling).with_ceiling_mounting(2.5, {2, 2});
  ParticleSet set;
  set.particles = {{159.5, 119.5, 0, 1}};
  ParticleRng rng(1);
  commanded_motion(set, {0.2, 0, 1.0}, {0, 0}, {&camera, 0.5}, {320, 240}, rng);
  EXPECT_NEAR(set.particles[0].x, 159.5 + 0.2 * 125, 1e-6);
  EXPECT_NEAR(set.particles[0].y, 119.5, 1e-6);
}

// Draws around proposals land near them, in proportion to their weights; a proposal of weight 0 is
// never used, and without any proposal of positive weight nothing changes.
TEST(ParticleFilter, DrawsAroundProposalsLandNearThemInProportionToTheirWeights) {
  ParticleRng rng(5);
  ParticleSet set = uniform_particles(1000, {640, 480}, true, rng);
  const ParticleSet before = set;
  ParticleSet proposals;
  proposals.particles = {{100, 100, 1.0, 3.0}, {500, 400, -2.0, 1.0}, {320, 240, 0.0, 0.0}};
  reseed_around(set, proposals, 0.2, 2.0, 0.1, {640, 480}, rng);
  int near_first = 0, near_second = 0, near_zero = 0, changed = 0;
  for (std::size_t i = 0; i < set.particles.size(); ++i) {
    const Particle& p = set.particles[i];
    if (p.x == before.particles[i].x && p.y == before.particles[i].y) continue;
    ++changed;
    if (std::hypot(p.x - 100, p.y - 100) < 8 && std::abs(p.heading - 1.0) < 0.4) ++near_first;
    if (std::hypot(p.x - 500, p.y - 400) < 8 && std::abs(p.heading + 2.0) < 0.4) ++near_second;
    if (std::hypot(p.x - 320, p.y - 240) < 8) ++near_zero;
  }
  EXPECT_EQ(changed, 200);
  EXPECT_EQ(near_first + near_second, changed) << "every draw within 4 sigma of a proposal";
  EXPECT_NEAR(near_first / static_cast<double>(changed), 0.75, 0.08);
  EXPECT_EQ(near_zero, 0);
  ParticleSet unchanged = before;
  proposals.particles = {{320, 240, 0.0, 0.0}};
  reseed_around(unchanged, proposals, 0.2, 2.0, 0.1, {640, 480}, rng);
  for (std::size_t i = 0; i < unchanged.particles.size(); ++i) EXPECT_EQ(unchanged.particles[i].x, before.particles[i].x);
}

// The seed's claim (B1): particles with the wrong orientation drift away from the robot and only those
// with the right one survive. The robot drives a known arc; the weights are a Gaussian likelihood of
// the true position only (no heading measurement), so the heading comes from the motion model alone.
TEST(ParticleFilter, RobotFilterRecoversItsHeadingFromCommandedMotion) {
  const ImageArea area{320, 240};
  ParticleRng rng(21);
  ParticleSet set = uniform_particles(1000, area, true, rng);
  double u = 80, v = 180, psi = 0.8;  // the truth, unknown to the filter; its arc stays inside the image
  const CommandedMotion m{30, 0.2, 1.0 / 15};
  Estimate e;
  for (int k = 0; k < 60; ++k) {
    u += m.speed * std::cos(psi) * m.dt;
    v -= m.speed * std::sin(psi) * m.dt;
    psi += m.turn_rate * m.dt;
    commanded_motion(set, m, {1.0, 0.05}, {}, area, rng);
    std::vector<double> w;
    for (const Particle& p : set.particles) w.push_back(std::exp(-(std::pow(p.x - u, 2) + std::pow(p.y - v, 2)) / (2 * 4.0 * 4.0)));
    w = normalized_weights(w);
    e = weighted_mean(set, w, 20, 20);
    set = systematic_resample(set, w, rng);
  }
  const double heading_error = std::fabs(std::remainder(e.heading - psi, 2 * std::numbers::pi));
  EXPECT_LT(heading_error, 10 * std::numbers::pi / 180) << "estimated " << e.heading << " rad, true " << psi << " rad";
  EXPECT_LT(std::hypot(e.x - u, e.y - v), 3.0);
}

}  // namespace
}  // namespace percept::tracking
