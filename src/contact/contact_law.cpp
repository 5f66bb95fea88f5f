#include "contact/contact_law.hpp"

#include <numbers>
#include <stdexcept>

namespace mpspd::contact {

double restitution_for_damping_ratio(double zeta, bool clipped) {
  if (!(zeta >= 0 && zeta < 1)) throw std::invalid_argument("damping ratio must be in [0, 1)");
  const double w = std::sqrt(1 - zeta * zeta);
  if (!clipped) return std::exp(-zeta * std::numbers::pi / w);
  // Overlap d = (v0 / w) exp(-zeta t) sin(w t) in units of 1/omega0; the force d + 2 zeta d'
  // first vanishes at phase phi = w t, and the particle leaves at speed -d'(t).
  const double phi = std::numbers::pi - std::atan2(2 * zeta * w, 1 - 2 * zeta * zeta);
  return std::exp(-zeta * phi / w) * (zeta * std::sin(phi) / w - std::cos(phi));
}

double damping_ratio_for_restitution(double e, bool clipped) {
  if (!(e > 0 && e <= 1)) throw std::invalid_argument("restitution coefficient must be in (0, 1]");
  const double l = std::log(e);
  const double linear = -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
  if (!clipped || e == 1) return linear;
  if (e < kMinClippedRestitution)
    throw std::invalid_argument("restitution coefficient below 0.14 is out of reach of a spring-dashpot without attraction");
  // The clipped law is more elastic than the linear one at equal zeta, so its zeta is larger;
  // e(zeta) decreases monotonically: bisection on [linear, 1).
  double lo = linear, hi = 0.999999;
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (restitution_for_damping_ratio(mid, true) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double stiffness_for_overlap(double mass, double speed, double max_overlap) {
  if (!(mass > 0 && speed > 0 && max_overlap > 0))
    throw std::invalid_argument("stiffness_for_overlap: mass, speed and overlap must be positive");
  return mass * speed * speed / (max_overlap * max_overlap);
}

double contact_duration(const ContactLaw& law, double mass) {
  const double w0 = std::sqrt(law.stiffness / mass);
  const double z = std::min(law.damping_ratio, 0.999999);
  return std::numbers::pi / (w0 * std::sqrt(1 - z * z));
}

}  // namespace mpspd::contact
