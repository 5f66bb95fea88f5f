#pragma once
// Orders a particle set by cell so that neighbours sit close in memory.
#include "core/cell_grid.hpp"
#include "core/particle_set.hpp"

namespace mpspd {

/// Sorts every field of `set` by the cell of each particle (cells of edge `cell` over `box`).
/// `grid` is rebuilt on the sorted positions, ready for neighbour searches.
void sort_by_cell(ParticleSet& set, double cell, const Aabb& box, CellGrid& grid);

}  // namespace mpspd
