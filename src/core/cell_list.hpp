#pragma once
// Cell list over the periodic box: cubic cells of side >= the largest search distance, so that
// every pair closer than that sits in neighbouring cells. A singly linked list per cell, sorted by
// particle id (cells hold a few particles, so removal finds the predecessor by a short walk). The
// list does not store a particle's cell: the caller names it on insertion and removal, and must name
// the same cell both times (the engine derives it with cell_at from the exact list centre it keeps,
// never from a rounded position; 4 bytes a particle less).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/box.hpp"

namespace edbd {

// Z-curve (Morton) order of a cell: the interleaved bits of three 21-bit coordinates (neighbouring
// cells get nearby codes, so particles numbered in this order share cache lines and pages).
inline uint64_t morton_code(const std::array<uint32_t, 3>& c) {
  uint64_t code = 0;
  for (int bit = 0; bit < 21; ++bit)
    for (int k = 0; k < 3; ++k) code |= static_cast<uint64_t>((c[k] >> bit) & 1u) << (3 * bit + k);
  return code;
}

class CellList {
 public:
  static constexpr int32_t empty = -1;

  // Cells of side >= min_side (the largest distance searched for), at least 4 per side so
  // that the 27 neighbour cells are distinct and every searched pair is far closer than L/2;
  // at most about one cell per particle, so dilute systems do not pay for empty cells.
  CellList(const Box& box, double min_side, std::size_t n_particles) : box_(box) {
    const int fit = static_cast<int>(box.edge / min_side);
    if (fit < 4)
      throw std::invalid_argument(
          "box too small for the cell list: edge L = " + std::to_string(box.edge) +
          " must be at least 4 neighbour-search distances (" + std::to_string(4 * min_side) +
          "); use more particles");
    const int sparse = std::max(4, static_cast<int>(std::cbrt(static_cast<double>(n_particles))));
    const int n = std::min(fit, sparse);
    per_side_ = n;
    side_ = box.edge / n;
    head_.assign(static_cast<std::size_t>(n) * n * n, empty);
    next_.assign(n_particles, empty);
  }

  int per_side() const { return per_side_; }
  double side() const { return side_; }
  std::array<int, 3> coords(uint32_t c) const {
    return {static_cast<int>(c % per_side_), static_cast<int>((c / per_side_) % per_side_),
            static_cast<int>(c / (per_side_ * per_side_))};
  }
  uint32_t index(int x, int y, int z) const {
    return static_cast<uint32_t>((z * per_side_ + y) * per_side_ + x);
  }
  // The ids 0 .. n-1 in the Z-curve order of their cells, cell_of(i) (a stable sort: the ids of
  // one cell keep their order).
  template <class CellOf>
  std::vector<uint32_t> z_curve_order(uint32_t n, CellOf cell_of) const {
    std::vector<uint64_t> key(n);
    for (uint32_t i = 0; i < n; ++i) {
      const auto c = coords(cell_of(i));
      key[i] = morton_code({static_cast<uint32_t>(c[0]), static_cast<uint32_t>(c[1]), static_cast<uint32_t>(c[2])});
    }
    std::vector<uint32_t> order(n);
    for (uint32_t i = 0; i < n; ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return key[a] < key[b]; });
    return order;
  }
  // Cell containing a folded position.
  uint32_t cell_at(const Vec3& r) const {
    std::array<int, 3> c{};
    for (int k = 0; k < 3; ++k) {
      c[k] = static_cast<int>(r[k] / side_);
      if (c[k] < 0) c[k] = 0;
      if (c[k] >= per_side_) c[k] = per_side_ - 1;
    }
    return index(c[0], c[1], c[2]);
  }

  // Keeps each cell's list sorted by particle id, so that iteration order depends only on the
  // set of particles in a cell, never on history (restarts reproduce it exactly).
  void insert(uint32_t i, uint32_t c) {
    const auto id = static_cast<int32_t>(i);
    int32_t before = empty, after = head_[c];
    while (after != empty && after < id) before = after, after = next_[after];
    next_[i] = after;
    (before != empty ? next_[before] : head_[c]) = id;
  }
  // i must be in cell c.
  void remove(uint32_t i, uint32_t c) {
    const auto id = static_cast<int32_t>(i);
    int32_t* link = &head_[c];
    while (*link != id) link = &next_[*link];
    *link = next_[i];
  }
  void move(uint32_t i, uint32_t from, uint32_t to) { remove(i, from), insert(i, to); }

  // Calls f(j, shift) for every particle j in the 27 cells around cell c; shift is the periodic
  // image offset to add to j's folded position to place it next to cell c.
  template <class F>
  void for_each_neighbour(uint32_t c, F&& f) const {
    for_each_neighbour_cell(c, [&](int32_t first, const Vec3& shift) {
      for (int32_t j = first; j != empty; j = next_[j]) f(static_cast<uint32_t>(j), shift);
    });
  }

  // Calls f(first, shift) for each of the 27 cells around cell c: first is the cell's first
  // particle (empty if none; continue with next()), shift as in for_each_neighbour.
  template <class F>
  void for_each_neighbour_cell(uint32_t c, F&& f) const {
    const auto [cx, cy, cz] = coords(c);
    int x[3], y[3], z[3];
    double sx[3], sy[3], sz[3];
    wrapped_range(cx, x, sx);
    wrapped_range(cy, y, sy);
    wrapped_range(cz, z, sz);
    for (int kz = 0; kz < 3; ++kz)
      for (int ky = 0; ky < 3; ++ky) {
        const int row = (z[kz] * per_side_ + y[ky]) * per_side_;
        for (int kx = 0; kx < 3; ++kx) f(head_[row + x[kx]], Vec3(sx[kx], sy[ky], sz[kz]));
      }
  }
  int32_t next(int32_t j) const { return next_[j]; }

  std::size_t memory_bytes() const {
    return head_.capacity() * sizeof(int32_t) + next_.capacity() * sizeof(int32_t);
  }

 private:
  // Cell coordinates c-1, c, c+1 folded into [0, n) with the image shift of each.
  void wrapped_range(int c, int (&index)[3], double (&shift)[3]) const {
    for (int k = 0; k < 3; ++k) {
      int v = c + k - 1;
      shift[k] = 0.0;
      if (v < 0) v += per_side_, shift[k] = -box_.edge;
      if (v >= per_side_) v -= per_side_, shift[k] = box_.edge;
      index[k] = v;
    }
  }

  Box box_;
  int per_side_ = 0;
  double side_ = 0.0;
  std::vector<int32_t> head_;   // first particle of each cell
  std::vector<int32_t> next_;   // next particle in the same cell
};

}  // namespace edbd
