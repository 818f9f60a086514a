#include "probe.h"

#include <sys/resource.h>

#include <chrono>
#include <cstdio>

namespace reebtool {

PhaseProbe::Sample PhaseProbe::now() {
  Sample s;
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  s.cpu_s = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
            1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  s.faults = ru.ru_minflt + ru.ru_majflt;
  return s;
}

PhaseProbe::PhaseProbe() : start_(now()) {}

void PhaseProbe::mark(std::string name) {
  marks_.push_back(now());
  marks_.back().name = std::move(name);
}

std::string PhaseProbe::report() const {
  std::string out;
  char line[160];
  auto row = [&](const char* name, const char* wall, double cpu_ms, long faults) {
    std::snprintf(line, sizeof line, "times: %-22s %9s %9.1f %8ld\n", name, wall, cpu_ms, faults);
    out += line;
  };
  std::snprintf(line, sizeof line, "times: %-22s %9s %9s %8s\n", "phase", "wall ms", "cpu ms", "faults");
  out += line;
  row("start-up (before cmd)", "-", 1e3 * start_.cpu_s, start_.faults);
  Sample prev = start_;
  char wall[32];
  for (const auto& m : marks_) {
    std::snprintf(wall, sizeof wall, "%.1f", 1e3 * (m.wall_s - prev.wall_s));
    row(m.name.c_str(), wall, 1e3 * (m.cpu_s - prev.cpu_s), m.faults - prev.faults);
    prev = m;
  }
  if (!marks_.empty()) {
    std::snprintf(wall, sizeof wall, "%.1f", 1e3 * (prev.wall_s - start_.wall_s));
    row("command (sum)", wall, 1e3 * (prev.cpu_s - start_.cpu_s), prev.faults - start_.faults);
  }
  return out;
}

}  // namespace reebtool
