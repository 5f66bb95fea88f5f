#pragma once
// Contact of particles with rigid shapes given by signed distance: tank walls,
// supports, a loading point moving at a prescribed velocity. A particle touches
// the shape when its centre is closer than its contact radius (half the particle
// spacing: the face of the cube it stands for) to the shape's surface.
#include <memory>
#include <string>
#include <vector>

#include "contact/contact_law.hpp"
#include "contact/particles.hpp"
#include "geometry/shape.hpp"

namespace mpspd::contact {

struct RigidObstacle {
  std::string name;
  std::shared_ptr<const geometry::Shape> shape;  // placement at time 0
  Vec3 velocity;                                 // prescribed translation (m/s)
};

/// Adds the contact forces of `obstacle` (placed at shape + velocity * time) to `out`
/// and returns their sum (the force the obstacle exerts on the particles; its reaction
/// is the opposite). The outward normal is the central-difference gradient of the
/// signed distance. Deterministic for any thread count. `contacts` (optional) receives
/// the number of particles in contact.
Vec3 add_obstacle_contact(const ParticleView& p, const RigidObstacle& obstacle, double time, const ContactLaw& law,
                          const ForceView& out, std::vector<Vec3>& scratch, std::size_t* contacts = nullptr);

}  // namespace mpspd::contact
