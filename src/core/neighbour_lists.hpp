#pragma once
// Symmetric near-neighbour lists with a fixed capacity per particle, stored flat: particle i's
// neighbours are ids_[i * capacity, i * capacity + count_[i]). The capacity is the longest list
// so far plus a little: it grows in steps of two (a list rarely outgrows it, and every list pays
// for the longest one).
#include <algorithm>
#include <cstdint>
#include <vector>

namespace edbd {

class NeighbourLists {
 public:
  NeighbourLists() = default;
  NeighbourLists(std::size_t n_particles, uint32_t capacity)
      : capacity_(capacity), ids_(n_particles * capacity), count_(n_particles, 0) {}

  const uint32_t* begin(uint32_t i) const { return ids_.data() + std::size_t{i} * capacity_; }
  const uint32_t* end(uint32_t i) const { return begin(i) + count_[i]; }
  uint32_t count(uint32_t i) const { return count_[i]; }
  // Starts loading i's list (its count and the lines of its slot) ahead of use; no effect on results.
  void prefetch(uint32_t i) const {
    __builtin_prefetch(&count_[i]);
    __builtin_prefetch(begin(i));
    __builtin_prefetch(begin(i) + capacity_ - 1);
  }
  uint32_t capacity() const { return capacity_; }
  // The pairs listed (each is in both lists).
  uint64_t pairs() const {
    uint64_t entries = 0;
    for (uint16_t c : count_) entries += c;
    return entries / 2;
  }

  // Appends j to i's list only (restoring saved lists, which are symmetric as a whole).
  void append(uint32_t i, uint32_t j) {
    if (count_[i] == capacity_) grow();
    push(i, j);
  }
  // Adds j to i's list and i to j's list.
  void link(uint32_t i, uint32_t j) {
    if (count_[i] == capacity_ || count_[j] == capacity_) grow();
    push(i, j);
    push(j, i);
  }
  // Removes i from the lists of all its neighbours and empties i's list.
  void unlink_all(uint32_t i) {
    for (const uint32_t* p = begin(i); p != end(i); ++p) erase(*p, i);
    count_[i] = 0;
  }
  // Empties every list (capacity kept).
  void clear() { std::fill(count_.begin(), count_.end(), 0); }
  std::size_t memory_bytes() const {
    return ids_.capacity() * sizeof(uint32_t) + count_.capacity() * sizeof(uint16_t);
  }

 private:
  void push(uint32_t i, uint32_t j) { ids_[std::size_t{i} * capacity_ + count_[i]++] = j; }
  void erase(uint32_t i, uint32_t j) {
    uint32_t* first = ids_.data() + std::size_t{i} * capacity_;
    uint32_t* last = first + count_[i];
    uint32_t* p = std::find(first, last, j);
    if (p != last) *p = *(last - 1), --count_[i];
  }
  void grow() {
    const uint32_t wider = capacity_ + 2;
    std::vector<uint32_t> ids(count_.size() * wider);
    for (std::size_t i = 0; i < count_.size(); ++i)
      std::copy_n(ids_.data() + i * capacity_, count_[i], ids.data() + i * wider);
    ids_.swap(ids);
    capacity_ = wider;
  }

  uint32_t capacity_ = 0;
  std::vector<uint32_t> ids_;
  std::vector<uint16_t> count_;
};

}  // namespace edbd
