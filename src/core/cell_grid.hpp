#pragma once
// Cell-linked list on a uniform grid: points binned by a stable counting sort, so
// the order inside each cell (and every neighbour list built from it) does not
// depend on the thread count.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"

namespace mpspd {

class CellGrid {
 public:
  /// Bins n points into cubes of edge `cell` covering `box`. Points outside `box`
  /// fall into the border cells (still found, only less efficiently). The cell is
  /// enlarged if the grid would otherwise exceed `max_cells`.
  void build(const double* x, const double* y, const double* z, std::size_t n, double cell, const Aabb& box,
             std::size_t max_cells = std::size_t(1) << 26);

  std::size_t point_count() const { return sorted_.size(); }
  std::size_t cell_count() const { return start_.empty() ? 0 : start_.size() - 1; }
  double cell_size() const { return h_; }
  /// sorted()[k] for k in [cell_start()[c], cell_start()[c+1]) are the points of cell c,
  /// and sorted() as a whole is the permutation that orders points by cell.
  const std::vector<std::uint32_t>& sorted() const { return sorted_; }
  const std::vector<std::uint32_t>& cell_start() const { return start_; }

  int clamp_x(double v) const { return clampi(int(std::floor((v - lo_.x) * inv_h_)), nx_); }
  int clamp_y(double v) const { return clampi(int(std::floor((v - lo_.y) * inv_h_)), ny_); }
  int clamp_z(double v) const { return clampi(int(std::floor((v - lo_.z) * inv_h_)), nz_); }
  std::size_t flat(int ix, int iy, int iz) const {
    return (std::size_t(iz) * ny_ + iy) * std::size_t(nx_) + ix;
  }

  /// Calls f(j) for every point j in the cells that overlap the cube [p - r, p + r].
  /// The caller checks the actual distance.
  template <class F>
  void for_each_candidate(const Vec3& p, double r, F&& f) const {
    if (sorted_.empty()) return;
    const int x0 = clamp_x(p.x - r), x1 = clamp_x(p.x + r);
    const int y0 = clamp_y(p.y - r), y1 = clamp_y(p.y + r);
    const int z0 = clamp_z(p.z - r), z1 = clamp_z(p.z + r);
    for (int iz = z0; iz <= z1; ++iz)
      for (int iy = y0; iy <= y1; ++iy) {
        // Cells along x are consecutive: one contiguous run of points per row.
        const std::uint32_t b = start_[flat(x0, iy, iz)], e = start_[flat(x1, iy, iz) + 1];
        for (std::uint32_t k = b; k < e; ++k) f(sorted_[k]);
      }
  }

 private:
  static int clampi(int v, int n) { return v < 0 ? 0 : (v >= n ? n - 1 : v); }
  Vec3 lo_;
  double h_ = 1, inv_h_ = 1;
  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<std::uint32_t> start_, sorted_, cell_of_, cursor_;
};

}  // namespace mpspd
