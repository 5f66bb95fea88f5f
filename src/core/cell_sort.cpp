#include "core/cell_sort.hpp"

namespace mpspd {

void sort_by_cell(ParticleSet& set, double cell, const Aabb& box, CellGrid& grid) {
  grid.build(set.x(), set.y(), set.z(), set.size(), cell, box);
  set.permute(grid.sorted());
  grid.build(set.x(), set.y(), set.z(), set.size(), cell, box);
}

}  // namespace mpspd
