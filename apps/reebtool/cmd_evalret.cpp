// reebtool evalret --db index.sqlite --classes FILE [--json]: leave-one-out
// retrieval on a classified collection (nearest neighbour, first / second
// tier, DCG), every model of the classes file being a query.
#include "command.h"
#include "common.h"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "reeb/mesh/errors.h"
#include "reeb/retrieval/evaluation.h"
#include "reeb/retrieval/query.h"

namespace fs = std::filesystem;

namespace {

struct Options {
  std::string db;
  std::string classes;
  bool json = false;
  std::string method = "reeb";
};

}  // namespace

namespace {
// A function, not a lambda in the macro: the body has unparenthesised commas.
reebtool::Runner setup_evalret(CLI::App& sub) {
  auto opts = std::make_shared<Options>();
  sub.add_option("--db", opts->db, "Index database (reebtool index)")->required();
  sub.add_option("--classes", opts->classes, "Classes file: one 'path class' per line ('#' comments)")->required();
  sub.add_flag("--json", opts->json, "JSON on stdout");
  sub.add_option("--method", opts->method, "reeb (partial similarity) or d2 (global baseline)");
  return [opts] {
    using namespace reeb::retrieval;
    Method method = parse_method(opts->method);
    std::ifstream in(opts->classes);
    if (!in) throw reeb::InvalidInputError(opts->classes + ": cannot open classes file");
    std::map<std::string, std::string> class_of;  // canonical path -> class
    std::string line;
    int lineno = 0;
    const fs::path base = fs::path(opts->classes).parent_path();
    while (std::getline(in, line)) {
      ++lineno;
      auto hash = line.find('#');
      if (hash != std::string::npos) line.resize(hash);
      std::istringstream ls(line);
      std::string path, cls, extra;
      if (!(ls >> path)) continue;
      if (!(ls >> cls) || (ls >> extra))
        throw reeb::InvalidInputError(opts->classes + ":" + std::to_string(lineno) + ": expected 'path class'");
      fs::path p(path);
      if (p.is_relative() && !fs::exists(p)) p = base / p;
      std::error_code ec;
      auto canon = fs::weakly_canonical(p, ec);
      class_of[ec ? p.string() : canon.string()] = cls;
    }
    if (class_of.empty()) throw reeb::InvalidInputError(opts->classes + ": no 'path class' lines");
    ShapeIndex index(opts->db, ShapeIndex::Mode::read_only);
    auto loaded = load_signatures(index);
    std::vector<ShapeSignature> sigs;
    std::vector<std::string> paths;
    std::vector<int> labels;
    std::map<std::string, int> class_id;
    for (std::size_t i = 0; i < loaded.paths.size(); ++i) {
      auto it = class_of.find(loaded.paths[i]);
      if (it == class_of.end()) continue;
      auto [cit, inserted] = class_id.emplace(it->second, static_cast<int>(class_id.size()));
      (void)inserted;
      labels.push_back(cit->second);
      sigs.push_back(std::move(loaded.signatures[i]));
      paths.push_back(loaded.paths[i]);
    }
    const std::size_t missing = class_of.size() - sigs.size();
    if (missing) reebtool::note("note: " + std::to_string(missing) + " classified files are not (successfully) indexed");
    if (sigs.size() < 2) throw reeb::InvalidInputError(opts->db + ": fewer than 2 indexed shapes of " + opts->classes);
    auto rankings = leave_one_out(sigs, method);
    auto m = classified_measures(rankings, labels);
    if (opts->json) {
      reebtool::json j;
      j["method"] = opts->method;
      j["models"] = sigs.size();
      j["classes"] = class_id.size();
      j["queries"] = m.queries;
      j["missing"] = missing;
      j["nearest_neighbor"] = m.nearest_neighbor;
      j["first_tier"] = m.first_tier;
      j["second_tier"] = m.second_tier;
      j["dcg"] = m.dcg;
      auto& nn = j["nearest"] = reebtool::json::array();
      for (std::size_t q = 0; q < sigs.size(); ++q)
        nn.push_back({{"query", paths[q]}, {"nearest", rankings[q].empty() ? "" : paths[static_cast<std::size_t>(rankings[q][0])]}});
      reebtool::write_json(j, "-");
    } else {
      std::cout << sigs.size() << " models, " << class_id.size() << " classes, method " << opts->method
                << ": nearest neighbour " << m.nearest_neighbor << ", first tier " << m.first_tier
                << ", second tier " << m.second_tier << ", DCG " << m.dcg << "\n";
    }
    return 0;
  };
}

}  // namespace

REEBTOOL_COMMAND("evalret", "Leave-one-out retrieval measures on a classified, indexed collection", setup_evalret);
