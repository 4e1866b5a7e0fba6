#include "table_accumulator.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace percept::fusion {

TableAccumulator::TableAccumulator(int bins)
    : sums_(static_cast<std::size_t>(bins), std::vector<double>(static_cast<std::size_t>(bins), 0.0)),
      counts_(static_cast<std::size_t>(bins), 0) {}

void TableAccumulator::add_table(const LikelihoodTable& t) {
  if (t.rows.size() != sums_.size())
    throw std::invalid_argument(fmt::format("cannot continue a {}-bin table with {} bins", t.rows.size(), sums_.size()));
  for (std::size_t k = 0; k < sums_.size(); ++k) {
    const std::int64_t n = k < t.samples.size() ? t.samples[k] : 0;
    for (std::size_t i = 0; i < sums_[k].size(); ++i) sums_[k][i] += t.rows[k][i] * static_cast<double>(n);
    counts_[k] += n;
  }
}

void TableAccumulator::add(int true_bin, const Evidence& e) {
  if (true_bin < 0 || static_cast<std::size_t>(true_bin) >= sums_.size() || e.p.size() != sums_.size())
    throw std::invalid_argument(
        fmt::format("a histogram of {} bins for true bin {} does not fit a {}-bin table", e.p.size(), true_bin, sums_.size()));
  auto& row = sums_[static_cast<std::size_t>(true_bin)];
  for (std::size_t i = 0; i < row.size(); ++i) row[i] += e.p[i];
  ++counts_[static_cast<std::size_t>(true_bin)];
}

LikelihoodTable TableAccumulator::table() const {
  LikelihoodTable t{sums_, counts_};
  for (std::size_t k = 0; k < t.rows.size(); ++k)
    for (double& v : t.rows[k]) v = counts_[k] > 0 ? v / static_cast<double>(counts_[k]) : 0.0;
  return t;
}

std::int64_t TableAccumulator::total() const {
  std::int64_t n = 0;
  for (auto c : counts_) n += c;
  return n;
}

}  // namespace percept::fusion
