#pragma once
// Internal helpers shared by the Reeb graph sweep and the exact Reeb charts.

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

#ifdef __linux__
#include <sys/mman.h>
#endif

namespace reeb::reebgraph::detail {

// Large arrays are written once, page by page; on Linux, ask for transparent
// huge pages (a 4 KiB page fault costs ~50 us on virtual machines).
template <class T>
void reserve_huge(std::vector<T>& v, std::size_t n) {
  std::vector<T>().swap(v);
  v.reserve(n);
#ifdef __linux__
  const std::uintptr_t page = std::uintptr_t(1) << 21;
  const auto p = reinterpret_cast<std::uintptr_t>(v.data());
  const std::uintptr_t b = (p + page - 1) & ~(page - 1), e = (p + n * sizeof(T)) & ~(page - 1);
  if (e > b) madvise(reinterpret_cast<void*>(b), e - b, MADV_HUGEPAGE);
#endif
}
template <class T>
void fill_huge(std::vector<T>& v, std::size_t n, const T& x) {
  reserve_huge(v, n);
  v.assign(n, x);
}

// Sweep order (increasing f, ties by index) into `order`: LSD radix sort
// (16-bit digits, stable) of the order-preserving integer image of f,
// starting from index order. O(N).
inline void sweep_order(const std::vector<double>& f, std::vector<int>& order) {
  const int nv = static_cast<int>(f.size());
  std::vector<std::uint64_t> key, key2;
  std::vector<int> idx2;
  reserve_huge(key, nv);
  fill_huge(key2, nv, std::uint64_t(0));
  fill_huge(idx2, nv, 0);
  fill_huge(order, nv, 0);
  for (int v = 0; v < nv; ++v) {
    double x = f[v] == 0.0 ? 0.0 : f[v];  // -0 == +0
    std::uint64_t b;
    std::memcpy(&b, &x, sizeof b);
    key.push_back((b >> 63) ? ~b : (b | (std::uint64_t(1) << 63)));
    order[v] = v;
  }
  std::vector<int> count(1 << 16);
  for (int pass = 0; pass < 4; ++pass) {
    const int shift = 16 * pass;
    std::fill(count.begin(), count.end(), 0);
    for (int i = 0; i < nv; ++i) ++count[(key[i] >> shift) & 0xffff];
    bool trivial = false;
    for (int c : count)
      if (c == nv) trivial = true;
    if (trivial) continue;
    int sum = 0;
    for (auto& c : count) {
      const int n = c;
      c = sum;
      sum += n;
    }
    for (int i = 0; i < nv; ++i) {
      const int pos = count[(key[i] >> shift) & 0xffff]++;
      key2[pos] = key[i];
      idx2[pos] = order[i];
    }
    key.swap(key2);
    order.swap(idx2);
  }
}

}  // namespace reeb::reebgraph::detail
