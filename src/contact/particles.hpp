#pragma once
// What a contact computation needs to know of the particles: positions and
// velocities as component arrays (ParticleSet fields or any other SoA storage),
// mass and contact radius (uniform, or per particle), and where to add forces.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/reduce.hpp"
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

}  // namespace mpspd::contact
