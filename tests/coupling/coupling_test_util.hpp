#pragma once
// Lattice blocks and their bonds (built here with the core neighbour search, so that
// these tests depend on nothing of the PD solver but the layout of its bond arrays).
#include <cmath>
#include <functional>
#include <vector>

#include "contact/fragments.hpp"
#include "core/cell_grid.hpp"
#include "core/neighbor_list.hpp"
#include "core/vec3.hpp"

namespace mpspd::coupling::testing {

struct Points {
  std::vector<double> x, y, z;
  std::size_t size() const { return x.size(); }
  void push(const Vec3& p) { x.push_back(p.x), y.push_back(p.y), z.push_back(p.z); }
  Vec3 at(std::size_t i) const { return {x[i], y[i], z[i]}; }
  PointCloud cloud() const { return {x.data(), y.data(), z.data(), x.size()}; }
};

/// Lattice points (i + 1/2) dx of the box [lo, hi].
inline Points lattice_box(const Vec3& lo, const Vec3& hi, double dx) {
  Points p;
  const int nx = int(std::lround((hi.x - lo.x) / dx)), ny = int(std::lround((hi.y - lo.y) / dx)),
            nz = int(std::lround((hi.z - lo.z) / dx));
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) p.push(lo + Vec3{(i + 0.5) * dx, (j + 0.5) * dx, (k + 0.5) * dx});
  return p;
}

/// Bonds within `horizon` in both directions (CSR), intact unless cut(a, b).
struct Bonds {
  std::vector<std::uint32_t> offset, neighbor;
  std::vector<double> length;
  std::vector<std::uint8_t> intact;
  contact::BondGraph graph() const { return {offset.data(), neighbor.data(), intact.data(), offset.size() - 1}; }
};

inline Bonds make_bonds(const Points& p, double horizon,
                        const std::function<bool(const Vec3&, const Vec3&)>& cut = nullptr) {
  // Brute force (the test bodies are small): independent of the code under test.
  Bonds b;
  b.offset.push_back(0);
  const double h2 = horizon * horizon;
  for (std::size_t a = 0; a < p.size(); ++a) {
    for (std::size_t j = 0; j < p.size(); ++j) {
      if (j == a || norm2(p.at(j) - p.at(a)) >= h2) continue;
      b.neighbor.push_back(std::uint32_t(j));
      b.length.push_back(norm(p.at(j) - p.at(a)));
      b.intact.push_back(cut && (a < j ? cut(p.at(a), p.at(j)) : cut(p.at(j), p.at(a))) ? 0 : 1);
    }
    b.offset.push_back(std::uint32_t(b.neighbor.size()));
  }
  return b;
}

/// A rotation matrix about a unit axis, applied to a vector.
inline Vec3 rotate(const Vec3& v, const Vec3& axis, double angle) {
  const Vec3 k = normalized(axis);
  const double c = std::cos(angle), s = std::sin(angle);
  return v * c + cross(k, v) * s + k * (dot(k, v) * (1 - c));
}

}  // namespace mpspd::coupling::testing
