#include "mps/ppe.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <utility>

#include "mps/operators.hpp"

namespace mpspd::mps {

std::size_t PpeMatrix::nonzeros() const {
  std::size_t s = n;
  if (has_rows())
    for (std::size_t i = 0; i < n; ++i) s += end[i] - start[i];
  else if (has_upper())
    for (std::size_t i = 0; i < n; ++i) s += 2 * std::size_t(uend[i] - ubegin[i]);
  return s;
}

void PpeMatrix::multiply(const double* x, double* y) const {
  const std::int64_t nn = std::int64_t(n);
  if (has_rows() || !has_upper()) {
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < nn; ++i) y[i] = row_times(std::size_t(i), x);
    return;
  }
  // Upper triangle only: a serial scatter (a check, not the CG's SpMV).
  for (std::size_t i = 0; i < n; ++i) y[i] = diag[i] * x[i];
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t e = ubegin[i]; e < uend[i]; ++e) {
      const std::uint32_t j = upper_col(e);
      y[i] += double(uval[e]) * x[j];
      y[j] += double(uval[e]) * x[i];
    }
}

void PpeMatrix::extract_upper(bool narrow) {
  ubegin.resize(n), uend.resize(n);
  ucol.clear(), uval.clear(), ucol16.clear();
  std::vector<std::pair<std::uint32_t, float>> row;
  for (std::size_t i = 0; i < n; ++i) {
    row.clear();
    for (std::uint32_t e = start[i]; e < end[i]; ++e)
      if (col[e] > i) row.emplace_back(col[e], val[e]);
    std::stable_sort(row.begin(), row.end(), [](const auto& p, const auto& q) { return p.first < q.first; });
    ubegin[i] = std::uint32_t(ucol.size());
    for (const auto& [j, v] : row) ucol.push_back(j), uval.push_back(v);
    uend[i] = std::uint32_t(ucol.size());
  }
  upper16 = narrow && n <= 65536;
  if (upper16) ucol16.assign(ucol.begin(), ucol.end()), ucol.clear();
}

void geometric_groups(const double* x, const double* y, const double* z, std::size_t n, const Aabb& box,
                      double edge, double reach, std::vector<std::uint32_t>& cell, PpeMatrix& a) {
  const std::array<double, 3> lo{box.lo.x, box.lo.y, box.lo.z}, hi{box.hi.x, box.hi.y, box.hi.z};
  std::array<std::int64_t, 3> dim{};
  std::array<int, 3> ax{0, 1, 2};
  // Guard for large boxes: the cell table (one entry a cell) stays within a few times the
  // unknowns, and the envelope width (the cells of a slab across the slowest axis) bounded;
  // beyond that the cells grow (fewer, larger aggregates: a weaker but still valid coarse space).
  for (;; edge *= 1.25) {
    for (int d = 0; d < 3; ++d) dim[d] = std::max<std::int64_t>(1, std::int64_t(std::ceil((hi[d] - lo[d]) / edge)));
    // Axes by extent, longest first: the slowest index (the others set the envelope width).
    ax = {0, 1, 2};
    std::stable_sort(ax.begin(), ax.end(), [&](int p, int q) { return dim[p] > dim[q]; });
    if (dim[0] * dim[1] * dim[2] <= std::int64_t(4 * n + 4096) && dim[ax[1]] * dim[ax[2]] <= 400) break;
  }
  const std::int64_t d1 = dim[ax[1]], d2 = dim[ax[2]];
  const std::size_t ncell = std::size_t(dim[0] * dim[1] * dim[2]);
  // Points outside the box fall in its border cells: that only brings cells closer.
  auto index = [&](const double* p, int d, std::size_t u) {
    return std::clamp<std::int64_t>(std::int64_t(std::floor((p[u] - lo[d]) / edge)), 0, dim[d] - 1);
  };
  const double* p[3] = {x, y, z};
  a.group.resize(n);
  // Keys in parallel (three floors a point); the occupied cells are then marked serially (a
  // store a point, no race) and numbered in key order.
#pragma omp parallel for schedule(static)
  for (std::int64_t u = 0; u < std::int64_t(n); ++u) {
    std::int64_t key = 0;
    for (int d : ax) key = key * dim[d] + index(p[d], d, std::size_t(u));
    a.group[std::size_t(u)] = std::uint32_t(key);
  }
  cell.assign(ncell + 1, 0);
  for (std::size_t u = 0; u < n; ++u) cell[a.group[u]] = 1;
  // cell[key]: occupied cells before key (the group of an occupied cell); key is occupied where
  // cell[key + 1] > cell[key].
  std::uint32_t g = 0;
  for (std::uint32_t& c : cell) {
    const std::uint32_t occupied = c;
    c = g, g += occupied;
  }
  a.n_groups = g;
  a.group_first.resize(g);
  a.group_key.resize(g);
  a.group_grid = {double(dim[0]), double(dim[1]), double(dim[2]), edge, lo[0], lo[1], lo[2]};
  // Points closer than `reach` lie at most r cells apart along each axis: the lowest key a
  // group can couple to is that of its cell shifted by r along all three axes.
  const std::int64_t r = std::int64_t(std::ceil(reach / edge));
  for (std::size_t key = 0; key < ncell; ++key) {
    if (cell[key + 1] == cell[key]) continue;
    const std::int64_t k = std::int64_t(key), i0 = k / (d1 * d2), i1 = (k / d2) % d1, i2 = k % d2;
    const std::int64_t low = std::max<std::int64_t>(0, ((i0 - r) * d1 + (i1 - r)) * d2 + (i2 - r));
    a.group_first[cell[key]] = cell[std::size_t(low)];
    a.group_key[cell[key]] = key;
  }
#pragma omp parallel for schedule(static)
  for (std::int64_t u = 0; u < std::int64_t(n); ++u) a.group[std::size_t(u)] = cell[a.group[std::size_t(u)]];
}

void assemble_ppe(const Cloud& c, const PpeInputs& in, const std::vector<std::uint32_t>& row_of_unknown,
                  PpeMatrix& a) {
  const std::size_t n = row_of_unknown.size();
  const NeighborList& list = *in.list;
  const double re = in.lap->re, re2 = re * re;
  const double coef = 2.0 * kDim / (in.lap->n0 * in.lap->lambda);
  a.n = n;
  a.start.resize(n);
  a.end.resize(n);
  a.diag.resize(n);
  a.ubegin.clear(), a.uend.clear(), a.upper16 = false;  // full rows only
  // Capacity: the neighbour count of each row, laid out in unknown order.
  std::size_t cap = 0;
  for (std::size_t u = 0; u < n; ++u) {
    a.start[u] = std::uint32_t(cap);
    cap += list.count(row_of_unknown[u]);
  }
  a.col.resize(cap);
  a.val.resize(cap);
  const std::int64_t nn = std::int64_t(n);
#pragma omp parallel for schedule(dynamic, 64)
  for (std::int64_t u = 0; u < nn; ++u) {
    const std::uint32_t k = row_of_unknown[u], i = in.rows[k];
    const double xi = c.x[i], yi = c.y[i], zi = c.z[i];
    double d = in.diagonal_shift;
    std::uint32_t out = a.start[u];
    for (std::uint32_t e = list.start[k]; e < list.start[k + 1]; ++e) {
      const std::uint32_t j = list.index[e];
      const double dx = c.x[j] - xi, dy = c.y[j] - yi, dz = c.z[j] - zi;
      const double r2 = dx * dx + dy * dy + dz * dz;
      if (r2 >= re2) continue;
      const double r = std::sqrt(r2);
      const double wij = re / (0.85 * r + 0.15 * re) - 1.0;
      if (c.kind[j] == kDummy) continue;
      // Wall-wall pairs are left out: the wall layer would otherwise conduct pressure
      // along the wall like fluid (docs/mps.md, "Walls").
      if (!in.wall_wall && c.kind[i] != kFluid && c.kind[j] != kFluid) continue;
      const double aij = coef * wij;
      d += aij;
      const std::int32_t col = in.unknown_of_point[j];
      if (col >= 0) {
        a.col[out] = std::uint32_t(col);
        a.val[out] = float(-aij);
        ++out;
      }
    }
    a.end[u] = out;
    a.diag[u] = d;
  }
}

}  // namespace mpspd::mps
