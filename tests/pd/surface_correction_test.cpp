// The state-based surface correction: a homogeneous uniaxial stress stores the
// elastic energy E eps^2 / 2 also in a particle on a face, where the plain LPS
// sums (cut family) overestimate it.
#include <gtest/gtest.h>

#include "pd_test_util.hpp"

namespace mpspd::pd {
namespace {

double face_energy_ratio(bool corrected) {
  Material m;
  m.density = 1000;
  m.youngs_modulus = 2e6;
  m.poisson_ratio = 0.4;
  PdSolver solver;
  auto& b = solver.add_body(testing::make_block(Model::osb, m, 12, 12, 12, 1e-3));
  b.set_surface_correction(corrected);
  const double eps = 1e-4, nu = m.poisson_ratio;
  testing::deform(b, [&](const Vec3& x) { return Vec3{x.x * (1 + eps), x.y * (1 - nu * eps), x.z * (1 - nu * eps)}; });
  solver.initialize(0);
  const std::size_t face = 6 + 12 * (6 + 12 * 0);  // centre of the bottom face (z layer 0)
  const std::size_t inner = 6 + 12 * (6 + 12 * 6);
  // relative to the interior, which carries the lattice's own anisotropy (+3 % here)
  return PdSolver::strain_energy_density(b, face) / PdSolver::strain_energy_density(b, inner);
}

TEST(PdSurfaceCorrection, FaceParticleStoresTheElasticEnergy) {
  const double plain = face_energy_ratio(false), corrected = face_energy_ratio(true);
  EXPECT_GT(plain, 1.2) << "the plain sums should be stiff on the face";
  EXPECT_NEAR(corrected, 1.0, 0.03) << "plain " << plain;
}

TEST(PdSurfaceCorrection, InteriorUnchanged) {
  // in a full family the corrected weights are the plain LPS ones
  Material m = testing::steel();
  PdSolver a, c;
  auto& ba = a.add_body(testing::make_block(Model::osb, m, 9, 9, 9, 1e-3));
  auto& bc = c.add_body(testing::make_block(Model::osb, m, 9, 9, 9, 1e-3));
  ba.set_surface_correction(false);
  auto shear = [](const Vec3& x) { return Vec3{x.x + 1e-4 * x.y, x.y, x.z + 2e-4 * x.x}; };
  testing::deform(ba, shear);
  testing::deform(bc, shear);
  a.initialize(0);
  c.initialize(0);
  const std::size_t centre = 4 + 9 * (4 + 9 * 4);
  EXPECT_NEAR(PdSolver::strain_energy_density(bc, centre), PdSolver::strain_energy_density(ba, centre),
              1e-9 * PdSolver::strain_energy_density(ba, centre));
}

}  // namespace
}  // namespace mpspd::pd
