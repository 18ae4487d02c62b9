#pragma once
// Event calendar of the engine: at most one pending event per particle, delivered in exact
// (time, particle id) order (ties broken by the smaller id, so the order never depends on
// history). O(1) per update and per event on average (bucket calendar after G. Paul, "A
// complexity O(1) priority queue for event driven molecular dynamics simulations", J. Comput.
// Phys. 221 (2007) 615):
//  - time is cut into buckets of width w; bucket k = floor((t - origin) / w) is monotone in t,
//    so every event of a later bucket comes after every event of an earlier one;
//  - the events of the current bucket sit in a small binary heap ordered by (time, id); the
//    next M - 1 buckets are a ring of unsorted doubly linked lists; later events wait in an
//    overflow list and move into the ring when the ring reaches them;
//  - infinite keys (no event) are not stored.
// w and M only affect speed, never the order: they are re-chosen from the key distribution at
// every rebuild() and when the calendar runs badly. Memory is fixed at rebuild (2 ints per
// particle and one per bucket) but for the heap, which grows to the largest current bucket seen
// (a few events; reserving room for all N cost 4 bytes a particle). The misses of a large
// calendar (a bucket's chain, a random list head) are prefetched: the next bucket's keys when a
// bucket is entered, and a slot before filing into it (prefetch(), withdraw()/file()).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

namespace edbd {

class EventCalendar {
 public:
  static constexpr uint32_t none = UINT32_MAX;

  // times must outlive the calendar; times[i] is the key of particle i.
  explicit EventCalendar(const std::vector<double>* times) : times_(times) {}

  // Re-reads every key (after a bulk re-prediction) and re-tunes the bucket width.
  void rebuild() {
    if (times_->size() >= std::size_t{overflow_bit}) throw std::length_error("event calendar: too many particles");
    choose_width();
    refile();
  }

  // The key of particle i changed (or i was just executed): file it anew.
  void update(uint32_t i) {
    withdraw(i);
    file(i);
  }
  // update(i) in two steps, for keys of several particles changing at once: each is withdrawn
  // before its key changes (the heap compares the keys it holds), and filed again after.
  // A re-tune re-reads every key, so it waits until nothing is withdrawn.
  void withdraw(uint32_t i) { remove(i), ++withdrawn_; }
  void file(uint32_t i) {
    insert(i);
    --withdrawn_;
    if (++updates_ >= retune_interval() && withdrawn_ == 0) retune();
  }

  // Starts loading what update(i) reads (i's links and, for its present key, the head of its
  // bucket's list; between withdraw(i) and file(i), what file(i) reads), so that these cache
  // misses overlap other work; no effect on the order.
  void prefetch(uint32_t i) const {
    __builtin_prefetch(&link_[i], 1);
    const double t = (*times_)[i];
    if (!(t < infinite)) return;
    const int64_t k = bucket(t);
    if (k > current_ && k < current_ + ring_size()) __builtin_prefetch(&head_[static_cast<uint64_t>(k) & mask_], 1);
  }

  // Particle with the smallest (time, id) among the finite keys; none if there is none.
  uint32_t top() {
    return top([](uint32_t) {});
  }
  // As top(), and calls upcoming(k) for the events k of the next bucket whenever it enters a
  // bucket (a hint for prefetching their data: these events may still change).
  template <class Upcoming>
  uint32_t top(Upcoming&& upcoming) {
    while (heap_.empty())
      if (!advance(upcoming)) return none;
    return heap_[0];
  }

  std::size_t size() const { return heap_.size() + ring_count_ + overflow_count_; }

  // Every finite key is filed exactly once, in the right place (for tests).
  bool valid() const {
    const auto n = static_cast<uint32_t>(times_->size());
    std::size_t filed = 0;
    for (uint32_t k = 0; k < heap_.size(); ++k) {
      if (link_[heap_[k]].next != static_cast<int32_t>(k) || link_[heap_[k]].prev != in_heap) return false;
      if (k > 0 && before(heap_[k], heap_[(k - 1) / 2])) return false;
      if (bucket((*times_)[heap_[k]]) > current_) return false;
      ++filed;
    }
    for (uint32_t list = 0; list <= mask_ + 1; ++list) {
      const int32_t flag = list > mask_ ? overflow_bit : 0;
      int32_t last = -static_cast<int32_t>(list) - 1;
      for (int32_t i = head_[list]; i != end_of_list; last = i | flag, i = link_[i].next) {
        if (link_[i].prev != last) return false;
        const int64_t k = bucket((*times_)[i]);
        if (list <= mask_ && (k <= current_ || k >= current_ + ring_size() ||
                              (static_cast<uint64_t>(k) & mask_) != list))
          return false;
        if (list > mask_ && (k < overflow_min_ || k <= current_)) return false;
        ++filed;
      }
    }
    for (uint32_t i = 0; i < n; ++i)
      if ((link_[i].prev == absent) != !((*times_)[i] < infinite)) return false;
    return filed == size();
  }

  std::size_t memory_bytes() const {
    return link_.capacity() * sizeof(Link) + head_.capacity() * sizeof(int32_t) +
           heap_.capacity() * sizeof(uint32_t);
  }

 private:
  // link_[i].prev: previous particle in i's list (>= 0; with overflow_bit set in the overflow list),
  // -(list + 1) for the head of list `list` (ring slots 0..M-1, overflow M), in_heap (link_[i].next
  // is then i's heap slot) or absent. Keys may change before update(), so a particle's list is
  // never re-derived from its key.
  static constexpr int32_t absent = std::numeric_limits<int32_t>::min();
  static constexpr int32_t overflow_bit = int32_t{1} << 30;
  static constexpr int32_t in_heap = absent + 1;
  static constexpr int32_t end_of_list = -1;
  static constexpr int64_t max_bucket = int64_t{1} << 60;
  static constexpr double infinite = std::numeric_limits<double>::infinity();

  int64_t ring_size() const { return int64_t{mask_} + 1; }
  uint32_t overflow_list() const { return mask_ + 1; }

  // Bucket of time t: floor((t - origin) / w), monotone in t (truncation of a value >= 0, or
  // 0 for rounding just below the origin); capped far beyond any ring.
  int64_t bucket(double t) const {
    const double q = (t - origin_) * inverse_width_;
    return q < static_cast<double>(max_bucket) ? static_cast<int64_t>(q) : max_bucket;
  }

  bool before(uint32_t a, uint32_t b) const {
    const double ta = (*times_)[a], tb = (*times_)[b];
    return ta < tb || (ta == tb && a < b);
  }

  void insert(uint32_t i) {
    const double t = (*times_)[i];
    if (!(t < infinite)) return;  // link_[i].prev is absent
    const int64_t k = bucket(t);
    if (k <= current_) {
      heap_push(i);
    } else if (k < current_ + ring_size()) {
      link(i, static_cast<uint32_t>(static_cast<uint64_t>(k) & mask_));
      ++ring_count_;
    } else {
      link(i, overflow_list());
      ++overflow_count_;
      overflow_min_ = std::min(overflow_min_, k);
    }
  }

  void remove(uint32_t i) {
    const int32_t p = link_[i].prev;
    if (p == absent) return;
    if (p == in_heap) {
      heap_erase(static_cast<uint32_t>(link_[i].next));
    } else {
      const int32_t n = link_[i].next;
      bool overflow;
      if (p >= 0) {
        link_[p & ~overflow_bit].next = n;
        overflow = (p & overflow_bit) != 0;
      } else {
        head_[-p - 1] = n;
        overflow = static_cast<uint32_t>(-p - 1) == overflow_list();
      }
      if (n != end_of_list) link_[n].prev = p;
      if (overflow) --overflow_count_; else --ring_count_;
    }
    link_[i].prev = absent;
  }

  void link(uint32_t i, uint32_t list) {
    const int32_t h = head_[list];
    link_[i].next = h;
    link_[i].prev = -static_cast<int32_t>(list) - 1;
    if (h != end_of_list) link_[h].prev = static_cast<int32_t>(i) | (list == overflow_list() ? overflow_bit : 0);
    head_[list] = static_cast<int32_t>(i);
  }

  // Moves to the next non-empty bucket and files its events in the heap; false if none is left.
  template <class Upcoming>
  bool advance(Upcoming& upcoming) {
    for (;;) {
      if (ring_count_ == 0) {
        if (overflow_count_ == 0) return false;
        if (overflow_min_ > current_ + 1) current_ = overflow_min_ - 1;  // skip empty stretch
      }
      ++current_;
      ++advances_;
      if (current_ >= overflow_min_) refill_ring_from_overflow();
      const uint32_t slot = static_cast<uint32_t>(static_cast<uint64_t>(current_) & mask_);
      for (int32_t i = head_[slot]; i != end_of_list;) {
        const int32_t n = link_[i].next;
        heap_push(static_cast<uint32_t>(i));
        --ring_count_;
        i = n;
      }
      head_[slot] = end_of_list;
      prefetch_bucket(current_ + 1, upcoming);
      if (!heap_.empty()) return true;
    }
  }

  // Starts loading the keys of bucket k's events, which the next advance() reads one after the
  // other (a chain of dependent misses otherwise), and hands them to upcoming.
  template <class Upcoming>
  void prefetch_bucket(int64_t k, Upcoming& upcoming) const {
    for (int32_t i = head_[static_cast<uint64_t>(k) & mask_]; i != end_of_list; i = link_[i].next) {
      __builtin_prefetch(&(*times_)[i]);
      upcoming(static_cast<uint32_t>(i));
    }
  }

  // Files the overflow events that the ring now reaches; the rest keep an exact lower bound.
  void refill_ring_from_overflow() {
    overflow_min_ = max_bucket;
    for (int32_t i = head_[overflow_list()]; i != end_of_list;) {
      const int32_t n = link_[i].next;
      const int64_t k = bucket((*times_)[i]);
      if (k < current_ + ring_size()) {
        // unlink from the overflow list (k >= current_: the bound was reached just now)
        const int32_t p = link_[i].prev;
        if (p >= 0) link_[p & ~overflow_bit].next = n; else head_[overflow_list()] = n;
        if (n != end_of_list) link_[n].prev = p;
        --overflow_count_;
        link(static_cast<uint32_t>(i), static_cast<uint32_t>(static_cast<uint64_t>(k) & mask_));
        ++ring_count_;
      } else {
        overflow_min_ = std::min(overflow_min_, k);
      }
      i = n;
    }
  }

  // Files every key anew (the bucket width already chosen).
  void refile() {
    const auto n = static_cast<uint32_t>(times_->size());
    link_.assign(n, Link{0, absent});
    heap_.clear();
    uint32_t buckets = 16;
    while (buckets < n) buckets *= 2;
    head_.assign(buckets + 1, end_of_list);
    mask_ = buckets - 1;
    double t_min = infinite;
    for (double t : *times_) t_min = std::min(t_min, t);
    origin_ = t_min < infinite ? t_min : 0.0;
    current_ = 0;
    ring_count_ = overflow_count_ = 0;
    overflow_min_ = max_bucket;
    updates_ = advances_ = 0;
    for (uint32_t i = 0; i < n; ++i) insert(i);
  }

  // Bucket width for about two events per bucket near the front if the keys are spread like
  // the present ones (mean distance from the earliest key over the number of keys).
  void choose_width() {
    double t_min = infinite, sum = 0.0;
    std::size_t count = 0;
    for (double t : *times_)
      if (t < infinite) t_min = std::min(t_min, t), ++count;
    for (double t : *times_)
      if (t < infinite) sum += t - t_min;
    const double c = static_cast<double>(count);
    set_width(count > 1 ? 2.0 * sum / (c * c) : 0.0);
  }
  void set_width(double width) {
    width_ = width;
    inverse_width_ = width > 0.0 && std::isfinite(1.0 / width) ? 1.0 / width : 0.0;
  }

  // Every few sweeps of the ring, the width is corrected by the measured updates per bucket
  // (target about three): keys drift (a cooling system slows down, a dense one speeds up).
  uint64_t retune_interval() const { return 8 * uint64_t{mask_ + 1}; }
  void retune() {
    const double per_bucket = static_cast<double>(updates_) / static_cast<double>(std::max<uint64_t>(advances_, 1));
    updates_ = advances_ = 0;
    if (per_bucket <= 16.0 && per_bucket >= 0.25) return;
    if (inverse_width_ == 0.0) choose_width(); else set_width(width_ * std::clamp(3.0 / per_bucket, 1.0 / 64, 64.0));
    refile();
  }

  void heap_push(uint32_t i) {
    heap_.push_back(i);
    sift_up(static_cast<uint32_t>(heap_.size() - 1), i);
  }
  void heap_erase(uint32_t k) {
    const uint32_t last = heap_.back();
    heap_.pop_back();
    if (k == heap_.size()) return;
    if (k > 0 && before(last, heap_[(k - 1) / 2])) sift_up(k, last); else sift_down(k, last);
  }
  void place(uint32_t k, uint32_t i) {
    heap_[k] = i;
    link_[i].next = static_cast<int32_t>(k);
    link_[i].prev = in_heap;
  }
  void sift_up(uint32_t k, uint32_t i) {
    while (k > 0) {
      const uint32_t parent = (k - 1) / 2;
      if (!before(i, heap_[parent])) break;
      place(k, heap_[parent]);
      k = parent;
    }
    place(k, i);
  }
  void sift_down(uint32_t k, uint32_t i) {
    const auto n = static_cast<uint32_t>(heap_.size());
    for (;;) {
      uint32_t child = 2 * k + 1;
      if (child >= n) break;
      if (child + 1 < n && before(heap_[child + 1], heap_[child])) ++child;
      if (!before(heap_[child], i)) break;
      place(k, heap_[child]);
      k = child;
    }
    place(k, i);
  }

  const std::vector<double>* times_;
  struct Link {
    int32_t next, prev;  // see above; side by side, so that an update reads one cache line per particle
  };
  std::vector<Link> link_;            // per particle
  std::vector<int32_t> head_;         // first particle of each ring slot, then of the overflow
  std::vector<uint32_t> heap_;        // the current bucket, a binary heap of particle ids
  uint32_t mask_ = 0;                 // M - 1 (M ring slots, a power of two)
  double origin_ = 0.0, width_ = 0.0, inverse_width_ = 0.0;
  int64_t current_ = 0;               // bucket of the heap
  int64_t overflow_min_ = max_bucket; // no overflow event has a smaller bucket
  std::size_t ring_count_ = 0, overflow_count_ = 0;
  uint64_t updates_ = 0, advances_ = 0;  // for retune()
  uint32_t withdrawn_ = 0;               // withdrawn and not yet filed again
};

}  // namespace edbd
