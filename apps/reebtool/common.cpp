#include "common.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "command.h"
#include "reeb/mesh/errors.h"

namespace reebtool {

namespace {
bool progress_drawn = false;
}

reeb::ProgressCallback make_progress() {
  if (global_options().quiet || !isatty(STDERR_FILENO)) return {};
  return [last = -1](std::string_view stage, double fraction) mutable {
    int pct = static_cast<int>(std::lround(100.0 * std::min(1.0, std::max(0.0, fraction))));
    if (pct == last) return;
    last = pct;
    std::fprintf(stderr, "\r%-32.*s %3d%%", static_cast<int>(stage.size()), stage.data(), pct);
    std::fflush(stderr);
    progress_drawn = true;
  };
}

void end_progress() {
  if (progress_drawn) {
    std::fprintf(stderr, "\r%-40s\r", "");
    std::fflush(stderr);
    progress_drawn = false;
  }
}

json to_json(const reeb::Vec3& p) { return json::array({p[0], p[1], p[2]}); }

void write_json(const json& j, const std::string& path) {
  if (path == "-") {
    std::cout << j.dump(2) << '\n';
    return;
  }
  std::ofstream out(path);
  if (!out) throw reeb::InvalidInputError(path + ": cannot open for writing");
  out << j.dump(2) << '\n';
  if (!out) throw reeb::InvalidInputError(path + ": write failed");
}

void write_text(const std::string& text, const std::string& path) {
  if (path == "-") {
    std::cout << text << '\n';
    return;
  }
  std::ofstream out(path);
  if (!out) throw reeb::InvalidInputError(path + ": cannot open for writing");
  out << text << '\n';
  if (!out) throw reeb::InvalidInputError(path + ": write failed");
}

void note(const std::string& line) {
  if (!global_options().quiet) std::cerr << line << '\n';
}

}  // namespace reebtool
