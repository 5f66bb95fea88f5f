// The pressure the fluid exerts on walls built from wall boxes (every face of a box is layer 1,
// geometry::fill_layers does not know which face the water touches): still water in a
// narrow channel like the hydrostatic plate's (docs/mps.md, "Walls": dry wall particles
// are Neumann neighbours, not p = 0).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "io/config.hpp"
#include "mps/mps_module.hpp"

using namespace mpspd;
using namespace mpspd::mps;

namespace {

// Water 0.2 x 0.04 x 0.4 m at dp 0.02 (two particles across), as in cases/hydrostatic_plate.yaml:
// end and side boxes 0.1 m thick (their far faces 5 dp from the water, dry, but within the
// 4.1 dp Laplacian of the wet wall particles), a floor two particles thick, all layer 1, on a
// filler box whose top face is layer 1 too (inside the solid, dry).
const char* kChannel = R"(
fluid:
  spacing: 0.02
  viscosity: 8.9e-4
  regions: [{box: {min: [0, 0, 0], max: [0.2, 0.04, 0.4]}}]
  walls:
    - {box: {min: [-0.1, 0, 0], max: [0, 0.04, 0.44]}}
    - {box: {min: [0.2, 0, 0], max: [0.3, 0.04, 0.44]}}
    - {box: {min: [-0.1, -0.1, -0.14], max: [0.3, 0, 0.44]}}
    - {box: {min: [-0.1, 0.04, -0.14], max: [0.3, 0.14, 0.44]}}
    - {box: {min: [-0.1, 0, -0.04], max: [0.3, 0.04, 0]}}
    - {box: {min: [-0.1, 0, -0.14], max: [0.3, 0.04, -0.04]}}
  ppe: {tolerance: 1.0e-6}
)";

// Mean pressure of the floor's top layer under the water (0 < x < 0.2, 0 < y < 0.04).
double floor_pressure(const MpsSolver& s) {
  const ParticleSet& w = s.walls();
  const double* p = w.real(w.find_real("pressure"));
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0; i < w.size(); ++i)
    if (w.z()[i] > -0.015 && w.z()[i] < 0 && w.x()[i] > 0 && w.x()[i] < 0.2 && w.y()[i] > 0 && w.y()[i] < 0.04)
      sum += p[i], ++n;
  EXPECT_EQ(n, 20);
  return sum / n;
}

}  // namespace

TEST(MpsWallPressure, NarrowChannelOfWallBoxesCarriesTheHydrostaticFloorLoad) {
  auto file = CaseFile::from_string(kChannel);
  GlobalSettings g;
  g.domain = {{-0.2, -0.2, -0.2}, {0.4, 0.3, 0.7}};
  auto s = build_mps_solver(file->root().child("fluid"), g);
  s->initialize();
  PhaseTimers t;
  // The floor particles sit dp/2 below the floor face: hydrostatic there is rho g (H + dp/2).
  const double expect = 1000 * 9.81 * (0.4 + 0.01);
  // With dry wall particles as p = 0 neighbours the floor carried 0.42 of this at 0.01 s and
  // 0.7-0.75 after 0.1 s: the wall layer leaked the water's pressure into the boxes' dry faces
  // through wall-wall pairs. Over 0.12 s the column settles from its lattice (velocity noise
  // of a few cm/s, the floor load oscillating by about 10 %); its mean must be the weight of
  // the water.
  double mean = 0;
  const int steps = 120;
  for (int k = 0; k < steps; ++k) {
    s->step(1e-3, t);
    mean += floor_pressure(*s) / steps;
  }
  EXPECT_EQ(s->totals().ppe_nonconverged, 0);
  EXPECT_NEAR(mean, expect, 0.06 * expect);
}

// Known limitation, not solved (docs/mps.md, "Wall particles and their number-density deficit"):
// a still layer of water 3 cm deep on the floor of a tank shell, at the column case's small steps
// (dt 2e-4 s). Wall particles at the water's edge and along the tank's edges have a number density
// below n0 because their fluid side is partly air, and they pass the beta test (the wall lattice
// alone gives 0.73 n0 on a face, 0.94 n0 on an edge); as a source the deficit gives them suction of
// gamma rho/dt^2 (n0 - n*)/n0 / a_ii: -1.0e4 to -1.3e4 Pa over these 10 ms (at the side wall /
// floor edges just beyond the layer's ends) against the layer's rho g h = 294 Pa. Keeping only the
// compression part of every wall row's source passes this test (lowest -0.8 kPa, floor 329 Pa) but
// made the closed still tank collapse from t = 0.4 s; keeping it only where the wall particle's
// short support holds surface fluid or none leaves -1.0e4 Pa. Enable this test with a cure.
TEST(MpsWallPressure, DISABLED_WaterEdgeAndTankEdgesGetNoSuctionFromTheirNumberDensity) {
  const char* tank = R"(
fluid:
  spacing: 0.01
  viscosity: 0
  regions: [{box: {min: [0.1, 0, 0], max: [0.16, 0.12, 0.03]}}]
  walls: [{tank: {min: [0, 0, 0], max: [0.3, 0.12, 0.12], open_top: true}, layers: 3}]
  ppe: {tolerance: 1.0e-8, preconditioner: jacobi}
)";
  auto file = CaseFile::from_string(tank);
  GlobalSettings g;
  g.domain = {{-0.1, -0.1, -0.1}, {0.4, 0.3, 0.3}};
  auto s = build_mps_solver(file->root().child("fluid"), g);
  s->initialize();
  PhaseTimers t;
  const double rgh = 1000 * 9.81 * 0.03;
  double pmin = 0;
  for (int k = 0; k < 50; ++k) {
    s->step(2e-4, t);
    const ParticleSet& w = s->walls();
    const double* p = w.real(w.find_real("pressure"));
    for (std::size_t i = 0; i < w.size(); ++i) pmin = std::min(pmin, p[i]);
  }
  EXPECT_GT(pmin, -5 * rgh);
  const ParticleSet& w = s->walls();
  const double* p = w.real(w.find_real("pressure"));
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0; i < w.size(); ++i)
    if (w.z()[i] < 0 && w.z()[i] > -0.01 && w.x()[i] > 0.12 && w.x()[i] < 0.14 && w.y()[i] > 0.03 && w.y()[i] < 0.09)
      sum += p[i], ++n;
  ASSERT_GT(n, 0);
  EXPECT_NEAR(sum / n, 1000 * 9.81 * (0.03 + 0.005), 0.25 * 1000 * 9.81 * (0.03 + 0.005));
}

namespace {
// Still water 0.1 m deep in a closed tank shell (dp 0.02), and under the tank's floor a second
// solid (a wall box) touching the floor's outer dummy layer, 4 dp below the lowest water: its
// top layer is wet (fluid within 4.1 dp) and in the PPE, coupled to the floor's particles.
// The box slides along x at `speed` (its velocity field only: the positions stay for the one
// step). Returns the pressure of every wall particle after one step.
std::vector<double> wall_pressure_with_sliding_solid(double speed, const char* divergence) {
  const std::string text = std::string(R"(
fluid:
  spacing: 0.02
  viscosity: 0
  regions: [{box: {min: [0, 0, 0], max: [0.4, 0.4, 0.1]}}]
  walls:
    - {tank: {min: [0, 0, 0], max: [0.4, 0.4, 0.3], open_top: false}, layers: 3}
    - {box: {min: [0.1, 0.1, -0.12], max: [0.3, 0.3, -0.06]}, layers: 3}
  ppe: {tolerance: 1.0e-10, preconditioner: jacobi, wall_divergence: )") +
                           divergence + "}\n";
  auto file = CaseFile::from_string(text);
  GlobalSettings g;
  g.domain = {{-0.2, -0.2, -0.2}, {0.6, 0.6, 0.5}};
  auto s = build_mps_solver(file->root().child("fluid"), g);
  ParticleSet& w = s->walls();
  double* u = w.real(w.find_real("velocity"), 0);
  std::size_t moving = 0;
  // The solid a quarter spacing along x off the tank's lattice, as a structure's particles
  // lie anywhere: the tank's particles are then not symmetric about its particles.
  for (std::size_t i = 0; i < w.size(); ++i)
    if (w.z()[i] < -0.06 && w.x()[i] > 0.1 && w.x()[i] < 0.3 && w.y()[i] > 0.1 && w.y()[i] < 0.3)
      u[i] = speed, w.x()[i] += 0.005, ++moving;
  EXPECT_EQ(moving, 10u * 10u * 3u);
  s->initialize();
  PhaseTimers t;
  s->step(1e-3, t);
  const double* p = w.real(w.find_real("pressure"));
  return {p, p + w.size()};
}
}  // namespace

// Two solids sliding over each other compress no water: a wall particle's div u* counts its
// fluid pairs only (ppe.wall_divergence: fluid, the default; docs/mps.md, "Walls"). A PD
// baffle carried along the tank floor at 3-5 m/s had 4e4-9e4 Pa on its MPS particles from the
// wall-wall terms (dp 4 mm), and shattered. The sliding solid's fluid pairs cancel by the
// symmetry of the water above it, so no wall particle's pressure may change with its speed.
TEST(MpsWallPressure, ASolidSlidingAlongAnotherLoadsNoWater) {
  const std::vector<double> still = wall_pressure_with_sliding_solid(0.0, "fluid");
  const std::vector<double> sliding = wall_pressure_with_sliding_solid(1.0, "fluid");
  ASSERT_EQ(still.size(), sliding.size());
  const double rgh = 1000 * 9.81 * 0.1;
  double worst = 0;
  for (std::size_t i = 0; i < still.size(); ++i) worst = std::max(worst, std::abs(sliding[i] - still[i]));
  EXPECT_LT(worst, 1e-6 * rgh);
  // With the wall pairs in the divergence (the paper's operator over every neighbour) the same
  // motion loads the floor: the test sees the effect it guards against.
  const std::vector<double> still_all = wall_pressure_with_sliding_solid(0.0, "all");
  const std::vector<double> sliding_all = wall_pressure_with_sliding_solid(1.0, "all");
  double worst_all = 0;
  for (std::size_t i = 0; i < still_all.size(); ++i)
    worst_all = std::max(worst_all, std::abs(sliding_all[i] - still_all[i]));
  EXPECT_GT(worst_all, 0.1 * rgh);
}
