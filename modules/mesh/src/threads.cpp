#include "reeb/mesh/threads.h"

#if defined(__linux__) && defined(__GLIBC__)
#include <pthread.h>
#include <sched.h>
#define REEB_PLACE_THREADS 1
#endif

namespace reeb::detail {

void place_beside(std::thread& helper) noexcept {
#ifdef REEB_PLACE_THREADS
  if (!helper.joinable()) return;
  cpu_set_t all;
  if (sched_getaffinity(0, sizeof all, &all) != 0) return;
  const int me = sched_getcpu();
  if (me < 0 || me >= CPU_SETSIZE || !CPU_ISSET(me, &all)) return;
  cpu_set_t others = all;
  CPU_CLR(me, &others);
  if (CPU_COUNT(&others) == 0) return;
  const pthread_t t = helper.native_handle();
  if (pthread_setaffinity_np(t, sizeof others, &others) != 0) return;
  pthread_setaffinity_np(t, sizeof all, &all);
#else
  (void)helper;
#endif
}

}  // namespace reeb::detail
