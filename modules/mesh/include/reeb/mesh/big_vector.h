#pragma once
/// \file
/// Internal memory helpers for the large per-vertex and per-edge arrays of the
/// pipeline (loading, curvature, geodesics, Morse function, Reeb graph,
/// skeleton). Not part of the stable API: namespace reeb::detail; the
/// functions are implemented in the mesh module (src/memory_util.cpp).
///
/// Why: on the virtual machines this runs on, a first-touch 4 KiB page fault
/// costs 10-100 us (~15 us measured on the benchmark VM), against ~0.3 us per
/// 4 KiB when the range is advised for 2 MiB transparent huge pages (Linux THP
/// in `madvise` mode). A 4M-triangle mesh has ~2M vertices and ~12M halfedge
/// slots: every fresh 16 MiB per-vertex array costs 4096 such faults.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace reeb::detail {

/// Asks the kernel for transparent huge pages on the 2 MiB-aligned part of
/// [p, p + bytes) (Linux MADV_HUGEPAGE; no-op elsewhere or for small ranges).
/// Call it before the memory is first touched.
void advise_huge(const void* p, std::size_t bytes);

/// Blocks of at least this size come from huge_alloc as whole 2 MiB pages.
constexpr std::size_t kHugeBlock = std::size_t(1) << 20;

/// `bytes` of uninitialised memory; from kHugeBlock on, a private anonymous
/// mapping aligned on 2 MiB and advised MADV_HUGEPAGE over its whole length
/// (so that not even its first and last pages fault 4 KiB at a time).
/// Throws std::bad_alloc. Release with huge_free(p, bytes).
void* huge_alloc(std::size_t bytes);
void huge_free(void* p, std::size_t bytes) noexcept;

/// std::allocator that takes large blocks from huge_alloc: for big internal
/// arrays that are written once or reset in place (not for arrays that grow
/// by push_back from empty: each doubling would map a fresh block).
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
/// for a BigVector; advised huge pages on the aligned interior of a
/// std::vector's block otherwise, which is how arrays that the public API
/// returns as std::vector get them).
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

/// `v` = a copy of [first, last), in fresh memory as reserve_huge.
template <class T, class A, class It>
void copy_huge(std::vector<T, A>& v, It first, It last) {
  reserve_huge(v, static_cast<std::size_t>(last - first));
  v.assign(first, last);
}

}  // namespace reeb::detail
