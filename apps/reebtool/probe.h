#pragma once
// Process-level cost probes for `--times`: wall clock, CPU time of the whole
// process (every thread, user + system) and minor page faults, read with
// getrusage at phase boundaries. The first probe of a process shows what it
// spent before the command ran (exec, dynamic loading, static initialisers,
// option parsing). Costs ~1 us a probe; only taken when --times is given.

#include <string>
#include <vector>

namespace reebtool {

class PhaseProbe {
 public:
  /// Takes the first probe ("start-up": everything since exec).
  PhaseProbe();
  /// Ends the current phase and names it.
  void mark(std::string name);
  /// One line per phase, "times: NAME  wall ms  cpu ms  faults", and a total.
  /// `indent_from`: phases after this many are printed indented (sub-phases).
  std::string report() const;

 private:
  struct Sample {
    std::string name;
    double wall_s = 0;  // steady clock
    double cpu_s = 0;   // RUSAGE_SELF user + system
    long faults = 0;    // RUSAGE_SELF minor + major faults
  };
  static Sample now();
  Sample start_;
  std::vector<Sample> marks_;
};

}  // namespace reebtool
