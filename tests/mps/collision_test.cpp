// The collision model on the predicted state (docs/mps.md, "Spray pairs inside the collision
// distance"): a spray particle that the predictor carries to 0.3 dp of a particle of a thin
// sheet must not be shot out by the pressure of that pair.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "mps/mps_solver.hpp"

using namespace mpspd;
using namespace mpspd::mps;

namespace {

// Fastest particle after one step: a sheet two particles thick (all of it free surface) at
// rest, and one particle above the middle of it falling at `speed` so that the predictor
// puts it 0.3 dp above the sheet's top particle.
double fastest_after_impact(bool before_pressure, double speed) {
  MpsParams p;
  p.dp = 0.025;
  p.viscosity = 0;
  p.gravity = {0, 0, 0};
  p.tolerance = 1e-8;
  p.collide_before_pressure = before_pressure;
  p.domain = {{-1, -1, -1}, {1, 1, 1}};
  MpsSolver s(p);
  const double dp = p.dp, dt = 5e-4;
  std::vector<Vec3> pts;
  for (int i = -4; i <= 4; ++i)
    for (int j = -4; j <= 4; ++j)
      for (int k = 0; k < 2; ++k) pts.push_back({i * dp, j * dp, -k * dp});
  pts.push_back({0, 0, 0.3 * dp + speed * dt});
  s.add_fluid(pts);
  ParticleSet& f = s.fluid();
  f.real(f.find_real("velocity"), 2)[pts.size() - 1] = -speed;
  s.initialize();
  PhaseTimers t;
  s.step(dt, t);
  const double *u = f.real(f.find_real("velocity"), 0), *v = f.real(f.find_real("velocity"), 1),
               *w = f.real(f.find_real("velocity"), 2);
  double vmax = 0;
  for (std::size_t i = 0; i < f.size(); ++i) vmax = std::max(vmax, std::sqrt(u[i] * u[i] + v[i] * v[i] + w[i] * w[i]));
  return vmax;
}

}  // namespace

TEST(MpsCollision, SprayParticleInsideTheCollisionDistanceIsNotShotOut) {
  const double speed = 12;  // m/s, as the spray of SPHERIC-2 at dp 0.025 (0.24 dp a step)
  // A collision only takes away approaching velocity; the pressure of the sheet, all of it free
  // surface but the struck particle, has nothing left to stop: nobody ends faster than the spray.
  EXPECT_LE(fastest_after_impact(true, speed), speed);
  // Without it (the order before 2026-12-19) the pair's pressure throws both apart: the scenario
  // is the failure this guards against (148 m/s when written), else the test would prove nothing.
  const double without = fastest_after_impact(false, speed);
  RecordProperty("fastest_without", std::to_string(without));
  std::printf("fastest particle without the collision before the pressure: %.1f m/s\n", without);
  EXPECT_GT(without, 3 * speed);
}

namespace {

// Closest approach (in dp) of a free particle (free surface: p = 0, only the collision model
// acts) flying head-on at `speed` at a second fluid particle flying at it (`at_wall` false) or
// at the middle of a 3 x 3 patch of wall particles (`at_wall`), with collision distances `dc`
// (fluid-fluid) and `dcw` (fluid-wall); dt moves a particle by 0.05 dp a step.
double closest_approach(double dc, double dcw, bool at_wall, double speed = 2.0) {
  MpsParams p;
  p.dp = 0.004;
  p.viscosity = 0;
  p.gravity = {0, 0, 0};
  p.collision_distance = dc;
  p.wall_collision_distance = dcw;
  p.domain = {{-0.05, -0.05, -0.05}, {0.05, 0.05, 0.05}};
  MpsSolver s(p);
  const double dp = p.dp, dt = 0.05 * dp / speed;
  if (at_wall) {
    s.add_fluid({{-1.2 * dp, 0, 0}});
    std::vector<Vec3> w;
    for (int j = -1; j <= 1; ++j)
      for (int k = -1; k <= 1; ++k) w.push_back({0, j * dp, k * dp});
    s.add_walls(w, std::vector<int>(w.size(), 1));
  } else {
    s.add_fluid({{-0.6 * dp, 0, 0}, {0.6 * dp, 0, 0}});
  }
  ParticleSet& f = s.fluid();
  double* u = f.real(f.find_real("velocity"), 0);
  u[0] = speed;
  if (!at_wall) u[1] = -speed;
  s.initialize();
  PhaseTimers t;
  double closest = 1e9;
  for (int n = 0; n < 40; ++n) {
    s.step(dt, t);
    closest = std::min(closest, at_wall ? std::abs(f.x()[0]) : std::abs(f.x()[1] - f.x()[0]));
  }
  return closest / dp;
}

}  // namespace

// The collision distance is what holds free-surface particles apart (p = 0 there): a thin
// surge sheet, all of it surface, is compressed down to it (docs/mps.md, "Collision distance
// and thin sheets"). The collision acts on the predicted state and moves the predicted
// positions with the corrected velocity, so a pair bounces back from the last distance it
// had outside the limit: within one step of relative motion above it, never below.
TEST(MpsCollision, FreeSurfacePairsStopAtTheCollisionDistance) {
  for (const double dc : {0.5, 0.8}) {
    const double closest = closest_approach(dc, dc, false);
    EXPECT_GE(closest, dc) << "collision distance " << dc;
    EXPECT_LT(closest, dc + 0.1 + 1e-9) << "collision distance " << dc;  // both move: 0.1 dp a step
  }
}

// Fluid-wall pairs have their own distance (collision.wall_distance): a wider fluid distance
// against packing must not hold water farther from a structure, whose MPS particles take no
// reaction from the collision model.
TEST(MpsCollision, FluidWallPairsUseTheWallDistance) {
  for (const auto& [dc, dcw] : {std::pair{0.8, 0.5}, std::pair{0.5, 0.8}}) {
    const double closest = closest_approach(dc, dcw, true);
    EXPECT_GE(closest, dcw) << dc << " / " << dcw;
    EXPECT_LT(closest, dcw + 0.05 + 1e-9) << dc << " / " << dcw;  // the wall stands: 0.05 dp a step
  }
}
