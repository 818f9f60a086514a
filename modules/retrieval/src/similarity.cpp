#include "reeb/retrieval/similarity.h"

#include <algorithm>
#include <cmath>
#include <deque>

#include "reeb/mesh/errors.h"
#include "reeb/retrieval/hungarian.h"

namespace reeb::retrieval {

using reebgraph::ChartType;

namespace {

// Dual graph with the neighbour groups of every chart:
// 0 = below the lower node, 1 = above the lower node (siblings),
// 2 = above the upper node (children), 3 = below the upper node (co-parents).
struct Prepared {
  const ShapeSignature* sig = nullptr;
  std::vector<std::array<std::vector<int>, 4>> groups;
  std::vector<int> pattern_of_root;  // chart -> pattern index, -1
  int root_chart = -1;               // chart leaving the lowest minimum
};

Prepared prepare(const ShapeSignature& s) {
  Prepared p;
  p.sig = &s;
  const std::size_t n = s.charts.size();
  p.groups.resize(n);
  std::vector<std::vector<int>> incident(s.node_f.size());
  for (std::size_t i = 0; i < n; ++i) {
    incident[static_cast<std::size_t>(s.charts[i].from)].push_back(static_cast<int>(i));
    incident[static_cast<std::size_t>(s.charts[i].to)].push_back(static_cast<int>(i));
  }
  for (std::size_t i = 0; i < n; ++i) {
    const auto& c = s.charts[i];
    for (int j : incident[static_cast<std::size_t>(c.from)]) {
      if (j == static_cast<int>(i)) continue;
      const auto& o = s.charts[static_cast<std::size_t>(j)];
      p.groups[i][o.to == c.from ? 0 : 1].push_back(j);
    }
    for (int j : incident[static_cast<std::size_t>(c.to)]) {
      if (j == static_cast<int>(i)) continue;
      const auto& o = s.charts[static_cast<std::size_t>(j)];
      p.groups[i][o.from == c.to ? 2 : 3].push_back(j);
    }
  }
  p.pattern_of_root.assign(n, -1);
  for (std::size_t k = 0; k < s.patterns.size(); ++k)
    p.pattern_of_root[static_cast<std::size_t>(s.patterns[k].root)] = static_cast<int>(k);
  double best = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (s.charts[i].from_extremum && (p.root_chart < 0 || s.node_f[static_cast<std::size_t>(s.charts[i].from)] < best)) {
      p.root_chart = static_cast<int>(i);
      best = s.node_f[static_cast<std::size_t>(s.charts[i].from)];
    }
  return p;
}

int degree(const Prepared& p, int c) { return static_cast<int>(p.sig->adjacency[static_cast<std::size_t>(c)].size()); }

class Expansion {
 public:
  Expansion(const Prepared& q, const Prepared& t, const SimilarityParams& params)
      : q_(q), t_(t), alpha_(params.alpha), restart_(params.restart), vq_(q.sig->charts.size(), 0), vt_(t.sig->charts.size(), 0) {}

  double sim(int a, int b) const {
    return 1.0 - stretch_distance(q_.sig->charts[static_cast<std::size_t>(a)].stretch,
                                  t_.sig->charts[static_cast<std::size_t>(b)].stretch);
  }

  // Runs one mapping from a seed pair of charts; when both root homologous
  // patterns they are matched as patterns. When the expansion stops, it
  // restarts from the next pair of `restarts` (homologous pattern pairs, best
  // first) whose two patterns are still wholly unvisited (thesis §7.4.2,
  // step 1: "restarts from another unvisited pair of topology equivalent
  // Reeb patterns"), until no such pair is left.
  Similarity run(int a, int b, const std::vector<std::array<int, 2>>& restarts) {
    ++stamp_;
    Similarity out;
    std::deque<std::array<int, 2>> queue;
    match(a, b, out, queue);
    std::size_t next = 0;
    for (;;) {
      while (!queue.empty()) {
        auto [x, y] = queue.front();
        queue.pop_front();
        bool pattern_pair = is_pattern_pair(x, y);
        for (int g = 0; g < 4; ++g) {
          if (pattern_pair && g >= 2) continue;  // the inside of matched patterns is done
          expand_group(q_.groups[static_cast<std::size_t>(x)][static_cast<std::size_t>(g)],
                       t_.groups[static_cast<std::size_t>(y)][static_cast<std::size_t>(g)], out, queue);
        }
      }
      if (!restart_) break;
      while (next < restarts.size() && !unvisited_pair(restarts[next][0], restarts[next][1])) ++next;
      if (next == restarts.size()) break;
      match(q_.sig->patterns[static_cast<std::size_t>(restarts[next][0])].root,
            t_.sig->patterns[static_cast<std::size_t>(restarts[next][1])].root, out, queue);
    }
    double sum = 0;
    for (auto& m : out.matches) sum += std::pow(std::max(0.0, m.similarity), alpha_);
    out.score = q_.sig->charts.empty() ? 0.0 : sum / static_cast<double>(q_.sig->charts.size());
    std::sort(out.matches.begin(), out.matches.end(), [](auto& l, auto& r) { return l.query < r.query; });
    return out;
  }

 private:
  // Patterns P (query) and Q (target) have no visited chart.
  bool unvisited_pair(int P, int Q) const {
    for (int c : q_.sig->patterns[static_cast<std::size_t>(P)].charts)
      if (vq_[static_cast<std::size_t>(c)] == stamp_) return false;
    for (int c : t_.sig->patterns[static_cast<std::size_t>(Q)].charts)
      if (vt_[static_cast<std::size_t>(c)] == stamp_) return false;
    return true;
  }

  bool is_pattern_pair(int x, int y) const {
    int P = q_.pattern_of_root[static_cast<std::size_t>(x)], Q = t_.pattern_of_root[static_cast<std::size_t>(y)];
    if (P < 0 || Q < 0) return false;
    const auto &p = q_.sig->patterns[static_cast<std::size_t>(P)], &r = t_.sig->patterns[static_cast<std::size_t>(Q)];
    return p.n_disk == r.n_disk && p.n_annulus == r.n_annulus;
  }

  void match(int a, int b, Similarity& out, std::deque<std::array<int, 2>>& queue) {
    vq_[static_cast<std::size_t>(a)] = stamp_;
    vt_[static_cast<std::size_t>(b)] = stamp_;
    out.matches.push_back({a, b, sim(a, b)});
    queue.push_back({a, b});
    if (!is_pattern_pair(a, b)) return;
    int P = q_.pattern_of_root[static_cast<std::size_t>(a)], Q = t_.pattern_of_root[static_cast<std::size_t>(b)];
    out.patterns.push_back({P, Q});
    const auto &p = q_.sig->patterns[static_cast<std::size_t>(P)], &r = t_.sig->patterns[static_cast<std::size_t>(Q)];
    for (ChartType type : {ChartType::disk, ChartType::annulus}) {
      std::vector<int> xs, ys;
      for (int c : p.charts)
        if (vq_[static_cast<std::size_t>(c)] != stamp_ && q_.sig->charts[static_cast<std::size_t>(c)].type == type)
          xs.push_back(c);
      for (int c : r.charts)
        if (vt_[static_cast<std::size_t>(c)] != stamp_ && t_.sig->charts[static_cast<std::size_t>(c)].type == type)
          ys.push_back(c);
      assign(xs, ys, false, out, nullptr);
    }
    for (int c : p.charts) vq_[static_cast<std::size_t>(c)] = stamp_;
    for (int c : r.charts) vt_[static_cast<std::size_t>(c)] = stamp_;
  }

  // Hungarian among xs x ys (unvisited); with `strict`, only same type and degree pairs.
  void assign(const std::vector<int>& xs, const std::vector<int>& ys, bool strict, Similarity& out,
              std::deque<std::array<int, 2>>* queue) {
    if (xs.empty() || ys.empty()) return;
    const int r = static_cast<int>(xs.size()), c = static_cast<int>(ys.size());
    std::vector<double> score(static_cast<std::size_t>(r) * static_cast<std::size_t>(c));
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j) {
        int a = xs[static_cast<std::size_t>(i)], b = ys[static_cast<std::size_t>(j)];
        bool ok = !strict || (q_.sig->charts[static_cast<std::size_t>(a)].type ==
                                  t_.sig->charts[static_cast<std::size_t>(b)].type &&
                              degree(q_, a) == degree(t_, b));
        score[static_cast<std::size_t>(i * c + j)] = ok ? sim(a, b) : -1.0;
      }
    auto asg = solve_assignment(score, r, c, true);
    for (int i = 0; i < r; ++i) {
      int j = asg.row_to_col[static_cast<std::size_t>(i)];
      if (j < 0 || score[static_cast<std::size_t>(i * c + j)] < 0) continue;
      int a = xs[static_cast<std::size_t>(i)], b = ys[static_cast<std::size_t>(j)];
      if (queue) {
        match(a, b, out, *queue);
      } else {
        vq_[static_cast<std::size_t>(a)] = stamp_;
        vt_[static_cast<std::size_t>(b)] = stamp_;
        out.matches.push_back({a, b, score[static_cast<std::size_t>(i * c + j)]});
      }
    }
  }

  void expand_group(const std::vector<int>& gq, const std::vector<int>& gt, Similarity& out,
                    std::deque<std::array<int, 2>>& queue) {
    std::vector<int> xs, ys;
    for (int a : gq)
      if (vq_[static_cast<std::size_t>(a)] != stamp_) xs.push_back(a);
    for (int b : gt)
      if (vt_[static_cast<std::size_t>(b)] != stamp_) ys.push_back(b);
    assign(xs, ys, true, out, &queue);
  }

  const Prepared& q_;
  const Prepared& t_;
  double alpha_;
  bool restart_;
  std::vector<int> vq_, vt_;
  int stamp_ = 0;
};

Similarity compare(const Prepared& q, const Prepared& t, const SimilarityParams& params) {
  Similarity best;
  if (q.sig->charts.empty() || t.sig->charts.empty()) return best;
  if (q.sig->samples != t.sig->samples)
    throw InvalidInputError("partial_similarity: signatures sampled at different ρ counts (" +
                            std::to_string(q.sig->samples) + " and " + std::to_string(t.sig->samples) + ")");
  Expansion ex(q, t, params);
  // Seeds: homologous pattern pairs ranked by root similarity weighted by pattern size, then the minima.
  struct Seed {
    double rank;
    int a, b;  // pattern indices (query, target)
  };
  std::vector<Seed> seeds;
  const auto &pq = q.sig->patterns, &pt = t.sig->patterns;
  for (std::size_t i = 0; i < pq.size(); ++i)
    for (std::size_t j = 0; j < pt.size(); ++j)
      if (pq[i].n_disk == pt[j].n_disk && pq[i].n_annulus == pt[j].n_annulus)
        seeds.push_back({ex.sim(pq[i].root, pt[j].root) * static_cast<double>(pq[i].charts.size()), static_cast<int>(i),
                         static_cast<int>(j)});
  std::sort(seeds.begin(), seeds.end(), [](const Seed& l, const Seed& r) {
    return l.rank > r.rank || (l.rank == r.rank && (l.a < r.a || (l.a == r.a && l.b < r.b)));
  });
  std::vector<std::array<int, 2>> restarts;  // every homologous pair, best first
  for (const auto& s : seeds) restarts.push_back({s.a, s.b});
  std::vector<std::array<int, 2>> starts;  // seed charts
  for (const auto& s : seeds) {
    if (static_cast<int>(starts.size()) >= params.max_seeds) break;
    starts.push_back({pq[static_cast<std::size_t>(s.a)].root, pt[static_cast<std::size_t>(s.b)].root});
  }
  if (q.root_chart >= 0 && t.root_chart >= 0) starts.push_back({q.root_chart, t.root_chart});
  for (const auto& s : starts) {
    auto r = ex.run(s[0], s[1], restarts);
    ++best.seeds;
    if (r.score > best.score || best.matches.empty()) {
      int n = best.seeds;
      best = std::move(r);
      best.seeds = n;
    }
  }
  return best;
}

}  // namespace

Similarity partial_similarity(const ShapeSignature& query, const ShapeSignature& target, const SimilarityParams& params) {
  if (!(params.alpha > 0) || !std::isfinite(params.alpha))
    throw InvalidInputError("partial_similarity: alpha must be a positive number");
  return compare(prepare(query), prepare(target), params);
}

std::vector<RankedResult> rank_targets(const ShapeSignature& query, const std::vector<ShapeSignature>& targets,
                                       const SimilarityParams& params) {
  if (!(params.alpha > 0) || !std::isfinite(params.alpha))
    throw InvalidInputError("partial_similarity: alpha must be a positive number");
  Prepared q = prepare(query);
  std::vector<RankedResult> out(targets.size());
  for (std::size_t i = 0; i < targets.size(); ++i) {
    Prepared t = prepare(targets[i]);
    out[i].index = i;
    out[i].similarity = compare(q, t, params);
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const RankedResult& l, const RankedResult& r) { return l.similarity.score > r.similarity.score; });
  return out;
}

}  // namespace reeb::retrieval
