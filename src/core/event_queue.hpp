#pragma once
// Event calendar: one pending event per particle, ordered by (time, particle id) so that ties
// are broken deterministically. Indexed binary heap: O(log N) per update, O(N) bulk rebuild,
// memory fixed at two 32-bit indices per particle (it can never grow).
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
    for (uint32_t i = 0; i < n; ++i) heap_[i] = i, slot_[i] = i;
    for (uint32_t k = n / 2; k-- > 0;) sift_down(k);
  }
  // The key of particle i changed: restore heap order.
  void update(uint32_t i) {
    const uint32_t k = slot_[i];
    if (k > 0 && before(i, heap_[(k - 1) / 2]))
      sift_up(k);
    else
      sift_down(k);
  }
  uint32_t top() const { return heap_[0]; }
  bool empty() const { return heap_.empty(); }
  std::size_t size() const { return heap_.size(); }

  // Heap invariant holds everywhere (for tests).
  bool valid() const {
    for (uint32_t k = 1; k < heap_.size(); ++k)
      if (before(heap_[k], heap_[(k - 1) / 2])) return false;
    for (uint32_t k = 0; k < heap_.size(); ++k)
      if (slot_[heap_[k]] != k) return false;
    return true;
  }

 private:
  bool before(uint32_t a, uint32_t b) const {
    const double ta = (*times_)[a], tb = (*times_)[b];
    return ta < tb || (ta == tb && a < b);
  }
  void place(uint32_t k, uint32_t id) { heap_[k] = id, slot_[id] = k; }
  void sift_up(uint32_t k) {
    const uint32_t id = heap_[k];
    while (k > 0) {
      const uint32_t parent = (k - 1) / 2;
      if (!before(id, heap_[parent])) break;
      place(k, heap_[parent]);
      k = parent;
    }
    place(k, id);
  }
  void sift_down(uint32_t k) {
    const uint32_t n = static_cast<uint32_t>(heap_.size());
    const uint32_t id = heap_[k];
    for (;;) {
      uint32_t child = 2 * k + 1;
      if (child >= n) break;
      if (child + 1 < n && before(heap_[child + 1], heap_[child])) ++child;
      if (!before(heap_[child], id)) break;
      place(k, heap_[child]);
      k = child;
    }
    place(k, id);
  }

  const std::vector<double>* times_;
  std::vector<uint32_t> heap_;  // heap_[k] = particle at heap slot k
  std::vector<uint32_t> slot_;  // slot_[i] = heap slot of particle i
};

}  // namespace edbd
