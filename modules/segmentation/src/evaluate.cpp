#include "reeb/segmentation/evaluate.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <functional>
#include <limits>
#include <queue>
#include <sstream>
#include <utility>

#include "reeb/mesh/errors.h"

namespace reeb::segmentation {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Maps arbitrary labels to 0..k-1 (in increasing label order); returns k.
int compact_labels(const std::vector<int>& labels, std::vector<int>& out) {
  std::vector<int> sorted(labels);
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
  out.resize(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i)
    out[i] = static_cast<int>(std::lower_bound(sorted.begin(), sorted.end(), labels[i]) - sorted.begin());
  return static_cast<int>(sorted.size());
}

/// n choose 2 as a double (exact for the face counts we see).
double choose2(double n) { return n * (n - 1) / 2; }

/// One non-empty cell of the confusion table between S1 and S2.
struct Cell {
  int a, b;        // segment of S1, of S2
  double count;    // faces in both
  double area;     // their area
};

}  // namespace

std::vector<int> read_seg(const std::string& path, std::size_t expected_faces) {
  std::ifstream in(path);
  if (!in) throw InvalidInputError(path + ": cannot open segmentation file");
  std::vector<int> labels;
  std::string token;
  while (in >> token) {
    std::size_t used = 0;
    long value = 0;
    try {
      value = std::stol(token, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != token.size() || value < std::numeric_limits<int>::min() ||
        value > std::numeric_limits<int>::max())
      throw InvalidInputError(path + ": entry " + std::to_string(labels.size() + 1) + " ('" + token +
                              "') is not an integer segment id");
    labels.push_back(static_cast<int>(value));
  }
  if (labels.empty()) throw InvalidInputError(path + ": segmentation file holds no segment ids");
  if (expected_faces != 0 && labels.size() != expected_faces)
    throw InvalidInputError(path + ": has " + std::to_string(labels.size()) + " segment ids but the mesh has " +
                            std::to_string(expected_faces) + " faces (one id per face expected)");
  return labels;
}

void write_seg(const std::string& path, const std::vector<int>& labels) {
  std::ofstream out(path);
  if (!out) throw InvalidInputError(path + ": cannot write segmentation file");
  std::string buffer;
  buffer.reserve(labels.size() * 3);
  for (int l : labels) {
    buffer += std::to_string(l);
    buffer += '\n';
  }
  out << buffer;
  if (!out) throw InvalidInputError(path + ": error while writing segmentation file");
}

int count_segments(const std::vector<int>& labels) {
  std::vector<int> compact;
  return compact_labels(labels, compact);
}

SegmentationEvaluator::SegmentationEvaluator(const Mesh& mesh) {
  const std::size_t nf = mesh.n_faces();
  const std::size_t nv = mesh.n_vertices();
  if (nf == 0) throw InvalidInputError("segmentation evaluation: the mesh has no faces");

  std::vector<Vec3> pos(nv);
  for (auto v : mesh.vertices()) pos[v.idx()] = mesh.point(v);

  face_area_.resize(nf);
  std::vector<Vec3> centroid(nf);
  Vec3 surface_centroid(0, 0, 0);
  for (auto f : mesh.faces()) {
    Vec3 p[3];
    int k = 0;
    for (auto v : mesh.fv_range(f)) {
      if (k < 3) p[k] = pos[v.idx()];
      ++k;
    }
    const double area = k == 3 ? 0.5 * ((p[1] - p[0]) % (p[2] - p[0])).norm() : 0.0;
    face_area_[f.idx()] = std::isfinite(area) ? area : 0.0;
    centroid[f.idx()] = (p[0] + p[1] + p[2]) / 3.0;
    total_area_ += face_area_[f.idx()];
    surface_centroid += face_area_[f.idx()] * centroid[f.idx()];
  }
  if (!(total_area_ > 0)) throw InvalidInputError("segmentation evaluation: the mesh has zero total area");
  surface_centroid /= total_area_;
  double weighted = 0;
  for (std::size_t f = 0; f < nf; ++f) weighted += face_area_[f] * (centroid[f] - surface_centroid).norm();
  average_radius_ = weighted / total_area_;

  const std::size_t ne = mesh.n_edges();
  edge_v0_.resize(ne);
  edge_v1_.resize(ne);
  edge_face0_.resize(ne);
  edge_face1_.resize(ne);
  adj_offset_.assign(nv + 1, 0);
  for (auto e : mesh.edges()) {
    auto h0 = mesh.halfedge_handle(e, 0);
    auto h1 = mesh.halfedge_handle(e, 1);
    const int i = e.idx();
    edge_v0_[i] = mesh.from_vertex_handle(h0).idx();
    edge_v1_[i] = mesh.to_vertex_handle(h0).idx();
    edge_face0_[i] = mesh.face_handle(h0).idx();
    edge_face1_[i] = mesh.face_handle(h1).idx();
    ++adj_offset_[edge_v0_[i] + 1];
    ++adj_offset_[edge_v1_[i] + 1];
  }
  for (std::size_t v = 0; v < nv; ++v) adj_offset_[v + 1] += adj_offset_[v];
  adj_vertex_.resize(2 * ne);
  adj_length_.resize(2 * ne);
  std::vector<int> fill(adj_offset_.begin(), adj_offset_.end() - 1);
  for (std::size_t i = 0; i < ne; ++i) {
    const int a = edge_v0_[i], b = edge_v1_[i];
    const double len = (pos[a] - pos[b]).norm();
    adj_vertex_[fill[a]] = b;
    adj_length_[fill[a]++] = len;
    adj_vertex_[fill[b]] = a;
    adj_length_[fill[b]++] = len;
  }
}

std::vector<double> SegmentationEvaluator::distance_from_cut(const std::vector<int>& labels,
                                                             std::vector<char>& on_cut) const {
  const std::size_t nv = adj_offset_.size() - 1;
  on_cut.assign(nv, 0);
  // A cut edge has a face on each side with different segments (boundary edges are not cuts).
  for (std::size_t e = 0; e < edge_v0_.size(); ++e) {
    const int fa = edge_face0_[e], fb = edge_face1_[e];
    if (fa < 0 || fb < 0 || labels[fa] == labels[fb]) continue;
    on_cut[edge_v0_[e]] = 1;
    on_cut[edge_v1_[e]] = 1;
  }
  std::vector<double> dist(nv, kInf);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
  for (std::size_t v = 0; v < nv; ++v)
    if (on_cut[v]) {
      dist[v] = 0;
      heap.push({0.0, static_cast<int>(v)});
    }
  while (!heap.empty()) {
    auto [d, v] = heap.top();
    heap.pop();
    if (d > dist[v]) continue;
    for (int k = adj_offset_[v]; k < adj_offset_[v + 1]; ++k) {
      const int u = adj_vertex_[k];
      const double nd = d + adj_length_[k];
      if (nd < dist[u]) {
        dist[u] = nd;
        heap.push({nd, u});
      }
    }
  }
  return dist;
}

SegmentationMetrics SegmentationEvaluator::compare(const std::vector<int>& computed,
                                                   const std::vector<int>& reference) const {
  const std::size_t nf = face_area_.size();
  if (computed.size() != nf || reference.size() != nf)
    throw InvalidInputError("segmentation evaluation: " + std::to_string(computed.size()) + " and " +
                            std::to_string(reference.size()) + " labels given for a mesh of " + std::to_string(nf) +
                            " faces");
  std::vector<int> s1, s2;
  const int n1 = compact_labels(computed, s1);
  const int n2 = compact_labels(reference, s2);
  const double n = static_cast<double>(nf);

  // Sparse confusion table: sort face keys (a, b) and run-length them.
  std::vector<std::pair<std::int64_t, int>> keys(nf);
  for (std::size_t f = 0; f < nf; ++f)
    keys[f] = {static_cast<std::int64_t>(s1[f]) * n2 + s2[f], static_cast<int>(f)};
  std::sort(keys.begin(), keys.end());
  std::vector<Cell> cells;
  std::vector<double> size1(n1, 0), size2(n2, 0), area1(n1, 0), area2(n2, 0);
  for (std::size_t i = 0; i < nf;) {
    const std::int64_t key = keys[i].first;
    Cell c{static_cast<int>(key / n2), static_cast<int>(key % n2), 0, 0};
    for (; i < nf && keys[i].first == key; ++i) {
      c.count += 1;
      c.area += face_area_[keys[i].second];
    }
    size1[c.a] += c.count;
    size2[c.b] += c.count;
    area1[c.a] += c.area;
    area2[c.b] += c.area;
    cells.push_back(c);
  }

  SegmentationMetrics m;

  // Hamming distance (Huang & Dom 1995), area weighted: D_H(S1 => S2) sums, over
  // the segments of S2, the area not covered by their best-overlapping S1 segment.
  {
    std::vector<double> best_for_1(n1, 0), best_for_2(n2, 0);
    for (const Cell& c : cells) {
      best_for_1[c.a] = std::max(best_for_1[c.a], c.area);
      best_for_2[c.b] = std::max(best_for_2[c.b], c.area);
    }
    double dh12 = total_area_, dh21 = total_area_;
    for (double a : best_for_2) dh12 -= a;
    for (double a : best_for_1) dh21 -= a;
    dh12 = std::max(dh12, 0.0);
    dh21 = std::max(dh21, 0.0);
    m.hamming_rm = dh12 / total_area_;
    m.hamming_rf = dh21 / total_area_;
    m.hamming = (dh12 + dh21) / (2 * total_area_);
  }

  // Rand Index error: fraction of face pairs on which the two disagree
  // (same segment in one, different segments in the other).
  if (nf > 1) {
    double sum = 0;
    for (double s : size1) sum += choose2(s);
    for (double s : size2) sum += choose2(s);
    for (const Cell& c : cells) sum -= 2 * choose2(c.count);
    m.rand_index = std::max(0.0, sum / choose2(n));
  }

  // Consistency errors (Martin et al. 2001). E(S1,S2,f) = |R(S1,f) \ R(S2,f)| / |R(S1,f)|;
  // every face of a cell shares the same value, so the sums run over cells.
  // The benchmark skips the trivial cases (a single segment, or one face per segment): 0.
  if (n1 != 1 && n2 != 1 && n1 != static_cast<int>(nf) && n2 != static_cast<int>(nf)) {
    double e12 = 0, e21 = 0, emin = 0, ea12 = 0, ea21 = 0, eamin = 0;
    for (const Cell& c : cells) {
      const double d12 = 1 - c.count / size1[c.a];
      const double d21 = 1 - c.count / size2[c.b];
      const double da12 = area1[c.a] > 0 ? 1 - c.area / area1[c.a] : 0.0;
      const double da21 = area2[c.b] > 0 ? 1 - c.area / area2[c.b] : 0.0;
      e12 += d12 * c.count;
      e21 += d21 * c.count;
      emin += std::min(d12, d21) * c.count;
      // As in the benchmark: area-based differences, weighted by face counts.
      ea12 += da12 * c.count;
      ea21 += da21 * c.count;
      eamin += std::min(da12, da21) * c.count;
    }
    m.gce = std::min(e12, e21) / n;
    m.lce = emin / n;
    m.gce_area = std::min(ea12, ea21) / n;
    m.lce_area = eamin / n;
  }

  // Cut Discrepancy: mean over the cut vertices of both segmentations of the
  // graph distance to the other segmentation's cut, over the average radius.
  // The benchmark pools both directions: (sum_12 + sum_21) / (|C1| + |C2|).
  {
    std::vector<char> cut1, cut2;
    const std::vector<double> d1 = distance_from_cut(computed, cut1);   // distance to S1's cut
    const std::vector<double> d2 = distance_from_cut(reference, cut2);  // distance to S2's cut
    double sum = 0, count = 0;
    bool defined = true;
    bool any1 = false, any2 = false;
    for (std::size_t v = 0; v < d1.size(); ++v) {
      any1 = any1 || cut1[v];
      any2 = any2 || cut2[v];
      // The benchmark selects the vertices at distance 0 from a cut (the cut
      // vertices, plus any vertex joined to them by zero-length edges).
      if (d2[v] == 0) {
        if (!std::isfinite(d1[v])) defined = false;
        sum += d1[v];
        count += 1;
      }
      if (d1[v] == 0) {
        if (!std::isfinite(d2[v])) defined = false;
        sum += d2[v];
        count += 1;
      }
    }
    if (any1 && any2 && defined && count > 0 && average_radius_ > 0) {
      m.cut_discrepancy_defined = true;
      m.cut_discrepancy = sum / count / average_radius_;
    }
  }
  return m;
}

Evaluation evaluate_segmentation(const SegmentationEvaluator& evaluator, const std::vector<int>& computed,
                                 const std::vector<std::vector<int>>& references) {
  if (references.empty()) throw InvalidInputError("segmentation evaluation: no reference segmentation given");
  Evaluation result;
  result.references = static_cast<int>(references.size());
  SegmentationMetrics& mean = result.mean;
  for (const auto& ref : references) {
    SegmentationMetrics m = evaluator.compare(computed, ref);
    mean.hamming += m.hamming;
    mean.hamming_rm += m.hamming_rm;
    mean.hamming_rf += m.hamming_rf;
    mean.rand_index += m.rand_index;
    mean.gce += m.gce;
    mean.lce += m.lce;
    mean.gce_area += m.gce_area;
    mean.lce_area += m.lce_area;
    if (m.cut_discrepancy_defined) {
      mean.cut_discrepancy += m.cut_discrepancy;
      ++result.cut_discrepancy_count;
    }
    result.per_reference.push_back(m);
  }
  const double r = result.references;
  mean.hamming /= r;
  mean.hamming_rm /= r;
  mean.hamming_rf /= r;
  mean.rand_index /= r;
  mean.gce /= r;
  mean.lce /= r;
  mean.gce_area /= r;
  mean.lce_area /= r;
  mean.cut_discrepancy_defined = result.cut_discrepancy_count > 0;
  if (mean.cut_discrepancy_defined) mean.cut_discrepancy /= result.cut_discrepancy_count;
  return result;
}

Evaluation evaluate_segmentation(const Mesh& mesh, const std::vector<int>& computed,
                                 const std::vector<std::vector<int>>& references) {
  SegmentationEvaluator evaluator(mesh);
  return evaluate_segmentation(evaluator, computed, references);
}

}  // namespace reeb::segmentation
