// The assignment solver against exhaustive search: the expectation is the definition itself (as many
// allowed pairs as possible, then the least total cost), enumerated over every partial matching.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tracking/hungarian.hpp"

namespace percept::tracking {
namespace {

using ::testing::ElementsAre;

struct Best {
  int pairs = -1;
  double cost = 0;
};

// Every row either takes a free column or stays unpaired.
void brute_force(const CostMatrix& m, int row, std::vector<char>& used, int pairs, double cost, Best& best) {
  if (row == m.rows()) {
    if (pairs > best.pairs || (pairs == best.pairs && cost < best.cost)) best = {pairs, cost};
    return;
  }
  brute_force(m, row + 1, used, pairs, cost, best);
  for (int c = 0; c < m.cols(); ++c) {
    if (used[c] || !CostMatrix::allowed(m(row, c))) continue;
    used[c] = 1;
    brute_force(m, row + 1, used, pairs + 1, cost + m(row, c), best);
    used[c] = 0;
  }
}

TEST(Hungarian, MatchesExhaustiveSearchOnRandomSmallMatricesWithForbiddenPairs) {
  std::mt19937 rng(20240611);
  std::uniform_int_distribution<int> size(0, 6);
  std::uniform_real_distribution<double> value(-5.0, 10.0), coin(0.0, 1.0);
  for (int trial = 0; trial < 3000; ++trial) {
    CostMatrix m(size(rng), size(rng));
    const double forbidden_share = coin(rng) * 0.8;
    const bool integer_costs = trial % 3 == 0;  // many ties
    for (int r = 0; r < m.rows(); ++r)
      for (int c = 0; c < m.cols(); ++c) {
        if (coin(rng) < forbidden_share)
          m(r, c) = trial % 2 ? kForbidden : std::nan("");
        else
          m(r, c) = integer_costs ? std::round(value(rng) / 3) : value(rng);
      }
    Best best;
    std::vector<char> used(m.cols(), 0);
    brute_force(m, 0, used, 0, 0.0, best);

    const std::vector<int> got = min_cost_assignment(m);
    ASSERT_EQ(got.size(), static_cast<std::size_t>(m.rows()));
    int pairs = 0;
    double cost = 0;
    std::vector<char> taken(m.cols(), 0);
    for (int r = 0; r < m.rows(); ++r) {
      if (got[r] < 0) continue;
      ASSERT_LT(got[r], m.cols());
      ASSERT_FALSE(taken[got[r]]) << "column " << got[r] << " assigned twice, trial " << trial;
      ASSERT_TRUE(CostMatrix::allowed(m(r, got[r]))) << "forbidden pair used, trial " << trial;
      taken[got[r]] = 1;
      ++pairs;
      cost += m(r, got[r]);
    }
    ASSERT_EQ(pairs, best.pairs) << "trial " << trial << ", " << m.rows() << "x" << m.cols();
    ASSERT_NEAR(cost, best.cost, 1e-9) << "trial " << trial << ", " << m.rows() << "x" << m.cols();
  }
}

TEST(Hungarian, PrefersMorePairsOverALowerTotalCost) {
  CostMatrix m(2, 2);
  m(0, 0) = 1;
  m(0, 1) = 50;
  m(1, 0) = 1;  // (1, 1) forbidden: the only way to pair both rows costs 51
  EXPECT_THAT(min_cost_assignment(m), ElementsAre(1, 0));
}

TEST(Hungarian, LeavesEveryRowUnpairedWhenEveryPairIsForbidden) {
  EXPECT_THAT(min_cost_assignment(CostMatrix(3, 2)), ElementsAre(-1, -1, -1));
  EXPECT_TRUE(min_cost_assignment(CostMatrix(0, 4)).empty());
  EXPECT_THAT(min_cost_assignment(CostMatrix(2, 0)), ElementsAre(-1, -1));
}

TEST(Hungarian, EqualCostsPairRowIWithColumnIWhateverTheShape) {
  EXPECT_THAT(min_cost_assignment(CostMatrix(4, 4, 0.5)), ElementsAre(0, 1, 2, 3));
  EXPECT_THAT(min_cost_assignment(CostMatrix(3, 5, 0.5)), ElementsAre(0, 1, 2));
  EXPECT_THAT(min_cost_assignment(CostMatrix(5, 3, 0.5)), ElementsAre(0, 1, 2, -1, -1));
}

TEST(Hungarian, RejectsMinusInfinity) {
  CostMatrix m(1, 1, -std::numeric_limits<double>::infinity());
  EXPECT_THROW(min_cost_assignment(m), std::invalid_argument);
}

}  // namespace
}  // namespace percept::tracking
