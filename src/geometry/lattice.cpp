#include "geometry/lattice.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mpspd::geometry {

namespace {
// Calls f(p) for every lattice point origin + (i + 1/2) dp inside the box `b`.
template <class F>
void for_lattice_points(const Aabb& b, double dp, const Vec3& origin, F&& f) {
  auto range = [&](double lo, double hi, double o, long& i0, long& i1) {
    i0 = long(std::ceil((lo - o) / dp - 0.5 - 1e-9));
    i1 = long(std::floor((hi - o) / dp - 0.5 + 1e-9));
  };
  long x0, x1, y0, y1, z0, z1;
  range(b.lo.x, b.hi.x, origin.x, x0, x1);
  range(b.lo.y, b.hi.y, origin.y, y0, y1);
  range(b.lo.z, b.hi.z, origin.z, z0, z1);
  for (long k = z0; k <= z1; ++k)
    for (long j = y0; j <= y1; ++j)
      for (long i = x0; i <= x1; ++i)
        f(Vec3{origin.x + (i + 0.5) * dp, origin.y + (j + 0.5) * dp, origin.z + (k + 0.5) * dp});
}
}  // namespace

std::vector<Vec3> fill(const Shape& shape, double dp, const Vec3& origin) {
  std::vector<Vec3> pts;
  const double tol = 1e-9 * dp;
  for_lattice_points(shape.bounds(), dp, origin, [&](const Vec3& p) {
    if (shape.signed_distance(p) <= tol) pts.push_back(p);
  });
  return pts;
}

void fill_layers(const Shape& solid, double dp, int layers, std::vector<Vec3>& points, std::vector<int>& layer,
                 const Vec3& origin) {
  const double tol = 1e-9 * dp;
  for_lattice_points(solid.bounds(), dp, origin, [&](const Vec3& p) {
    const double depth = -solid.signed_distance(p);  // > 0 inside
    if (depth < -tol) return;
    // A point (k - 1/2) dp below a flat face is in layer k; at edges and corners the depth
    // is the distance to the nearest face, which keeps the layers concentric.
    const int lay = std::max(1, int(std::ceil(depth / dp - 1e-6)));
    if (lay > layers) return;
    points.push_back(p);
    layer.push_back(lay);
  });
}

namespace {
// The walls of a rectangular tank. Depth is measured from the wetted surface (the
// hollow), in the max-norm, so that every layer is a complete box shell including
// edges and corners (wall particles in the corners complete the fluid's PND).
class TankShell : public Shape {
 public:
  TankShell(const Aabb& inner, double thickness, bool open_top) : inner_(inner), t_(thickness), open_(open_top) {}
  double signed_distance(const Vec3& p) const override {
    const double hz = open_ ? std::numeric_limits<double>::infinity() : inner_.hi.z;
    const double gap = std::max({inner_.lo.x - p.x, p.x - inner_.hi.x, inner_.lo.y - p.y, p.y - inner_.hi.y,
                                 inner_.lo.z - p.z, p.z - hz});
    if (gap <= 0) return -gap;  // inside the hollow: outside the solid
    const Aabb b = bounds();
    const double out = std::max({b.lo.x - p.x, p.x - b.hi.x, b.lo.y - p.y, p.y - b.hi.y, b.lo.z - p.z, p.z - b.hi.z});
    return out > 0 ? out : -gap;
  }
  Aabb bounds() const override {
    return {inner_.lo - Vec3{t_, t_, t_}, inner_.hi + Vec3{t_, t_, open_ ? 0.0 : t_}};
  }

 private:
  Aabb inner_;
  double t_;
  bool open_;
};
}  // namespace

std::shared_ptr<Shape> make_tank_shell(const Aabb& inner, double dp, int layers, bool open_top) {
  return std::make_shared<TankShell>(inner, layers * dp, open_top);
}

}  // namespace mpspd::geometry
