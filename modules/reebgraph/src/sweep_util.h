#pragma once
// Internal helpers shared by the Reeb graph sweep and the exact Reeb charts.

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

#include "reeb/mesh/big_vector.h"

namespace reeb::reebgraph::detail {

// Large arrays are written once, page by page: advised for transparent huge
// pages (reeb/mesh/big_vector.h; a 4 KiB page fault costs ~15 us on the VM).
using reeb::detail::reserve_huge;
template <class T>
void fill_huge(std::vector<T>& v, std::size_t n, const T& x) {
  reeb::detail::assign_huge(v, n, x);
}

// Order-preserving integer image of a double (-0 maps to +0's image).
inline std::uint64_t sweep_key(double value) {
  double x = value == 0.0 ? 0.0 : value;  // -0 == +0
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return (b >> 63) ? ~b : (b | (std::uint64_t(1) << 63));
}

// Below this many vertices sweep_order() sorts (key, index) pairs instead:
// the radix sort's four passes over 2^16 counters cost ~0.13 ms whatever the
// size, a sort of 1000 pairs ~6 us (crossover ~5000).
constexpr int kSweepRadixMin = 4096;

// Sweep order (increasing f, ties by index) into `order`: LSD radix sort
// (16-bit digits, stable) of the order-preserving integer image of f,
// starting from index order. O(N). Small inputs: a sort by (key, index),
// which gives the same order.
inline void sweep_order(const std::vector<double>& f, std::vector<int>& order) {
  const int nv = static_cast<int>(f.size());
  if (nv < kSweepRadixMin) {
    std::vector<std::pair<std::uint64_t, int>> keyed(nv);
    for (int v = 0; v < nv; ++v) keyed[v] = {sweep_key(f[v]), v};
    std::sort(keyed.begin(), keyed.end());
    order.assign(nv, 0);
    for (int i = 0; i < nv; ++i) order[i] = keyed[i].second;
    return;
  }
  std::vector<std::uint64_t> key, key2;
  std::vector<int> idx2;
  reserve_huge(key, nv);
  fill_huge(key2, nv, std::uint64_t(0));
  fill_huge(idx2, nv, 0);
  fill_huge(order, nv, 0);
  for (int v = 0; v < nv; ++v) {
    key.push_back(sweep_key(f[v]));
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
