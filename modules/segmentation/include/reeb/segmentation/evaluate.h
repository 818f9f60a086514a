#pragma once
/// \file
/// Evaluation of mesh segmentations against reference (human) segmentations
/// with the metrics of the Princeton Segmentation Benchmark (Chen, Golovinskiy,
/// Funkhouser 2009, "A Benchmark for 3D Mesh Segmentation"), computed as that
/// benchmark's own `segEval` program computes them, and `.seg` file I/O.
///
/// All metrics are errors in [0, 1] (Cut Discrepancy in [0, inf)): 0 means the
/// two segmentations agree. What is weighted how follows the benchmark code:
/// - Cut Discrepancy: over mesh *vertices* on cut edges, graph (Dijkstra) distance
///   through Euclidean edge lengths, normalized by the area-weighted mean distance
///   of face centroids to the area-weighted surface centroid.
/// - Hamming distance and its parts Rm (missing rate), Rf (false-alarm rate):
///   weighted by face *area*.
/// - Rand Index (reported as 1 - RI) and GCE / LCE: counted over *faces*.
///   The area-weighted GCEa / LCEa of the benchmark are provided as extra fields.
/// See docs/segmentation.md for the formulas and the few places where we differ
/// from the benchmark code (degenerate inputs only).

#include <string>
#include <vector>

#include "reeb/mesh/mesh.h"

namespace reeb::segmentation {

/// Reads a `.seg` file: one integer segment id per face, in face order
/// (whitespace separated). Throws InvalidInputError naming the file when it
/// cannot be read, holds a token that is not an integer, or when
/// `expected_faces` is non-zero and the number of ids differs from it.
/// O(F).
std::vector<int> read_seg(const std::string& path, std::size_t expected_faces = 0);

/// Writes `labels` as a `.seg` file (one id per line). Throws InvalidInputError
/// when the file cannot be written. O(F).
void write_seg(const std::string& path, const std::vector<int>& labels);

/// The benchmark's metrics for one (computed, reference) pair.
struct SegmentationMetrics {
  double cut_discrepancy = 0;     ///< CD / average radius; valid only when cut_discrepancy_defined
  bool cut_discrepancy_defined = false;  ///< false when either segmentation has no cut (benchmark: no entry)
  double hamming = 0;             ///< (Rm + Rf) / 2
  double hamming_rm = 0;          ///< missing rate D_H(S1 => S2) / area
  double hamming_rf = 0;          ///< false-alarm rate D_H(S2 => S1) / area
  double rand_index = 0;          ///< 1 - Rand Index (an error, as the benchmark reports it)
  double gce = 0;                 ///< Global Consistency Error (face counts)
  double lce = 0;                 ///< Local Consistency Error (face counts)
  double gce_area = 0;            ///< the benchmark's area-based GCEa
  double lce_area = 0;            ///< the benchmark's area-based LCEa
};

/// Geometry the metrics need, copied once out of the mesh so that one computed
/// segmentation can be compared with many references cheaply.
class SegmentationEvaluator {
 public:
  /// Precomputes face areas, the edge graph with Euclidean lengths and the
  /// average radius. Throws InvalidInputError when the mesh has no faces or
  /// zero total area. O(V + F).
  explicit SegmentationEvaluator(const Mesh& mesh);

  /// Metrics of `computed` (S1) against `reference` (S2), both one label per
  /// face (any integers; only equality matters). Throws InvalidInputError when
  /// a size differs from the face count. O(F log F + V log V) (the cut
  /// discrepancy runs two multi-source Dijkstra searches).
  SegmentationMetrics compare(const std::vector<int>& computed, const std::vector<int>& reference) const;

  std::size_t faces() const { return face_area_.size(); }
  double average_radius() const { return average_radius_; }

 private:
  std::vector<double> face_area_;
  std::vector<int> edge_face0_, edge_face1_;  // faces on each side (-1 on a boundary)
  std::vector<int> edge_v0_, edge_v1_;
  std::vector<int> adj_offset_, adj_vertex_;  // vertex adjacency (CSR)
  std::vector<double> adj_length_;
  double total_area_ = 0;
  double average_radius_ = 0;

  std::vector<double> distance_from_cut(const std::vector<int>& labels, std::vector<char>& on_cut) const;
};

/// Metrics of one computed segmentation averaged over several references (the
/// human segmentations of one model), as the benchmark reports a model.
struct Evaluation {
  SegmentationMetrics mean;                   ///< per-metric mean over references (CD over those where it is defined)
  int references = 0;                         ///< number of references
  int cut_discrepancy_count = 0;              ///< references where CD is defined (mean.cut_discrepancy_defined = count > 0)
  std::vector<SegmentationMetrics> per_reference;
};

/// Compares `computed` with every reference and averages. Throws
/// InvalidInputError when `references` is empty or a size is wrong.
/// O(R (F log F + V log V)).
Evaluation evaluate_segmentation(const Mesh& mesh, const std::vector<int>& computed,
                                 const std::vector<std::vector<int>>& references);

/// Same, reusing a precomputed evaluator.
Evaluation evaluate_segmentation(const SegmentationEvaluator& evaluator, const std::vector<int>& computed,
                                 const std::vector<std::vector<int>>& references);

/// Number of distinct labels.
int count_segments(const std::vector<int>& labels);

}  // namespace reeb::segmentation
