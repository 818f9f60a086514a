#pragma once
// Timers, statistics and memory figures shared by the benchmark programs.
// Benchmarks report thread CPU time where the machine may be shared (wall time
// then mostly measures the other jobs) and wall time where threads matter.

#include <vector>

namespace reeb::bench {

/// CPU time of the calling thread, seconds (CLOCK_THREAD_CPUTIME_ID).
double thread_cpu_seconds();

/// CPU time of the whole process (all threads), seconds.
double process_cpu_seconds();

/// Monotonic wall clock, seconds.
double wall_seconds();

/// Median of `v` (mean of the two middle values for an even count; 0 when empty).
double median(std::vector<double> v);

/// Peak resident set size of this process in MiB (VmHWM from /proc/self/status,
/// which reset_peak_rss() lowers to the current RSS; getrusage as a fallback).
double peak_rss_mb();

/// Resets the peak RSS to the current RSS (writes 5 to /proc/self/clear_refs),
/// so that peak_rss_mb() measures one stage. Silently does nothing where not supported.
void reset_peak_rss();

}  // namespace reeb::bench
