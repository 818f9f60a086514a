#pragma once
/// \file
/// A quaternary min-heap of (key, vertex) pairs for the priority floods of the
/// Morse stage (each vertex pushed at most once).

#include <cstddef>
#include <utility>
#include <vector>

namespace reeb::geodesics {

/// Lexicographic (key, vertex) order without branches: the comparisons of a
/// heap's sift-down are data-dependent coin flips, and mispredicted branches
/// dominate a heap's cost. `Key` is an arithmetic type; NaN keys are not allowed.
template <class Key>
inline bool heap_item_less(const std::pair<Key, int>& a, const std::pair<Key, int>& b) {
  return (a.first < b.first) | ((a.first == b.first) & (a.second < b.second));
}

/// Min-heap of (key, vertex) pairs, four children per node, branchless child
/// selection. Pops in increasing (key, vertex) order, so with unique pairs the
/// pop order is exactly that of std::push_heap / std::pop_heap with
/// std::greater<>: swapping one for the other changes no result.
/// push and pop are O(log n).
template <class Key>
class QuaternaryHeap {
 public:
  using Item = std::pair<Key, int>;

  bool empty() const { return heap_.empty(); }
  std::size_t size() const { return heap_.size(); }
  void clear() { heap_.clear(); }
  void reserve(std::size_t n) { heap_.reserve(n); }
  /// Smallest entry (the heap must not be empty).
  const Item& top() const { return heap_.front(); }

  /// Adds (key, vertex).
  void push(Key key, int vertex) {
    const Item x(key, vertex);
    std::size_t i = heap_.size();
    heap_.push_back(x);
    while (i > 0) {
      const std::size_t parent = (i - 1) / 4;
      if (!heap_item_less(x, heap_[parent])) break;
      heap_[i] = heap_[parent];
      i = parent;
    }
    heap_[i] = x;
  }

  /// Removes and returns the smallest entry (the heap must not be empty).
  Item pop() {
    const Item top = heap_.front();
    const Item x = heap_.back();
    heap_.pop_back();
    const std::size_t n = heap_.size();
    if (n == 0) return top;
    std::size_t i = 0;
    for (;;) {
      const std::size_t first = 4 * i + 1;
      if (first >= n) break;
      std::size_t m;
      if (first + 4 <= n) {
        const std::size_t a = heap_item_less(heap_[first + 1], heap_[first]) ? first + 1 : first;
        const std::size_t b = heap_item_less(heap_[first + 3], heap_[first + 2]) ? first + 3 : first + 2;
        m = heap_item_less(heap_[b], heap_[a]) ? b : a;
      } else {
        m = first;
        for (std::size_t j = first + 1; j < n; ++j) m = heap_item_less(heap_[j], heap_[m]) ? j : m;
      }
      if (!heap_item_less(heap_[m], x)) break;
      heap_[i] = heap_[m];
      i = m;
    }
    heap_[i] = x;
    return top;
  }

 private:
  std::vector<Item> heap_;
};

}  // namespace reeb::geodesics
