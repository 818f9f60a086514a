#pragma once
/// \file
/// The generated retrieval collection shared by bench_retrieval_eval and
/// bench_retrieval_partial (issue 10, item 2): shapes of reeb::shapes in
/// random poses at half their default resolution, their signatures computed
/// on several threads (optionally cached in a file), the graded relevance of
/// the partial-matching protocol, and the ranking + NDCG loop of one query.
/// Header-only: the programs that include it link reeb::shapes and
/// reeb::retrieval (bench_support itself does not).

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "reeb/retrieval/evaluation.h"
#include "reeb/retrieval/query.h"
#include "reeb/retrieval/signature.h"
#include "reeb/shapes/shapes.h"

namespace reeb::bench {

/// One generated shape and its signature.
struct RetrievalItem {
  shapes::Kind kind = shapes::Kind::sphere;
  std::uint64_t seed = 0;          ///< pose and shape seed
  bool ok = false;                 ///< signature available
  std::vector<std::uint8_t> blob;  ///< serialised signature (the cache's content)
  retrieval::ShapeSignature sig;
  double seconds = 0;              ///< generation + signature wall time (0 when cached)
};

/// per_kind shapes of every kind, interleaved (kind order repeated), seeds seed0, seed0 + 1, ...
inline std::vector<RetrievalItem> make_items(const std::vector<shapes::Kind>& kinds, int per_kind, std::uint64_t seed0) {
  std::vector<RetrievalItem> out;
  for (int i = 0; i < per_kind; ++i)
    for (auto k : kinds) {
      RetrievalItem it;
      it.kind = k;
      it.seed = seed0 + out.size();
      out.push_back(it);
    }
  return out;
}

/// Generates and signs every item not yet ok, on `jobs` threads. A shape the
/// generator or the signature refuses stays !ok (reported on stderr).
inline void compute_items(std::vector<RetrievalItem>& items, int jobs, const retrieval::SignatureParams& sp) {
  using Clock = std::chrono::steady_clock;
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i; (i = next++) < items.size();) {
      auto& it = items[i];
      if (it.ok) continue;
      try {
        auto t0 = Clock::now();
        shapes::ShapeParams p;
        p.kind = it.kind;
        p.random_pose = it.seed;
        p.seed = it.seed;
        p.resolution = std::max(shapes::min_resolution(p), shapes::default_resolution(p.kind) / 2);
        auto shape = shapes::generate_shape(p);
        it.sig = retrieval::compute_signature(shape.mesh, sp);
        it.blob = retrieval::serialize(it.sig);
        it.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
        it.ok = true;
      } catch (const std::exception& e) {
        std::fprintf(stderr, "%s seed %llu failed: %s\n", shapes::kind_name(it.kind).c_str(),
                     static_cast<unsigned long long>(it.seed), e.what());
      }
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < std::max(1, jobs); ++j) threads.emplace_back(work);
  for (auto& t : threads) t.join();
}

/// Cache tag: the signature format and the A(ρ) measure; a cache written with
/// another tag is ignored (recomputed), so a stale file cannot be measured.
inline std::string cache_tag(const retrieval::SignatureParams& sp) {
  return "reebcache " + std::to_string(retrieval::kSignatureFormatVersion) + " " +
         std::to_string(static_cast<int>(sp.area)) + " " + std::to_string(sp.samples);
}

/// Loads cached blobs (file: tag line, then per item "kind seed size\n" + bytes) into the matching items.
inline void load_cache(const std::string& path, const retrieval::SignatureParams& sp, std::vector<RetrievalItem>& items) {
  std::ifstream in(path, std::ios::binary);
  std::string tag;
  if (!in || !std::getline(in, tag) || tag != cache_tag(sp)) return;
  std::map<std::pair<int, std::uint64_t>, std::vector<std::uint8_t>> blobs;
  int kind;
  unsigned long long seed;
  std::size_t size;
  while (in >> kind >> seed >> size) {
    in.get();
    std::vector<std::uint8_t> b(size);
    in.read(reinterpret_cast<char*>(b.data()), static_cast<std::streamsize>(size));
    if (!in) break;
    blobs[{kind, seed}] = std::move(b);
  }
  for (auto& it : items) {
    auto f = blobs.find({static_cast<int>(it.kind), it.seed});
    if (f == blobs.end()) continue;
    try {
      it.sig = retrieval::deserialize(f->second);
      it.blob = f->second;
      it.ok = true;
    } catch (const std::exception&) {
    }
  }
}

/// Writes the ok items of every list.
inline void save_cache(const std::string& path, const retrieval::SignatureParams& sp,
                       const std::vector<const std::vector<RetrievalItem>*>& lists) {
  std::ofstream out(path, std::ios::binary);
  out << cache_tag(sp) << "\n";
  for (auto* v : lists)
    for (auto& it : *v)
      if (it.ok) {
        out << static_cast<int>(it.kind) << " " << it.seed << " " << it.blob.size() << "\n";
        out.write(reinterpret_cast<const char*>(it.blob.data()), static_cast<std::streamsize>(it.blob.size()));
      }
}

/// Graded relevance of the partial protocol: highly = same kind; marginally =
/// shares a part (hand <-> humanoid, humanoid <-> quadruped; centaur ->
/// humanoid and quadruped).
inline int partial_grade(shapes::Kind q, shapes::Kind t) {
  using shapes::Kind;
  if (q == t) return retrieval::kHighlyRelevant;
  const bool shares = (q == Kind::hand && t == Kind::humanoid) || (q == Kind::humanoid && t == Kind::hand) ||
                      (q == Kind::humanoid && t == Kind::quadruped) || (q == Kind::quadruped && t == Kind::humanoid) ||
                      (q == Kind::centaur && (t == Kind::humanoid || t == Kind::quadruped));
  return shares ? retrieval::kMarginallyRelevant : retrieval::kNotRelevant;
}

/// One query's evaluation: the targets ranked by decreasing score (stable:
/// ties by index), their grades in that order and the NDCG curve.
struct GradedRanking {
  std::vector<std::size_t> order;  ///< target indices, best first
  std::vector<int> grades;         ///< grade of order[i]
  std::vector<double> ndcg;        ///< retrieval::ndcg(grades)
  double seconds = 0;              ///< wall time of scoring + sorting
};

/// Scores every target with `score(i)`, sorts, grades with `grade(i)`. O(n log n) + n scores.
inline GradedRanking graded_ranking(std::size_t targets, const std::function<double(std::size_t)>& score,
                                    const std::function<int(std::size_t)>& grade) {
  using Clock = std::chrono::steady_clock;
  GradedRanking r;
  auto t0 = Clock::now();
  std::vector<std::pair<double, std::size_t>> scored(targets);
  for (std::size_t i = 0; i < targets; ++i) scored[i] = {score(i), i};
  std::stable_sort(scored.begin(), scored.end(), [](auto& l, auto& x) { return l.first > x.first; });
  r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  for (auto& [s, i] : scored) {
    r.order.push_back(i);
    r.grades.push_back(grade(i));
  }
  r.ndcg = retrieval::ndcg(r.grades);
  return r;
}

}  // namespace reeb::bench
