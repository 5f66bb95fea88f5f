// The PPE matrix: symmetric, positive diagonal, zero row sums for rows whose neighbours
// all have unknowns, and positive row sums next to Dirichlet (free-surface) particles.
// The solvers reach the requested tolerance, with a warm start taking fewer iterations.
#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "mps/cloud.hpp"
#include "mps/ppe.hpp"
#include "mps/pressure_solver.hpp"

using namespace mpspd;
using namespace mpspd::mps;

namespace {
constexpr double kDp = 0.01;

struct Block {
  Cloud c;
  std::vector<std::uint32_t> rows, row_of_unknown;
  std::vector<std::int32_t> unknown_of_point;
  NeighborList list;
  LatticeConstants lap = lattice_constants(kDp, 4.1 * kDp);
  PpeMatrix a;
  // An m^3 block of jittered particles; the top two layers are Dirichlet (p = 0).
  explicit Block(int m, double shift = 0) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> jit(-0.1 * kDp, 0.1 * kDp);
    for (int k = 0; k < m; ++k)
      for (int j = 0; j < m; ++j)
        for (int i = 0; i < m; ++i)
          c.x.push_back(i * kDp + jit(rng)), c.y.push_back(j * kDp + jit(rng)), c.z.push_back(k * kDp + jit(rng));
    const std::size_t n = c.x.size();
    c.u.assign(n, 0), c.v.assign(n, 0), c.w.assign(n, 0), c.p.assign(n, 0), c.kind.assign(n, kFluid);
    c.n_fluid = n;
    for (std::size_t i = 0; i < n; ++i) rows.push_back(std::uint32_t(i));
    CellGrid g;
    g.build(c.x.data(), c.y.data(), c.z.data(), n, lap.re, Aabb{{-1, -1, -1}, {1, 1, 1}});
    search_rows(g, c, rows.data(), 0, n, lap.re, list);
    unknown_of_point.assign(n, -1);
    for (std::size_t i = 0; i < n; ++i)
      if (c.z[i] < (m - 2.5) * kDp) {
        unknown_of_point[i] = std::int32_t(row_of_unknown.size());
        row_of_unknown.push_back(std::uint32_t(i));
      }
    PpeInputs in;
    in.lap = &lap, in.rows = rows.data(), in.list = &list, in.unknown_of_point = unknown_of_point.data();
    in.diagonal_shift = shift;
    assemble_ppe(c, in, row_of_unknown, a);
    // Aggregates for the two-level preconditioner: cells of 4 dp over the block.
    std::vector<double> ux, uy, uz;
    for (std::uint32_t i : row_of_unknown) ux.push_back(c.x[i]), uy.push_back(c.y[i]), uz.push_back(c.z[i]);
    std::vector<std::uint32_t> scratch;
    geometric_groups(ux.data(), uy.data(), uz.data(), ux.size(), Aabb{{-kDp, -kDp, -kDp}, {m * kDp, m * kDp, m * kDp}},
                     4 * kDp, lap.re, scratch, a);
  }
};
}  // namespace

TEST(MpsPpe, MatrixIsSymmetricWithNonNegativeRowSums) {
  Block b(9);
  std::map<std::pair<std::uint32_t, std::uint32_t>, float> entries;
  for (std::uint32_t i = 0; i < b.a.n; ++i)
    for (std::uint32_t e = b.a.start[i]; e < b.a.end[i]; ++e) entries[{i, b.a.col[e]}] = b.a.val[e];
  ASSERT_GT(entries.size(), 0u);
  for (const auto& [ij, v] : entries) {
    auto it = entries.find({ij.second, ij.first});
    ASSERT_NE(it, entries.end());
    EXPECT_EQ(it->second, v);  // exactly: both rows compute w from the same squared distance
    EXPECT_LT(v, 0.0f);
  }
  const double coef = 2.0 * 3 / (b.lap.n0 * b.lap.lambda);
  int interior = 0, near_surface = 0;
  for (std::uint32_t u = 0; u < b.a.n; ++u) {
    double sum = b.a.diag[u];
    for (std::uint32_t e = b.a.start[u]; e < b.a.end[u]; ++e) sum += b.a.val[e];
    // Row sum = coefficients to Dirichlet neighbours: zero deep down, positive near the top.
    const std::uint32_t i = b.row_of_unknown[u];
    const double depth = (9 - 2.5) * kDp - b.c.z[i];
    if (depth > 4.3 * kDp) {
      EXPECT_NEAR(sum, 0.0, 1e-6 * b.a.diag[u]) << "row " << u;
      ++interior;
    } else if (depth < 0.8 * kDp) {
      EXPECT_GT(sum, 0.01 * coef);
      ++near_surface;
    }
  }
  EXPECT_GT(interior, 0);
  EXPECT_GT(near_surface, 0);
}

TEST(MpsPpe, SolversReachToleranceAndWarmStartHelps) {
  Block b(10);
  std::vector<double> rhs(b.a.n, 1000.0), ref(b.a.n, 0.0);
  for (const char* pre : {"jacobi", "ic", "none", "twolevel"}) {
    auto s = make_pressure_solver("cg", pre);
    std::vector<double> x(b.a.n, 0.0), r(b.a.n);
    const SolveStats cold = s->solve(b.a, rhs, x, 1e-8, 5000);
    EXPECT_TRUE(cold.converged) << pre;
    b.a.multiply(x.data(), r.data());
    double rr = 0, bb = 0;
    for (std::size_t i = 0; i < r.size(); ++i) rr += (rhs[i] - r[i]) * (rhs[i] - r[i]), bb += rhs[i] * rhs[i];
    EXPECT_LT(std::sqrt(rr / bb), 2e-8) << pre;
    if (ref[0] == 0) ref = x;
    for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(x[i], ref[i], 1e-5 * std::abs(ref[i]) + 1e-9);
    // Warm start from a slightly perturbed solution: far fewer iterations.
    for (double& v : x) v *= 1.001;
    const SolveStats warm = s->solve(b.a, rhs, x, 1e-8, 5000);
    EXPECT_LT(warm.iterations, cold.iterations) << pre;
  }
}

TEST(MpsPpe, AggregatesCoverTheCouplingsAndCutIterations) {
  Block b(12);
  ASSERT_GT(b.a.n_groups, 8u);
  ASSERT_EQ(b.a.group.size(), b.a.n);
  // Every coupling lies inside the envelope the aggregates claim (the coarse matrix needs it).
  for (std::size_t i = 0; i < b.a.n; ++i)
    for (std::uint32_t e = b.a.start[i]; e < b.a.end[i]; ++e) {
      const std::uint32_t g = b.a.group[i], h = b.a.group[b.a.col[e]];
      EXPECT_GE(std::min(g, h), b.a.group_first[std::max(g, h)]);
    }
  // The coarse correction removes the smooth error Jacobi is slow on: fewer iterations from cold.
  std::vector<double> rhs(b.a.n, 1000.0);
  int its[2];
  const char* pres[2] = {"jacobi", "twolevel"};
  for (int k = 0; k < 2; ++k) {
    std::vector<double> x(b.a.n, 0.0);
    const SolveStats st = make_pressure_solver("cg", pres[k])->solve(b.a, rhs, x, 1e-8, 5000);
    ASSERT_TRUE(st.converged) << pres[k];
    its[k] = st.iterations;
  }
  EXPECT_LT(its[1], its[0]);
}

TEST(MpsPpe, ClusterWithoutFreeSurfaceIsSolvable) {
  // Every particle has an unknown (a sealed pocket): singular without the compressibility term.
  Block b(7, 0.0);
  std::vector<std::int32_t> all(b.c.size());
  std::vector<std::uint32_t> rou;
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = std::int32_t(i), rou.push_back(std::uint32_t(i));
  PpeInputs in;
  in.lap = &b.lap, in.rows = b.rows.data(), in.list = &b.list, in.unknown_of_point = all.data();
  in.diagonal_shift = 1000.0 * 0.45e-9 / (1e-3 * 1e-3);  // rho kappa / dt^2
  PpeMatrix a;
  assemble_ppe(b.c, in, rou, a);
  std::vector<double> rhs(a.n), x(a.n, 0.0);
  for (std::size_t i = 0; i < a.n; ++i) rhs[i] = 100.0 * std::sin(double(i));
  auto s = make_pressure_solver("cg", "jacobi");
  const SolveStats st = s->solve(a, rhs, x, 1e-6, 20000);
  EXPECT_TRUE(st.converged);
  for (double v : x) ASSERT_TRUE(std::isfinite(v));
}

TEST(MpsPpe, UpperFormSolvesLikeTheFullRows) {
  Block b(10);
  // Full rows sorted by column: then the CG's own extraction and the given upper form hold
  // the same entries in the same order, and the solves must agree to the bit.
  for (std::size_t i = 0; i < b.a.n; ++i) {
    std::vector<std::pair<std::uint32_t, float>> row;
    for (std::uint32_t e = b.a.start[i]; e < b.a.end[i]; ++e) row.emplace_back(b.a.col[e], b.a.val[e]);
    std::sort(row.begin(), row.end());
    for (std::size_t q = 0; q < row.size(); ++q) b.a.col[b.a.start[i] + q] = row[q].first, b.a.val[b.a.start[i] + q] = row[q].second;
  }
  PpeMatrix up = b.a;
  up.extract_upper();
  up.start.clear(), up.end.clear(), up.col.clear(), up.val.clear();
  ASSERT_TRUE(up.has_upper());
  ASSERT_FALSE(up.has_rows());
  PpeMatrix up16 = b.a;  // the same entries in 16-bit columns
  up16.extract_upper(true);
  up16.start.clear(), up16.end.clear(), up16.col.clear(), up16.val.clear();
  ASSERT_TRUE(up16.upper16);
  ASSERT_EQ(up16.ucol16.size(), up.ucol.size());
  EXPECT_EQ(up.nonzeros(), b.a.nonzeros());  // symmetric: twice the upper part
  std::vector<double> rhs(b.a.n), y0(b.a.n), y1(b.a.n);
  for (std::size_t i = 0; i < b.a.n; ++i) rhs[i] = 1000.0 + 10.0 * std::sin(double(i));
  b.a.multiply(rhs.data(), y0.data());
  up.multiply(rhs.data(), y1.data());
  for (std::size_t i = 0; i < b.a.n; ++i) EXPECT_NEAR(y1[i], y0[i], 1e-12 * b.a.diag[i] * 1000.0);
  for (const char* pre : {"jacobi", "none", "twolevel"}) {
    auto s = make_pressure_solver("cg", pre);
    EXPECT_FALSE(s->needs_full_rows()) << pre;
    std::vector<double> x0(b.a.n, 0.0), x1(b.a.n, 0.0);
    const SolveStats s0 = s->solve(b.a, rhs, x0, 1e-8, 5000);
    const SolveStats s1 = s->solve(up, rhs, x1, 1e-8, 5000);
    std::vector<double> x2(b.a.n, 0.0);
    const SolveStats s2 = s->solve(up16, rhs, x2, 1e-8, 5000);
    EXPECT_TRUE(s1.converged) << pre;
    EXPECT_EQ(s0.iterations, s1.iterations) << pre;
    EXPECT_EQ(s0.residual, s1.residual) << pre;
    EXPECT_EQ(s0.iterations, s2.iterations) << pre;
    for (std::size_t i = 0; i < x0.size(); ++i) ASSERT_EQ(x0[i], x1[i]) << pre << " unknown " << i;
    for (std::size_t i = 0; i < x0.size(); ++i) ASSERT_EQ(x0[i], x2[i]) << pre << " 16-bit, unknown " << i;
  }
  // The block SGS and IC need the full rows.
  for (const char* pre : {"sgs", "ic"}) EXPECT_TRUE(make_pressure_solver("cg", pre)->needs_full_rows()) << pre;
  std::vector<double> x(b.a.n, 0.0);
  EXPECT_THROW(make_pressure_solver("cg", "sgs")->solve(up, rhs, x, 1e-8, 100), std::invalid_argument);
}

// The two-level aggregates: one group a cell, numbered in cell order; every pair of points within
// the reach lies inside the envelope (the lower group at or above the higher one's group_first);
// the same groups for any thread count (the keys are computed in parallel).
TEST(MpsPpe, GeometricGroupsAreCellsInOrderAndTheirEnvelopeHoldsEveryCoupling) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(0.0, 0.6), uyz(0.0, 0.25);
  const std::size_t n = 3000;
  std::vector<double> x(n), y(n), z(n);
  for (std::size_t u = 0; u < n; ++u) x[u] = ux(rng), y[u] = uyz(rng), z[u] = uyz(rng);
  const Aabb box{{0, 0, 0}, {0.6, 0.25, 0.25}};
  const double edge = 0.04, reach = 0.041;
  std::vector<std::uint32_t> scratch;
  PpeMatrix a, b;
  const int before = omp_get_max_threads();
  omp_set_num_threads(1);
  geometric_groups(x.data(), y.data(), z.data(), n, box, edge, reach, scratch, a);
  omp_set_num_threads(2);
  geometric_groups(x.data(), y.data(), z.data(), n, box, edge, reach, scratch, b);
  omp_set_num_threads(before);
  EXPECT_EQ(a.group, b.group);
  EXPECT_EQ(a.group_first, b.group_first);
  EXPECT_EQ(a.n_groups, b.n_groups);
  ASSERT_EQ(a.group.size(), n);
  ASSERT_EQ(a.group_first.size(), a.n_groups);
  // x is the longest side: the slowest index, so groups grow with the cell's x index.
  auto cell = [&](std::size_t u) {
    return std::array<int, 3>{int(x[u] / edge), int(y[u] / edge), int(z[u] / edge)};
  };
  std::map<std::array<int, 3>, std::uint32_t> group_of_cell;
  for (std::size_t u = 0; u < n; ++u) {
    ASSERT_LT(a.group[u], a.n_groups);
    auto [it, fresh] = group_of_cell.emplace(cell(u), a.group[u]);
    EXPECT_EQ(it->second, a.group[u]);  // one group a cell
  }
  EXPECT_EQ(group_of_cell.size(), a.n_groups);  // and one cell a group
  std::uint32_t last = 0;
  for (const auto& [c, g] : group_of_cell) EXPECT_GE(g, last), last = g;  // numbered in cell order
  for (std::size_t u = 0; u < n; ++u)
    for (std::size_t v = 0; v < n; ++v) {
      const double dx = x[u] - x[v], dy = y[u] - y[v], dz = z[u] - z[v];
      if (dx * dx + dy * dy + dz * dz >= reach * reach) continue;
      const std::uint32_t hi = std::max(a.group[u], a.group[v]), lo = std::min(a.group[u], a.group[v]);
      EXPECT_LE(a.group_first[hi], lo);
      EXPECT_LE(a.group_first[hi], hi);
    }
}

namespace {
// |b - A x| / |b| from the matrix itself (not from the solver's own recurrence).
double relative_residual(const PpeMatrix& a, const std::vector<double>& b, const std::vector<double>& x) {
  std::vector<double> r(a.n);
  a.multiply(x.data(), r.data());
  double rr = 0, bb = 0;
  for (std::size_t i = 0; i < r.size(); ++i) rr += (b[i] - r[i]) * (b[i] - r[i]), bb += b[i] * b[i];
  return std::sqrt(rr / bb);
}
}  // namespace

// The two-level solver keeps its coarse factor only where the caller allows it and the
// aggregates are cells of the same grid; a kept factor (of a nearby matrix, or of other cells
// of that grid: unknowns in cells it lacks get Jacobi alone) still gives the tolerance.
TEST(MpsPpe, TwoLevelKeepsItsCoarseFactorOnlyOnTheSameGrid) {
  Block b(10), shifted(10, 2.0e4);  // the same points and aggregates, another diagonal
  ASSERT_EQ(b.a.group_key, shifted.a.group_key);
  std::vector<double> rhs(b.a.n, 1000.0);
  auto s = make_pressure_solver("cg", "twolevel");
  std::vector<double> x(b.a.n, 0.0);
  s->allow_reuse(true);  // nothing to keep yet: built
  EXPECT_TRUE(s->solve(b.a, rhs, x, 1e-8, 5000).preconditioner_built);
  s->allow_reuse(false);
  EXPECT_TRUE(s->solve(shifted.a, rhs, x, 1e-8, 5000).preconditioner_built);
  s->allow_reuse(true);
  std::fill(x.begin(), x.end(), 0.0);
  const SolveStats kept = s->solve(b.a, rhs, x, 1e-8, 5000);  // with the factor of `shifted`
  EXPECT_FALSE(kept.preconditioner_built);
  EXPECT_TRUE(kept.converged);
  EXPECT_LT(relative_residual(b.a, rhs, x), 2e-8);
  // Aggregates in partly other cells of the same grid (the upper unknowns a cell higher, some
  // in cells the factor lacks): kept, and the tolerance reached.
  const Aabb box{{-kDp, -kDp, -kDp}, {10 * kDp, 10 * kDp, 20 * kDp}};
  std::vector<double> ux, uy, uz;
  for (std::uint32_t i : b.row_of_unknown) ux.push_back(b.c.x[i]), uy.push_back(b.c.y[i]), uz.push_back(b.c.z[i]);
  std::vector<std::uint32_t> scratch;
  PpeMatrix base = b.a, moved = b.a;
  geometric_groups(ux.data(), uy.data(), uz.data(), ux.size(), box, 4 * kDp, b.lap.re, scratch, base);
  for (std::size_t u = 0; u < uz.size(); ++u) uz[u] += uz[u] > 0.035 ? 0.08 : 0.0;
  geometric_groups(ux.data(), uy.data(), uz.data(), ux.size(), box, 4 * kDp, b.lap.re, scratch, moved);
  ASSERT_EQ(moved.group_grid, base.group_grid);
  ASSERT_NE(moved.group_key, base.group_key);
  s->allow_reuse(false);
  EXPECT_TRUE(s->solve(base, rhs, x, 1e-8, 5000).preconditioner_built);
  s->allow_reuse(true);
  std::fill(x.begin(), x.end(), 0.0);
  const SolveStats partly = s->solve(moved, rhs, x, 1e-8, 5000);
  EXPECT_FALSE(partly.preconditioner_built);
  EXPECT_LT(relative_residual(moved, rhs, x), 2e-8);
  // Cells of another grid (aggregates of 3 dp): built again, though allowed to keep.
  PpeMatrix other = b.a;
  for (std::size_t u = 0; u < ux.size(); ++u) uz[u] = b.c.z[b.row_of_unknown[u]];
  geometric_groups(ux.data(), uy.data(), uz.data(), ux.size(), box, 3 * kDp, b.lap.re, scratch, other);
  std::fill(x.begin(), x.end(), 0.0);
  const SolveStats rebuilt = s->solve(other, rhs, x, 1e-8, 5000);
  EXPECT_TRUE(rebuilt.preconditioner_built);
  EXPECT_LT(relative_residual(other, rhs, x), 2e-8);
}

// A kept factor travels through save_state / load_state: a solver restored from it solves
// the next system with the same bits and iterations as the one that never stopped.
TEST(MpsPpe, TwoLevelStateRoundTripsThroughACheckpoint) {
  Block b(10), shifted(10, 2.0e4);
  std::vector<double> rhs(b.a.n, 1000.0), x0(b.a.n, 0.0);
  auto first = make_pressure_solver("cg", "twolevel");
  first->solve(shifted.a, rhs, x0, 1e-8, 5000);
  std::stringstream state;
  first->save_state(state);
  auto second = make_pressure_solver("cg", "twolevel");
  second->load_state(state);
  EXPECT_EQ(state.peek(), std::char_traits<char>::eof());  // read exactly what was written
  std::vector<double> xa(b.a.n, 0.0), xb(b.a.n, 0.0);
  first->allow_reuse(true), second->allow_reuse(true);
  const SolveStats sa = first->solve(b.a, rhs, xa, 1e-8, 5000), sb = second->solve(b.a, rhs, xb, 1e-8, 5000);
  EXPECT_FALSE(sa.preconditioner_built);
  EXPECT_FALSE(sb.preconditioner_built);
  EXPECT_EQ(sa.iterations, sb.iterations);
  EXPECT_EQ(xa, xb);
  // A damaged state is reported, not used.
  std::string bytes = state.str();
  bytes.resize(bytes.size() / 2);
  std::stringstream cut(bytes);
  EXPECT_THROW(make_pressure_solver("cg", "twolevel")->load_state(cut), std::exception);
}
