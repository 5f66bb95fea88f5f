#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <limits>
#include <random>
#include <stdexcept>

#include "core/cell_grid.hpp"
#include "core/neighbor_list.hpp"

using namespace mpspd;

namespace {

struct Points {
  std::vector<double> x, y, z;
  std::size_t size() const { return x.size(); }
  void add(const Vec3& p) { x.push_back(p.x), y.push_back(p.y), z.push_back(p.z); }
  PointCloud cloud() const { return {x.data(), y.data(), z.data(), x.size()}; }
};

Points random_points(std::size_t n, const Aabb& spread, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  Points p;
  const Vec3 e = spread.size();
  for (std::size_t i = 0; i < n; ++i)
    p.add({spread.lo.x + e.x * u(rng), spread.lo.y + e.y * u(rng), spread.lo.z + e.z * u(rng)});
  return p;
}

Points lattice(int nx, int ny, int nz, double dp) {
  Points p;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) p.add({(i + 0.5) * dp, (j + 0.5) * dp, (k + 0.5) * dp});
  return p;
}

// The neighbours of every query by checking every pair, sorted.
std::vector<std::vector<std::uint32_t>> brute_force(const Points& t, const Points& q, double r, bool same_set) {
  std::vector<std::vector<std::uint32_t>> out(q.size());
  for (std::size_t i = 0; i < q.size(); ++i)
    for (std::size_t j = 0; j < t.size(); ++j) {
      if (same_set && i == j) continue;
      const double dx = t.x[j] - q.x[i], dy = t.y[j] - q.y[i], dz = t.z[j] - q.z[i];
      if (dx * dx + dy * dy + dz * dz < r * r) out[i].push_back(std::uint32_t(j));
    }
  return out;
}

std::vector<std::uint32_t> sorted_row(const NeighborList& nl, std::size_t i) {
  std::vector<std::uint32_t> row(nl.index.begin() + nl.start[i], nl.index.begin() + nl.start[i + 1]);
  std::sort(row.begin(), row.end());
  return row;
}

void expect_matches_brute_force(const Points& t, const Points& q, double cell, const Aabb& box, double r,
                                bool same_set) {
  CellGrid grid;
  grid.build(t.x.data(), t.y.data(), t.z.data(), t.size(), cell, box);
  NeighborList nl;
  find_neighbors(grid, t.cloud(), q.cloud(), 0, q.size(), r, same_set, nl);
  const auto ref = brute_force(t, q, r, same_set);
  ASSERT_EQ(nl.queries(), q.size());
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    ASSERT_EQ(sorted_row(nl, i), ref[i]) << "query " << i << " radius " << r << " cell " << cell;
    pairs += ref[i].size();
  }
  EXPECT_EQ(nl.index.size(), pairs);
  EXPECT_GT(pairs, 0u) << "the case should have neighbours at all";
}

}  // namespace

TEST(NeighborSearch, RandomPointsSameSetSeveralRadii) {
  const Aabb box{{0, 0, 0}, {1, 1, 1}};
  const Points p = random_points(3000, box, 1);
  const double cell = 0.1;
  for (double r : {0.03, 0.1, 0.17, 0.35})  // smaller than, equal to and larger than the cell
    expect_matches_brute_force(p, p, cell, box, r, true);
  // A radius of many cells (the search's untrimmed path).
  expect_matches_brute_force(p, p, 0.02, box, 0.35, true);
}

TEST(NeighborSearch, RandomPointsTwoSets) {
  const Aabb box{{0, 0, 0}, {1, 1, 1}};
  const Points targets = random_points(2000, box, 2);
  const Points queries = random_points(700, {{-0.2, -0.2, -0.2}, {1.2, 1.2, 1.2}}, 3);
  for (double r : {0.05, 0.12, 0.3}) expect_matches_brute_force(targets, queries, 0.1, box, r, false);
}

TEST(NeighborSearch, PointsOutsideTheGridBoxAreFound) {
  // The grid covers only the middle of the cloud: outer points land in the border cells.
  const Points p = random_points(2000, {{-1, -1, -1}, {2, 2, 2}}, 4);
  const Aabb box{{0, 0, 0}, {1, 1, 1}};
  for (double r : {0.08, 0.2, 0.5}) expect_matches_brute_force(p, p, 0.1, box, r, true);
  // Queries far away from every cell.
  Points far;
  far.add({-50, 0.5, 0.5});
  far.add({0.5, 80, 0.5});
  far.add({2.1, 2.1, 2.1});
  expect_matches_brute_force(p, far, 0.1, box, 1.0, false);
}

TEST(NeighborSearch, LatticeCountsMatchTheory) {
  // On a cubic lattice an interior particle has 32 neighbours within 2.01 dp
  // (|v|^2 = 1, 2, 3, 4: 6 + 12 + 8 + 6) and 122 within 3.015 dp (the PD family).
  const double dp = 0.01;
  const Points p = lattice(12, 12, 12, dp);
  const Aabb box{{0, 0, 0}, {0.12, 0.12, 0.12}};
  for (auto [r, expected] : {std::pair{2.01 * dp, 32u}, std::pair{3.015 * dp, 122u}}) {
    CellGrid grid;
    grid.build(p.x.data(), p.y.data(), p.z.data(), p.size(), r, box);
    NeighborList nl;
    find_neighbors(grid, p.cloud(), p.cloud(), 0, p.size(), r, true, nl);
    const std::size_t centre = (6 * 12 + 6) * 12 + 6;
    EXPECT_EQ(nl.count(centre), expected) << "radius " << r / dp << " dp";
  }
  // Lattice points on cell faces (cell = dp, = 2 dp) and radii on lattice distances.
  for (double cell : {dp, 2 * dp, 4.1 * dp})
    for (double r : {1.0 * dp, 2.01 * dp, 4.1 * dp}) expect_matches_brute_force(p, p, cell, box, r, true);
}

TEST(NeighborSearch, LatticeTwoSetsFluidAndWall) {
  const double dp = 0.01;
  Points fluid = lattice(8, 8, 6, dp);
  Points wall;  // three layers under the fluid
  for (int k = -3; k < 0; ++k)
    for (int j = -3; j < 11; ++j)
      for (int i = -3; i < 11; ++i) wall.add({(i + 0.5) * dp, (j + 0.5) * dp, (k + 0.5) * dp});
  const Aabb wall_box{{-0.03, -0.03, -0.03}, {0.11, 0.11, 0}};
  for (double r : {2.01 * dp, 4.1 * dp}) {
    expect_matches_brute_force(wall, fluid, r, wall_box, r, false);
    expect_matches_brute_force(fluid, wall, r, {{0, 0, 0}, {0.08, 0.08, 0.06}}, r, false);
  }
}

TEST(NeighborSearch, QueryRangeAndEmptySets) {
  const Aabb box{{0, 0, 0}, {1, 1, 1}};
  const Points p = random_points(1500, box, 5);
  CellGrid grid;
  grid.build(p.x.data(), p.y.data(), p.z.data(), p.size(), 0.1, box);
  NeighborList all, part;
  find_neighbors(grid, p.cloud(), p.cloud(), 0, p.size(), 0.15, true, all);
  // An owned range [200, 900): rows equal to those of the full search, self still excluded.
  find_neighbors(grid, p.cloud(), p.cloud(), 200, 900, 0.15, true, part);
  ASSERT_EQ(part.queries(), 700u);
  for (std::size_t k = 0; k < 700; ++k) EXPECT_EQ(sorted_row(part, k), sorted_row(all, 200 + k));
  find_neighbors(grid, p.cloud(), p.cloud(), 5, 5, 0.15, true, part);
  EXPECT_EQ(part.queries(), 0u);
  EXPECT_TRUE(part.index.empty());

  Points none;
  CellGrid empty;
  empty.build(none.x.data(), none.y.data(), none.z.data(), 0, 0.1, box);
  EXPECT_EQ(empty.point_count(), 0u);
  find_neighbors(empty, none.cloud(), p.cloud(), 0, p.size(), 0.15, false, part);
  EXPECT_EQ(part.queries(), p.size());
  EXPECT_TRUE(part.index.empty());
}

TEST(NeighborSearch, CellOrderedSetTakesTheContiguousPath) {
  // Lattice points in x-fastest order with one point per cell are already in cell
  // order: the grid notices, and the search reads coordinates in sequence.
  const double dp = 0.01;
  const Points p = lattice(10, 9, 8, dp);
  CellGrid grid;
  grid.build(p.x.data(), p.y.data(), p.z.data(), p.size(), dp, {{0, 0, 0}, {0.1, 0.09, 0.08}});
  EXPECT_TRUE(grid.identity_order());
  NeighborList nl;
  find_neighbors(grid, p.cloud(), p.cloud(), 0, p.size(), 2.01 * dp, true, nl);
  const auto ref = brute_force(p, p, 2.01 * dp, true);
  for (std::size_t i = 0; i < p.size(); ++i) ASSERT_EQ(sorted_row(nl, i), ref[i]);
  // Two points per cell along x in an order that is not the cell order.
  grid.build(p.x.data(), p.y.data(), p.z.data(), p.size(), 2 * dp, {{0, 0, 0}, {0.1, 0.09, 0.08}});
  EXPECT_FALSE(grid.identity_order());
}

TEST(NeighborSearch, SameListsForOneAndTwoThreads) {
  // Random points (indexed path) and a lattice in cell order (contiguous path).
  const Points random = random_points(20000, {{0, 0, 0}, {1, 1, 1}}, 6);
  const Points grid_ordered = lattice(30, 30, 30, 1.0 / 30);
  const int saved = omp_get_max_threads();
  for (const Points* p : {&random, &grid_ordered}) {
    NeighborList nl[2];
    std::vector<std::uint32_t> order[2];
    for (int t = 0; t < 2; ++t) {
      omp_set_num_threads(t + 1);
      CellGrid grid;
      grid.build(p->x.data(), p->y.data(), p->z.data(), p->size(), 1.0 / 30, {{0, 0, 0}, {1, 1, 1}});
      order[t] = grid.sorted();
      find_neighbors(grid, p->cloud(), p->cloud(), 0, p->size(), 2.01 / 30, true, nl[t]);
    }
    EXPECT_EQ(order[0], order[1]);
    EXPECT_EQ(nl[0].start, nl[1].start);
    EXPECT_EQ(nl[0].index, nl[1].index) << "same lists in the same order";
    EXPECT_GT(nl[0].index.size(), 0u);
  }
  omp_set_num_threads(saved);
}

TEST(NeighborSearch, GridIsCoarsenedWhenTooManyCells) {
  const Aabb box{{0, 0, 0}, {1, 1, 1}};
  const Points p = random_points(500, box, 8);
  CellGrid grid;
  grid.build(p.x.data(), p.y.data(), p.z.data(), p.size(), 0.01, box, 1000);
  EXPECT_LE(grid.cell_count(), 1000u);
  EXPECT_GT(grid.cell_size(), 0.01);
  NeighborList nl;
  find_neighbors(grid, p.cloud(), p.cloud(), 0, p.size(), 0.2, true, nl);
  const auto ref = brute_force(p, p, 0.2, true);
  for (std::size_t i = 0; i < p.size(); ++i) ASSERT_EQ(sorted_row(nl, i), ref[i]);
  // A box of 10^12 cells per axis (more than an int holds) is coarsened too.
  grid.build(p.x.data(), p.y.data(), p.z.data(), p.size(), 1e-6, {{0, 0, 0}, {1e6, 1e6, 1e6}}, 4096);
  EXPECT_LE(grid.cell_count(), 4096u);
  find_neighbors(grid, p.cloud(), p.cloud(), 0, p.size(), 0.2, true, nl);
  for (std::size_t i = 0; i < p.size(); ++i) ASSERT_EQ(sorted_row(nl, i), ref[i]);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(grid.build(p.x.data(), p.y.data(), p.z.data(), p.size(), 0.1, {{0, 0, 0}, {inf, 1, 1}}),
               std::invalid_argument);
}
