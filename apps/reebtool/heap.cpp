#include "heap.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <system_error>
#include <filesystem>

#if defined(__linux__) && defined(__GLIBC__)
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>
#define REEBTOOL_TUNE_HEAP 1
#endif

namespace reebtool {

void prepare_heap(const std::string& input) {
#ifdef REEBTOOL_TUNE_HEAP
  static bool done = false;
  if (done) return;
  done = true;
  std::error_code ec;
  std::uintmax_t bytes = std::filesystem::file_size(input, ec);
  if (ec) bytes = 0;  // unreadable: load_mesh reports it
  constexpr std::size_t MiB = std::size_t(1) << 20;
  const std::size_t reserve =
      static_cast<std::size_t>(std::min<std::uintmax_t>(2048 * MiB, 16 * MiB + 16 * bytes));
  mallopt(M_ARENA_MAX, 1);
  mallopt(M_MMAP_THRESHOLD, static_cast<int>(32 * MiB));  // glibc's maximum on 64-bit
  mallopt(M_TRIM_THRESHOLD, 0x7fffffff);  // never give freed memory back
  // A 2 MiB region gets a huge page at its first touch only if none of its
  // 4 KiB pages was touched before the madvise; otherwise all its 512 pages
  // fault one by one (measured: ~700 of the ~900 faults of a 50k-triangle run
  // came from the first 3 MiB of the heap). So glibc must write nothing into
  // the new range before it is advised, and the allocations should start on a
  // 2 MiB boundary:
  // 1. Grow the heap by `reserve` (M_TOP_PAD) with a block just too large for
  //    the current top chunk: it is carved from the old top, and the header of
  //    the new top chunk lands 16 bytes below the old end of the heap, on a
  //    page already in use. Then free it (the top is whole again).
  // 2. Advise the new range MADV_HUGEPAGE.
  // 3. Keep (never free) one block from the top's start up to the first 2 MiB
  //    boundary of the new range: the next top header, the first write there,
  //    is a huge-page fault, and every later block lies in whole 2 MiB regions.
  //    It costs < 2 MiB of address space and one touched page.
  // glibc's layout is checked at every step; when it differs (another
  // allocator, a non-contiguous heap), only the range is advised.
  constexpr std::uintptr_t huge = std::uintptr_t(2) * MiB;
#if __GLIBC_PREREQ(2, 33)
  const std::size_t top = mallinfo2().keepcost;  // size of the top chunk, header included
#else
  const std::size_t top = 0;  // unknown: only advise
#endif
  auto* before = static_cast<char*>(sbrk(0));
  char* top_start = before - top;
  mallopt(M_TOP_PAD, static_cast<int>(reserve));
  // Chunk size (request + 8, rounded to 16) = top - 16: one MINSIZE short of fitting.
  const std::size_t probe = top >= 4096 ? top - 24 : MiB;
  void* volatile block = std::malloc(probe);  // volatile: the compiler must not elide the pair
  auto* after = static_cast<char*>(sbrk(0));
  const bool layout_as_expected = top >= 4096 && static_cast<char*>(block) == top_start + 16;
  std::free(block);
  mallopt(M_TOP_PAD, static_cast<int>(16 * MiB));  // later growth in large steps (not advised)
  if (before == reinterpret_cast<char*>(-1) || after == reinterpret_cast<char*>(-1) || after <= before) return;
  const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  const std::uintptr_t b = reinterpret_cast<std::uintptr_t>(before) & ~(page - 1);
  const std::uintptr_t e = reinterpret_cast<std::uintptr_t>(after) & ~(page - 1);
  if (e > b) madvise(reinterpret_cast<void*>(b), e - b, MADV_HUGEPAGE);
  if (!layout_as_expected) return;
  const std::uintptr_t boundary = (reinterpret_cast<std::uintptr_t>(before) + huge - 1) & ~(huge - 1);
  if (boundary + huge > e) return;  // the reserve holds no whole 2 MiB region
  const std::size_t pad = boundary - reinterpret_cast<std::uintptr_t>(top_start);  // chunk size, a multiple of 16
  static void* skipped = nullptr;  // kept for the life of the process
  skipped = std::malloc(pad - 8);
  if (static_cast<char*>(skipped) != top_start + 16) {
    std::free(skipped);
    skipped = nullptr;
  }
#else
  (void)input;
#endif
}

}  // namespace reebtool
