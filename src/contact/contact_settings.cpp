#include "contact/contact_settings.hpp"

#include "io/config.hpp"

namespace mpspd::contact {

ContactSettings read_contact_settings(const ConfigNode& node) {
  ContactSettings s;
  s.enabled = node.get<bool>("enabled", true);
  s.between_fragments = node.get<bool>("between_fragments", true);
  s.fluid_walls = node.get<bool>("walls", true);
  s.restitution = node.get<double>("restitution", s.restitution);
  if (!(s.restitution >= kMinClippedRestitution && s.restitution <= 1))
    node.fail_key("restitution", "must be in [0.14, 1] (the least a spring-dashpot without attraction reaches)");
  s.friction = node.get<double>("friction", s.friction);
  if (!(s.friction >= 0)) node.fail_key("friction", "must be >= 0");
  s.tangential_ratio = node.positive("tangential_ratio", s.tangential_ratio);
  if (node.has("stiffness") && (node.has("max_overlap") || node.has("impact_speed")))
    node.fail_key("stiffness", "give either stiffness or max_overlap/impact_speed, not both");
  if (node.has("stiffness")) s.stiffness = node.positive("stiffness");
  s.max_overlap = node.positive("max_overlap", s.max_overlap);
  if (s.max_overlap >= 1) node.fail_key("max_overlap", "must be below 1 (a fraction of the contact radius)");
  s.impact_speed = node.positive("impact_speed", s.impact_speed);
  if (auto obs = node.find("obstacles")) {
    if (!obs->is_sequence()) obs->fail("expected a list of obstacles");
    for (std::size_t i = 0; i < obs->size(); ++i) {
      const ConfigNode o = obs->at(i);
      RigidObstacle r;
      r.name = o.get<std::string>("name", "obstacle" + std::to_string(i));
      r.shape = geometry::parse_shape(o.child("shape"));
      r.velocity = o.vec3("velocity", {});
      s.obstacles.push_back(std::move(r));
    }
  }
  return s;
}

ContactLaw law_for(const ContactSettings& s, double mass, double radius) {
  ContactLaw law;
  law.stiffness = s.stiffness > 0 ? s.stiffness : stiffness_for_overlap(mass, s.impact_speed, s.max_overlap * radius);
  law.damping_ratio = damping_ratio_for_restitution(s.restitution);
  law.friction = s.friction;
  law.tangential_ratio = s.tangential_ratio;
  return law;
}

}  // namespace mpspd::contact
