#pragma once
// The `contact:` section of a case (docs/case-format.md, Coupling): whether DEM
// contact is on, the law's parameters, and the rigid obstacles. The stiffness may
// be given directly or from an allowed overlap at an expected impact speed; the
// latter needs the particle mass, so it is resolved per body by law_for().
#include <vector>

#include "contact/contact_law.hpp"
#include "contact/obstacle_contact.hpp"

namespace mpspd {
class ConfigNode;
}

namespace mpspd::contact {

struct ContactSettings {
  bool enabled = false;
  bool between_fragments = true;  // fragment-fragment and body-body contact
  bool fluid_walls = true;        // the fluid's walls (tanks, solid shapes) are obstacles too
  double restitution = 0.5;
  double friction = 0.3;
  double tangential_ratio = 1.0;
  double stiffness = 0;           // N/m; 0 = from max_overlap and impact_speed
  double max_overlap = 0.1;       // allowed overlap as a fraction of the contact radius
  double impact_speed = 1.0;      // m/s
  std::vector<RigidObstacle> obstacles;
};

/// Reads a `contact:` map (absent keys take the defaults above; `enabled` defaults to true
/// when the section is present).
ContactSettings read_contact_settings(const ConfigNode& node);

/// The law for particles of mass m and contact radius r: k = stiffness, or
/// m v^2 / (max_overlap r)^2; zeta from the restitution coefficient.
ContactLaw law_for(const ContactSettings& s, double mass, double radius);

}  // namespace mpspd::contact
