#pragma once
/// \file
/// Partial similarity of two shape signatures by Reeb pattern unfolding
/// (thesis §7.4): homologous Reeb pattern pairs (same structural signature),
/// simultaneous expansion of common sub-graphs of the dual Reeb graphs,
/// Hungarian matching of the charts inside matched patterns, and the score
/// S(m) of eq. 7.20 of the best mapping.

#include <array>
#include <cstddef>
#include <vector>

#include "reeb/retrieval/signature.h"

namespace reeb::retrieval {

/// Parameters of partial_similarity().
struct SimilarityParams {
  double alpha = 4;    ///< α of eq. 7.20 (thesis: 4, after training)
  int max_seeds = 32;  ///< homologous pattern pairs expanded per comparison (the best by root-chart similarity)
  bool restart = true; ///< when an expansion stops, restart it from the next wholly unvisited homologous pattern
                       ///< pair (§7.4.2 step 1); false = one seed pair per mapping (the first session's behaviour)
};

/// A pair of matched charts (query chart id, target chart id).
struct ChartMatch {
  int query = -1;
  int target = -1;
  double similarity = 0;  ///< 1 - L_N1 of their stretching signatures (eq. 7.19)
};

/// The best mapping found.
struct Similarity {
  double score = 0;                            ///< S(m*) of eq. 7.20, in [0, 1]
  std::vector<ChartMatch> matches;             ///< matched chart pairs, by query chart
  std::vector<std::array<int, 2>> patterns;    ///< matched (query, target) pattern indices
  int seeds = 0;                               ///< mappings m expanded
};

/// Partial similarity of `query` to `target` (not symmetric: S is normalised
/// by the query's dual graph size |R_q|). Each seed m is a pair of homologous
/// Reeb patterns (identical (n_D, n_A)) or the pair of charts at the global
/// minima; the expansion visits both dual graphs simultaneously from the
/// seed, matching at each node the neighbours in the same position (below /
/// above the shared lower / upper node) that have the same chart type and
/// dual degree (Hungarian on 1 - L_N1 among them); when two matched charts
/// root homologous patterns, their charts are matched by two Hungarian runs
/// (disks, annuli) and the expansion does not enter them again. Returns the
/// mapping of largest S(m) = sum over matched pairs (1 - L_N1)^α / |R_q|.
/// O(seeds · charts · d^3) with d the largest group of candidates.
Similarity partial_similarity(const ShapeSignature& query, const ShapeSignature& target,
                              const SimilarityParams& params = {});

/// One ranked result.
struct RankedResult {
  std::size_t index = 0;  ///< index into the target list
  Similarity similarity;
};

/// Compares `query` with every target and sorts by decreasing score (ties by index).
std::vector<RankedResult> rank_targets(const ShapeSignature& query, const std::vector<ShapeSignature>& targets,
                                       const SimilarityParams& params = {});

}  // namespace reeb::retrieval
