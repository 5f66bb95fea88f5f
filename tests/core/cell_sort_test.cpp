#include "core/cell_sort.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <random>
#include <set>

#include "core/neighbor_list.hpp"

using namespace mpspd;

namespace {
// Neighbour lists keyed by particle id, each a set of ids: independent of the order of the set.
std::map<std::int32_t, std::set<std::int32_t>> lists_by_id(const ParticleSet& s, const CellGrid& grid, double r) {
  const PointCloud pc{s.x(), s.y(), s.z(), s.size()};
  NeighborList nl;
  find_neighbors(grid, pc, pc, 0, s.size(), r, true, nl);
  std::map<std::int32_t, std::set<std::int32_t>> out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    auto& row = out[s.id()[i]];
    for (std::uint32_t k = nl.start[i]; k < nl.start[i + 1]; ++k) row.insert(s.id()[nl.index[k]]);
  }
  return out;
}
}  // namespace

TEST(CellSort, KeepsFieldsConsistentAndNeighboursUnchanged) {
  ParticleSet s("fluid");
  const int v = s.add_real("velocity", 3);
  const int t = s.add_int("type");
  const std::size_t n = 4000;
  s.resize(n);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vec3> pos(n);
  for (std::size_t i = 0; i < n; ++i) {
    pos[i] = {u(rng), u(rng), 0.5 * u(rng)};
    s.set_position(i, pos[i]);
    for (int c = 0; c < 3; ++c) s.real(v, c)[i] = 3.0 * i + c;
    s.integer(t)[i] = std::int32_t(i % 7);
  }
  const Aabb box{{0, 0, 0}, {1, 1, 0.5}};
  const double r = 0.06;
  CellGrid grid;
  grid.build(s.x(), s.y(), s.z(), n, r, box);
  EXPECT_FALSE(grid.identity_order());
  const auto before = lists_by_id(s, grid, r);

  sort_by_cell(s, r, box, grid);
  ASSERT_EQ(s.size(), n);
  std::vector<std::int32_t> ids(s.id(), s.id() + n);
  std::sort(ids.begin(), ids.end());
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(ids[i], std::int32_t(i)) << "every particle once";
  for (std::size_t i = 0; i < n; ++i) {
    const auto id = std::size_t(s.id()[i]);
    ASSERT_EQ(s.position(i), pos[id]);
    for (int c = 0; c < 3; ++c) ASSERT_EQ(s.real(v, c)[i], 3.0 * id + c);
    ASSERT_EQ(s.integer(t)[i], std::int32_t(id % 7));
  }
  // The set is now in cell order: the rebuilt grid's order is the identity.
  std::vector<std::uint32_t> identity(n);
  std::iota(identity.begin(), identity.end(), 0u);
  EXPECT_EQ(grid.sorted(), identity);
  EXPECT_TRUE(grid.identity_order());
  EXPECT_EQ(lists_by_id(s, grid, r), before);
}
