// Neighbour lists: inline slots and the spill pool give exactly the lists of a plain
// vector-of-vectors model (same order: push at the end, erase moves the last into the hole).
#include <catch2/catch.hpp>

#include <algorithm>
#include <random>
#include <vector>

#include "core/neighbour_lists.hpp"

using namespace edbd;

namespace {

struct ModelLists {
  std::vector<std::vector<uint32_t>> list;
  void push(uint32_t i, uint32_t j) { list[i].push_back(j); }
  void erase(uint32_t i, uint32_t j) {
    auto& l = list[i];
    const auto p = std::find(l.begin(), l.end(), j);
    if (p != l.end()) *p = l.back(), l.pop_back();
  }
  void unlink_all(uint32_t i) {
    for (uint32_t j : list[i]) erase(j, i);
    list[i].clear();
  }
};

void check_same(const NeighbourLists& lists, const ModelLists& model) {
  uint64_t entries = 0;
  for (uint32_t i = 0; i < model.list.size(); ++i) {
    REQUIRE(lists.count(i) == model.list[i].size());
    REQUIRE(std::vector<uint32_t>(lists.begin(i), lists.end(i)) == model.list[i]);
    entries += model.list[i].size();
  }
  REQUIRE(lists.pairs() == entries / 2);
}

// Random relinking as the engine does it (unlink_all, then links to a random set), with `reach`
// neighbours a particle on average; checks against the model after every step.
void relink_randomly(uint32_t n, double reach, int steps, uint32_t seed,
                     NeighbourLists& lists, ModelLists& model) {
  std::mt19937 rng(seed);
  std::bernoulli_distribution linked(reach / n);
  for (int step = 0; step < steps; ++step) {
    const uint32_t i = rng() % n;
    lists.unlink_all(i);
    model.unlink_all(i);
    for (uint32_t j = 0; j < n; ++j)
      if (j != i && linked(rng)) lists.link(i, j), model.push(i, j), model.push(j, i);
    check_same(lists, model);
  }
}

}  // namespace

TEST_CASE("neighbour lists: spilled and inline lists keep the exact order of the model", "[engine]") {
  const uint32_t n = 400;
  NeighbourLists lists(n, 4);
  ModelLists model{std::vector<std::vector<uint32_t>>(n)};
  relink_randomly(n, 6.0, 3000, 7, lists, model);
  // The stride widened beyond 4 (6 neighbours on average), and some lists are spilled.
  CHECK(lists.stride() > 4);
  CHECK(lists.spilled() > 0);
  // Lists far longer than any stride or spill slot: one particle linked to every other.
  lists.unlink_all(0), model.unlink_all(0);
  for (uint32_t j = 1; j < n; ++j) lists.link(0, j), model.push(0, j), model.push(j, 0);
  check_same(lists, model);
  CHECK(lists.count(0) == n - 1);
  // And back: shorter lists return into their inline slots, the others are untouched.
  relink_randomly(n, 2.0, 3000, 8, lists, model);
  for (uint32_t i = 0; i < n; ++i) lists.unlink_all(i), model.unlink_all(i);
  check_same(lists, model);
  CHECK(lists.spilled() == 0);
}

TEST_CASE("neighbour lists: erase moves the last entry into the hole, across the spill boundary", "[engine]") {
  // A stride of 2 and many particles: a list of 3 is spilled without the stride widening.
  const uint32_t n = 1000;
  NeighbourLists lists(n, 2);
  ModelLists model{std::vector<std::vector<uint32_t>>(n)};
  for (uint32_t j : {5u, 6u, 7u, 8u}) lists.link(1, j), model.push(1, j), model.push(j, 1);
  REQUIRE(lists.stride() == 2);
  CHECK(lists.spilled() == 1);
  CHECK(std::vector<uint32_t>(lists.begin(1), lists.end(1)) == std::vector<uint32_t>{5, 6, 7, 8});
  lists.unlink_all(6), model.unlink_all(6);  // 1's list: 5 8 7, still spilled
  CHECK(std::vector<uint32_t>(lists.begin(1), lists.end(1)) == std::vector<uint32_t>{5, 8, 7});
  lists.unlink_all(5), model.unlink_all(5);  // 7 8: back inline
  CHECK(std::vector<uint32_t>(lists.begin(1), lists.end(1)) == std::vector<uint32_t>{7, 8});
  CHECK(lists.spilled() == 0);
  check_same(lists, model);
  // Restoring saved lists one side at a time (append), then clearing all.
  for (uint32_t j : {9u, 3u, 4u, 2u}) lists.append(0, j), model.push(0, j);
  check_same(lists, model);
  lists.clear();
  for (auto& l : model.list) l.clear();
  check_same(lists, model);
  CHECK(lists.spilled() == 0);
}
