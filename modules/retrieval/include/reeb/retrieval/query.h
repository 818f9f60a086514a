#pragma once
/// \file
/// Queries against an index: loading the signatures, ranking by the Reeb
/// pattern partial similarity or by the D2 baseline, leave-one-out rankings
/// of a collection (for the classified-collection measures).

#include <string>
#include <vector>

#include "reeb/retrieval/index.h"
#include "reeb/retrieval/signature.h"
#include "reeb/retrieval/similarity.h"

namespace reeb::retrieval {

/// Which similarity ranks the results.
enum class Method { reeb, d2 };

/// "reeb" or "d2"; throws InvalidInputError otherwise.
Method parse_method(const std::string& name);

/// The usable rows of an index.
struct LoadedSignatures {
  std::vector<std::string> paths;             ///< canonical paths, index order
  std::vector<ShapeSignature> signatures;     ///< same order
  std::size_t failed = 0;                     ///< rows whose indexing failed (not loaded)
  std::size_t stale = 0;                      ///< rows of another signature format (re-run index)
};

/// Reads every ok row of the current signature format. O(index size).
LoadedSignatures load_signatures(const ShapeIndex& index);

/// Score of `target` for `query`: S(m*) of eq. 7.20 (reeb, with its
/// matches) or 1 - L1(D2) / 2 (d2, no matches). Throws InvalidInputError when
/// a signature lacks what the method needs.
Similarity score_pair(const ShapeSignature& query, const ShapeSignature& target, Method method,
                      const SimilarityParams& params = {});

/// All targets ranked by decreasing score_pair() (ties by index).
std::vector<RankedResult> rank(const ShapeSignature& query, const std::vector<ShapeSignature>& targets, Method method,
                               const SimilarityParams& params = {});

/// Leave-one-out: for each model i, the other models ranked for query i.
/// O(n^2) comparisons (the evaluation protocol itself is quadratic).
std::vector<std::vector<int>> leave_one_out(const std::vector<ShapeSignature>& signatures, Method method,
                                            const SimilarityParams& params = {});

}  // namespace reeb::retrieval
