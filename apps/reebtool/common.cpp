#include "common.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>

#include <cmath>
#include <cstdio>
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

void write_file(const std::string& path, std::initializer_list<std::string_view> parts) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0) throw reeb::InvalidInputError(path + ": cannot open for writing");
  bool ok = true;
  off_t length = 0;
  for (std::string_view part : parts) {
    std::size_t done = 0;
    while (ok && done < part.size()) {
      const ssize_t n = ::write(fd, part.data() + done, part.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) ok = false;
      else done += static_cast<std::size_t>(n);
    }
    length += static_cast<off_t>(part.size());
  }
  struct stat st {};
  if (ok && ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > length) ok = ::ftruncate(fd, length) == 0;
  if (::close(fd) != 0) ok = false;
  if (!ok) throw reeb::InvalidInputError(path + ": write failed");
}

void write_json(const json& j, const std::string& path) { write_text(j.dump(2), path); }

void write_text(const std::string& text, const std::string& path) {
  if (path == "-") {
    std::cout << text << '\n';
    return;
  }
  write_file(path, {text, "\n"});
}

void note(const std::string& line) {
  if (!global_options().quiet) std::cerr << line << '\n';
}

}  // namespace reebtool
