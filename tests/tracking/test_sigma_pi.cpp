// Sigma-Pi (seed 001, eqs. 4-7) against values computed by hand, and the node's combination modes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>

#include "percept/harness.hpp"
#include "percept/messages/pose.hpp"
#include "tracking/sigma_pi.hpp"

namespace percept::tracking {
namespace {

// NodeHarness finds node types on the plugin path.
[[maybe_unused]] const int kPluginPath = setenv("PERCEPT_PLUGIN_PATH", PERCEPT_PLUGIN_DIR, 1);

const CueActivations kA{0.9, 0.5, 0.2, 0.1};

TEST(SigmaPi, ActivationIsOneHalfAtTheThresholdAndNearZeroForNothingSeen) {
  EXPECT_DOUBLE_EQ(activation(0.5, 10, 0.5), 0.5);
  EXPECT_NEAR(activation(0.0, 10, 0.5), 1 / (1 + std::exp(5.0)), 1e-15);  // 0.00669
  EXPECT_LT(activation(0.0, 10, 0.5), 0.007);
  EXPECT_GT(activation(1.0, 10, 0.5), 0.993);
  // The seed's eq. 5 without a threshold gives 0.5 for x = 0: the reason for x0 (sigma_pi.hpp).
  EXPECT_DOUBLE_EQ(activation(0.0, 10, 0.0), 0.5);
}

TEST(SigmaPi, FourteenTermsInTheDocumentedOrder) {
  const auto& t = sigma_pi_terms();
  EXPECT_EQ(t[0], (std::vector<int>{0}));
  EXPECT_EQ(t[4], (std::vector<int>{0, 1}));
  EXPECT_EQ(t[9], (std::vector<int>{2, 3}));
  EXPECT_EQ(t[10], (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(t[13], (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(term_name(11, {"color", "shape", "motion", "nn"}), "color*shape*nn");
}

TEST(SigmaPi, WeightOfEquationFourMatchesAHandComputedSum) {
  TermValues alpha;
  alpha.fill(1.0);
  // Linear 0.9 + 0.5 + 0.2 + 0.1 = 1.7; pairs 0.45 + 0.18 + 0.09 + 0.10 + 0.05 + 0.02 = 0.89;
  // triples 0.09 + 0.045 + 0.018 + 0.01 = 0.163. Total 2.753.
  EXPECT_NEAR(sigma_pi_weight(alpha, kA), 2.753, 1e-12);
  alpha.fill(0.0);
  alpha[5] = 2.0;  // the (color, motion) pair alone: 2 * 0.9 * 0.2
  EXPECT_NEAR(sigma_pi_weight(alpha, kA), 0.36, 1e-12);
}

TEST(SigmaPi, SumAndProductAblationsMatchHandComputedValues) {
  TermValues alpha;
  alpha.fill(0.0);
  alpha[0] = 1, alpha[1] = 2, alpha[2] = 3, alpha[3] = 4;
  EXPECT_NEAR(weighted_sum_weight(alpha, kA), 0.9 + 1.0 + 0.6 + 0.4, 1e-12);
  EXPECT_NEAR(product_weight(kA), 0.009, 1e-15);
}

TEST(SigmaPi, HebbianStepMatchesAHandComputedUpdate) {
  TermValues alpha;
  alpha.fill(1.0);
  std::array<bool, kSigmaPiTerms> adaptive;
  adaptive.fill(true);
  adaptive[2] = false;  // motion fixed
  const TermValues next = hebbian_update(alpha, kA, 0.1, 0.1, adaptive);
  // Term activations sum to 2.753. Colour (T = 0.9): f = (2.753 - 0.9) * 0.9 = 1.6677, so
  // alpha = 0.9 * 1 + 0.1 * (1.6677 + 0.1) = 1.07677.
  EXPECT_NEAR(next[0], 1.07677, 1e-12);
  // (color, shape) (T = 0.45): f = (2.753 - 0.45) * 0.45 = 1.03635: alpha = 0.9 + 0.113635 = 1.013635.
  EXPECT_NEAR(next[4], 1.013635, 1e-12);
  // (shape, motion, nn) (T = 0.01): f = 2.743 * 0.01 = 0.02743: alpha = 0.9 + 0.012743 = 0.912743.
  EXPECT_NEAR(next[13], 0.912743, 1e-12);
  EXPECT_DOUBLE_EQ(next[2], 1.0) << "a fixed term keeps its reliability";
}

ParticleSet scored(std::vector<double> values) {
  ParticleSet s;
  for (std::size_t i = 0; i < values.size(); ++i) s.particles.push_back(Particle{10.0 * static_cast<double>(i), 0, 0, values[i]});
  return s;
}

TEST(SigmaPiNode, CombinesFourCueSetsParticleByParticle) {
  NodeHarness h("sigma_pi", {{"gain", "10"}, {"threshold", "0.5"}, {"epsilon", "0"}});
  // Particle 0 sees cue values giving activations ~1 on every cue, particle 1 ~0 on every cue.
  for (const char* cue : {"color", "shape", "motion", "nn"}) h.feed(cue, 0, scored({1.0, 0.0}));
  h.run();
  const auto out = h.values<ParticleSet>("weights");
  ASSERT_EQ(out.size(), 1u);
  ASSERT_EQ(out[0].particles.size(), 2u);
  const double hi = activation(1.0, 10, 0.5), lo = activation(0.0, 10, 0.5);
  // All 14 alphas 1: 4 A + 6 A^2 + 4 A^3.
  EXPECT_NEAR(out[0].particles[0].weight, 4 * hi + 6 * hi * hi + 4 * hi * hi * hi, 1e-12);
  EXPECT_NEAR(out[0].particles[1].weight, 4 * lo + 6 * lo * lo + 4 * lo * lo * lo, 1e-12);
  EXPECT_DOUBLE_EQ(out[0].particles[1].x, 10.0) << "positions pass through in order";
}

TEST(SigmaPiNode, ProductOverConnectedCuesOnly) {
  NodeHarness h("sigma_pi", {{"combination", "product"}});
  h.feed("color", 0, scored({1.0}));
  h.feed("motion", 0, scored({0.5}));
  h.run();
  EXPECT_NEAR(h.values<ParticleSet>("weights")[0].particles[0].weight, activation(1.0, 10, 0.5) * 0.5, 1e-12);
}

TEST(SigmaPiNode, CueSetsOfDifferentSizesAreAnErrorNamingThePort) {
  NodeHarness h("sigma_pi");
  h.feed("color", 0, scored({1.0, 0.0}));
  h.feed("shape", 0, scored({1.0}));
  try {
    h.run();
    FAIL() << "mismatched cue sets were accepted";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("input 'shape' scores 1 particles"));
  }
}

TEST(SigmaPiNode, UnknownFixedTermIsAnErrorListingTheForm) {
  NodeHarness h("sigma_pi", {{"fixed", "[motoin]"}});
  h.feed("color", 0, scored({1.0}));
  try {
    h.run();
    FAIL() << "an unknown term was accepted";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("no term 'motoin'"));
  }
}

}  // namespace
}  // namespace percept::tracking
