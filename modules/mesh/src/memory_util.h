#pragma once
// Internal helpers of the mesh module for large arrays and file data.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace reeb::detail {

/// Asks the kernel for transparent huge pages on the 2 MiB-aligned part of
/// [p, p + bytes) (Linux MADV_HUGEPAGE; no-op elsewhere or for small ranges).
/// A 4 KiB page fault costs 10-100 us on the virtual machines this runs on;
/// a 2 MiB page replaces 512 of them. Call it before the memory is first touched.
void advise_huge(const void* p, std::size_t bytes);

/// Blocks of at least this size come from huge_alloc as whole 2 MiB pages.
constexpr std::size_t kHugeBlock = std::size_t(1) << 20;

/// `bytes` of uninitialised memory; from kHugeBlock on, a private anonymous
/// mapping aligned on 2 MiB and advised MADV_HUGEPAGE over its whole length
/// (so that not even its first and last pages fault 4 KiB at a time).
/// Throws std::bad_alloc. Release with huge_free(p, bytes).
void* huge_alloc(std::size_t bytes);
void huge_free(void* p, std::size_t bytes) noexcept;

/// std::allocator that takes large blocks from huge_alloc: for the big
/// temporary arrays of loading and curvature, each written once.
template <class T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) { return static_cast<T*>(huge_alloc(n * sizeof(T))); }
  void deallocate(T* p, std::size_t n) noexcept { huge_free(p, n * sizeof(T)); }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const noexcept { return true; }
  template <class U>
  bool operator!=(const HugePageAllocator<U>&) const noexcept { return false; }
};

template <class T>
using BigVector = std::vector<T, HugePageAllocator<T>>;

/// Faults in [p, p + bytes) for writing with one system call
/// (Linux MADV_POPULATE_WRITE, 5.14+; no-op elsewhere): for memory that is
/// about to be written in full, instead of one page fault per 4 KiB page.
void populate(const void* p, std::size_t bytes);

/// Empties `v` and reserves exactly `n` elements in fresh memory (huge pages
/// for a BigVector; advised huge pages on the aligned interior otherwise).
template <class T, class A>
void reserve_huge(std::vector<T, A>& v, std::size_t n) {
  std::vector<T, A>().swap(v);
  v.reserve(n);
  advise_huge(v.data(), n * sizeof(T));
}

/// `v` = n copies of x, in fresh memory as reserve_huge.
template <class T, class A>
void assign_huge(std::vector<T, A>& v, std::size_t n, const T& x) {
  reserve_huge(v, n);
  v.assign(n, x);
}

/// The bytes of a file: a read-only private mapping of a regular file
/// (populated at once: no page fault per 4 KiB), else a copy read in blocks.
class FileData {
 public:
  /// Throws InvalidInputError "PATH: ..." when the path is a directory, cannot be opened or read.
  explicit FileData(const std::string& path);
  ~FileData();
  FileData(const FileData&) = delete;
  FileData& operator=(const FileData&) = delete;
  std::string_view view() const { return {data_, size_}; }

 private:
  const char* data_ = nullptr;
  std::size_t size_ = 0;
  void* map_ = nullptr;  // non-null when mapped
  std::string copy_;     // used when not mapped
};

}  // namespace reeb::detail
