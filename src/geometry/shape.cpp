#include "geometry/shape.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "io/config.hpp"

namespace mpspd::geometry {

namespace {

class Box : public Shape {
 public:
  Box(const Vec3& lo, const Vec3& hi) : lo_(lo), hi_(hi) {}
  double signed_distance(const Vec3& p) const override {
    const Vec3 c = (lo_ + hi_) * 0.5, h = (hi_ - lo_) * 0.5;
    const Vec3 q{std::abs(p.x - c.x) - h.x, std::abs(p.y - c.y) - h.y, std::abs(p.z - c.z) - h.z};
    const Vec3 out{std::max(q.x, 0.0), std::max(q.y, 0.0), std::max(q.z, 0.0)};
    return norm(out) + std::min(std::max({q.x, q.y, q.z}), 0.0);
  }
  Aabb bounds() const override { return {lo_, hi_}; }

 private:
  Vec3 lo_, hi_;
};

class Cylinder : public Shape {
 public:
  Cylinder(const Vec3& base, const Vec3& axis, double r, double len)
      : base_(base), axis_(normalized(axis)), r_(r), len_(len) {}
  double signed_distance(const Vec3& p) const override {
    const Vec3 d = p - base_;
    const double a = dot(d, axis_);
    const double radial = norm(d - axis_ * a);
    const double qr = radial - r_, qa = std::abs(a - 0.5 * len_) - 0.5 * len_;
    const double ox = std::max(qr, 0.0), oy = std::max(qa, 0.0);
    return std::sqrt(ox * ox + oy * oy) + std::min(std::max(qr, qa), 0.0);
  }
  Aabb bounds() const override {
    const Vec3 top = base_ + axis_ * len_;
    // Extent of a disc of radius r normal to the axis, per coordinate: r sqrt(1 - a_k^2).
    const Vec3 e{r_ * std::sqrt(std::max(0.0, 1 - axis_.x * axis_.x)),
                 r_ * std::sqrt(std::max(0.0, 1 - axis_.y * axis_.y)),
                 r_ * std::sqrt(std::max(0.0, 1 - axis_.z * axis_.z))};
    return {cwise_min(base_, top) - e, cwise_max(base_, top) + e};
  }

 private:
  Vec3 base_, axis_;
  double r_, len_;
};

class Sphere : public Shape {
 public:
  Sphere(const Vec3& c, double r) : c_(c), r_(r) {}
  double signed_distance(const Vec3& p) const override { return norm(p - c_) - r_; }
  Aabb bounds() const override { return {c_ - Vec3{r_, r_, r_}, c_ + Vec3{r_, r_, r_}}; }

 private:
  Vec3 c_;
  double r_;
};

}  // namespace

std::shared_ptr<Shape> make_box(const Vec3& lo, const Vec3& hi) { return std::make_shared<Box>(lo, hi); }
std::shared_ptr<Shape> make_cylinder(const Vec3& base, const Vec3& axis, double radius, double length) {
  return std::make_shared<Cylinder>(base, axis, radius, length);
}
std::shared_ptr<Shape> make_sphere(const Vec3& center, double radius) {
  return std::make_shared<Sphere>(center, radius);
}

double Region::signed_distance(const Vec3& p) const {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& s : add) d = std::min(d, s->signed_distance(p));
  for (const auto& s : subtract) d = std::max(d, -s->signed_distance(p));
  return d;
}

Aabb Region::bounds() const {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Aabb b{{inf, inf, inf}, {-inf, -inf, -inf}};
  for (const auto& s : add) {
    const Aabb sb = s->bounds();
    b.lo = cwise_min(b.lo, sb.lo);
    b.hi = cwise_max(b.hi, sb.hi);
  }
  return b;
}

std::shared_ptr<Shape> parse_shape(const ConfigNode& node) {
  if (!node.is_map()) node.fail("expected a shape: box, cylinder, sphere or union");
  const auto kinds = std::vector<std::string>{"box", "cylinder", "sphere", "union"};
  std::string kind;
  for (const auto& k : node.keys())
    if (std::find(kinds.begin(), kinds.end(), k) != kinds.end()) {
      if (!kind.empty()) node.fail("give one shape per entry, found both '" + kind + "' and '" + k + "'");
      kind = k;
    }
  if (kind.empty()) node.fail("expected one of the shapes: box, cylinder, sphere, union");
  if (kind == "box") {
    const ConfigNode b = node.child("box");
    const Vec3 lo = b.vec3("min"), hi = b.vec3("max");
    if (!(hi.x > lo.x && hi.y > lo.y && hi.z > lo.z)) b.fail("max must exceed min in x, y and z");
    return make_box(lo, hi);
  }
  if (kind == "cylinder") {
    const ConfigNode c = node.child("cylinder");
    const Vec3 axis = c.vec3("axis", {0, 0, 1});
    if (norm(axis) == 0) c.fail_key("axis", "axis must not be zero");
    return make_cylinder(c.vec3("base"), axis, c.positive("radius"), c.positive("length"));
  }
  if (kind == "sphere") {
    const ConfigNode s = node.child("sphere");
    return make_sphere(s.vec3("center"), s.positive("radius"));
  }
  // union: {union: [shapes], subtract: [shapes]}
  auto region = std::make_shared<Region>();
  const ConfigNode u = node.child("union");
  if (!u.is_sequence() || u.size() == 0) u.fail("expected a non-empty list of shapes");
  for (std::size_t i = 0; i < u.size(); ++i) region->add.push_back(parse_shape(u.at(i)));
  if (auto sub = node.find("subtract")) {
    if (!sub->is_sequence()) sub->fail("expected a list of shapes");
    for (std::size_t i = 0; i < sub->size(); ++i) region->subtract.push_back(parse_shape(sub->at(i)));
  }
  return region;
}

}  // namespace mpspd::geometry
