#pragma once
// What a contact computation needs to know of the particles: positions and
// velocities as component arrays (ParticleSet fields or any other SoA storage),
// mass and contact radius (uniform, or per particle), and where to add forces.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"

namespace mpspd::contact {

struct ParticleView {
  const double *x = nullptr, *y = nullptr, *z = nullptr;
  const double *vx = nullptr, *vy = nullptr, *vz = nullptr;
  std::size_t n = 0;
  double mass = 0;                     // kg, when per_mass is null
  double radius = 0;                   // m (half the particle spacing), when per_radius is null
  const double* per_mass = nullptr;    // optional per-particle mass
  const double* per_radius = nullptr;  // optional per-particle contact radius
  Vec3 position(std::size_t i) const { return {x[i], y[i], z[i]}; }
  Vec3 velocity(std::size_t i) const { return {vx[i], vy[i], vz[i]}; }
  double mass_of(std::size_t i) const { return per_mass ? per_mass[i] : mass; }
  double radius_of(std::size_t i) const { return per_radius ? per_radius[i] : radius; }
};

/// Forces are added (+=) to these arrays.
struct ForceView {
  double *fx = nullptr, *fy = nullptr, *fz = nullptr;
  void add(std::size_t i, const Vec3& f) const { fx[i] += f.x, fy[i] += f.y, fz[i] += f.z; }
};

/// Sum of f(i), i in [0, n), in fixed chunks summed in order: the same bits for any thread count.
template <class F>
Vec3 ordered_sum(std::size_t n, std::vector<Vec3>& scratch, F&& f) {
  constexpr std::size_t chunk = 2048;
  const std::size_t chunks = (n + chunk - 1) / chunk;
  if (scratch.size() < chunks) scratch.resize(chunks);
  Vec3* part = scratch.data();
#pragma omp parallel for schedule(static) if (chunks > 1)
  for (std::size_t c = 0; c < chunks; ++c) {
    Vec3 s;
    const std::size_t e = (c + 1) * chunk < n ? (c + 1) * chunk : n;
    for (std::size_t i = c * chunk; i < e; ++i) s += f(i);
    part[c] = s;
  }
  Vec3 total;
  for (std::size_t c = 0; c < chunks; ++c) total += part[c];
  return total;
}

}  // namespace mpspd::contact
