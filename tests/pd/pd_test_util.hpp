#pragma once
// Small lattice blocks for the PD unit tests.
#include <vector>

#include "pd/pd_solver.hpp"

namespace mpspd::pd::testing {

inline std::vector<Vec3> block_points(int nx, int ny, int nz, double dx) {
  std::vector<Vec3> p;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) p.push_back({(i + 0.5) * dx, (j + 0.5) * dx, (k + 0.5) * dx});
  return p;
}

inline Material steel() {
  Material m;
  m.density = 8000;
  m.youngs_modulus = 191e9;
  m.poisson_ratio = 0.25;
  return m;
}

inline Body make_block(Model model, const Material& mat, int nx, int ny, int nz, double dx) {
  Body b("block", model, mat, dx, 3.015);
  b.add_particles(block_points(nx, ny, nz, dx));
  return b;
}

/// Moves every particle to x -> f(x) (positions and displacements).
template <class F>
void deform(Body& b, F&& f) {
  auto& s = b.particles();
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Vec3 x0{s.real(b.f_initial, 0)[i], s.real(b.f_initial, 1)[i], s.real(b.f_initial, 2)[i]};
    const Vec3 x = f(x0);
    s.set_position(i, x);
    for (int c = 0; c < 3; ++c) s.real(b.f_disp, c)[i] = x[c] - x0[c];
  }
}

}  // namespace mpspd::pd::testing
