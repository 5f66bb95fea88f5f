#include "coupling/structural_particles.hpp"

#include "core/error.hpp"
#include "geometry/lattice.hpp"

namespace mpspd::coupling {

void make_structural_particles(const geometry::Shape& body, double dp, int layers, std::vector<Vec3>& points,
                               std::vector<int>& layer, const Vec3& origin) {
  if (!(dp > 0) || layers < 1) throw InputError("structural particles: need dp > 0 and at least one layer");
  points.clear();
  layer.clear();
  geometry::fill_layers(body, dp, layers, points, layer, origin);
  if (points.empty())
    throw InputError("structural particles: the structure holds no lattice point of the fluid spacing " +
                     std::to_string(dp) + " m (it is thinner than one fluid particle)");
}

}  // namespace mpspd::coupling
