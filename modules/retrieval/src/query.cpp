#include "reeb/retrieval/query.h"

#include <algorithm>

#include "reeb/mesh/errors.h"
#include "reeb/retrieval/d2.h"

namespace reeb::retrieval {

Method parse_method(const std::string& name) {
  if (name == "reeb") return Method::reeb;
  if (name == "d2") return Method::d2;
  throw InvalidInputError("unknown retrieval method '" + name + "' (expected reeb or d2)");
}

LoadedSignatures load_signatures(const ShapeIndex& index) {
  LoadedSignatures out;
  for (auto& e : index.entries(true)) {
    if (e.status != EntryStatus::ok) {
      ++out.failed;
      continue;
    }
    if (e.format_version != kSignatureFormatVersion) {
      ++out.stale;
      continue;
    }
    try {
      out.signatures.push_back(deserialize(e.signature));
    } catch (const InvalidInputError& err) {
      throw InvalidInputError(index.path() + ": row " + e.path + ": " + err.what());
    }
    out.paths.push_back(e.path);
  }
  return out;
}

Similarity score_pair(const ShapeSignature& query, const ShapeSignature& target, Method method,
                      const SimilarityParams& params) {
  if (method == Method::reeb) return partial_similarity(query, target, params);
  if (query.d2.empty() || target.d2.empty()) throw InvalidInputError("d2 ranking: a signature has no D2 histogram");
  Similarity s;
  s.score = 1.0 - 0.5 * d2_distance(query.d2, target.d2);
  return s;
}

std::vector<RankedResult> rank(const ShapeSignature& query, const std::vector<ShapeSignature>& targets, Method method,
                               const SimilarityParams& params) {
  if (method == Method::reeb) return rank_targets(query, targets, params);
  std::vector<RankedResult> out(targets.size());
  for (std::size_t i = 0; i < targets.size(); ++i) {
    out[i].index = i;
    out[i].similarity = score_pair(query, targets[i], method, params);
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const RankedResult& l, const RankedResult& r) { return l.similarity.score > r.similarity.score; });
  return out;
}

std::vector<std::vector<int>> leave_one_out(const std::vector<ShapeSignature>& signatures, Method method,
                                            const SimilarityParams& params) {
  std::vector<std::vector<int>> out(signatures.size());
  for (std::size_t q = 0; q < signatures.size(); ++q) {
    for (auto& r : rank(signatures[q], signatures, method, params))
      if (r.index != q) out[q].push_back(static_cast<int>(r.index));
  }
  return out;
}

}  // namespace reeb::retrieval
