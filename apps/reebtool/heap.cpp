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
  // The next growth of the heap adds `reserve` bytes past the request: force it
  // with a block larger than any free top chunk the start-up left, then advise
  // the whole new range. Untouched pages cost nothing.
  mallopt(M_TOP_PAD, static_cast<int>(reserve));
  auto* before = static_cast<char*>(sbrk(0));
  void* volatile block = std::malloc(MiB);  // volatile: the compiler must not elide the pair
  auto* after = static_cast<char*>(sbrk(0));
  std::free(block);
  mallopt(M_TOP_PAD, static_cast<int>(16 * MiB));  // later growth in large steps (not advised)
  if (before == reinterpret_cast<char*>(-1) || after == reinterpret_cast<char*>(-1) || after <= before) return;
  const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  const std::uintptr_t b = reinterpret_cast<std::uintptr_t>(before) & ~(page - 1);
  const std::uintptr_t e = reinterpret_cast<std::uintptr_t>(after) & ~(page - 1);
  if (e > b) madvise(reinterpret_cast<void*>(b), e - b, MADV_HUGEPAGE);
#else
  (void)input;
#endif
}

}  // namespace reebtool
