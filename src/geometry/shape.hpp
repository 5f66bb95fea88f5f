#pragma once
// Solid shapes described by signed distance (negative inside), so that the same
// description answers "is this point inside" and "how many layers below the
// surface is it" (wall and dummy layers, clamped layers).
#include <memory>
#include <vector>

#include "core/vec3.hpp"

namespace mpspd {
class ConfigNode;
}

namespace mpspd::geometry {

class Shape {
 public:
  virtual ~Shape() = default;
  /// Signed distance to the surface: < 0 inside, > 0 outside (exact for box and cylinder).
  virtual double signed_distance(const Vec3& p) const = 0;
  virtual Aabb bounds() const = 0;
  bool contains(const Vec3& p) const { return signed_distance(p) <= 0; }
};

std::shared_ptr<Shape> make_box(const Vec3& lo, const Vec3& hi);
/// Cylinder from `base` (centre of one end face) along unit `axis` over `length`.
std::shared_ptr<Shape> make_cylinder(const Vec3& base, const Vec3& axis, double radius, double length);
/// Sphere of `radius` around `center`.
std::shared_ptr<Shape> make_sphere(const Vec3& center, double radius);

/// A union of shapes minus another union: the general region of a case.
class Region : public Shape {
 public:
  std::vector<std::shared_ptr<Shape>> add, subtract;
  double signed_distance(const Vec3& p) const override;
  Aabb bounds() const override;
};

/// Reads one shape from the case: `{box: {min, max}}`, `{cylinder: {base, axis, radius, length}}`,
/// `{sphere: {center, radius}}`, or a region `{union: [shapes], subtract: [shapes]}`.
std::shared_ptr<Shape> parse_shape(const ConfigNode& node);

}  // namespace mpspd::geometry
