#include "reeb/retrieval/evaluation.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <unordered_map>

#include "reeb/mesh/errors.h"

namespace reeb::retrieval {

namespace {

std::vector<double> dcg(const std::vector<int>& grades) {
  std::vector<double> out(grades.size());
  double acc = 0;
  for (std::size_t i = 0; i < grades.size(); ++i) {
    double g = grades[i];
    acc += i == 0 ? g : g / std::log2(static_cast<double>(i + 1));
    out[i] = acc;
  }
  return out;
}

}  // namespace

std::vector<double> ndcg(const std::vector<int>& ranked_grades) {
  for (int g : ranked_grades)
    if (g < 0) throw InvalidInputError("ndcg: negative relevance grade " + std::to_string(g));
  auto ideal_grades = ranked_grades;
  std::sort(ideal_grades.begin(), ideal_grades.end(), std::greater<int>());
  auto d = dcg(ranked_grades), ideal = dcg(ideal_grades);
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = ideal[i] > 0 ? d[i] / ideal[i] : 0.0;
  return d;
}

std::vector<double> mean_curve(const std::vector<std::vector<double>>& curves) {
  if (curves.empty()) throw InvalidInputError("mean_curve: no curves");
  std::vector<double> out(curves[0].size(), 0.0);
  for (auto& c : curves) {
    if (c.size() != out.size()) throw InvalidInputError("mean_curve: curves of different lengths");
    for (std::size_t i = 0; i < c.size(); ++i) out[i] += c[i];
  }
  for (auto& x : out) x /= static_cast<double>(curves.size());
  return out;
}

double ndcg_gain(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) throw InvalidInputError("ndcg_gain: curves of different lengths");
  double num = 0, den = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    num += a[i] - b[i];
    den += b[i];
  }
  if (!(den > 0)) throw InvalidInputError("ndcg_gain: the reference curve is zero");
  return num / den;
}

ClassifiedMeasures classified_measures(const std::vector<std::vector<int>>& rankings, const std::vector<int>& labels) {
  if (rankings.size() != labels.size())
    throw InvalidInputError("classified_measures: " + std::to_string(rankings.size()) + " rankings for " +
                            std::to_string(labels.size()) + " models");
  std::unordered_map<int, int> class_size;
  for (int l : labels) ++class_size[l];
  const int n = static_cast<int>(labels.size());
  ClassifiedMeasures m;
  std::vector<int> seen(labels.size(), -1);
  for (int q = 0; q < n; ++q) {
    const auto& r = rankings[static_cast<std::size_t>(q)];
    for (int i : r) {
      if (i < 0 || i >= n) throw InvalidInputError("classified_measures: result index out of range");
      if (i == q) throw InvalidInputError("classified_measures: ranking of query " + std::to_string(q) + " contains it");
      if (seen[static_cast<std::size_t>(i)] == q)
        throw InvalidInputError("classified_measures: ranking of query " + std::to_string(q) + " has a duplicate");
      seen[static_cast<std::size_t>(i)] = q;
    }
    const int relevant = class_size[labels[static_cast<std::size_t>(q)]] - 1;
    if (relevant < 1) continue;
    ++m.queries;
    auto same = [&](int i) { return labels[static_cast<std::size_t>(i)] == labels[static_cast<std::size_t>(q)]; };
    if (!r.empty() && same(r[0])) m.nearest_neighbor += 1;
    int ft = 0, st = 0;
    double d = 0;
    for (std::size_t k = 0; k < r.size(); ++k) {
      if (!same(r[k])) continue;
      if (static_cast<int>(k) < relevant) ++ft;
      if (static_cast<int>(k) < 2 * relevant) ++st;
      d += k == 0 ? 1.0 : 1.0 / std::log2(static_cast<double>(k + 1));
    }
    double ideal = 1;
    for (int k = 1; k < relevant; ++k) ideal += 1.0 / std::log2(static_cast<double>(k + 1));
    m.first_tier += static_cast<double>(ft) / relevant;
    m.second_tier += static_cast<double>(st) / relevant;
    m.dcg += d / ideal;
  }
  if (m.queries > 0) {
    m.nearest_neighbor /= m.queries;
    m.first_tier /= m.queries;
    m.second_tier /= m.queries;
    m.dcg /= m.queries;
  }
  return m;
}

}  // namespace reeb::retrieval
