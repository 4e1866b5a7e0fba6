// Minimum-cost assignment between the rows and columns of a rectangular cost matrix (Kuhn–Munkres
// with shortest augmenting paths, as in Jonker–Volgenant). Shared by the CLEAR MOT evaluation and the
// trackers that associate detections with tracks.
//
// Pairs may be forbidden (cost +inf or NaN). The result first pairs as many rows with columns as the
// allowed pairs permit, and among those pairings has the least total cost: the same answer as
// py-motmetrics' solvers, which give forbidden pairs a cost larger than any complete assignment.
#pragma once

#include <limits>
#include <vector>

namespace percept::tracking {

inline constexpr double kForbidden = std::numeric_limits<double>::infinity();

class CostMatrix {
 public:
  CostMatrix() = default;
  CostMatrix(int rows, int cols, double fill = kForbidden);

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  double& operator()(int row, int col) { return values_[row * cols_ + col]; }
  double operator()(int row, int col) const { return values_[row * cols_ + col]; }
  static bool allowed(double cost) { return cost < kForbidden; }  // false for +inf and NaN

 private:
  int rows_ = 0, cols_ = 0;
  std::vector<double> values_;
};

// For each row, the column assigned to it, or -1. Deterministic: the answer depends only on the
// matrix. When optima tie, the lines of the shorter side are placed in index order and each takes
// the lowest free line of the other side among its equally cheap choices, so an all-equal matrix
// pairs row i with column i. Throws std::invalid_argument for a cost of -inf.
std::vector<int> min_cost_assignment(const CostMatrix& costs);

}  // namespace percept::tracking
