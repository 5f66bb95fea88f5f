#include "core/cell_grid.hpp"

#include <stdexcept>

namespace mpspd {

void CellGrid::build(const double* x, const double* y, const double* z, std::size_t n, double cell, const Aabb& box,
                     std::size_t max_cells) {
  if (!(cell > 0)) throw std::invalid_argument("CellGrid: cell size must be positive");
  const Vec3 ext = box.size();
  h_ = cell;
  auto dims = [&](double h) {
    nx_ = std::max(1, int(std::ceil(ext.x / h)) + 1);
    ny_ = std::max(1, int(std::ceil(ext.y / h)) + 1);
    nz_ = std::max(1, int(std::ceil(ext.z / h)) + 1);
  };
  dims(h_);
  while (std::size_t(nx_) * ny_ * nz_ > max_cells) dims(h_ *= 1.25);
  inv_h_ = 1.0 / h_;
  lo_ = box.lo;

  const std::size_t ncell = std::size_t(nx_) * ny_ * nz_;
  cell_of_.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    cell_of_[i] = std::uint32_t(flat(clamp_x(x[i]), clamp_y(y[i]), clamp_z(z[i])));

  // Stable counting sort by cell.
  start_.assign(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++start_[cell_of_[i] + 1];
  for (std::size_t c = 0; c < ncell; ++c) start_[c + 1] += start_[c];
  sorted_.resize(n);
  cursor_.assign(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) sorted_[cursor_[cell_of_[i]]++] = std::uint32_t(i);
}

}  // namespace mpspd
