#include "memory_util.h"

#include <cerrno>
#include <cstdlib>
#include <new>
#include <cstdio>
#include <cstring>
#include <filesystem>

#ifdef __linux__
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#endif

#include "reeb/mesh/errors.h"

namespace reeb::detail {

void advise_huge(const void* p, std::size_t bytes) {
#ifdef __linux__
  const std::uintptr_t page = std::uintptr_t(1) << 21;
  const auto a = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t b = (a + page - 1) & ~(page - 1), e = (a + bytes) & ~(page - 1);
  if (p && e > b) madvise(reinterpret_cast<void*>(b), e - b, MADV_HUGEPAGE);
#else
  (void)p;
  (void)bytes;
#endif
}

void populate(const void* p, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
  const auto a = reinterpret_cast<std::uintptr_t>(p) & ~std::uintptr_t(4095);
  const auto e = reinterpret_cast<std::uintptr_t>(p) + bytes;
  if (p && bytes >= (std::size_t(1) << 16)) madvise(reinterpret_cast<void*>(a), e - a, MADV_POPULATE_WRITE);
#else
  (void)p;
  (void)bytes;
#endif
}

void* huge_alloc(std::size_t bytes) {
#ifdef __linux__
  if (bytes >= kHugeBlock) {
    const std::size_t page = std::size_t(1) << 21;
    const std::size_t len = (bytes + page - 1) & ~(page - 1);
    void* m = ::mmap(nullptr, len + page, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (m == MAP_FAILED) throw std::bad_alloc();
    // Keep the 2 MiB-aligned part, give the rest back.
    const auto a = reinterpret_cast<std::uintptr_t>(m);
    const std::uintptr_t b = (a + page - 1) & ~(page - 1);
    if (b > a) ::munmap(m, b - a);
    if (a + page > b) ::munmap(reinterpret_cast<void*>(b + len), a + page - b);
    madvise(reinterpret_cast<void*>(b), len, MADV_HUGEPAGE);
    return reinterpret_cast<void*>(b);
  }
#endif
  void* p = std::malloc(bytes ? bytes : 1);
  if (!p) throw std::bad_alloc();
  return p;
}

void huge_free(void* p, std::size_t bytes) noexcept {
  if (!p) return;
#ifdef __linux__
  if (bytes >= kHugeBlock) {
    const std::size_t page = std::size_t(1) << 21;
    ::munmap(p, (bytes + page - 1) & ~(page - 1));
    return;
  }
#endif
  std::free(p);
}

namespace {
[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw InvalidInputError(path + ": " + what);
}
}  // namespace

FileData::FileData(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail(path, "is a directory, not a mesh file");
#ifdef __linux__
  {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) fail(path, std::string("cannot open (") + std::strerror(errno) + ")");
    struct stat st;
    if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
      const auto size = static_cast<std::size_t>(st.st_size);
      void* m = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
      if (m != MAP_FAILED) {
        ::close(fd);
        map_ = m;
        data_ = static_cast<const char*>(m);
        size_ = size;
        return;
      }
    }
    ::close(fd);
  }
#endif
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) fail(path, std::string("cannot open (") + std::strerror(errno) + ")");
  char buf[1 << 16];
  std::size_t got;
  while ((got = std::fread(buf, 1, sizeof buf, f)) > 0) copy_.append(buf, got);
  const bool err = std::ferror(f) != 0;
  std::fclose(f);
  if (err) fail(path, "read error");
  data_ = copy_.data();
  size_ = copy_.size();
}

FileData::~FileData() {
#ifdef __linux__
  if (map_) ::munmap(map_, size_);
#endif
}

}  // namespace reeb::detail
