#include "mps/cloud.hpp"

namespace mpspd::mps {

void search_rows(const CellGrid& grid, const Cloud& c, const std::uint32_t* rows, std::size_t k_begin,
                 std::size_t k_end, double radius, NeighborList& list) {
  const double r2 = radius * radius;
  list.start.resize(k_end + 1);
  if (k_begin == 0) list.start[0] = 0;
  auto visit = [&](std::uint32_t i, auto&& emit) {
    const Vec3 p{c.x[i], c.y[i], c.z[i]};
    grid.for_each_candidate(p, radius, [&](std::uint32_t j) {
      const double dx = c.x[j] - p.x, dy = c.y[j] - p.y, dz = c.z[j] - p.z;
      if (j != i && dx * dx + dy * dy + dz * dz < r2) emit(j);
    });
  };
#pragma omp parallel for schedule(dynamic, 128)
  for (std::size_t k = k_begin; k < k_end; ++k) {
    std::uint32_t n = 0;
    visit(rows[k], [&](std::uint32_t) { ++n; });
    list.start[k + 1] = n;
  }
  for (std::size_t k = k_begin; k < k_end; ++k) list.start[k + 1] += list.start[k];
  list.index.resize(list.start[k_end]);
#pragma omp parallel for schedule(dynamic, 128)
  for (std::size_t k = k_begin; k < k_end; ++k) {
    std::uint32_t* dst = list.index.data() + list.start[k];
    visit(rows[k], [&](std::uint32_t j) { *dst++ = j; });
  }
}

void filter_list(const Cloud& c, const std::uint32_t* rows, const NeighborList& wide, double radius,
                 NeighborList& narrow) {
  const std::size_t nr = wide.queries();
  const double r2 = radius * radius;
  narrow.start.resize(nr + 1);
  narrow.start[0] = 0;
  auto visit = [&](std::size_t k, auto&& emit) {
    const std::uint32_t i = rows[k];
    const double xi = c.x[i], yi = c.y[i], zi = c.z[i];
    for (std::uint32_t e = wide.start[k]; e < wide.start[k + 1]; ++e) {
      const std::uint32_t j = wide.index[e];
      const double dx = c.x[j] - xi, dy = c.y[j] - yi, dz = c.z[j] - zi;
      if (dx * dx + dy * dy + dz * dz < r2) emit(j);
    }
  };
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < nr; ++k) {
    std::uint32_t n = 0;
    visit(k, [&](std::uint32_t) { ++n; });
    narrow.start[k + 1] = n;
  }
  for (std::size_t k = 0; k < nr; ++k) narrow.start[k + 1] += narrow.start[k];
  narrow.index.resize(narrow.start[nr]);
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < nr; ++k) {
    std::uint32_t* dst = narrow.index.data() + narrow.start[k];
    visit(k, [&](std::uint32_t j) { *dst++ = j; });
  }
}

}  // namespace mpspd::mps
