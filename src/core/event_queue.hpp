#pragma once
// Event calendar: one pending event per particle, ordered by (time, particle id) so that ties
// are broken deterministically. Indexed 4-ary heap holding a copy of each key next to its id
// (sifting never touches the per-particle arrays, and a node's four children share one or two
// cache lines: half the depth of a binary heap): O(log N) per update, O(N) bulk rebuild,
// memory fixed at one entry per particle (it can never grow).
#include <algorithm>
#include <cstdint>
#include <vector>

namespace edbd {

class EventQueue {
 public:
  // times must outlive the queue; times[i] is the key of particle i.
  explicit EventQueue(const std::vector<double>* times) : times_(times) {}

  // Rebuild the whole heap from the current keys (after a bulk re-prediction).
  void rebuild() {
    const uint32_t n = static_cast<uint32_t>(times_->size());
    heap_.resize(n);
    slot_.resize(n);
    for (uint32_t i = 0; i < n; ++i) heap_[i] = {(*times_)[i], i}, slot_[i] = i;
    for (uint32_t k = n / arity + 1; k-- > 0;)
      if (k < n) sift_down(k);
  }
  // The key of particle i changed: restore heap order.
  void update(uint32_t i) {
    const uint32_t k = slot_[i];
    heap_[k].time = (*times_)[i];
    if (k > 0 && before(heap_[k], heap_[(k - 1) / arity]))
      sift_up(k);
    else
      sift_down(k);
  }
  uint32_t top() const { return heap_[0].id; }
  bool empty() const { return heap_.empty(); }
  std::size_t size() const { return heap_.size(); }

  // Heap invariant holds everywhere (for tests).
  bool valid() const {
    for (uint32_t k = 1; k < heap_.size(); ++k)
      if (before(heap_[k], heap_[(k - 1) / arity])) return false;
    for (uint32_t k = 0; k < heap_.size(); ++k)
      if (slot_[heap_[k].id] != k || heap_[k].time != (*times_)[heap_[k].id]) return false;
    return true;
  }
  std::size_t memory_bytes() const {
    return heap_.capacity() * sizeof(Entry) + slot_.capacity() * sizeof(uint32_t);
  }

 private:
  static constexpr uint32_t arity = 4;
  struct Entry {
    double time;
    uint32_t id;
  };
  static bool before(const Entry& a, const Entry& b) {
    return a.time < b.time || (a.time == b.time && a.id < b.id);
  }
  void place(uint32_t k, const Entry& e) { heap_[k] = e, slot_[e.id] = k; }
  void sift_up(uint32_t k) {
    const Entry e = heap_[k];
    while (k > 0) {
      const uint32_t parent = (k - 1) / arity;
      if (!before(e, heap_[parent])) break;
      place(k, heap_[parent]);
      k = parent;
    }
    place(k, e);
  }
  void sift_down(uint32_t k) {
    const uint32_t n = static_cast<uint32_t>(heap_.size());
    const Entry e = heap_[k];
    for (;;) {
      const uint32_t first = arity * k + 1;
      if (first >= n) break;
      const uint32_t last = std::min(first + arity, n);
      uint32_t child = first;
      for (uint32_t c = first + 1; c < last; ++c)
        if (before(heap_[c], heap_[child])) child = c;
      if (!before(heap_[child], e)) break;
      place(k, heap_[child]);
      k = child;
    }
    place(k, e);
  }

  const std::vector<double>* times_;
  std::vector<Entry> heap_;     // heap_[k] = key and particle at heap slot k
  std::vector<uint32_t> slot_;  // slot_[i] = heap slot of particle i
};

}  // namespace edbd
