#pragma once
// Symmetric near-neighbour lists, each contiguous and in its exact order (push at the end, erase
// moves the last into the hole). A list of at most `stride` entries sits in the particle's own
// slot of the inline array; a longer one moves as a whole into a slot of the spill pool (stride
// `wide` >= the longest list), whose index it leaves in the first word of its inline slot, and
// moves back when it shrinks to `stride` again. The inline stride widens by one when the spill
// pool would outgrow one more inline column (spilled x wide > N entries): it settles where the
// few longest lists spill (phi = 0.45: stride 15 for a mean of 12.8), instead of every list
// paying for the longest one. Only the layout changes, never the order of a list. The pool follows
// the inline slots in one array, grown by N/8 entries: a separate pool, reallocated as it grew,
// left its old blocks as resident holes in the heap (N = 1e5: 11.5 instead of 5.2 B a particle).
#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

namespace edbd {

class NeighbourLists {
 public:
  NeighbourLists() = default;
  // `stride`: the inline entries a list starts with (it widens as the lists need).
  NeighbourLists(std::size_t n_particles, uint32_t stride)
      : NeighbourLists(n_particles, stride, stride + 4) {}

  const uint32_t* begin(uint32_t i) const { return data(i); }
  const uint32_t* end(uint32_t i) const { return data(i) + count_[i]; }
  uint32_t count(uint32_t i) const { return count_[i]; }
  // Starts loading i's count and inline slot ahead of use (a spilled list is not fetched); no
  // effect on results.
  void prefetch(uint32_t i) const {
    __builtin_prefetch(&count_[i]);
    __builtin_prefetch(entries_.data() + std::size_t{i} * stride_);
    __builtin_prefetch(entries_.data() + std::size_t{i} * stride_ + stride_ - 1);
  }
  uint32_t stride() const { return stride_; }
  uint32_t spilled() const { return spilled_; }  // lists in the spill pool
  // The pairs listed (each is in both lists).
  uint64_t pairs() const {
    uint64_t entries = 0;
    for (uint16_t c : count_) entries += c;
    return entries / 2;
  }

  // Appends j to i's list only (restoring saved lists, which are symmetric as a whole).
  void append(uint32_t i, uint32_t j) { push(i, j); }
  // Adds j to i's list and i to j's list.
  void link(uint32_t i, uint32_t j) {
    push(i, j);
    push(j, i);
  }
  // Removes i from the lists of all its neighbours and empties i's list.
  void unlink_all(uint32_t i) {
    for (const uint32_t* p = begin(i); p != end(i); ++p) erase(*p, i);  // never moves i's list
    if (count_[i] > stride_) release(entries_[std::size_t{i} * stride_]);
    count_[i] = 0;
  }
  // Empties every list (strides kept).
  void clear() {
    std::fill(count_.begin(), count_.end(), 0);
    entries_.resize(count_.size() * stride_);
    free_slot_ = no_slot;
    spilled_ = 0;
  }
  std::size_t memory_bytes() const {
    return entries_.capacity() * sizeof(uint32_t) + count_.capacity() * sizeof(uint16_t);
  }

 private:
  static constexpr uint32_t no_slot = UINT32_MAX;

  NeighbourLists(std::size_t n_particles, uint32_t stride, uint32_t wide)
      : stride_(stride), wide_(wide), entries_(n_particles * stride), count_(n_particles, 0) {}

  bool is_spilled(uint32_t i) const { return count_[i] > stride_; }
  const uint32_t* pool() const { return entries_.data() + count_.size() * stride_; }
  uint32_t* pool() { return entries_.data() + count_.size() * stride_; }
  uint32_t* data(uint32_t i) { return const_cast<uint32_t*>(std::as_const(*this).data(i)); }
  const uint32_t* data(uint32_t i) const {
    const uint32_t* slot = entries_.data() + std::size_t{i} * stride_;
    return is_spilled(i) ? pool() + std::size_t{*slot} * wide_ : slot;
  }

  void push(uint32_t i, uint32_t j) {
    const uint32_t c = count_[i];
    if (c == stride_) {
      if (std::size_t{spilled_ + 1} * wide_ > count_.size())
        relayout(stride_ + 1, std::max(wide_, stride_ + 2));  // then i's list stays inline
      else
        spill(i);
    } else if (c == wide_) {
      relayout(stride_, wide_ + 2);
    }
    ++count_[i];  // first: it decides where the list now lies
    data(i)[c] = j;
  }
  void erase(uint32_t i, uint32_t j) {
    uint32_t* first = data(i);
    uint32_t* last = first + count_[i];
    uint32_t* p = std::find(first, last, j);
    if (p == last) return;
    *p = *(last - 1);
    if (--count_[i] == stride_) {  // back into its inline slot
      uint32_t* slot = entries_.data() + std::size_t{i} * stride_;
      const uint32_t spill_slot = *slot;
      std::copy_n(first, stride_, slot);
      release(spill_slot);
    }
  }

  // Moves i's full inline list (count == stride) into a spill slot.
  void spill(uint32_t i) {
    const uint32_t s = take();  // first: it may move the array
    uint32_t* slot = entries_.data() + std::size_t{i} * stride_;
    std::copy_n(slot, stride_, pool() + std::size_t{s} * wide_);
    *slot = s;
  }
  uint32_t take() {
    ++spilled_;
    if (free_slot_ != no_slot) {
      const uint32_t s = free_slot_;
      free_slot_ = pool()[std::size_t{s} * wide_];
      return s;
    }
    if (entries_.size() + wide_ > entries_.capacity())  // by N/8 entries (resize would double it)
      entries_.reserve(entries_.size() + (count_.size() / 8 / wide_ + 16) * wide_);
    const std::size_t s = (entries_.size() - count_.size() * stride_) / wide_;
    entries_.resize(entries_.size() + wide_);
    return static_cast<uint32_t>(s);
  }
  void release(uint32_t s) {  // free slots form a list through their first words
    --spilled_;
    pool()[std::size_t{s} * wide_] = free_slot_;
    free_slot_ = s;
  }
  void relayout(uint32_t stride, uint32_t wide) {
    NeighbourLists wider(count_.size(), stride, wide);
    for (uint32_t i = 0; i < count_.size(); ++i) {
      wider.count_[i] = count_[i];
      if (wider.is_spilled(i)) wider.entries_[std::size_t{i} * stride] = wider.take();
      std::copy_n(data(i), count_[i], wider.data(i));
    }
    *this = std::move(wider);
  }

  uint32_t stride_ = 0;               // inline entries per particle
  uint32_t wide_ = 0;                 // entries per spill slot
  std::vector<uint32_t> entries_;     // particle i's inline slot at i * stride_, then the spill slots
  std::vector<uint16_t> count_;
  uint32_t free_slot_ = no_slot;      // first free spill slot
  uint32_t spilled_ = 0;
};

}  // namespace edbd
