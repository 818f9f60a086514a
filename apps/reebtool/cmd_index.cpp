// reebtool index PATHS... --db index.sqlite [--jobs N]: signatures of mesh
// files (or folders) into the persistent SQLite index (crash-safe, skips
// unchanged files, records failures).
#include "command.h"
#include "common.h"

#include <iostream>

#include "reeb/retrieval/index.h"
#include "reeb/retrieval/signature.h"

namespace {

struct Options {
  std::vector<std::string> paths;
  std::string db;
  int jobs = 2;
  bool retry_failed = false;
  bool json = false;
};

}  // namespace

namespace {
// A function, not a lambda in the macro: the body has unparenthesised commas.
reebtool::Runner setup_index(CLI::App& sub) {
  auto opts = std::make_shared<Options>();
  sub.add_option("paths", opts->paths, "Mesh files or folders (searched recursively)")->required();
  sub.add_option("--db", opts->db, "Index database (created when absent)")->required();
  sub.add_option("--jobs", opts->jobs, "Worker threads computing signatures")->check(CLI::Range(1, 64));
  sub.add_flag("--retry-failed", opts->retry_failed, "Recompute files that failed before");
  sub.add_flag("--json", opts->json, "Print the report as JSON on stdout");
  return [opts] {
    using namespace reeb::retrieval;
    auto files = collect_mesh_files(opts->paths);
    ShapeIndex index(opts->db);
    IndexParams params;
    params.jobs = opts->jobs;
    params.retry_failed = opts->retry_failed;
    params.format_version = kSignatureFormatVersion;
    params.signature = [](const std::string& path) { return serialize(compute_signature_file(path)); };
    params.progress = reebtool::make_progress();
    auto report = index_files(index, files, params);
    reebtool::end_progress();
    const double rate = report.seconds > 0 ? static_cast<double>(report.indexed + report.failed) / report.seconds : 0.0;
    if (opts->json) {
      reebtool::json j;
      j["db"] = opts->db;
      j["files"] = report.files;
      j["indexed"] = report.indexed;
      j["skipped"] = report.skipped;
      j["failed"] = report.failed;
      j["seconds"] = report.seconds;
      j["shapes_per_second"] = rate;
      j["jobs"] = opts->jobs;
      j["total_rows"] = index.size();
      auto& f = j["failures"] = reebtool::json::array();
      for (auto& [path, error] : report.failures) f.push_back({{"path", path}, {"error", error}});
      reebtool::write_json(j, "-");
    } else {
      for (auto& [path, error] : report.failures) reebtool::note("failed: " + error);
      std::cout << opts->db << ": " << report.indexed << " indexed, " << report.skipped << " unchanged, "
                << report.failed << " failed of " << report.files << " files in " << report.seconds << " s ("
                << rate << " shapes/s on " << opts->jobs << " threads); " << index.size() << " rows\n";
    }
    return 0;
  };
}

}  // namespace

REEBTOOL_COMMAND("index", "Index mesh files (Reeb chart signatures + D2) into a SQLite database", setup_index);
