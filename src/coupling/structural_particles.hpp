#pragma once
// The MPS view of a PD body: particles at the fluid's spacing dp filling the body
// to `layers` layers below its surface, like a wall (layer 1 at the surface is in
// the PPE; deeper layers are dummies that complete the fluid's number density).
#include <vector>

#include "geometry/shape.hpp"

namespace mpspd::coupling {

/// Lattice points (spacing dp, lattice `origin`) of `body` up to `layers` deep, with their
/// layer numbers. Throws InputError if the body holds no lattice point (dp too coarse).
void make_structural_particles(const geometry::Shape& body, double dp, int layers, std::vector<Vec3>& points,
                               std::vector<int>& layer, const Vec3& origin = {});

}  // namespace mpspd::coupling
