#include "compare_bootstrap.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace percept::cli {

namespace {

double difference(const std::vector<PairedUnit>& units, const std::vector<std::size_t>& pick) {
  double na = 0, da = 0, nb = 0, db = 0;
  for (std::size_t i : pick) {
    na += units[i].num_a, da += units[i].den_a;
    nb += units[i].num_b, db += units[i].den_b;
  }
  return da > 0 && db > 0 ? nb / db - na / da : NAN;
}

double percentile(const std::vector<double>& sorted, double q) {
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (pos - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

}  // namespace

DifferenceInterval paired_bootstrap(const std::vector<PairedUnit>& units, int resamples, std::uint64_t seed, double level) {
  DifferenceInterval out;
  std::vector<std::size_t> all(units.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  out.difference = difference(units, all);
  out.lo = out.hi = NAN;
  if (units.empty()) return out;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> draw(0, units.size() - 1);
  std::vector<double> diffs;
  std::vector<std::size_t> pick(units.size());
  for (int r = 0; r < resamples; ++r) {
    for (auto& p : pick) p = draw(rng);
    const double d = difference(units, pick);
    if (std::isfinite(d)) diffs.push_back(d);
  }
  out.resamples = static_cast<int>(diffs.size());
  if (diffs.empty()) return out;
  std::sort(diffs.begin(), diffs.end());
  out.lo = percentile(diffs, 0.5 * (1 - level));
  out.hi = percentile(diffs, 1 - 0.5 * (1 - level));
  return out;
}

}  // namespace percept::cli
