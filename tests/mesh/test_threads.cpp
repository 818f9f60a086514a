// detail::place_beside: a helper thread is moved off its creator's CPU, then free to run anywhere again.
#include <catch2/catch.hpp>

#include <atomic>
#include <thread>

#include "reeb/mesh/threads.h"

#if defined(__linux__) && defined(__GLIBC__)
#include <pthread.h>
#include <sched.h>
#endif

TEST_CASE("threads: place_beside leaves the helper's affinity as the process's, and runs it", "[mesh][threads]") {
  std::atomic<bool> release{false};
  std::atomic<int> ran{0};
  std::thread t([&] {
    while (!release.load()) std::this_thread::yield();
    ran = 1;
  });
  reeb::detail::place_beside(t);
#if defined(__linux__) && defined(__GLIBC__)
  cpu_set_t process, helper;
  REQUIRE(sched_getaffinity(0, sizeof process, &process) == 0);
  REQUIRE(pthread_getaffinity_np(t.native_handle(), sizeof helper, &helper) == 0);
  CHECK(CPU_EQUAL(&process, &helper));  // not left pinned to the other CPUs
#endif
  release = true;
  t.join();
  CHECK(ran == 1);
  std::thread none;
  reeb::detail::place_beside(none);  // not joinable: nothing to do, no throw
  CHECK_FALSE(none.joinable());
}
