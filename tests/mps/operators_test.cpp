// MPS operators on a cubic lattice: n0 and lambda, and the gradient, divergence and
// Laplacian of linear and quadratic fields, which these operators reproduce exactly
// at a particle whose full support lies inside the lattice (the lattice is symmetric).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mps/cloud.hpp"
#include "mps/kernel.hpp"
#include "mps/operators.hpp"

using namespace mpspd;
using namespace mpspd::mps;

namespace {
constexpr double kDp = 0.01;

struct LatticeFixture {
  Cloud c;
  CellGrid grid;
  std::vector<std::uint32_t> rows;
  NeighborList list;
  // An (2m+1)^3 block of fluid; the rows are the points at least `margin` lattice steps inside.
  LatticeFixture(int m, int margin, double radius) {
    for (int k = -m; k <= m; ++k)
      for (int j = -m; j <= m; ++j)
        for (int i = -m; i <= m; ++i) {
          c.x.push_back(i * kDp), c.y.push_back(j * kDp), c.z.push_back(k * kDp);
        }
    const std::size_t n = c.x.size();
    c.u.assign(n, 0), c.v.assign(n, 0), c.w.assign(n, 0), c.p.assign(n, 0), c.kind.assign(n, kFluid);
    c.n_fluid = n;
    const int w = 2 * m + 1;
    for (int k = -m + margin; k <= m - margin; ++k)
      for (int j = -m + margin; j <= m - margin; ++j)
        for (int i = -m + margin; i <= m - margin; ++i)
          rows.push_back(std::uint32_t(((k + m) * w + (j + m)) * w + (i + m)));
    grid.build(c.x.data(), c.y.data(), c.z.data(), n, radius, Aabb{{-1, -1, -1}, {1, 1, 1}});
    search_rows(grid, c, rows.data(), 0, rows.size(), radius, list);
  }
};
}  // namespace

TEST(MpsKernel, ZhangWeightValues) {
  EXPECT_DOUBLE_EQ(kernel_weight(0.0, 1.0), 1.0 / 0.15 - 1.0);
  EXPECT_DOUBLE_EQ(kernel_weight(1.0, 1.0), 0.0);
  EXPECT_NEAR(kernel_weight(0.5, 1.0), 1.0 / 0.575 - 1.0, 1e-15);
  EXPECT_EQ(kernel_weight(1.2, 1.0), 0.0);
}

TEST(MpsKernel, LatticeConstantsFromTheLattice) {
  // 2.01 r0 holds the 6 + 12 + 8 + 6 lattice points at distances 1, sqrt2, sqrt3, 2.
  const LatticeConstants s = lattice_constants(kDp, 2.01 * kDp);
  EXPECT_EQ(s.neighbours, 32);
  double n0 = 0;
  for (auto [count, d2] : {std::pair{6, 1.0}, {12, 2.0}, {8, 3.0}, {6, 4.0}})
    n0 += count * kernel_weight(std::sqrt(d2) * kDp, 2.01 * kDp);
  EXPECT_NEAR(s.n0, n0, 1e-12);
  // 4.1 r0: the lattice points with i^2 + j^2 + k^2 < 16.81 (the spec's "about 290"
  // is the sphere's volume 4/3 pi 4.1^3; the lattice holds 256).
  const LatticeConstants l = lattice_constants(kDp, 4.1 * kDp);
  EXPECT_EQ(l.neighbours, 256);
  EXPECT_GT(l.lambda, 0.0);
  EXPECT_LT(l.lambda, std::pow(4.1 * kDp, 2));
  // The flat-surface asymmetry is of order one (interior particles have |F| = 0).
  EXPECT_GT(s.f0, 0.3);
  EXPECT_LT(s.f0, 2.0);
}

TEST(MpsOperators, NumberDensityOfInteriorEqualsN0) {
  LatticeFixture f(3, 3, 2.01 * kDp);
  const LatticeConstants s = lattice_constants(kDp, 2.01 * kDp);
  std::vector<double> n(f.rows.size()), fm(f.rows.size());
  number_density(f.c, f.rows.data(), f.list, s.re, n.data());
  asymmetry(f.c, f.rows.data(), f.list, s, fm.data());
  EXPECT_NEAR(n[0], s.n0, 1e-12);
  EXPECT_NEAR(fm[0], 0.0, 1e-12);
}

TEST(MpsOperators, GradientAndDivergenceExactForLinearFields) {
  LatticeFixture f(5, 3, 2.01 * kDp);
  const LatticeConstants s = lattice_constants(kDp, 2.01 * kDp);
  const std::size_t n = f.c.size();
  std::vector<double> phi(n), ux(n), uy(n), uz(n);
  for (std::size_t i = 0; i < n; ++i) {
    phi[i] = 3.0 + 2.0 * f.c.x[i] - 1.5 * f.c.y[i] + 0.5 * f.c.z[i];
    ux[i] = 4.0 * f.c.x[i] + f.c.y[i];
    uy[i] = -2.0 * f.c.y[i] + 7.0 * f.c.z[i];
    uz[i] = 1.0 * f.c.z[i] - 3.0 * f.c.x[i];
  }
  const std::size_t nr = f.rows.size();
  std::vector<double> gx(nr), gy(nr), gz(nr), dv(nr);
  gradient(f.c, f.rows.data(), f.list, s, phi.data(), gx.data(), gy.data(), gz.data());
  divergence(f.c, f.rows.data(), f.list, s, ux.data(), uy.data(), uz.data(), dv.data());
  for (std::size_t k = 0; k < nr; ++k) {
    EXPECT_NEAR(gx[k], 2.0, 1e-9);
    EXPECT_NEAR(gy[k], -1.5, 1e-9);
    EXPECT_NEAR(gz[k], 0.5, 1e-9);
    EXPECT_NEAR(dv[k], 4.0 - 2.0 + 1.0, 1e-9);
  }
}

TEST(MpsOperators, LaplacianExactForQuadraticFields) {
  LatticeFixture f(6, 5, 4.1 * kDp);
  const LatticeConstants l = lattice_constants(kDp, 4.1 * kDp);
  const std::size_t n = f.c.size();
  std::vector<double> phi(n), lin(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = f.c.x[i], y = f.c.y[i], z = f.c.z[i];
    phi[i] = 2.0 * x * x + 3.0 * y * y - z * z + x * y + 5.0 * x;  // lap = 4 + 6 - 2 = 8
    lin[i] = 1.0 + x - 2.0 * y + z;
  }
  std::vector<double> out(f.rows.size()), out_lin(f.rows.size());
  laplacian(f.c, f.rows.data(), f.list, l, phi.data(), out.data());
  laplacian(f.c, f.rows.data(), f.list, l, lin.data(), out_lin.data());
  for (std::size_t k = 0; k < f.rows.size(); ++k) {
    EXPECT_NEAR(out[k], 8.0, 1e-8);
    EXPECT_NEAR(out_lin[k], 0.0, 1e-8);
  }
}

TEST(MpsOperators, VectorLaplacianExactForQuadraticFields) {
  // Lists longer than the support (the solver's wide lists: r_lap + skin) must give the same sums.
  LatticeFixture f(6, 5, 1.2 * 4.1 * kDp);
  const LatticeConstants l = lattice_constants(kDp, 4.1 * kDp);
  const std::size_t n = f.c.size();
  std::vector<double> ux(n), uy(n), uz(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = f.c.x[i], y = f.c.y[i], z = f.c.z[i];
    ux[i] = 2.0 * x * x + 3.0 * y * y - z * z + x * y;  // lap 8
    uy[i] = 1.0 + x - 2.0 * y + z;                      // lap 0
    uz[i] = -x * x + 0.5 * z * z + y * z;               // lap -1
  }
  const std::size_t m = f.rows.size();
  std::vector<double> lx(m), ly(m), lz(m);
  vector_laplacian(f.c, f.rows.data(), f.list, l, ux.data(), uy.data(), uz.data(), lx.data(), ly.data(), lz.data());
  for (std::size_t k = 0; k < m; ++k) {
    EXPECT_NEAR(lx[k], 8.0, 1e-8);
    EXPECT_NEAR(ly[k], 0.0, 1e-8);
    EXPECT_NEAR(lz[k], -1.0, 1e-8);
  }
}

TEST(MpsOperators, VectorLaplacianSimdAndPortableLoopsAgree) {
  // A disordered block, every point a row (rows of many lengths, cut by the block's faces), lists
  // longer than the support: the eight-at-a-time loop (AVX-512 builds) must keep the same pairs
  // as the portable loop (they sum in other orders: equal to rounding), and both agree with
  // the scalar Laplacian of each component.
  LatticeFixture f(5, 0, 1.3 * 4.1 * kDp);
  const std::size_t n = f.c.size();
  std::uint64_t seed = 12345;
  auto jitter = [&seed]() {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return (double(seed >> 11) / double(1ull << 53) - 0.5) * 0.4 * kDp;
  };
  std::vector<double> ux(n), uy(n), uz(n);
  for (std::size_t i = 0; i < n; ++i) {
    f.c.x[i] += jitter(), f.c.y[i] += jitter(), f.c.z[i] += jitter();
    ux[i] = std::sin(40 * f.c.x[i]) + f.c.y[i], uy[i] = f.c.z[i] * f.c.x[i], uz[i] = std::cos(30 * f.c.y[i]);
  }
  f.c.x[7] = f.c.x[8], f.c.y[7] = f.c.y[8], f.c.z[7] = f.c.z[8];  // coincident points: left out
  const LatticeConstants l = lattice_constants(kDp, 4.1 * kDp);
  std::vector<PackedPoint> pts;
  pack_points(f.c, ux.data(), uy.data(), uz.data(), pts);
  const std::size_t m = f.rows.size();
  std::vector<double> a(3 * m), b(3 * m), one(m);
  vector_laplacian(f.rows.data(), f.list, l, pts.data(), a.data(), a.data() + m, a.data() + 2 * m, kAllRows,
                   false);
  vector_laplacian(f.rows.data(), f.list, l, pts.data(), b.data(), b.data() + m, b.data() + 2 * m, kAllRows,
                   true);
  for (int d = 0; d < 3; ++d) {
    laplacian(f.c, f.rows.data(), f.list, l, (d == 0 ? ux : d == 1 ? uy : uz).data(), one.data());
    double scale = 0;
    for (std::size_t k = 0; k < m; ++k) scale = std::max(scale, std::abs(one[k]));
    for (std::size_t k = 0; k < m; ++k) {
      // Rounding of sums of about 300 terms of this size: far below a missing pair's share.
      EXPECT_NEAR(a[d * m + k], one[k], 1e-12 * scale) << "component " << d << ", row " << k;
      EXPECT_NEAR(b[d * m + k], one[k], 1e-12 * scale) << "component " << d << ", row " << k;
    }
  }
}

TEST(MpsOperators, FlatSurfaceAsymmetryMatchesF0) {
  // A half-space block (z <= 0): the top-centre particle has |F| = |F0|.
  Cloud c;
  for (int k = -4; k <= 0; ++k)
    for (int j = -4; j <= 4; ++j)
      for (int i = -4; i <= 4; ++i) c.x.push_back(i * kDp), c.y.push_back(j * kDp), c.z.push_back(k * kDp);
  const std::size_t n = c.x.size();
  c.u.assign(n, 0), c.v.assign(n, 0), c.w.assign(n, 0), c.p.assign(n, 0), c.kind.assign(n, kFluid);
  const LatticeConstants s = lattice_constants(kDp, 2.01 * kDp);
  std::uint32_t top = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (c.x[i] == 0 && c.y[i] == 0 && c.z[i] == 0) top = std::uint32_t(i);
  CellGrid g;
  g.build(c.x.data(), c.y.data(), c.z.data(), n, s.re, Aabb{{-1, -1, -1}, {1, 1, 1}});
  NeighborList list;
  search_rows(g, c, &top, 0, 1, s.re, list);
  double fm = 0, nd = 0;
  asymmetry(c, &top, list, s, &fm);
  number_density(c, &top, list, s.re, &nd);
  EXPECT_NEAR(fm, s.f0, 1e-12);
  EXPECT_LT(nd, s.n0);
}
