#include "hungarian.hpp"

#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace percept::tracking {

namespace {

// A forbidden pair costs one unit of a first, dominating component instead of a big finite number:
// the comparison is exact, and costs of any magnitude keep their precision in the second component.
struct LexCost {
  std::int64_t forbidden = 0;
  double cost = 0.0;

  LexCost operator+(const LexCost& o) const { return {forbidden + o.forbidden, cost + o.cost}; }
  LexCost operator-(const LexCost& o) const { return {forbidden - o.forbidden, cost - o.cost}; }
  LexCost& operator+=(const LexCost& o) { return *this = *this + o; }
  LexCost& operator-=(const LexCost& o) { return *this = *this - o; }
  bool operator<(const LexCost& o) const { return forbidden != o.forbidden ? forbidden < o.forbidden : cost < o.cost; }
  bool operator==(const LexCost& o) const { return forbidden == o.forbidden && cost == o.cost; }
};

// Larger than any reduced cost: those stay within a few multiples of the matrix size.
constexpr LexCost kUnreached{std::int64_t{1} << 60, 0.0};

// Shortest augmenting paths with row and column potentials (1-based, column 0 is the path's root).
// Needs rows <= cols; every row ends up with a column.
std::vector<int> solve_wide(int n, int m, const std::vector<LexCost>& a) {
  std::vector<LexCost> u(n + 1), v(m + 1);
  std::vector<int> row_of(m + 1, 0), way(m + 1, 0);
  for (int i = 1; i <= n; ++i) {
    row_of[0] = i;
    int j0 = 0;
    std::vector<LexCost> minv(m + 1, kUnreached);
    std::vector<char> used(m + 1, 0);
    do {
      used[j0] = 1;
      const int i0 = row_of[j0];
      LexCost delta = kUnreached;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const LexCost cur = a[(i0 - 1) * m + (j - 1)] - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        // On a tie, a free column ends the search at once: earlier rows keep their columns.
        const bool tie_to_free = minv[j] == delta && j1 != 0 && row_of[j1] != 0 && row_of[j] == 0;
        if (minv[j] < delta || tie_to_free) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (used[j]) {
          u[row_of[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (row_of[j0] != 0);
    do {
      const int j1 = way[j0];
      row_of[j0] = row_of[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> col_of(n, -1);
  for (int j = 1; j <= m; ++j)
    if (row_of[j] != 0) col_of[row_of[j] - 1] = j - 1;
  return col_of;
}

}  // namespace

CostMatrix::CostMatrix(int rows, int cols, double fill) : rows_(rows), cols_(cols) {
  if (rows < 0 || cols < 0) throw std::invalid_argument("a cost matrix cannot have a negative size");
  values_.assign(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols), fill);
}

std::vector<int> min_cost_assignment(const CostMatrix& costs) {
  const int rows = costs.rows(), cols = costs.cols();
  std::vector<int> col_of(rows, -1);
  if (rows == 0 || cols == 0) return col_of;
  // The solver wants at most as many rows as columns: solve the transpose of a tall matrix.
  const bool transpose = rows > cols;
  const int n = transpose ? cols : rows, m = transpose ? rows : cols;
  std::vector<LexCost> a(static_cast<std::size_t>(n) * static_cast<std::size_t>(m));
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      const double c = transpose ? costs(j, i) : costs(i, j);
      if (std::isinf(c) && c < 0) throw std::invalid_argument("a cost of -inf has no minimum-cost assignment");
      a[i * m + j] = CostMatrix::allowed(c) ? LexCost{0, c} : LexCost{1, 0.0};
    }
  }
  const std::vector<int> solved = solve_wide(n, m, a);
  for (int i = 0; i < n; ++i) {
    const int j = solved[i];
    const int r = transpose ? j : i, c = transpose ? i : j;
    if (CostMatrix::allowed(costs(r, c))) col_of[r] = c;
  }
  return col_of;
}

}  // namespace percept::tracking
