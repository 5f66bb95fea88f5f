#include "geometry/crack.hpp"

#include <cmath>

#include "io/config.hpp"

namespace mpspd::geometry {

bool CrackSurface::crosses(const Vec3& a, const Vec3& b) const {
  const Vec3 n = cross(edge_u, edge_v);
  const double da = dot(a - corner, n), db = dot(b - corner, n);
  // Both ends strictly on one side: no crossing. An end exactly on the plane counts as
  // crossing only if the other is not on it too (a bond lying in the plane is not cut).
  if ((da > 0 && db > 0) || (da < 0 && db < 0) || (da == 0 && db == 0)) return false;
  const double t = da / (da - db);
  const Vec3 hit = a + (b - a) * t - corner;
  const double uu = dot(edge_u, edge_u), vv = dot(edge_v, edge_v), uv = dot(edge_u, edge_v);
  const double hu = dot(hit, edge_u), hv = dot(hit, edge_v);
  // Coordinates of the hit point in the (u, v) frame of the rectangle (edges need not be orthogonal).
  const double det = uu * vv - uv * uv;
  const double s = (hu * vv - hv * uv) / det, r = (hv * uu - hu * uv) / det;
  return s >= 0 && s <= 1 && r >= 0 && r <= 1;
}

CrackSurface parse_crack(const ConfigNode& node) {
  CrackSurface c{node.vec3("corner"), node.vec3("edge_u"), node.vec3("edge_v")};
  if (norm(cross(c.edge_u, c.edge_v)) == 0) node.fail("edge_u and edge_v must span a rectangle (not parallel)");
  return c;
}

}  // namespace mpspd::geometry
