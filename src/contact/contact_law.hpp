#pragma once
// The DEM contact law: a linear spring-dashpot normal force with Coulomb friction
// regularised by a viscous tangential force (the model of Haff and Werner 1986 as
// used in DEM codes without tangential history; Xie et al. 2021b/2025 use a
// spring-dashpot law of this family for fragments against walls).
//
// For an overlap d > 0 along the unit normal n (pointing towards the particle
// that feels the force) and the relative velocity v = v_particle - v_other:
//   normal      F_n = k d - c_n (v . n),       clipped at 0 (no attraction)
//   tangential  F_t = -min(mu F_n, c_t |v_t|) v_t / |v_t|,   v_t = v - (v . n) n
// with c_n = 2 zeta sqrt(k m), c_t = 2 zeta_t sqrt(k m) and m the effective mass
// (the particle's for a rigid wall, m1 m2 / (m1 + m2) for a pair). zeta follows
// from the restitution coefficient e of a head-on bounce: the linear oscillator
// gives zeta = -ln e / sqrt(pi^2 + ln^2 e), but with the force clipped at zero the
// particle leaves when k d + c_n d' = 0, before the overlap closes, and the bounce
// is more elastic (e = 0.40 instead of 0.30 at that zeta). damping_ratio_for_restitution
// inverts the exact restitution of the clipped law, so the bounce ends at e v0.
// See docs/coupling.md.
#include <algorithm>
#include <cmath>

#include "core/vec3.hpp"

namespace mpspd::contact {

struct ContactLaw {
  double stiffness = 0;          // k (N/m)
  double damping_ratio = 0;      // zeta of the normal dashpot (from the restitution coefficient)
  double friction = 0;           // Coulomb coefficient mu
  double tangential_ratio = 1;   // zeta_t of the regularising tangential dashpot
  bool clip_tension = true;      // false only for tests of the linear oscillator
};

/// The restitution coefficient of a head-on bounce under the law with damping ratio zeta < 1:
/// clipped (no attraction): e = exp(-zeta phi / w) (zeta sin(phi) / w - cos(phi)), w = sqrt(1 - zeta^2),
/// phi = pi - atan2(2 zeta w, 1 - 2 zeta^2) the phase at which the force vanishes;
/// linear (not clipped): e = exp(-zeta pi / w).
double restitution_for_damping_ratio(double zeta, bool clipped = true);
/// The inverse: zeta for e in (0, 1] (linear, closed form) or in [0.14, 1] (clipped, by
/// bisection; the clipped law cannot dissipate more than that in one bounce).
double damping_ratio_for_restitution(double e, bool clipped = true);
/// The smallest restitution coefficient the clipped law reaches (zeta -> 1).
constexpr double kMinClippedRestitution = 0.14;
/// k that stops a mass m arriving at speed v within an overlap d_max: k = m v^2 / d_max^2.
double stiffness_for_overlap(double mass, double speed, double max_overlap);
/// Duration of one contact of a mass m: pi / (omega0 sqrt(1 - zeta^2)), omega0 = sqrt(k / m).
double contact_duration(const ContactLaw& law, double mass);

/// Force on the particle for an overlap d > 0, unit normal n and relative velocity v.
inline Vec3 contact_force(const ContactLaw& law, double overlap, const Vec3& n, const Vec3& v, double mass) {
  const double root = std::sqrt(law.stiffness * mass);
  const double vn = dot(v, n);
  double fn = law.stiffness * overlap - 2 * law.damping_ratio * root * vn;
  if (law.clip_tension && fn < 0) fn = 0;
  Vec3 f = n * fn;
  if (law.friction > 0 && fn > 0) {
    const Vec3 vt = v - n * vn;
    const double speed = norm(vt);
    if (speed > 0) {
      const double ft = std::min(law.friction * fn, 2 * law.tangential_ratio * root * speed);
      f -= vt * (ft / speed);
    }
  }
  return f;
}

}  // namespace mpspd::contact
