#include "coupling/interface_map.hpp"

#include <omp.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.hpp"
#include "coupling/kernel.hpp"

namespace mpspd::coupling {

namespace {
Aabb bounds_of(const PointCloud& c) {
  if (c.n == 0) return {};
  Aabb b{{c.x[0], c.y[0], c.z[0]}, {c.x[0], c.y[0], c.z[0]}};
  for (std::size_t i = 0; i < c.n; ++i) {
    b.lo = cwise_min(b.lo, {c.x[i], c.y[i], c.z[i]});
    b.hi = cwise_max(b.hi, {c.x[i], c.y[i], c.z[i]});
  }
  return b;
}

// Typical spacing of a cloud: the edge of the cube each point would fill in its box.
double mean_spacing(const PointCloud& c) {
  const Vec3 s = bounds_of(c).size();
  const double v = std::max(s.x, 1e-300) * std::max(s.y, 1e-300) * std::max(s.z, 1e-300);
  return std::max(std::cbrt(v / double(std::max<std::size_t>(c.n, 1))), 1e-12);
}
}  // namespace

void InterfaceMap::build_transpose() {
  col_start.assign(n_cols + 1, 0);
  for (std::uint32_t c : col) ++col_start[c + 1];
  for (std::size_t a = 0; a < n_cols; ++a) col_start[a + 1] += col_start[a];
  row.resize(col.size());
  col_weight.resize(col.size());
  std::vector<std::uint32_t> cursor(col_start.begin(), col_start.end() - 1);
  for (std::size_t i = 0; i < n_rows; ++i)  // serial, in row order: each column's rows ascend
    for (std::uint32_t k = row_start[i]; k < row_start[i + 1]; ++k) {
      const std::uint32_t slot = cursor[col[k]]++;
      row[slot] = std::uint32_t(i);
      col_weight[slot] = weight[k];
    }
}

std::size_t InterfaceMap::memory_bytes() const {
  return (row_start.capacity() + col.capacity() + col_start.capacity() + row.capacity()) * 4 +
         (weight.capacity() + col_weight.capacity()) * 8;
}

void MapBuilder::find_owners(const PointCloud& mps, const PointCloud& pd, std::vector<std::int32_t>& owner) {
  owner.assign(mps.n, -1);
  if (pd.n == 0) return;
  const double h = mean_spacing(pd);
  grid_.build(pd.x, pd.y, pd.z, pd.n, 2 * h, bounds_of(pd));
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < mps.n; ++i) {
    const Vec3 p{mps.x[i], mps.y[i], mps.z[i]};
    double best = std::numeric_limits<double>::infinity();
    std::int32_t who = -1;
    // Widen the search until something is found (points far from the body are rare).
    for (double r = 2 * h; who < 0; r *= 2) {
      grid_.for_each_candidate(p, r, [&](std::uint32_t a) {
        const double d = norm2(Vec3{pd.x[a], pd.y[a], pd.z[a]} - p);
        if (d < best || (d == best && std::int32_t(a) < who)) best = d, who = std::int32_t(a);
      });
      if (who >= 0 && best > r * r) who = -1, best = std::numeric_limits<double>::infinity();  // a closer one may lie outside r
      if (r > 1e6 * h) break;
    }
    owner[i] = who;
  }
}

std::uint32_t lattice_corner_bonds(double m) {
  const int r = int(std::floor(m));
  std::uint32_t count = 0;
  for (int i = 0; i <= r; ++i)
    for (int j = 0; j <= r; ++j)
      for (int k = 0; k <= r; ++k) count += (i + j + k > 0 && i * i + j * j + k * k < m * m);
  return count;
}

std::size_t mark_anchored(const contact::BondGraph& g, const std::int32_t* fragment, std::size_t min_fragment,
                          std::uint32_t min_bonds, std::vector<std::uint32_t>& size, std::vector<std::uint8_t>& anchored) {
  anchored.resize(g.n);
  size.assign(g.n, 0);
  for (std::size_t a = 0; a < g.n; ++a) ++size[fragment[a]];
  std::size_t loose = 0;
#pragma omp parallel for schedule(static) reduction(+ : loose)
  for (std::size_t a = 0; a < g.n; ++a) {
    std::uint32_t intact = 0;
    for (std::uint32_t k = g.offset[a]; k < g.offset[a + 1]; ++k) intact += g.intact[k] != 0;
    anchored[a] = size[fragment[a]] >= min_fragment && intact >= min_bonds;
    loose += !anchored[a];
  }
  return loose;
}

std::size_t MapBuilder::own_by_anchored(const PointCloud& mps, const PointCloud& pd, const std::int32_t* nearest,
                                        const std::uint8_t* anchored, double radius, std::vector<std::int32_t>& owner) {
  owner.resize(mps.n);
  bool any_loose = false;
  for (std::size_t a = 0; a < pd.n && !any_loose; ++a) any_loose = !anchored[a];
  std::size_t changed = 0;
  if (!any_loose) {  // the common case: every PD particle can carry its MPS particles
    for (std::size_t i = 0; i < mps.n; ++i) changed += owner[i] != nearest[i], owner[i] = nearest[i];
    return changed;
  }
  grid_.build(pd.x, pd.y, pd.z, pd.n, radius, bounds_of(pd));
  const double r2 = radius * radius;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : changed)
  for (std::size_t i = 0; i < mps.n; ++i) {
    std::int32_t who = nearest[i];
    if (who >= 0 && !anchored[who]) {
      const Vec3 p{mps.x[i], mps.y[i], mps.z[i]};
      double best = r2;
      std::int32_t firm = -1;
      grid_.for_each_candidate(p, radius, [&](std::uint32_t a) {
        if (!anchored[a]) return;
        const double d = norm2(Vec3{pd.x[a], pd.y[a], pd.z[a]} - p);
        if (d < best || (d == best && std::int32_t(a) < firm)) best = d, firm = std::int32_t(a);
      });
      if (firm >= 0) who = firm;
    }
    changed += owner[i] != who;
    owner[i] = who;
  }
  return changed;
}

std::size_t MapBuilder::row_candidates(std::size_t i, const PointCloud& mps, const PdPoints& pd, std::int32_t o,
                                       const MapOptions& opt, std::int32_t* stamp, std::uint32_t* dst,
                                       RowKind* kind) const {
  const Vec3 p{mps.x[i], mps.y[i], mps.z[i]};
  const double r2 = opt.radius * opt.radius;
  const contact::BondGraph& g = pd.bonds;
  const bool sided = g.offset != nullptr && o >= 0;
  const std::int32_t tag = std::int32_t(i) + 1;
  if (sided)
    for (std::uint32_t k = g.offset[o]; k < g.offset[o + 1]; ++k)
      if (g.intact[k]) stamp[g.neighbor[k]] = tag;
  auto same_side = [&](std::uint32_t a) {
    if (!sided || std::int32_t(a) == o || stamp[a] == tag) return true;
    for (std::uint32_t k = g.offset[a]; k < g.offset[a + 1]; ++k)
      if (g.intact[k] && stamp[g.neighbor[k]] == tag) return true;
    return false;
  };
  auto gather = [&](const std::uint8_t* eligible) {
    std::size_t c = 0;
    grid_.for_each_candidate(p, opt.radius, [&](std::uint32_t a) {
      if ((eligible && !eligible[a]) || (pd.anchored && !pd.anchored[a])) return;
      const double d2 = norm2(Vec3{pd.x0[a], pd.y0[a], pd.z0[a]} - p);
      if (!(d2 < r2) || !same_side(a)) return;
      if (dst) dst[c] = a;
      ++c;
    });
    return c;
  };
  if (kind) *kind = RowKind::regular;
  std::size_t c = gather(pd.eligible);
  if (c == 0 && o >= 0) {
    if (kind) *kind = RowKind::fallback;
    if (pd.eligible) c = gather(nullptr);  // the anchored particles of the side, eligible or not
    if (c == 0) {
      if (opt.drop_unanchored && pd.anchored && !pd.anchored[o]) {
        if (kind) *kind = RowKind::dropped;
      } else {  // the owner alone
        if (dst) dst[0] = std::uint32_t(o);
        c = 1;
      }
    }
  }
  return c;
}

void MapBuilder::build(const PointCloud& mps, const PdPoints& pd, const std::int32_t* owner, const MapOptions& opt,
                       InterfaceMap& out) {
  if (!(opt.radius > 0)) throw std::invalid_argument("MapBuilder: interpolation radius must be positive");
  out.n_rows = mps.n;
  out.n_cols = pd.n;
  out.row_start.assign(mps.n + 1, 0);
  out.col.clear();
  out.weight.clear();
  out.fallback_rows = 0;
  out.dropped_rows = 0;
  if (pd.n == 0 || mps.n == 0) {
    out.build_transpose();
    return;
  }
  grid_.build(pd.x0, pd.y0, pd.z0, pd.n, opt.radius, bounds_of(pd.cloud()));
  const int threads = omp_get_max_threads();
  const bool sided = pd.bonds.offset != nullptr;
  if (sided) stamps_.assign(std::size_t(threads) * pd.n, 0);

  // Pass 1: count; pass 2: fill (same candidates in the same order), then weigh each row.
  std::uint32_t* count = out.row_start.data() + 1;
#pragma omp parallel for schedule(dynamic, 128)
  for (std::size_t i = 0; i < mps.n; ++i) {
    std::int32_t* stamp = sided ? stamps_.data() + std::size_t(omp_get_thread_num()) * pd.n : nullptr;
    count[i] = std::uint32_t(row_candidates(i, mps, pd, owner ? owner[i] : -1, opt, stamp, nullptr, nullptr));
  }
  for (std::size_t i = 0; i < mps.n; ++i) out.row_start[i + 1] += out.row_start[i];
  out.col.resize(out.row_start[mps.n]);
  out.weight.resize(out.row_start[mps.n]);
  std::size_t fallbacks = 0, dropped = 0;
#pragma omp parallel for schedule(dynamic, 128) reduction(+ : fallbacks, dropped)
  for (std::size_t i = 0; i < mps.n; ++i) {
    std::int32_t* stamp = sided ? stamps_.data() + std::size_t(omp_get_thread_num()) * pd.n : nullptr;
    const std::uint32_t b = out.row_start[i], e = out.row_start[i + 1];
    RowKind kind = RowKind::regular;
    row_candidates(i, mps, pd, owner ? owner[i] : -1, opt, stamp, out.col.data() + b, &kind);
    fallbacks += kind != RowKind::regular;
    dropped += kind == RowKind::dropped;
    if (b == e) continue;  // no owner, nothing near, or dropped: the row stays empty
    double* w = out.weight.data() + b;
    if (e - b == 1) {  // the owner alone, or a single particle within reach
      w[0] = 1;
      continue;
    }
    const Vec3 p{mps.x[i], mps.y[i], mps.z[i]};
    const std::uint32_t* c = out.col.data() + b;
    double sum = 0;
    for (std::uint32_t k = 0; k < e - b; ++k) {
      w[k] = kernel_weight(norm(Vec3{pd.x0[c[k]], pd.y0[c[k]], pd.z0[c[k]]} - p), opt.radius);
      sum += w[k];
    }
    for (std::uint32_t k = 0; k < e - b; ++k) w[k] /= sum;
    if (opt.interpolation != Interpolation::linear || e - b < 2) continue;
    // First-order correction: w_k *= 1 + d . M^+ (X_k - Xbar).
    Eigen::Vector3d xbar = Eigen::Vector3d::Zero();
    for (std::uint32_t k = 0; k < e - b; ++k) xbar += w[k] * Eigen::Vector3d(pd.x0[c[k]], pd.y0[c[k]], pd.z0[c[k]]);
    Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
    for (std::uint32_t k = 0; k < e - b; ++k) {
      const Eigen::Vector3d r = Eigen::Vector3d(pd.x0[c[k]], pd.y0[c[k]], pd.z0[c[k]]) - xbar;
      m += w[k] * r * r.transpose();
    }
    // Coordinates relative to the MPS particle keep the sums well scaled.
    const Eigen::Vector3d dvec = Eigen::Vector3d(p.x, p.y, p.z) - xbar;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(m, Eigen::EigenvaluesOnly);  // eigenvalues are accurate; its vectors are not
    const Eigen::Vector3d lam = eig.eigenvalues();   // ascending
    Eigen::Vector3d a;
    if (lam[0] > 1e-3 * lam[2]) {
      a = m.llt().solve(dvec);
    } else {  // the support is (nearly) flat or a line: pseudo-inverse, Shepard across it
      eig.compute(m);
      const Eigen::Vector3d l = eig.eigenvalues();
      Eigen::Vector3d inv;
      for (int d = 0; d < 3; ++d) inv[d] = l[d] > 1e-3 * l[2] && l[d] > 0 ? 1 / l[d] : 0;
      a = eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose() * dvec;
    }
    double total = 0;
    for (std::uint32_t k = 0; k < e - b; ++k) {
      w[k] *= 1 + a.dot(Eigen::Vector3d(pd.x0[c[k]], pd.y0[c[k]], pd.z0[c[k]]) - xbar);
      total += w[k];
    }
    // The correction sums to zero in exact arithmetic; remove its round-off so that
    // each row is a partition of unity to the last bit the sum allows.
    for (std::uint32_t k = 0; k < e - b; ++k) w[k] /= total;
  }
  out.fallback_rows = fallbacks;
  out.dropped_rows = dropped;
  out.build_transpose();
}

void MapBuilder::point_to_point(const PointCloud& mps, const PointCloud& pd, double tolerance, InterfaceMap& out) {
  out.n_rows = mps.n;
  out.n_cols = pd.n;
  out.fallback_rows = 0;
  out.row_start.resize(mps.n + 1);
  out.col.assign(mps.n, 0);
  out.weight.assign(mps.n, 1.0);
  for (std::size_t i = 0; i <= mps.n; ++i) out.row_start[i] = std::uint32_t(i);
  if (mps.n && pd.n == 0) throw InputError("point-to-point coupling: the structure has no PD particles");
  if (mps.n == 0) {
    out.build_transpose();
    return;
  }
  grid_.build(pd.x, pd.y, pd.z, pd.n, std::max(tolerance, mean_spacing(pd)), bounds_of(pd));
  std::size_t missing = 0, first_missing = mps.n;
#pragma omp parallel for schedule(static) reduction(+ : missing) reduction(min : first_missing)
  for (std::size_t i = 0; i < mps.n; ++i) {
    const Vec3 p{mps.x[i], mps.y[i], mps.z[i]};
    std::int64_t twin = -1;
    grid_.for_each_candidate(p, tolerance, [&](std::uint32_t a) {
      if (twin < 0 && norm2(Vec3{pd.x[a], pd.y[a], pd.z[a]} - p) <= tolerance * tolerance) twin = a;
    });
    if (twin < 0) {
      ++missing;
      first_missing = std::min(first_missing, i);
    } else {
      out.col[i] = std::uint32_t(twin);
    }
  }
  if (missing) {
    const Vec3 p{mps.x[first_missing], mps.y[first_missing], mps.z[first_missing]};
    throw InputError("point-to-point coupling: " + std::to_string(missing) +
                     " MPS structural particles have no PD particle at their place (the first at (" +
                     std::to_string(p.x) + ", " + std::to_string(p.y) + ", " + std::to_string(p.z) +
                     ")); PtoP needs the fluid spacing equal to the structure's and one lattice origin - use "
                     "coupling.method: kfbi otherwise");
  }
  out.build_transpose();
}

}  // namespace mpspd::coupling
