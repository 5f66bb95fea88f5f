#pragma once
// Particles on a cubic lattice. Convention for the whole code: a particle stands
// for the cube of edge dp around it, and the lattice of spacing dp has its points
// at origin + (i + 1/2) dp (i any integer), origin (0, 0, 0) unless a case says
// otherwise. So a box [0, L] holds L/dp particles per side, bodies of one spacing
// share a lattice, and wall layers meet the fluid at the right distance.
#include <vector>

#include "geometry/shape.hpp"

namespace mpspd::geometry {

/// Lattice points inside `shape` (signed distance <= tolerance of 1e-9 dp).
std::vector<Vec3> fill(const Shape& shape, double dp, const Vec3& origin = {});

/// Lattice points inside `solid` whose depth below its surface is less than layers * dp,
/// with the layer number of each (1 = the layer at the surface, 2 the next, ...).
/// With `solid` a tank shell (outer box minus inner box) this gives tank walls; with an
/// obstacle box it gives the obstacle's wall and dummy particles.
void fill_layers(const Shape& solid, double dp, int layers, std::vector<Vec3>& points, std::vector<int>& layer,
                 const Vec3& origin = {});

/// The solid shell of a rectangular tank whose inside (the fluid space) is `inner`:
/// walls of `layers` particles on every side, without a lid when `open_top`.
std::shared_ptr<Shape> make_tank_shell(const Aabb& inner, double dp, int layers, bool open_top);

}  // namespace mpspd::geometry
