#include "core/cell_grid.hpp"

#include <stdexcept>

namespace mpspd {

void CellGrid::build(const double* x, const double* y, const double* z, std::size_t n, double cell, const Aabb& box,
                     std::size_t max_cells) {
  if (!(cell > 0)) throw std::invalid_argument("CellGrid: cell size must be positive");
  const Vec3 ext = box.size();
  if (!std::isfinite(ext.x) || !std::isfinite(ext.y) || !std::isfinite(ext.z))
    throw std::invalid_argument("CellGrid: the box must be finite");
  h_ = cell;
  // Cells per axis, in floating point so that a huge box over a tiny cell cannot
  // overflow an int before the grid is coarsened.
  auto per_axis = [](double e, double h) { return std::max(1.0, std::ceil(e / h) + 1); };
  auto total = [&](double h) { return per_axis(ext.x, h) * per_axis(ext.y, h) * per_axis(ext.z, h); };
  while (total(h_) > double(max_cells)) h_ *= 1.25;
  nx_ = int(per_axis(ext.x, h_));
  ny_ = int(per_axis(ext.y, h_));
  nz_ = int(per_axis(ext.z, h_));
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
  bool identity = true;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t k = cursor_[cell_of_[i]]++;
    sorted_[k] = std::uint32_t(i);
    identity &= (k == i);
  }
  identity_ = identity;
}

}  // namespace mpspd
