#pragma once
/// \file
/// Placement of the short helper threads the pipeline's stages start.

#include <thread>

namespace reeb::detail {

/// Moves a just-started helper thread to another CPU than the calling thread's,
/// then lets it run anywhere again. Measured on a 2-CPU KVM guest (Linux 6.18):
/// a new thread is queued on its creator's CPU and migrates to the idle one
/// only ~1.2 ms later, so a helper meant to run beside its creator ran after
/// it instead, for its first 1.2 ms of work (docs/morse.md, "Eleventh session,
/// third round"). Setting the thread's affinity to the other CPUs moves it at
/// once; restoring the original mask right after leaves the scheduler free to
/// move it later (the thread stays where it is until there is a reason to
/// move). Results never depend on it. Does nothing when the process may use one
/// CPU only, on other systems, or when a call fails (e.g. the thread has
/// already finished). Never throws.
void place_beside(std::thread& helper) noexcept;

}  // namespace reeb::detail
