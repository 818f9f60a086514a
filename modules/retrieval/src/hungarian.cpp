#include "reeb/retrieval/hungarian.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "reeb/mesh/errors.h"

namespace reeb::retrieval {

Assignment solve_assignment(const std::vector<double>& score, int rows, int cols, bool maximize) {
  if (rows < 0 || cols < 0 || score.size() != static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols))
    throw InvalidInputError("solve_assignment: score has " + std::to_string(score.size()) + " cells, expected " +
                            std::to_string(rows) + " x " + std::to_string(cols));
  for (double s : score)
    if (!std::isfinite(s)) throw InvalidInputError("solve_assignment: non-finite score");
  Assignment out;
  out.row_to_col.assign(static_cast<std::size_t>(rows), -1);
  if (rows == 0 || cols == 0) return out;

  // Shortest augmenting paths with potentials on an n x m cost matrix, n <= m
  // (transposed when rows > cols). 1-based arrays, column 0 is the sentinel.
  const bool transposed = rows > cols;
  const int n = transposed ? cols : rows, m = transposed ? rows : cols;
  auto cost = [&](int i, int j) {  // i in [1,n], j in [1,m]
    int r = transposed ? j - 1 : i - 1, c = transposed ? i - 1 : j - 1;
    double s = score[static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c)];
    return maximize ? -s : s;
  };
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(static_cast<std::size_t>(n) + 1, 0), v(static_cast<std::size_t>(m) + 1, 0);
  std::vector<int> p(static_cast<std::size_t>(m) + 1, 0), way(static_cast<std::size_t>(m) + 1, 0);
  std::vector<double> minv(static_cast<std::size_t>(m) + 1);
  std::vector<char> used(static_cast<std::size_t>(m) + 1);
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::fill(minv.begin(), minv.end(), inf);
    std::fill(used.begin(), used.end(), 0);
    do {
      used[static_cast<std::size_t>(j0)] = 1;
      int i0 = p[static_cast<std::size_t>(j0)], j1 = 0;
      double delta = inf;
      for (int j = 1; j <= m; ++j) {
        auto J = static_cast<std::size_t>(j);
        if (used[J]) continue;
        double cur = cost(i0, j) - u[static_cast<std::size_t>(i0)] - v[J];
        if (cur < minv[J]) {
          minv[J] = cur;
          way[J] = j0;
        }
        if (minv[J] < delta) {
          delta = minv[J];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        auto J = static_cast<std::size_t>(j);
        if (used[J]) {
          u[static_cast<std::size_t>(p[J])] += delta;
          v[J] -= delta;
        } else {
          minv[J] -= delta;
        }
      }
      j0 = j1;
    } while (p[static_cast<std::size_t>(j0)] != 0);
    do {
      int j1 = way[static_cast<std::size_t>(j0)];
      p[static_cast<std::size_t>(j0)] = p[static_cast<std::size_t>(j1)];
      j0 = j1;
    } while (j0);
  }
  for (int j = 1; j <= m; ++j) {
    int i = p[static_cast<std::size_t>(j)];
    if (i == 0) continue;
    int r = transposed ? j - 1 : i - 1, c = transposed ? i - 1 : j - 1;
    out.row_to_col[static_cast<std::size_t>(r)] = c;
    out.total += score[static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c)];
  }
  return out;
}

}  // namespace reeb::retrieval
