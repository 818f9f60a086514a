#pragma once
/// \file
/// Optimal assignment (Kuhn-Munkres / Hungarian algorithm, Munkres 1957),
/// used for the intra-pattern chart matching of thesis §7.4.3.

#include <vector>

namespace reeb::retrieval {

/// An assignment of rows to columns.
struct Assignment {
  std::vector<int> row_to_col;  ///< #rows: matched column, -1 when the row is left out (rows > cols)
  double total = 0;             ///< sum of the scores of the matched cells
};

/// Assignment maximising (maximize = true) or minimising the sum of
/// `score[r * cols + c]` over a matching of size min(rows, cols) (every row
/// matched when rows <= cols, every column otherwise). Scores must be finite
/// (throws InvalidInputError otherwise or on a size mismatch).
/// O(min(r,c)^2 * max(r,c)) time, O(r * c) memory.
Assignment solve_assignment(const std::vector<double>& score, int rows, int cols, bool maximize = true);

}  // namespace reeb::retrieval
