#include "contact/obstacle_contact.hpp"

#include <algorithm>

namespace mpspd::contact {

Vec3 add_obstacle_contact(const ParticleView& p, const RigidObstacle& ob, double time, const ContactLaw& law,
                          const ForceView& out, std::vector<Vec3>& scratch, std::size_t* contacts) {
  const geometry::Shape& shape = *ob.shape;
  const Vec3 shift = ob.velocity * time;
  double rmax = p.radius;
  if (p.per_radius)
    for (std::size_t i = 0; i < p.n; ++i) rmax = std::max(rmax, p.per_radius[i]);
  // Particles outside the obstacle's box grown by the radius cannot touch it.
  Aabb box = shape.bounds();
  box.lo = box.lo + shift - Vec3{rmax, rmax, rmax};
  box.hi = box.hi + shift + Vec3{rmax, rmax, rmax};
  std::size_t touching = 0;
  const Vec3 total = ordered_sum(p.n, scratch, [&](std::size_t i) {
    const Vec3 x = p.position(i);
    if (!box.contains(x)) return Vec3{};
    const double r = p.radius_of(i);
    const Vec3 q = x - shift;  // the particle in the obstacle's frame at time 0
    const double d = shape.signed_distance(q);
    if (d >= r) return Vec3{};
    const double h = 1e-3 * r;
    const Vec3 grad{shape.signed_distance(q + Vec3{h, 0, 0}) - shape.signed_distance(q - Vec3{h, 0, 0}),
                    shape.signed_distance(q + Vec3{0, h, 0}) - shape.signed_distance(q - Vec3{0, h, 0}),
                    shape.signed_distance(q + Vec3{0, 0, h}) - shape.signed_distance(q - Vec3{0, 0, h})};
    const Vec3 n = normalized(grad);
    if (norm2(n) == 0) return Vec3{};  // at a ridge of the distance field: no defined direction
    const Vec3 f = contact_force(law, r - d, n, p.velocity(i) - ob.velocity, p.mass_of(i));
    out.add(i, f);
    return f;
  });
  if (contacts) {
    // Counted separately so that the force loop stays a pure ordered sum.
#pragma omp parallel for schedule(static) reduction(+ : touching)
    for (std::size_t i = 0; i < p.n; ++i) {
      const Vec3 x = p.position(i);
      if (box.contains(x) && shape.signed_distance(x - shift) < p.radius_of(i)) ++touching;
    }
    *contacts = touching;
  }
  return total;
}

}  // namespace mpspd::contact
