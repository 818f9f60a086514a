#pragma once
/// \file
/// The global-descriptor baseline: D2 shape distribution (Osada, Funkhouser,
/// Chazelle, Dobkin 2002), the histogram of Euclidean distances between
/// random pairs of surface points sampled uniformly by area.

#include <cstdint>
#include <vector>

#include "reeb/mesh/mesh.h"

namespace reeb::retrieval {

/// Parameters of compute_d2().
struct D2Params {
  int bins = 64;                 ///< histogram bins over [0, range_over_mean * mean distance]
  int pairs = 1 << 16;           ///< random point pairs (Osada et al. use 1024^2; 64K is stable to ~1%)
  double range_over_mean = 3.0;  ///< histogram range in units of the mean pair distance (scale invariance)
  std::uint64_t seed = 1;        ///< seed of the sampler (same seed, same histogram)
};

/// D2 histogram of `mesh`, normalised to sum 1; distances are divided by
/// their mean so the descriptor is scale invariant, and distances beyond the
/// range fall into the last bin. Throws InvalidInputError for a mesh without
/// faces of positive area or invalid params. O(F + pairs * log F).
std::vector<double> compute_d2(const Mesh& mesh, const D2Params& params = {});

/// L1 distance between two D2 histograms of the same size, in [0, 2].
/// Throws InvalidInputError on a size mismatch. O(bins).
double d2_distance(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace reeb::retrieval
