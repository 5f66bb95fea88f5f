// Whole steps of the MPS solver built from a `fluid:` section: still water settles to
// hydrostatic pressure, a drop in flight falls freely (no free-surface trouble, no NaN),
// the run does not depend on when it is interrupted, and escaping particles are counted.
#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <string>

#include "io/config.hpp"
#include "mps/cloud.hpp"
#include "mps/mps_module.hpp"

using namespace mpspd;
using namespace mpspd::mps;

namespace {

GlobalSettings settings(const Aabb& domain) {
  GlobalSettings g;
  g.domain = domain;
  return g;
}

// Builds the solver of a `fluid:` section, runs `steps` steps of dt 2 ms, and keeps the fluid's x
// and z coordinates (x of every particle, then z) with the solver.
struct SteppedRun {
  std::unique_ptr<MpsSolver> solver;
  std::vector<double> xz;
};
SteppedRun run_steps(const std::string& text, const Aabb& domain, int steps) {
  auto file = CaseFile::from_string(text);
  SteppedRun r{build_mps_solver(file->root().child("fluid"), settings(domain)), {}};
  r.solver->initialize();
  PhaseTimers t;
  for (int k = 0; k < steps; ++k) r.solver->step(2e-3, t);
  const ParticleSet& f = r.solver->fluid();
  r.xz.assign(f.x(), f.x() + f.size());
  r.xz.insert(r.xz.end(), f.z(), f.z() + f.size());
  return r;
}

const char* kTank = R"(
fluid:
  spacing: 0.02
  regions: [{box: {min: [0, 0, 0], max: [0.2, 0.2, 0.2]}}]
  walls: [{tank: {min: [0, 0, 0], max: [0.2, 0.2, 0.3], open_top: true}, layers: 3}]
  ppe: {tolerance: 1.0e-8}
)";

// Mean pressure of the fluid particles in a horizontal slab around z (away from the side walls).
double slab_pressure(const MpsSolver& s, double z, double half) {
  const ParticleSet& f = s.fluid();
  const double* p = f.real(f.find_real("pressure"));
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0; i < f.size(); ++i)
    if (std::abs(f.z()[i] - z) < half && std::abs(f.x()[i] - 0.1) < 0.05 && std::abs(f.y()[i] - 0.1) < 0.05)
      sum += p[i], ++n;
  return n ? sum / n : 0.0;
}

}  // namespace

TEST(MpsStep, StillWaterIsNearlyHydrostatic) {
  // A coarse, narrow tank (10 particles wide): the pressure of MPS with a 4.1 r0 Laplacian is
  // hydrostatic only to about 15 % here (docs/mps.md, "Known limitations"); the finer case
  // cases/hydrostatic_tank.yaml meets 3 % (docs/validation.md).
  auto file = CaseFile::from_string(kTank);
  auto s = build_mps_solver(file->root().child("fluid"), settings({{-0.1, -0.1, -0.1}, {0.3, 0.3, 0.4}}));
  s->initialize();
  PhaseTimers t;
  const double dt = 2e-3;
  for (int k = 0; k < 100; ++k) s->step(dt, t);
  EXPECT_EQ(s->totals().removed, 0);
  EXPECT_EQ(s->totals().ppe_nonconverged, 0);
  // Free surface at the top particles' cube faces, z = 0.2.
  for (double z : {0.01, 0.05}) {
    const double expect = 1000 * 9.81 * (0.2 - z);
    EXPECT_NEAR(slab_pressure(*s, z, 0.005), expect, 0.15 * expect) << "z = " << z;
  }
  EXPECT_LT(s->kinetic_energy(), 0.01 * s->potential_energy());
}

TEST(MpsStep, DropInFlightFallsFreely) {
  const char* drop = R"(
fluid:
  spacing: 0.02
  regions: [{sphere: {center: [0, 0, 0], radius: 0.07}}]
  viscosity: 0
)";
  auto file = CaseFile::from_string(drop);
  auto s = build_mps_solver(file->root().child("fluid"), settings({{-1, -1, -1}, {1, 1, 1}}));
  s->initialize();
  PhaseTimers t;
  const std::size_t n = s->fluid().size();
  double z0 = 0;
  for (std::size_t i = 0; i < n; ++i) z0 += s->fluid().z()[i];
  for (int k = 0; k < 50; ++k) s->step(1e-3, t);
  double z = 0;
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_TRUE(std::isfinite(s->fluid().z()[i]));
    z += s->fluid().z()[i];
  }
  // Centre of mass: pressure forces are internal (the gradient is antisymmetric), so it falls
  // as g t^2 / 2 (semi-implicit Euler: g dt^2 k(k+1)/2).
  EXPECT_NEAR((z - z0) / n, -9.81 * 1e-6 * 50 * 51 / 2, 1e-6);
}

TEST(MpsStep, RestartGivesIdenticalResults) {
  auto run = [](int split, std::vector<double>& out) {
    auto file = CaseFile::from_string(kTank);
    const GlobalSettings g = settings({{-0.1, -0.1, -0.1}, {0.3, 0.3, 0.4}});
    auto m = make_mps_module(file->root().child("fluid"), g);
    m->initialize(0);
    PhaseTimers t;
    for (int k = 0; k < split; ++k) m->advance(0, 2e-3, t);
    // "Restart": copy every checkpoint field and the state into a freshly built module.
    auto file2 = CaseFile::from_string(kTank);
    auto m2 = make_mps_module(file2->root().child("fluid"), g);
    auto b1 = m->bodies(), b2 = m2->bodies();
    for (std::size_t b = 0; b < b1.size(); ++b) {
      b2[b]->resize(b1[b]->size());
      for (int f = 0; f < b1[b]->real_count(); ++f)
        if (b1[b]->real_field(f).flags & kFieldCheckpoint) b2[b]->real_field(f).comp = b1[b]->real_field(f).comp;
      for (int f = 0; f < b1[b]->int_count(); ++f)
        if (b1[b]->int_field(f).flags & kFieldCheckpoint) b2[b]->int_field(f).data = b1[b]->int_field(f).data;
    }
    std::stringstream st;
    m->save_state(st);
    m2->load_state(st);
    m2->initialize(0);
    for (int k = split; k < 30; ++k) m2->advance(0, 2e-3, t);
    const ParticleSet& f = *m2->bodies()[0];
    out.assign(f.x(), f.x() + f.size());
    out.insert(out.end(), f.z(), f.z() + f.size());
  };
  std::vector<double> a, b;
  run(30, a);
  run(13, b);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;
}

TEST(MpsStep, ResultsDoNotDependOnListSkinOrThreadCount) {
  // A collapsing column, re-sorted every 5 steps. Lists are rows sorted by index, renumbered at
  // a re-sort, and every sum has a fixed order: a small skin (a list build every step), a wide
  // one (lists kept across re-sorts) and the thread count must give the same bits.
  auto run = [](double skin, int threads, std::vector<double>& out, const char* extra = "",
                const char* ppe = "") {
    const std::string text = std::string(R"(
fluid:
  spacing: 0.02
  sort_interval: 5
  regions: [{box: {min: [0, 0, 0], max: [0.1, 0.2, 0.2]}}]
  walls: [{tank: {min: [0, 0, 0], max: [0.3, 0.2, 0.3], open_top: true}, layers: 3}]
  ppe: {tolerance: 1.0e-6)") + ppe + "}\n  neighbour_skin: " + std::to_string(skin) + "\n" + extra;
    auto file = CaseFile::from_string(text);
    auto s = build_mps_solver(file->root().child("fluid"), settings({{-0.1, -0.1, -0.1}, {0.4, 0.3, 0.4}}));
    s->initialize();
    PhaseTimers t;
    const int before = omp_get_max_threads();
    omp_set_num_threads(threads);
    for (int k = 0; k < 25; ++k) s->step(2e-3, t);
    omp_set_num_threads(before);
    const ParticleSet& f = s->fluid();
    out.assign(f.x(), f.x() + f.size());
    out.insert(out.end(), f.z(), f.z() + f.size());
    return s->totals().list_builds;
  };
  std::vector<double> a, b, c;
  const auto builds_small = run(0.05, 1, a);
  const auto builds_wide = run(1.0, 2, b);
  run(0.05, 2, c);
  EXPECT_LT(builds_wide, builds_small);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], c[i]) << i;
  // The two-level preconditioner: coarse sums and the coarse solve in a fixed order.
  run(0.05, 1, a, "", ", preconditioner: twolevel");
  run(1.0, 2, b, "", ", preconditioner: twolevel");
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;
  // Wall pressure extrapolated from the fluid: searched in the fluid grid, renumbered with the lists.
  run(0.05, 1, a, "  wall_pressure: extrapolate\n");
  run(1.0, 2, b, "  wall_pressure: extrapolate\n");
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;
}

TEST(MpsStep, Avx512AndPortableListLoopsAgree) {
  // The collapsing column with the eight-entry AVX-512 loops (where the build has them) and with
  // `portable_loops`: without viscosity the short-range pass must keep the same pairs with the
  // same bits (the same run to the last bit); with it, the viscosity sums in another order
  // (the same to rounding, which 25 steps of a collapse leave far below 1e-9 m).
  auto run = [](bool portable, const char* viscosity, std::vector<double>& out) {
    const std::string text = std::string(R"(
fluid:
  spacing: 0.02
  regions: [{box: {min: [0, 0, 0], max: [0.1, 0.2, 0.2]}}]
  walls: [{tank: {min: [0, 0, 0], max: [0.3, 0.2, 0.3], open_top: true}, layers: 3}]
  ppe: {tolerance: 1.0e-8}
  viscosity: )") + viscosity + "\n  portable_loops: " + (portable ? "true" : "false") + "\n";
    out = run_steps(text, {{-0.1, -0.1, -0.1}, {0.4, 0.3, 0.4}}, 25).xz;
  };
  std::vector<double> a, b;
  run(false, "0", a);
  run(true, "0", b);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;
  run(false, "8.9e-2", a);  // a viscosity that moves the particles measurably in 25 steps
  run(true, "8.9e-2", b);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-9) << i;
}

TEST(MpsStep, RemovedParticlesLeaveTheOthersUntouched) {
  // A few particles far above the tank, outside the domain, touching nothing: removed after the
  // first step. The rest must move exactly as in a run without them (the cached wall-wall lists
  // must follow the shift of the wall indices in the cloud when the fluid count changes).
  auto run = [](bool extra, std::vector<double>& out) {
    std::string text = R"(
fluid:
  spacing: 0.02
  regions: [{box: {min: [0, 0, 0], max: [0.1, 0.2, 0.2]}}EXTRA]
  walls: [{tank: {min: [0, 0, 0], max: [0.3, 0.2, 0.3], open_top: true}, layers: 3}]
  neighbour_skin: 1.0
)";
    text.replace(text.find("EXTRA"), 5, extra ? ", {box: {min: [0.2, 0.1, 0.6], max: [0.24, 0.14, 0.64]}}" : "");
    SteppedRun r = run_steps(text, {{-0.1, -0.1, -0.1}, {0.4, 0.3, 0.5}}, 12);
    out = std::move(r.xz);
    return r.solver->totals().removed;
  };
  std::vector<double> a, b;
  EXPECT_EQ(run(false, a), 0);
  EXPECT_EQ(run(true, b), 8);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;
}

TEST(MpsStep, EscapingParticlesAreRemovedOrStopTheRun) {
  const char* text = R"(
fluid:
  spacing: 0.02
  regions: [{box: {min: [0, 0, 0], max: [0.1, 0.1, 0.1]}}]
  escape: ESCAPE
)";
  for (const std::string mode : {"remove", "stop"}) {
    std::string t = text;
    t.replace(t.find("ESCAPE"), 6, mode);
    auto file = CaseFile::from_string(t);
    // The domain floor cuts through the block's lowest layer after a few steps of free fall.
    auto s = build_mps_solver(file->root().child("fluid"), settings({{-1, -1, -0.02}, {1, 1, 1}}));
    s->initialize();
    PhaseTimers timers;
    auto go = [&] {
      for (int k = 0; k < 40; ++k) s->step(2e-3, timers);
    };
    if (mode == "remove") {
      go();
      EXPECT_GT(s->totals().removed, 0);
      EXPECT_EQ(s->fluid().size() + std::size_t(s->totals().removed), 125u);
    } else {
      EXPECT_THROW(go(), RunError);
    }
  }
}

// The energy guard: a fluid's kinetic energy can never exceed its kinetic and potential
// energy above the lowest point it can reach (no work is done on it in a closed tank).
TEST(MpsStep, AvailableEnergyIsKineticPlusPotentialAboveTheDomainFloor) {
  const char* text = R"(
fluid:
  spacing: 0.02
  regions: [{box: {min: [0, 0, 0], max: [0.1, 0.1, 0.1]}}]
)";
  auto file = CaseFile::from_string(text);
  auto s = build_mps_solver(file->root().child("fluid"), settings({{-1, -1, -0.5}, {1, 1, 1}}));
  s->initialize();
  ParticleSet& f = s->fluid();
  double* w = f.real(f.find_real("velocity"), 2);
  double expect = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    w[i] = 0.5;
    expect += s->particle_mass() * (9.81 * (f.z()[i] + 0.5) + 0.5 * 0.25);
  }
  EXPECT_NEAR(s->available_energy(), expect, 1e-12 * expect);
}

TEST(MpsStep, EnergyGuardLetsAFallProceedAndStopsEnergyFromNowhere) {
  const char* text = R"(
fluid:
  spacing: 0.02
  regions: [{box: {min: [0, 0, 0], max: [0.1, 0.1, 0.1]}}]
  viscosity: 0
  energy_guard: GUARD
)";
  for (const std::string guard : {"1.0", "0"}) {
    std::string t = text;
    t.replace(t.find("GUARD"), 5, guard);
    auto file = CaseFile::from_string(t);
    auto s = build_mps_solver(file->root().child("fluid"), settings({{-1, -1, -1}, {1, 1, 1}}));
    s->initialize();
    PhaseTimers timers;
    s->check_energy(0);  // arms the guard: 1 kg at rest about 1 m above the domain's floor (10.3 J)
    // Free fall turns potential into kinetic energy: never beyond what was available.
    for (int k = 0; k < 100; ++k) {
      s->step(2e-3, timers);
      EXPECT_NO_THROW(s->check_energy(2e-3 * (k + 1)));
    }
    EXPECT_GT(s->kinetic_energy(), 0.01);
    // 20 m/s upward is 200 J, far more than the 10.3 J the block had: a blown-up run.
    ParticleSet& f = s->fluid();
    double* w = f.real(f.find_real("velocity"), 2);
    for (std::size_t i = 0; i < f.size(); ++i) w[i] = 20;
    if (guard == "0") {
      EXPECT_NO_THROW(s->check_energy(0.3));
    } else {
      EXPECT_THROW(s->check_energy(0.3), RunError);
      // What a coupled structure could have given the fluid raises the bound.
      EXPECT_NO_THROW(s->check_energy(0.3, 300.0));
    }
  }
}

// The rigid wall particles are stored in cell order (grid of cell r_lap / 2 over their bounds), so
// a row's wall neighbours lie close in memory; each keeps its own layer (type) tag.
TEST(MpsStep, WallParticlesComeInCellOrderWithTheirLayers) {
  auto file = CaseFile::from_string(kTank);
  auto s = build_mps_solver(file->root().child("fluid"), settings({{-0.1, -0.1, -0.1}, {0.3, 0.3, 0.4}}));
  const ParticleSet& w = s->walls();
  ASSERT_GT(w.size(), 0u);
  const Aabb b = w.bounds();
  const double h = 0.5 * s->lap_constants().re;
  const int nx = int(std::floor((b.hi.x - b.lo.x) / h)) + 1, ny = int(std::floor((b.hi.y - b.lo.y) / h)) + 1;
  auto cell = [&](std::size_t i) {
    const int ix = int(std::floor((w.x()[i] - b.lo.x) / h)), iy = int(std::floor((w.y()[i] - b.lo.y) / h)),
              iz = int(std::floor((w.z()[i] - b.lo.z) / h));
    return (std::int64_t(iz) * ny + iy) * nx + ix;
  };
  // Runs of equal cells in nondecreasing order, whatever the grid's own axis order: count the cells
  // entered more than once (a point order that visits each cell in one run has none).
  std::size_t changes = 0;
  std::vector<std::int64_t> seen;
  for (std::size_t i = 0; i < w.size(); ++i)
    if (i == 0 || cell(i) != cell(i - 1)) ++changes, seen.push_back(cell(i));
  std::sort(seen.begin(), seen.end());
  EXPECT_EQ(std::adjacent_find(seen.begin(), seen.end()), seen.end()) << "a cell's points are split into runs";
  EXPECT_EQ(changes, seen.size());
  // Each particle kept its layer's type: layer 1 wall (PPE) particles, deeper layers dummies.
  const std::int32_t* layer = w.integer(w.find_int("layer"));
  const std::int32_t* type = w.integer(w.find_int("type"));
  std::size_t first = 0, deeper = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    EXPECT_EQ(type[i], layer[i] <= 1 ? std::int32_t(kWall) : std::int32_t(kDummy)) << "wall particle " << i;
    (layer[i] <= 1 ? first : deeper)++;
  }
  EXPECT_GT(first, 0u);
  EXPECT_GT(deeper, first);
}
