#include "core/neighbor_list.hpp"

namespace mpspd {

void find_neighbors(const CellGrid& grid, const PointCloud& t, const PointCloud& q, std::size_t q_begin,
                    std::size_t q_end, double radius, bool same_set, NeighborList& out) {
  const std::size_t nq = q_end - q_begin;
  const double r2 = radius * radius;
  out.start.resize(nq + 1);
  out.start[0] = 0;
  auto visit = [&](std::size_t i, auto&& emit) {
    const Vec3 p{q.x[i], q.y[i], q.z[i]};
    grid.for_each_candidate(p, radius, [&](std::uint32_t j) {
      if (same_set && j == i) return;
      const double dx = t.x[j] - p.x, dy = t.y[j] - p.y, dz = t.z[j] - p.z;
      if (dx * dx + dy * dy + dz * dz < r2) emit(j);
    });
  };
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t k = 0; k < nq; ++k) {
    std::uint32_t c = 0;
    visit(q_begin + k, [&](std::uint32_t) { ++c; });
    out.start[k + 1] = c;
  }
  for (std::size_t k = 0; k < nq; ++k) out.start[k + 1] += out.start[k];
  out.index.resize(out.start[nq]);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t k = 0; k < nq; ++k) {
    std::uint32_t* dst = out.index.data() + out.start[k];
    visit(q_begin + k, [&](std::uint32_t j) { *dst++ = j; });
  }
}

}  // namespace mpspd
