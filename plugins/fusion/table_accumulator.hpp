// Training one likelihood table (algorithms.md §A6): each normalized histogram observed while the
// speaker stood in bin k is added to row k; the table is the mean per row, so row k estimates
// p(E | S_k). A row never trained stays zeros with 0 samples (the fusion rules' smoothing decides
// what it means). Tables read back from a file continue the sums (mean · samples).
#pragma once

#include "evidence.hpp"
#include "likelihood_tables.hpp"

namespace percept::fusion {

class TableAccumulator {
 public:
  explicit TableAccumulator(int bins = 18);
  // Continues the sums of a table trained before.
  void add_table(const LikelihoodTable& t);
  void add(int true_bin, const Evidence& e);
  LikelihoodTable table() const;
  std::int64_t total() const;

 private:
  Matrix sums_;
  std::vector<std::int64_t> counts_;
};

}  // namespace percept::fusion
