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
