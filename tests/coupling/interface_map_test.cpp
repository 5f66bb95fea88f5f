// KFBI and PtoP maps: force conservation, rigid and linear motion, crack sides,
// thread-count independence.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>

#include "core/error.hpp"
#include "coupling/interface_map.hpp"
#include "coupling/kernel.hpp"
#include "coupling/transfer.hpp"
#include "coupling_test_util.hpp"

using namespace mpspd;
using namespace mpspd::coupling;
using namespace mpspd::coupling::testing;

namespace {

const Vec3 kLo{0, 0, 0}, kHi{0.03, 0.012, 0.012};  // a small plate, 30 x 12 x 12 mm

struct PlateSetup {
  Points pd, mps;
  Bonds bonds;
  std::vector<std::int32_t> owner;
  double dx, dp;
};

PlateSetup make_setup(double ratio, double dx = 1e-3) {
  PlateSetup s;
  s.dx = dx;
  s.dp = ratio * dx;
  s.pd = lattice_box(kLo, kHi, dx);
  // MPS structural particles: the lattice of dp that fits the plate (the plate's
  // dimensions are multiples of dx, not of dp: the MPS lattice is centred on it).
  const Vec3 size = kHi - kLo;
  const int nx = int(size.x / s.dp), ny = int(size.y / s.dp), nz = int(size.z / s.dp);
  const Vec3 lo = kLo + (size - Vec3{nx * s.dp, ny * s.dp, nz * s.dp}) * 0.5;
  s.mps = lattice_box(lo, lo + Vec3{nx * s.dp, ny * s.dp, nz * s.dp}, s.dp);
  s.bonds = make_bonds(s.pd, 3.015 * dx);
  MapBuilder mb;
  mb.find_owners(s.mps.cloud(), s.pd.cloud(), s.owner);
  return s;
}

PdPoints pd_points(const PlateSetup& s, const std::uint8_t* eligible = nullptr) {
  PdPoints p;
  p.x0 = s.pd.x.data(), p.y0 = s.pd.y.data(), p.z0 = s.pd.z.data(), p.n = s.pd.size();
  p.bonds = s.bonds.graph();
  p.eligible = eligible;
  return p;
}

// Pseudo-random but reproducible values.
double noise(std::size_t i, int salt) {
  const double v = std::sin(12.9898 * double(i) + 78.233 * salt) * 43758.5453;
  return v - std::floor(v) - 0.5;
}

}  // namespace

TEST(Kernel, WendlandIsSmoothPositiveAndCompact) {
  EXPECT_DOUBLE_EQ(kernel_weight(0, 1), 1.0);
  EXPECT_GT(kernel_weight(0.999, 1), 0.0);
  EXPECT_EQ(kernel_weight(1.0, 1), 0.0);
  EXPECT_EQ(kernel_weight(1.5, 1), 0.0);
  // Decays monotonically from the centre to the edge.
  for (double q = 0; q < 1; q += 0.01) EXPECT_GE(kernel_weight(q, 1), kernel_weight(q + 0.01, 1));
}

TEST(InterfaceMap, OwnersAreNearestPdParticles) {
  const PlateSetup s = make_setup(1.5);
  for (std::size_t i = 0; i < s.mps.size(); i += 7) {
    double best = 1e9;
    for (std::size_t a = 0; a < s.pd.size(); ++a) best = std::min(best, norm(s.pd.at(a) - s.mps.at(i)));
    EXPECT_NEAR(norm(s.pd.at(s.owner[i]) - s.mps.at(i)), best, 1e-15);
  }
}

TEST(InterfaceMap, ForceOnPdParticlesSumsToTheFluidForce) {
  for (double ratio : {1.0, 1.25, 1.5}) {
    const PlateSetup s = make_setup(ratio);
    for (double rei : {1.5, 2.0, 3.0})
      for (bool surface_only : {true, false}) {
        // PD surface particles: the outermost lattice layer.
        std::vector<std::uint8_t> surface(s.pd.size());
        for (std::size_t a = 0; a < s.pd.size(); ++a) {
          const Vec3 p = s.pd.at(a);
          const double depth = std::min({p.x - kLo.x, kHi.x - p.x, p.y - kLo.y, kHi.y - p.y, p.z - kLo.z, kHi.z - p.z});
          surface[a] = depth < s.dx;
        }
        InterfaceMap map;
        MapBuilder mb;
        mb.build(s.mps.cloud(), pd_points(s, surface_only ? surface.data() : nullptr), s.owner.data(),
                 {rei * s.dp, Interpolation::shepard}, map);
        // Arbitrary forces on the MPS wall layer (as if -P dS n with any P and n).
        const std::size_t n = s.mps.size();
        std::vector<double> f[3], g[3];
        for (int c = 0; c < 3; ++c) {
          f[c].resize(n);
          g[c].assign(s.pd.size(), 0);
          for (std::size_t i = 0; i < n; ++i) {
            const Vec3 p = s.mps.at(i);
            const double depth =
                std::min({p.x - kLo.x, kHi.x - p.x, p.y - kLo.y, kHi.y - p.y, p.z - kLo.z, kHi.z - p.z});
            f[c][i] = depth < s.dp ? 1000 * noise(i, c) + (c == 2 ? 500 : 0) : 0.0;
          }
        }
        if (!surface_only) {  // every row finds PD particles; surface-only maps may send deep rows to their owner
          EXPECT_EQ(map.fallback_rows, 0u);
        }
        const double* src[3] = {f[0].data(), f[1].data(), f[2].data()};
        double* dst[3] = {g[0].data(), g[1].data(), g[2].data()};
        distribute(map, src, dst, 3);
        for (int c = 0; c < 3; ++c) {
          double fluid = 0, structure = 0, scale = 0;
          for (double v : f[c]) fluid += v, scale += std::abs(v);
          for (double v : g[c]) structure += v;
          EXPECT_NEAR(structure, fluid, 1e-13 * scale) << "ratio " << ratio << " r_ei " << rei;
        }
        if (surface_only)  // nothing reaches the interior
          for (std::size_t a = 0; a < s.pd.size(); ++a)
            if (!surface[a]) {
              EXPECT_EQ(g[0][a], 0.0);
            }
      }
  }
}

TEST(InterfaceMap, RowsArePartitionsOfUnity) {
  const PlateSetup s = make_setup(1.25);
  for (auto interp : {Interpolation::shepard, Interpolation::linear}) {
    InterfaceMap map;
    MapBuilder mb;
    mb.build(s.mps.cloud(), pd_points(s), s.owner.data(), {2 * s.dp, interp}, map);
    EXPECT_EQ(map.fallback_rows, 0u);
    for (std::size_t i = 0; i < map.n_rows; ++i) {
      double sum = 0;
      for (std::uint32_t k = map.row_start[i]; k < map.row_start[i + 1]; ++k) sum += map.weight[k];
      EXPECT_NEAR(sum, 1.0, 1e-14);
    }
  }
}

TEST(InterfaceMap, LinearMapReproducesRigidMotionExactly) {
  for (double ratio : {1.0, 1.25, 1.5}) {
    const PlateSetup s = make_setup(ratio);
    InterfaceMap map;
    MapBuilder mb;
    mb.build(s.mps.cloud(), pd_points(s), s.owner.data(), {2 * s.dp, Interpolation::linear}, map);
    // A large rotation about an axis through the plate, a translation, and the rigid velocity field.
    const Vec3 axis{0.3, -0.5, 0.8}, centre{0.01, 0.004, 0.006}, shift{0.05, -0.02, 0.1}, omega = axis * 4.0;
    const double angle = 1.1;
    const std::size_t np = s.pd.size(), nm = s.mps.size();
    std::vector<double> u[3], v[3], X[3], x[3], w[3];
    for (int c = 0; c < 3; ++c) u[c].resize(np), v[c].resize(np), X[c].resize(nm), x[c].resize(nm), w[c].resize(nm);
    for (std::size_t a = 0; a < np; ++a) {
      const Vec3 p0 = s.pd.at(a);
      const Vec3 p = centre + rotate(p0 - centre, axis, angle) + shift;
      const Vec3 vel = Vec3{1, 2, 3} + cross(omega, p - centre - shift);
      for (int c = 0; c < 3; ++c) u[c][a] = p[c] - p0[c], v[c][a] = vel[c];
    }
    for (std::size_t i = 0; i < nm; ++i)
      for (int c = 0; c < 3; ++c) X[c][i] = s.mps.at(i)[c];
    const double* Xp[3] = {X[0].data(), X[1].data(), X[2].data()};
    const double* up[3] = {u[0].data(), u[1].data(), u[2].data()};
    const double* vp[3] = {v[0].data(), v[1].data(), v[2].data()};
    double* xp[3] = {x[0].data(), x[1].data(), x[2].data()};
    double* wp[3] = {w[0].data(), w[1].data(), w[2].data()};
    move_structural_particles(map, Xp, up, vp, xp, wp);
    double err_x = 0, err_v = 0;
    for (std::size_t i = 0; i < nm; ++i) {
      const Vec3 expect = centre + rotate(s.mps.at(i) - centre, axis, angle) + shift;
      const Vec3 expect_v = Vec3{1, 2, 3} + cross(omega, expect - centre - shift);
      err_x = std::max(err_x, norm(Vec3{x[0][i], x[1][i], x[2][i]} - expect));
      err_v = std::max(err_v, norm(Vec3{w[0][i], w[1][i], w[2][i]} - expect_v));
    }
    EXPECT_LT(err_x, 1e-14) << "ratio " << ratio;
    EXPECT_LT(err_v, 1e-12) << "ratio " << ratio;
  }
}

TEST(InterfaceMap, ShepardMapReproducesTranslationExactlyAndLinearFieldsNearly) {
  const PlateSetup s = make_setup(1.5);
  InterfaceMap map;
  MapBuilder mb;
  mb.build(s.mps.cloud(), pd_points(s), s.owner.data(), {2 * s.dp, Interpolation::shepard}, map);
  const std::size_t np = s.pd.size(), nm = s.mps.size();
  std::vector<double> t(np, 0.25), lin(np), out_t(nm), out_l(nm);
  for (std::size_t a = 0; a < np; ++a) lin[a] = 2 * s.pd.x[a] - s.pd.z[a];
  const double* st[1] = {t.data()};
  const double* sl[1] = {lin.data()};
  double* dt[1] = {out_t.data()};
  double* dl[1] = {out_l.data()};
  interpolate(map, st, dt, 1);
  interpolate(map, sl, dl, 1);
  double err_t = 0, err_in = 0, err_all = 0;
  for (std::size_t i = 0; i < nm; ++i) {
    err_t = std::max(err_t, std::abs(out_t[i] - 0.25));
    const Vec3 p = s.mps.at(i);
    const double e = std::abs(out_l[i] - (2 * p.x - p.z));
    err_all = std::max(err_all, e);
    // Away from the surface the support is symmetric enough: the Shepard error is small.
    const double depth = std::min({p.x - kLo.x, kHi.x - p.x, p.y - kLo.y, kHi.y - p.y, p.z - kLo.z, kHi.z - p.z});
    if (depth > 2 * s.dp + s.dx) err_in = std::max(err_in, e);
  }
  EXPECT_LT(err_t, 1e-15);
  EXPECT_LT(err_in, 0.05 * s.dx);    // the lattices do not align: a small residual
  EXPECT_LT(err_all, 2.0 * s.dx);    // near faces the one-sided support shifts the average inwards
}

TEST(InterfaceMap, LinearMapReproducesAffineFields) {
  const PlateSetup s = make_setup(1.25);
  InterfaceMap map;
  MapBuilder mb;
  mb.build(s.mps.cloud(), pd_points(s), s.owner.data(), {1.5 * s.dp, Interpolation::linear}, map);
  std::vector<double> f(s.pd.size()), out(s.mps.size());
  for (std::size_t a = 0; a < s.pd.size(); ++a) f[a] = 3 + 5 * s.pd.x[a] - 7 * s.pd.y[a] + 11 * s.pd.z[a];
  const double* src[1] = {f.data()};
  double* dst[1] = {out.data()};
  interpolate(map, src, dst, 1);
  for (std::size_t i = 0; i < s.mps.size(); ++i) {
    const Vec3 p = s.mps.at(i);
    EXPECT_NEAR(out[i], 3 + 5 * p.x - 7 * p.y + 11 * p.z, 1e-13);
  }
}

TEST(InterfaceMap, ParticlesTakeMotionOnlyFromTheirSideOfACrack) {
  // A crack through the whole plate at x = 15 mm: the right part moves up by 1 mm and rotates.
  PlateSetup s = make_setup(1.5);
  const double xc = 0.015;
  s.bonds = make_bonds(s.pd, 3.015 * s.dx, [&](const Vec3& a, const Vec3& b) { return (a.x - xc) * (b.x - xc) < 0; });
  InterfaceMap map;
  MapBuilder mb;
  mb.build(s.mps.cloud(), pd_points(s), s.owner.data(), {3 * s.dp, Interpolation::linear}, map);
  const std::size_t np = s.pd.size();
  std::vector<double> u(np);
  for (std::size_t a = 0; a < np; ++a) u[a] = s.pd.x[a] > xc ? 1e-3 + 0.1 * (s.pd.x[a] - xc) : 0.0;
  std::vector<double> out(s.mps.size());
  const double* src[1] = {u.data()};
  double* dst[1] = {out.data()};
  interpolate(map, src, dst, 1);
  for (std::size_t i = 0; i < s.mps.size(); ++i) {
    const double x = s.mps.x[i];
    const bool right = s.pd.x[s.owner[i]] > xc;
    if (right) {
      EXPECT_NEAR(out[i], 1e-3 + 0.1 * (x - xc), 1e-15) << i;
    } else {
      EXPECT_EQ(out[i], 0.0) << i;
    }
  }
  // A partial crack (half the height) lets particles near its tip see both sides through
  // bonds around the tip, but a particle deep on the left of the crack faces sees only the left.
  s.bonds = make_bonds(s.pd, 3.015 * s.dx,
                       [&](const Vec3& a, const Vec3& b) { return (a.x - xc) * (b.x - xc) < 0 && a.z > 0.006 && b.z > 0.006; });
  mb.build(s.mps.cloud(), pd_points(s), s.owner.data(), {2 * s.dp, Interpolation::shepard}, map);
  for (std::size_t i = 0; i < s.mps.size(); ++i) {
    if (s.mps.z[i] < 0.009 || s.pd.x[s.owner[i]] > xc) continue;
    for (std::uint32_t k = map.row_start[i]; k < map.row_start[i + 1]; ++k) EXPECT_LT(s.pd.x[map.col[k]], xc) << i;
  }
}

TEST(InterfaceMap, PointToPointPairsTwinsAndRejectsOtherLattices) {
  const PlateSetup s = make_setup(1.0);
  InterfaceMap map;
  MapBuilder mb;
  mb.point_to_point(s.mps.cloud(), s.pd.cloud(), 1e-3 * s.dp, map);
  ASSERT_EQ(map.entries(), s.mps.size());
  for (std::size_t i = 0; i < s.mps.size(); ++i) EXPECT_LT(norm(s.pd.at(map.col[i]) - s.mps.at(i)), 1e-15);
  const PlateSetup t = make_setup(1.5);
  EXPECT_THROW(mb.point_to_point(t.mps.cloud(), t.pd.cloud(), 1e-3 * t.dp, map), InputError);
}

TEST(InterfaceMap, SameMapAndTransfersForAnyThreadCount) {
  const PlateSetup s = make_setup(1.25);
  std::vector<std::vector<double>> results;
  for (int threads : {1, 2, 4}) {
    omp_set_num_threads(threads);
    InterfaceMap map;
    MapBuilder mb;
    mb.build(s.mps.cloud(), pd_points(s), s.owner.data(), {2 * s.dp, Interpolation::linear}, map);
    std::vector<double> f(s.mps.size()), g(s.pd.size());
    for (std::size_t i = 0; i < f.size(); ++i) f[i] = noise(i, 9);
    const double* src[1] = {f.data()};
    double* dst[1] = {g.data()};
    distribute(map, src, dst, 1);
    std::vector<double> r = map.weight;
    r.insert(r.end(), g.begin(), g.end());
    results.push_back(r);
  }
  omp_set_num_threads(2);
  EXPECT_EQ(results[0], results[1]);
  EXPECT_EQ(results[0], results[2]);
}

TEST(InterfaceMap, UniformPressureGivesUniformLoadOnTheFace) {
  // A uniform pressure on the top face through the surface-force map: each PD surface
  // particle of the face (away from its edges) carries P dx^2 up to the ripple of two
  // incommensurate lattices, which shrinks as the support widens.
  for (double ratio : {1.25, 1.5})
    for (double rei : {1.5, 2.0, 3.0}) {
      const PlateSetup s = make_setup(ratio);
      std::vector<std::uint8_t> top(s.pd.size());
      for (std::size_t a = 0; a < s.pd.size(); ++a) top[a] = kHi.z - s.pd.z[a] < s.dx;
      InterfaceMap map;
      MapBuilder mb;
      mb.build(s.mps.cloud(), pd_points(s, top.data()), s.owner.data(), {rei * s.dp, Interpolation::shepard}, map);
      const double P = 1000;
      std::vector<double> f(s.mps.size()), g(s.pd.size());
      for (std::size_t i = 0; i < s.mps.size(); ++i) f[i] = kHi.z - s.mps.z[i] < s.dp ? -P * s.dp * s.dp : 0.0;
      const double* src[1] = {f.data()};
      double* dst[1] = {g.data()};
      distribute(map, src, dst, 1);
      const double margin = rei * s.dp + s.dp;
      double worst = 0;
      for (std::size_t a = 0; a < s.pd.size(); ++a) {
        const Vec3 p = s.pd.at(a);
        if (!top[a] || p.x < margin || p.x > kHi.x - margin || p.y < margin || p.y > kHi.y - margin) continue;
        worst = std::max(worst, std::abs(g[a] / (-P * s.dx * s.dx) - 1));
      }
      // Measured: about 10 % at r_ei = 1.5 dp, 1-2 % at 2 dp, below 0.2 % at 3 dp.
      const double bound = rei < 1.75 ? 0.15 : (rei < 2.5 ? 0.03 : 0.005);
      EXPECT_LT(worst, bound) << "ratio " << ratio << " r_ei " << rei;
    }
}

// A PD particle set free (all its bonds broken) is smaller than an MPS particle at dp/dx = 4:
// it is not anchored, and the MPS particles it owned go with the nearest PD particle of the
// body; with a fragment of at least (dp/dx)^3 particles, or dp = dx, nothing changes. Then no
// row of the force map puts a whole MPS particle's force on the lone particle.
TEST(InterfaceMap, FragmentsSmallerThanAnMpsParticleGiveTheirMpsParticlesAway) {
  PlateSetup s = make_setup(4.0);
  const std::size_t np = s.pd.size();
  // The PD particle nearest to the first MPS particle, set free.
  const std::int32_t lone = s.owner[0];
  s.bonds = make_bonds(s.pd, 3.015 * s.dx, [&](const Vec3& a, const Vec3& b) {
    return norm(a - s.pd.at(lone)) < 1e-12 || norm(b - s.pd.at(lone)) < 1e-12;
  });
  std::vector<std::int32_t> frag(np);
  std::vector<std::uint32_t> sizes;
  ASSERT_EQ(contact::label_fragments(s.bonds.graph(), frag.data(), sizes), 2u);
  std::vector<std::uint8_t> anchored;
  EXPECT_EQ(mark_anchored(s.bonds.graph(), frag.data(), 64, 1, sizes, anchored), 1u);
  EXPECT_FALSE(anchored[std::size_t(lone)]);
  MapBuilder mb;
  std::vector<std::int32_t> owner = s.owner;  // the count is of changes against the vector's contents
  const std::size_t changed = mb.own_by_anchored(s.mps.cloud(), s.pd.cloud(), s.owner.data(), anchored.data(),
                                                 2 * s.dp, owner);
  EXPECT_GE(changed, 1u);
  for (std::size_t i = 0; i < s.mps.size(); ++i) {
    if (s.owner[i] != lone) {
      EXPECT_EQ(owner[i], s.owner[i]) << i;
      continue;
    }
    ASSERT_NE(owner[i], lone);
    // The nearest PD particle other than the lone one.
    double best = 1e30;
    for (std::size_t a = 0; a < np; ++a)
      if (std::int32_t(a) != lone) best = std::min(best, norm(s.pd.at(a) - s.mps.at(i)));
    EXPECT_NEAR(norm(s.pd.at(std::size_t(owner[i])) - s.mps.at(i)), best, 1e-15) << i;
  }
  // The force map (the lone particle has no bonds, no surface): no row takes it.
  std::vector<std::uint8_t> eligible(np, 1);
  eligible[std::size_t(lone)] = 0;
  InterfaceMap map;
  mb.build(s.mps.cloud(), pd_points(s, eligible.data()), owner.data(), {2 * s.dp, Interpolation::shepard}, map);
  for (std::size_t k = 0; k < map.col.size(); ++k) EXPECT_NE(std::int32_t(map.col[k]), lone);
  // At dp = dx (min_fragment 1, no bond count) everything is anchored: back to the nearest owners.
  EXPECT_EQ(mark_anchored(s.bonds.graph(), frag.data(), 1, 0, sizes, anchored), 0u);
  EXPECT_EQ(mb.own_by_anchored(s.mps.cloud(), s.pd.cloud(), s.owner.data(), anchored.data(), 2 * s.dp, owner),
            changed);
  EXPECT_EQ(owner, s.owner);
}

TEST(InterfaceMap, TheFewestBondsOfAnIntactLatticeAreItsCornersAndCountAsAnchored) {
  EXPECT_EQ(lattice_corner_bonds(1.015), 3u);
  EXPECT_EQ(lattice_corner_bonds(2.015), 10u);
  EXPECT_EQ(lattice_corner_bonds(3.015), 28u);
  const PlateSetup s = make_setup(4.0);
  const contact::BondGraph g = s.bonds.graph();
  std::uint32_t fewest = ~0u;
  for (std::size_t a = 0; a < g.n; ++a) fewest = std::min(fewest, g.offset[a + 1] - g.offset[a]);
  EXPECT_EQ(fewest, lattice_corner_bonds(3.015));
  // The coupling's threshold (half a corner's bonds) leaves every particle of an intact body anchored.
  std::vector<std::int32_t> frag(g.n, 0);
  std::vector<std::uint32_t> sizes;
  std::vector<std::uint8_t> anchored;
  EXPECT_EQ(mark_anchored(g, frag.data(), 64, lattice_corner_bonds(3.015) / 2, sizes, anchored), 0u);
}

// A PD particle hanging by its few nearest-neighbour bonds (still one fragment with the body)
// cannot carry an MPS particle's load: it is not anchored, owns no MPS particle and enters no
// row. A force row that finds no eligible (surface) particle spreads its load over the
// anchored particles of its side instead of putting it on its owner; a row with no anchored
// particle within reach keeps its owner in the motion map and is dropped from the force map.
TEST(InterfaceMap, ParticlesHangingByAFewBondsCarryNoMpsParticle) {
  PlateSetup s = make_setup(4.0);
  const std::size_t np = s.pd.size();
  const std::int32_t hung = s.owner[0];
  const Vec3 ph = s.pd.at(std::size_t(hung));
  s.bonds = make_bonds(s.pd, 3.015 * s.dx, [&](const Vec3& a, const Vec3& b) {
    const bool touches = norm(a - ph) < 1e-12 || norm(b - ph) < 1e-12;
    return touches && norm(a - b) > 1.01 * s.dx;  // keeps the bonds to its nearest neighbours
  });
  const contact::BondGraph g = s.bonds.graph();
  std::vector<std::int32_t> frag(np);
  std::vector<std::uint32_t> sizes;
  ASSERT_EQ(contact::label_fragments(g, frag.data(), sizes), 1u);
  std::uint32_t kept = 0;
  for (std::uint32_t k = g.offset[hung]; k < g.offset[hung + 1]; ++k) kept += g.intact[k];
  ASSERT_GE(kept, 1u);
  ASSERT_LE(kept, 6u);
  std::vector<std::uint8_t> anchored;
  const std::uint32_t min_bonds = lattice_corner_bonds(3.015) / 2;
  ASSERT_EQ(mark_anchored(g, frag.data(), 64, min_bonds, sizes, anchored), 1u);
  EXPECT_FALSE(anchored[std::size_t(hung)]);
  MapBuilder mb;
  std::vector<std::int32_t> owner;
  EXPECT_GE(mb.own_by_anchored(s.mps.cloud(), s.pd.cloud(), s.owner.data(), anchored.data(), 2 * s.dp, owner), 1u);
  for (std::size_t i = 0; i < s.mps.size(); ++i) EXPECT_NE(owner[i], hung) << i;
  PdPoints pd = pd_points(s);
  pd.anchored = anchored.data();
  for (Interpolation how : {Interpolation::shepard, Interpolation::linear}) {
    InterfaceMap map;
    mb.build(s.mps.cloud(), pd, owner.data(), {2 * s.dp, how}, map);
    EXPECT_EQ(map.fallback_rows, 0u);
    for (std::size_t k = 0; k < map.col.size(); ++k) EXPECT_NE(std::int32_t(map.col[k]), hung);
  }
  // No eligible particle anywhere: every force row falls back onto its side's anchored
  // particles within r_ei (many of them, weights summing to one), none onto one particle.
  const std::vector<std::uint8_t> none(np, 0);
  pd.eligible = none.data();
  InterfaceMap spread;
  mb.build(s.mps.cloud(), pd, owner.data(), {2 * s.dp, Interpolation::shepard, true}, spread);
  EXPECT_EQ(spread.fallback_rows, s.mps.size());
  EXPECT_EQ(spread.dropped_rows, 0u);
  for (std::size_t i = 0; i < s.mps.size(); ++i) {
    EXPECT_GT(spread.row_start[i + 1] - spread.row_start[i], 8u) << i;
    double sum = 0;
    for (std::uint32_t k = spread.row_start[i]; k < spread.row_start[i + 1]; ++k) {
      EXPECT_NE(std::int32_t(spread.col[k]), hung);
      EXPECT_GT(spread.weight[k], 0.0);
      sum += spread.weight[k];
    }
    EXPECT_NEAR(sum, 1.0, 1e-14) << i;
  }
  // Nothing anchored (debris only): the motion map keeps the owners, the force map drops the rows.
  const std::vector<std::uint8_t> loose(np, 0);
  pd.eligible = nullptr;
  pd.anchored = loose.data();
  InterfaceMap motion, force;
  mb.build(s.mps.cloud(), pd, s.owner.data(), {2 * s.dp, Interpolation::linear}, motion);
  for (std::size_t i = 0; i < s.mps.size(); ++i) {
    ASSERT_EQ(motion.row_start[i + 1] - motion.row_start[i], 1u);
    EXPECT_EQ(std::int32_t(motion.col[motion.row_start[i]]), s.owner[i]);
  }
  EXPECT_EQ(motion.fallback_rows, s.mps.size());
  mb.build(s.mps.cloud(), pd, s.owner.data(), {2 * s.dp, Interpolation::shepard, true}, force);
  EXPECT_EQ(force.entries(), 0u);
  EXPECT_EQ(force.dropped_rows, s.mps.size());
}
