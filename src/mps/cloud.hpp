#pragma once
// The combined view the MPS operators work on: fluid particles first, then wall
// and dummy particles, in flat arrays (gathered from the `fluid` and `walls`
// particle sets each step), and neighbour lists in compressed rows for a list of
// "row" particles (the fluid and the wall particles that take part in the PPE).
#include <cstdint>
#include <vector>

#include "core/cell_grid.hpp"
#include "core/neighbor_list.hpp"

namespace mpspd::mps {

enum Kind : std::uint8_t {
  kFluid = 0,
  kWall = 1,   // wall particle next to the fluid: has a pressure unknown in the PPE
  kDummy = 2,  // outer wall layers: complete the number density, no unknown
};

struct Cloud {
  std::vector<double> x, y, z;  // positions
  std::vector<double> u, v, w;  // velocities
  std::vector<double> p;        // pressure seen by the gradient
  std::vector<std::uint8_t> kind;
  std::size_t n_fluid = 0;
  std::size_t size() const { return x.size(); }
  void resize(std::size_t n) {
    for (auto* a : {&x, &y, &z, &u, &v, &w, &p}) a->resize(n);
    kind.resize(n);
  }
  PointCloud points() const { return {x.data(), y.data(), z.data(), x.size()}; }
};

/// Neighbours within `radius` of the cloud points rows[k], k in [k_begin, k_end), never
/// the point itself; written as CSR rows k (list.start must already hold rows [0, k_begin)
/// when k_begin > 0: rows are appended). Two parallel passes; same lists for any thread count.
void search_rows(const CellGrid& grid, const Cloud& cloud, const std::uint32_t* rows, std::size_t k_begin,
                 std::size_t k_end, double radius, NeighborList& list);

/// Keeps the entries of `wide` closer than `radius` (at the cloud's current positions).
void filter_list(const Cloud& cloud, const std::uint32_t* rows, const NeighborList& wide, double radius,
                 NeighborList& narrow);

}  // namespace mpspd::mps
