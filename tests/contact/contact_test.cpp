// DEM contact: the force law, restitution per bounce, the friction limit, Newton's
// third law between fragments, and independence of the thread count.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "contact/contact_law.hpp"
#include "contact/contact_settings.hpp"
#include "contact/fragments.hpp"
#include "contact/obstacle_contact.hpp"
#include "contact/particle_contact.hpp"
#include "io/config.hpp"

using namespace mpspd;
using namespace mpspd::contact;

namespace {

// One particle in SoA arrays.
struct One {
  double x, y, z, vx, vy, vz, fx = 0, fy = 0, fz = 0;
  ParticleView view(double m, double r) { return {&x, &y, &z, &vx, &vy, &vz, 1, m, r}; }
  ForceView force() { return {&fx, &fy, &fz}; }
};

RigidObstacle floor_obstacle(Vec3 velocity = {}) {
  return {"floor", geometry::make_box({-1, -1, -1}, {1, 1, 0}), velocity};
}

// Drops a particle on the floor at speed v0 and returns its rebound speed.
double bounce(const ContactLaw& law, double m, double r, double v0) {
  One p{0, 0, r, 0, 0, -v0};
  const RigidObstacle floor = floor_obstacle();
  std::vector<Vec3> scratch;
  const double dt = contact_duration(law, m) / 2000;
  auto accel = [&] {
    p.fz = 0;
    add_obstacle_contact(p.view(m, r), floor, 0, law, p.force(), scratch);
    return p.fz / m;
  };
  double a = accel();
  for (int step = 0; step < 100000 && (p.z < r || p.vz < 0); ++step) {  // velocity Verlet, no gravity
    p.vz += 0.5 * dt * a;
    p.z += dt * p.vz;
    a = accel();
    p.vz += 0.5 * dt * a;
  }
  return p.vz;
}

}  // namespace

TEST(ContactLaw, NormalForceIsSpringPlusDashpot) {
  ContactLaw law{1000, 0.2, 0, 1};
  const double m = 0.01;
  const Vec3 n{0, 0, 1};
  // At rest: k d.
  EXPECT_DOUBLE_EQ(contact_force(law, 1e-3, n, {}, m).z, 1.0);
  // Approaching at 0.1 m/s: k d + 2 zeta sqrt(k m) * 0.1.
  const double c = 2 * 0.2 * std::sqrt(1000 * m);
  EXPECT_NEAR(contact_force(law, 1e-3, n, {0, 0, -0.1}, m).z, 1.0 + c * 0.1, 1e-14);
  // Separating fast: the dashpot would pull; clipped at zero.
  EXPECT_EQ(contact_force(law, 1e-3, n, {0, 0, 100}, m).z, 0.0);
  law.clip_tension = false;
  EXPECT_LT(contact_force(law, 1e-3, n, {0, 0, 100}, m).z, 0.0);
}

TEST(ContactLaw, ObstacleForceAlongOutwardNormalWithOverlap) {
  ContactLaw law{500, 0, 0, 1};
  const double r = 0.5e-3;
  One p{0.1, 0.2, 0.3e-3, 0, 0, 0};  // centre 0.3 mm above the floor: overlap 0.2 mm
  std::vector<Vec3> scratch;
  std::size_t touching = 0;
  const Vec3 total = add_obstacle_contact(p.view(1e-3, r), floor_obstacle(), 0, law, p.force(), scratch, &touching);
  EXPECT_EQ(touching, 1u);
  EXPECT_NEAR(p.fz, 500 * 0.2e-3, 1e-12);
  EXPECT_NEAR(p.fx, 0, 1e-12);
  EXPECT_NEAR(p.fy, 0, 1e-12);
  EXPECT_EQ(total.z, p.fz);
  // Out of reach: nothing.
  One q{0, 0, 0.6e-3, 0, 0, 0};
  add_obstacle_contact(q.view(1e-3, r), floor_obstacle(), 0, law, q.force(), scratch);
  EXPECT_EQ(q.fz, 0.0);
}

TEST(ContactLaw, MovingObstacleUsesItsPlacementAndRelativeVelocity) {
  // A plate moving up at 1 m/s: at t = 1 ms its top is at z = 1 mm.
  ContactLaw law{100, 0.3, 0, 1};
  const double r = 0.5e-3, m = 1e-3;
  One p{0, 0, 1.2e-3, 0, 0, 0};  // overlap 0.3 mm, particle at rest, plate approaching
  std::vector<Vec3> scratch;
  add_obstacle_contact(p.view(m, r), floor_obstacle({0, 0, 1}), 1e-3, law, p.force(), scratch);
  const double c = 2 * 0.3 * std::sqrt(100 * m);
  EXPECT_NEAR(p.fz, 100 * 0.3e-3 + c * 1.0, 1e-12);
}

TEST(ContactLaw, RestitutionCoefficientRoundTrip) {
  for (double e : {0.1, 0.5, 0.9, 1.0})
    EXPECT_NEAR(restitution_for_damping_ratio(damping_ratio_for_restitution(e, false), false), e, 1e-14);
  for (double e : {0.15, 0.5, 0.9, 1.0})
    EXPECT_NEAR(restitution_for_damping_ratio(damping_ratio_for_restitution(e, true), true), e, 1e-12);
  EXPECT_THROW(damping_ratio_for_restitution(0.1, true), std::invalid_argument);
  EXPECT_NEAR(stiffness_for_overlap(2.0, 3.0, 0.1), 2.0 * 9 / 0.01, 1e-9);
}

TEST(ContactLaw, BounceLosesTheEnergyTheRestitutionCoefficientSays) {
  const double m = 3.7e-6, r = 0.75e-3, v0 = 1.0;  // a PD particle of the baffle case
  for (double e : {0.3, 0.6, 0.9}) {
    ContactLaw law;
    law.stiffness = stiffness_for_overlap(m, v0, 0.1 * r);
    // The law as used (force clipped at zero): the kinetic energy left after the
    // bounce is e^2 of the energy before, to the integrator's error.
    law.damping_ratio = damping_ratio_for_restitution(e);
    const double v_clip = bounce(law, m, r, v0);
    EXPECT_NEAR(v_clip / v0, e, 2e-3 * e) << "e = " << e;
    EXPECT_NEAR(v_clip * v_clip / (v0 * v0), e * e, 4e-3 * e * e);
    // The linear oscillator (no clipping) with its closed-form zeta.
    law.damping_ratio = damping_ratio_for_restitution(e, false);
    law.clip_tension = false;
    const double v_lin = bounce(law, m, r, v0);
    EXPECT_NEAR(v_lin / v0, e, 2e-3 * e) << "e = " << e;
    // The clipped law at the linear zeta bounces higher: the reason for the inversion.
    law.clip_tension = true;
    EXPECT_GT(bounce(law, m, r, v0) / v0, e + 0.5 * (restitution_for_damping_ratio(law.damping_ratio) - e));
  }
}

TEST(ContactLaw, FrictionIsCappedByCoulombAndOpposesSliding) {
  ContactLaw law{1000, 0.1, 0.4, 1};
  const double m = 1e-3;
  const Vec3 n{0, 0, 1};
  // Fast sliding: |F_t| = mu F_n exactly, against the slip.
  const Vec3 fast = contact_force(law, 1e-3, n, {2.0, 0, 0}, m);
  EXPECT_NEAR(fast.x, -0.4 * fast.z, 1e-14);
  EXPECT_NEAR(fast.y, 0, 1e-15);
  // Slow sliding: the viscous regularisation 2 zeta_t sqrt(k m) |v_t|, below the cap.
  const double vt = 1e-4;
  const Vec3 slow = contact_force(law, 1e-3, n, {0, vt, 0}, m);
  EXPECT_NEAR(slow.y, -2 * std::sqrt(1000 * m) * vt, 1e-15);
  EXPECT_LT(std::abs(slow.y), 0.4 * slow.z);
  // No friction without a normal force.
  EXPECT_EQ(norm(contact_force(law, 1e-3, n, {5, 0, 100}, m)), 0.0);
}

TEST(ContactLaw, ParticleSlidingOnAWallDeceleratesAtMuG) {
  // A particle pressed on the floor by its weight, sliding: deceleration mu g while it slides.
  const double m = 1e-3, r = 0.5e-3, g = 9.81, mu = 0.3;
  ContactLaw law{stiffness_for_overlap(m, 1.0, 0.05 * r), 0.9, mu, 1};
  const double z_eq = r - m * g / law.stiffness;
  One p{0, 0, z_eq, 0.5, 0, 0};
  std::vector<Vec3> scratch;
  const RigidObstacle floor = floor_obstacle();
  const double dt = contact_duration(law, m) / 50;
  const double t_end = 0.05;
  for (double t = 0; t < t_end; t += dt) {
    p.fx = p.fy = p.fz = 0;
    add_obstacle_contact(p.view(m, r), floor, 0, law, p.force(), scratch);
    p.vx += dt * p.fx / m;
    p.vz += dt * (p.fz / m - g);
    p.x += dt * p.vx;
    p.z += dt * p.vz;
  }
  EXPECT_NEAR(p.vx, 0.5 - mu * g * t_end, 5e-3);
}

namespace {
// A block of particles split into two groups along x, pressed into each other.
struct Cloud {
  std::vector<double> x, y, z, vx, vy, vz, fx, fy, fz;
  std::vector<std::int32_t> group;
  ParticleView view(double m, double r) {
    return {x.data(), y.data(), z.data(), vx.data(), vy.data(), vz.data(), x.size(), m, r};
  }
  ForceView force() { return {fx.data(), fy.data(), fz.data()}; }
  void zero() {
    fx.assign(x.size(), 0), fy.assign(x.size(), 0), fz.assign(x.size(), 0);
  }
};

Cloud two_blocks(double dx, double overlap) {
  Cloud c;
  unsigned seed = 12345;
  auto jitter = [&] { seed = seed * 1103515245u + 12345u; return ((seed >> 8) % 1000 / 1000.0 - 0.5) * 0.1 * dx; };
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < 12; ++i) {
        const int g = i < 6 ? 0 : 1;
        const double shift = g == 1 ? -overlap : 0;
        c.x.push_back((i + 0.5) * dx + shift + jitter());
        c.y.push_back((j + 0.5) * dx + jitter());
        c.z.push_back((k + 0.5) * dx + jitter());
        c.vx.push_back(g == 0 ? 0.1 : -0.2), c.vy.push_back(jitter() * 10), c.vz.push_back(jitter() * 10);
        c.group.push_back(g * 7 + 3);
      }
  c.zero();
  return c;
}
}  // namespace

TEST(ParticleContact, PairForcesAreOppositeAndSumToZero) {
  const double dx = 1e-3;
  Cloud c = two_blocks(dx, 0.2 * dx);
  ContactLaw law{200, 0.3, 0.4, 1};
  ParticleContact pc;
  const std::size_t pairs = pc.add_forces(c.view(1e-6, dx / 2), c.group.data(), law, c.force());
  EXPECT_GT(pairs, 30u);
  Vec3 total, absolute;
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    total += Vec3{c.fx[i], c.fy[i], c.fz[i]};
    absolute += Vec3{std::abs(c.fx[i]), std::abs(c.fy[i]), std::abs(c.fz[i])};
  }
  EXPECT_GT(absolute.x, 0);
  EXPECT_LE(std::abs(total.x), 1e-14 * absolute.x);
  EXPECT_LE(std::abs(total.y), 1e-14 * absolute.x);
  EXPECT_LE(std::abs(total.z), 1e-14 * absolute.x);
  // The blocks push each other apart: group 0 (left) is pushed to -x.
  double left = 0;
  for (std::size_t i = 0; i < c.x.size(); ++i) left += c.group[i] == 3 ? c.fx[i] : 0;
  EXPECT_LT(left, 0);
}

TEST(ParticleContact, TwoParticlesGetBitwiseOppositeForces) {
  std::vector<double> x{0, 0.9e-3}, y{0, 0.1e-3}, z{0, -0.05e-3}, vx{0.3, -0.1}, vy{0, 0.2}, vz{0.1, 0};
  std::vector<double> fx(2, 0), fy(2, 0), fz(2, 0);
  std::vector<std::int32_t> group{0, 1};
  ParticleContact pc;
  ContactLaw law{300, 0.4, 0.5, 1};
  pc.add_forces({x.data(), y.data(), z.data(), vx.data(), vy.data(), vz.data(), 2, 1e-6, 0.5e-3}, group.data(), law,
                {fx.data(), fy.data(), fz.data()});
  EXPECT_NE(fx[0], 0.0);
  EXPECT_EQ(fx[0], -fx[1]);
  EXPECT_EQ(fy[0], -fy[1]);
  EXPECT_EQ(fz[0], -fz[1]);
}

TEST(ParticleContact, SameGroupNeverTouches) {
  const double dx = 1e-3;
  Cloud c = two_blocks(dx, 0.2 * dx);
  c.group.assign(c.x.size(), 5);
  ParticleContact pc;
  EXPECT_EQ(pc.add_forces(c.view(1e-6, dx / 2), c.group.data(), ContactLaw{200, 0.3, 0.4, 1}, c.force()), 0u);
  for (double f : c.fx) EXPECT_EQ(f, 0.0);
}

TEST(ParticleContact, ListIsReusedUntilParticlesMoveHalfTheSkin) {
  const double dx = 1e-3;
  Cloud c = two_blocks(dx, 0.2 * dx);
  ParticleContact pc(0.5);
  ContactLaw law{200, 0.3, 0.4, 1};
  pc.add_forces(c.view(1e-6, dx / 2), c.group.data(), law, c.force());
  for (auto& v : c.x) v += 0.1 * dx;  // below half the skin (0.125 dx)
  pc.add_forces(c.view(1e-6, dx / 2), c.group.data(), law, c.force());
  EXPECT_EQ(pc.rebuilds(), 1u);
  c.x[0] += 0.1 * dx;
  pc.add_forces(c.view(1e-6, dx / 2), c.group.data(), law, c.force());
  EXPECT_EQ(pc.rebuilds(), 2u);
  c.group[5] = 99;
  pc.add_forces(c.view(1e-6, dx / 2), c.group.data(), law, c.force());
  EXPECT_EQ(pc.rebuilds(), 3u);
}

TEST(ParticleContact, SameForcesForAnyThreadCount) {
  const double dx = 1e-3;
  ContactLaw law{200, 0.3, 0.4, 1};
  std::vector<std::vector<double>> results;
  for (int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    Cloud c = two_blocks(dx, 0.25 * dx);
    ParticleContact pc;
    pc.add_forces(c.view(1e-6, dx / 2), c.group.data(), law, c.force());
    std::vector<Vec3> scratch;
    std::vector<double> r = c.fx;
    r.insert(r.end(), c.fz.begin(), c.fz.end());
    const Vec3 wall = add_obstacle_contact(c.view(1e-6, dx / 2), floor_obstacle(), 0, law, c.force(), scratch);
    r.push_back(wall.z);
    results.push_back(r);
  }
  omp_set_num_threads(2);
  EXPECT_EQ(results[0], results[1]);
  EXPECT_EQ(results[0], results[2]);
}

TEST(Fragments, ComponentsThroughIntactBondsLabelledBySmallestIndex) {
  // A chain 0-1-2-3-4 with the bond 2-3 broken, plus an isolated particle 5; both directions stored.
  std::vector<std::uint32_t> offset{0, 1, 3, 5, 7, 8, 8};
  std::vector<std::uint32_t> neighbor{1, 0, 2, 1, 3, 2, 4, 3};
  std::vector<std::uint8_t> intact{1, 1, 1, 1, 0, 0, 1, 1};
  std::vector<std::int32_t> label(6);
  std::vector<std::uint32_t> scratch;
  const std::size_t n = label_fragments({offset.data(), neighbor.data(), intact.data(), 6}, label.data(), scratch);
  EXPECT_EQ(n, 3u);
  EXPECT_EQ(label, (std::vector<std::int32_t>{0, 0, 0, 3, 3, 5}));
}

TEST(ContactSettings, ReadsTheSectionAndDerivesTheStiffness) {
  auto file = CaseFile::from_string(
      "contact:\n  restitution: 0.4\n  friction: 0.2\n  max_overlap: 0.05\n  impact_speed: 2\n"
      "  obstacles:\n    - {name: floor, shape: {box: {min: [0, 0, -1], max: [1, 1, 0]}}, velocity: [0, 0, 0.1]}\n");
  const ContactSettings s = read_contact_settings(file->root().child("contact"));
  EXPECT_TRUE(s.enabled);
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_EQ(s.obstacles[0].name, "floor");
  EXPECT_EQ(s.obstacles[0].velocity.z, 0.1);
  const ContactLaw law = law_for(s, 1e-6, 1e-3);
  EXPECT_NEAR(law.stiffness, 1e-6 * 4 / (0.05e-3 * 0.05e-3), 1e-6);
  EXPECT_NEAR(restitution_for_damping_ratio(law.damping_ratio), 0.4, 1e-14);
  EXPECT_EQ(law.friction, 0.2);
  auto bad = CaseFile::from_string("contact:\n  restitution: 1.5\n");
  EXPECT_THROW(read_contact_settings(bad->root().child("contact")), InputError);
}
