#pragma once
// Cell-linked list on a uniform grid: points binned by a stable counting sort, so
// the order inside each cell (and every neighbour list built from it) does not
// depend on the thread count.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "core/vec3.hpp"

namespace mpspd {

class CellGrid {
 public:
  /// Bins n points into cubes of edge `cell` covering `box`. Points outside `box`
  /// fall into the border cells (still found, only less efficiently). The cell is
  /// enlarged if the grid would otherwise exceed `max_cells`.
  /// Any cell works for any search radius; the search is fastest with a cell of r
  /// to r/2 (docs/performance.md). One grid of cell 2.05 dp serves both MPS radii
  /// (2.01 and 4.1 dp), and a set sorted by it takes the contiguous path for both.
  void build(const double* x, const double* y, const double* z, std::size_t n, double cell, const Aabb& box,
             std::size_t max_cells = std::size_t(1) << 26);

  std::size_t point_count() const { return sorted_.size(); }
  std::size_t cell_count() const { return start_.empty() ? 0 : start_.size() - 1; }
  double cell_size() const { return h_; }
  /// sorted()[k] for k in [cell_start()[c], cell_start()[c+1]) are the points of cell c,
  /// and sorted() as a whole is the permutation that orders points by cell.
  const std::vector<std::uint32_t>& sorted() const { return sorted_; }
  const std::vector<std::uint32_t>& cell_start() const { return start_; }
  /// True when the points were already in cell order (sorted()[k] == k for all k,
  /// as after sort_by_cell): a run of candidates is then a range of point indices,
  /// and a search can read coordinates contiguously.
  bool identity_order() const { return identity_; }

  int clamp_x(double v) const { return clampi((v - lo_.x) * inv_h_, nx_); }
  int clamp_y(double v) const { return clampi((v - lo_.y) * inv_h_, ny_); }
  int clamp_z(double v) const { return clampi((v - lo_.z) * inv_h_, nz_); }
  std::size_t flat(int ix, int iy, int iz) const {
    return (std::size_t(iz) * ny_ + iy) * std::size_t(nx_) + ix;
  }

  /// Calls f(begin, end) for runs of point indices (pointers into sorted()) that
  /// together hold every point closer than r to p, and few others: each row of
  /// cells along x is cut to the part the sphere of radius r can reach, and rows
  /// the sphere misses are skipped. The caller checks the actual distance.
  /// If f returns bool, returning false stops the search.
  template <class F>
  void for_each_candidate_run(const Vec3& p, double r, F&& f) const {
    if (sorted_.empty()) return;
    // A point's distance to p is at least its cell's distance to p along each axis
    // (a "gap"). The small margins keep every point that the caller's floating-point
    // distance test could accept, whatever the rounding of the gaps.
    const double r2 = r * r * (1 + 1e-9);
    const double margin = 1e-7 * h_;
    const int z0 = clamp_z(p.z - r), z1 = clamp_z(p.z + r);
    const int y0 = clamp_y(p.y - r), y1 = clamp_y(p.y + r);
    const int x0 = clamp_x(p.x - r), x1 = clamp_x(p.x + r);
    // Squared gaps of the cells in range along each axis, computed once per query.
    // A radius of more than kMaxSpan cells skips the trimming (rare: the grid's
    // cell is normally r or r/2).
    constexpr int kMaxSpan = 16;
    if (x1 - x0 >= kMaxSpan || y1 - y0 >= kMaxSpan || z1 - z0 >= kMaxSpan) {
      for (int iz = z0; iz <= z1; ++iz)
        for (int iy = y0; iy <= y1; ++iy)
          if (!emit_run(start_[flat(x0, iy, iz)], start_[flat(x1, iy, iz) + 1], f)) return;
      return;
    }
    double gx2[kMaxSpan], gy2[kMaxSpan], gz2[kMaxSpan];
    auto fill_gaps = [&](double* g2, double v, double lo, int i0, int i1, int n) {
      for (int i = i0; i <= i1; ++i) {
        const double g = gap(v, lo, i, n) - margin;
        g2[i - i0] = g > 0 ? g * g : 0.0;
      }
    };
    fill_gaps(gx2, p.x, lo_.x, x0, x1, nx_);
    fill_gaps(gy2, p.y, lo_.y, y0, y1, ny_);
    fill_gaps(gz2, p.z, lo_.z, z0, z1, nz_);
    for (int iz = z0; iz <= z1; ++iz) {
      const double rz2 = r2 - gz2[iz - z0];
      if (rz2 <= 0) continue;
      for (int iy = y0; iy <= y1; ++iy) {
        const double rem = rz2 - gy2[iy - y0];
        if (rem <= 0) continue;
        // Trim the row's end cells that lie beyond the sphere's slice at this row.
        int xa = x0, xb = x1;
        while (xa < xb && gx2[xa - x0] >= rem) ++xa;
        while (xb > xa && gx2[xb - x0] >= rem) --xb;
        // Cells along x are consecutive: one contiguous run of points per row.
        if (!emit_run(start_[flat(xa, iy, iz)], start_[flat(xb, iy, iz) + 1], f)) return;
      }
    }
  }

  /// Calls f(j) for every candidate point j of for_each_candidate_run.
  template <class F>
  void for_each_candidate(const Vec3& p, double r, F&& f) const {
    for_each_candidate_run(p, r, [&](const std::uint32_t* b, const std::uint32_t* e) {
      for (; b != e; ++b) f(*b);
    });
  }

 private:
  // Passes sorted()[b, e) to f; false if f asked to stop.
  template <class F>
  bool emit_run(std::uint32_t b, std::uint32_t e, F& f) const {
    if (b >= e) return true;
    if constexpr (std::is_same_v<decltype(f(sorted_.data(), sorted_.data())), bool>) {
      return f(sorted_.data() + b, sorted_.data() + e);
    } else {
      f(sorted_.data() + b, sorted_.data() + e);
      return true;
    }
  }
  // Cell index of a coordinate already scaled to cells. Clamping happens before the
  // conversion to int, so far-away points (and NaN, sent to cell 0) stay defined.
  static int clampi(double v, int n) { return !(v >= 0) ? 0 : (v >= n ? n - 1 : int(v)); }
  // Distance from coordinate v to the slab of cell i along one axis (0 inside it);
  // the border cells reach to infinity, as they hold every point beyond the box.
  double gap(double v, double lo, int i, int n) const {
    const double a = lo + i * h_, b = a + h_;
    if (i > 0 && v < a) return a - v;
    if (i < n - 1 && v > b) return v - b;
    return 0;
  }
  Vec3 lo_;
  double h_ = 1, inv_h_ = 1;
  int nx_ = 0, ny_ = 0, nz_ = 0;
  bool identity_ = true;
  std::vector<std::uint32_t> start_, sorted_, cell_of_, cursor_;
};

}  // namespace mpspd
