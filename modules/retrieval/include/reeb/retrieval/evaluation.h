#pragma once
/// \file
/// Retrieval performance measures: NDCG with graded relevance (thesis §7.5,
/// the SHREC 2007 partial-retrieval protocol) and its gain (eq. 7.21), and
/// the classified-collection measures of the Princeton Shape Benchmark
/// (Shilane et al. 2004): nearest neighbour, first tier, second tier, DCG.

#include <vector>

namespace reeb::retrieval {

/// Relevance grades of the SHREC 2007 partial track.
inline constexpr int kHighlyRelevant = 2;
inline constexpr int kMarginallyRelevant = 1;
inline constexpr int kNotRelevant = 0;

/// NDCG vector of one ranked list: `ranked_grades[i]` is the relevance grade
/// (>= 0) of the result at rank i+1. DCG[1] = G[1], DCG[i] = DCG[i-1] +
/// G[i] / log2(i); NDCG[i] = DCG[i] / IDCG[i], IDCG being the DCG of the same
/// grades sorted in decreasing order (NDCG[i] = 0 where IDCG[i] = 0).
/// Entries are in [0, 1]. Throws InvalidInputError on a negative grade.
/// O(n log n).
std::vector<double> ndcg(const std::vector<int>& ranked_grades);

/// Mean of several NDCG vectors of the same length (the average NDCG curve of
/// a query set). Throws InvalidInputError on empty input or length mismatch.
std::vector<double> mean_curve(const std::vector<std::vector<double>>& curves);

/// NDCG vector gain of curve A over curve B, thesis eq. 7.21:
/// sum_i (A[i] - B[i]) / sum_i B[i]. Throws InvalidInputError on a length
/// mismatch or when B sums to zero. O(n).
double ndcg_gain(const std::vector<double>& a, const std::vector<double>& b);

/// Classified-collection measures, averaged over queries, each in [0, 1].
struct ClassifiedMeasures {
  double nearest_neighbor = 0;  ///< fraction of queries whose top result shares their class
  double first_tier = 0;        ///< mean recall in the top |C|-1 results
  double second_tier = 0;       ///< mean recall in the top 2(|C|-1) results
  double dcg = 0;               ///< mean normalised DCG (binary relevance: same class)
  int queries = 0;              ///< queries counted (models whose class has >= 2 members)
};

/// Measures with every model as a query: `rankings[q]` lists the other
/// models (indices into `labels`, query excluded) from most to least
/// similar; `labels[i]` is the class of model i. Queries whose class has no
/// other member are not counted. Throws InvalidInputError when a ranking
/// contains the query itself, an index out of range, or a duplicate.
/// O(sum of ranking lengths).
ClassifiedMeasures classified_measures(const std::vector<std::vector<int>>& rankings, const std::vector<int>& labels);

}  // namespace reeb::retrieval
