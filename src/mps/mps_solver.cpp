#include "mps/mps_solver.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>

#include "core/cell_sort.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "mps/operators.hpp"
#include "mps/simd8.hpp"

namespace mpspd::mps {

namespace {
// Sorts a row found in the cell order of a grid of a set that was in that cell order at its
// last sort: nearly sorted, so an insertion sort is linear in the row length plus the moves;
// past a budget of moves (a row far from sorted) std::sort finishes it.
void sort_nearly_sorted(std::uint32_t* b, std::uint32_t* e) {
  std::size_t budget = 8 * std::size_t(e - b);
  for (std::uint32_t* p = b + 1; p < e; ++p) {
    const std::uint32_t v = *p;
    std::uint32_t* q = p;
    for (; q > b && q[-1] > v; --q) {
      *q = q[-1];
      if (--budget == 0) {
        *(q - 1) = v;  // keep the row a permutation of its entries
        std::sort(b, e);
        return;
      }
    }
    *q = v;
  }
}
// The collision rule for fluid point i over row i of `list` (a Jacobi sweep: reads only the
// cloud): each approaching pair closer than sqrt(rc2) (fluid-fluid) or sqrt(rcw2) (fluid-wall)
// loses (1 + e) times the approaching part of its relative velocity, half to each of two fluid
// particles, all of it to the fluid against a wall. Adds the change of i's velocity to du, dv,
// dw; returns the number of such pairs.
std::uint32_t collision_change(const Cloud& c, const NeighborList& list, std::size_t i, std::size_t nf, double rc2,
                               double rcw2, double e, double& du, double& dv, double& dw) {
  std::uint32_t hits = 0;
  for (std::uint32_t q = list.start[i]; q < list.start[i + 1]; ++q) {
    const std::uint32_t j = list.index[q];
    const double dx = c.x[j] - c.x[i], dy = c.y[j] - c.y[i], dz = c.z[j] - c.z[i];
    const double r2 = dx * dx + dy * dy + dz * dz;
    if (r2 >= (j < nf ? rc2 : rcw2) || r2 == 0.0) continue;
    const double r = std::sqrt(r2);
    const double nx = dx / r, ny = dy / r, nz = dz / r;
    const double vn = (c.u[i] - c.u[j]) * nx + (c.v[i] - c.v[j]) * ny + (c.w[i] - c.w[j]) * nz;
    if (vn <= 0) continue;  // separating
    const double m = (j < nf ? 0.5 : 1.0) * (1 + e) * vn;
    du -= m * nx, dv -= m * ny, dw -= m * nz;
    ++hits;
  }
  return hits;
}
}  // namespace

MpsSolver::MpsSolver(const MpsParams& p) : prm_(p) {
  if (!(p.dp > 0)) throw InputError("MPS: particle spacing must be positive");
  kp_ = lattice_constants(p.dp, p.re_pnd * p.dp);
  kl_ = lattice_constants(p.dp, p.re_lap * p.dp);
  f_vel_ = fluid_.add_real("velocity", 3);
  f_p_ = fluid_.add_real("pressure", 1);
  f_pnd_ = fluid_.add_real("pnd", 1, kFieldOutput);
  f_surf_ = fluid_.add_int("surface", kFieldOutput);
  w_vel_ = walls_.add_real("velocity", 3);
  w_p_ = walls_.add_real("pressure", 1);
  w_type_ = walls_.add_int("type");
  w_layer_ = walls_.add_int("layer");
  w_ppe_ = walls_.add_real("ppe_pressure", 1, kFieldCheckpoint);
  w_pnd_ = walls_.add_real("pnd", 1, kFieldOutput);
  solver_ = make_pressure_solver(p.solver, p.preconditioner);
}

void MpsSolver::add_fluid(const std::vector<Vec3>& pts) {
  for (const Vec3& q : pts) fluid_.append(q);
}

void MpsSolver::add_walls(const std::vector<Vec3>& pts, const std::vector<int>& layer, bool in_cell_order) {
  if (in_cell_order && walls_.size() == 0) cell_ordered_walls_ = pts.size();
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const std::size_t i = walls_.append(pts[k]);
    walls_.integer(w_layer_)[i] = layer[k];
    walls_.integer(w_type_)[i] = layer[k] <= 1 ? kWall : kDummy;
  }
}

void MpsSolver::initialize() {
  lists_valid_ = wall_lists_valid_ = ww_built_ = ww_partial_ = false;
  narrow_reusable_ = false;
  // Search box: the domain and everything in it; points outside fall in border cells.
  box_ = prm_.domain;
  for (const ParticleSet* s : {&fluid_, &walls_})
    if (s->size()) {
      const Aabb b = s->bounds();
      box_.lo = cwise_min(box_.lo, b.lo), box_.hi = cwise_max(box_.hi, b.hi);
    }
  // Each dummy's nearest wall particle (ties: lower index), for wall_pressure: ppe.
  const std::size_t nw = walls_.size();
  src_.assign(nw, -1);
  if (nw) {
    CellGrid g;
    const std::int32_t* layer = walls_.integer(w_layer_);
    const double r = 4.0 * prm_.dp * std::max(1, *std::max_element(layer, layer + nw));
    g.build(walls_.x(), walls_.y(), walls_.z(), nw, r, walls_.bounds());
    const std::int32_t* type = walls_.integer(w_type_);
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < std::int64_t(nw); ++i) {
      if (type[i] != kDummy) continue;
      const Vec3 p = walls_.position(i);
      double best = std::numeric_limits<double>::infinity();
      g.for_each_candidate(p, r, [&](std::uint32_t j) {
        if (type[j] != kWall) return;
        const double d = norm2(walls_.position(j) - p);
        if (d < best || (d == best && std::int32_t(j) < src_[i])) best = d, src_[i] = std::int32_t(j);
      });
    }
  }
}

void MpsSolver::gather() {
  const std::size_t nf = fluid_.size(), nw = walls_.size(), n = nf + nw;
  c_.resize(n);
  c_.n_fluid = nf;
  const double *fu = fluid_.real(f_vel_, 0), *fv = fluid_.real(f_vel_, 1), *fw = fluid_.real(f_vel_, 2);
  const double *wu = walls_.real(w_vel_, 0), *wv = walls_.real(w_vel_, 1), *ww = walls_.real(w_vel_, 2);
  const std::int32_t* type = walls_.integer(w_type_);
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < std::int64_t(nf); ++i) {
    c_.x[i] = fluid_.x()[i], c_.y[i] = fluid_.y()[i], c_.z[i] = fluid_.z()[i];
    c_.u[i] = fu[i], c_.v[i] = fv[i], c_.w[i] = fw[i];
    c_.kind[i] = kFluid;
  }
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < std::int64_t(nw); ++i) {
    const std::size_t k = nf + i;
    c_.x[k] = walls_.x()[i], c_.y[k] = walls_.y()[i], c_.z[k] = walls_.z()[i];
    c_.u[k] = wu[i], c_.v[k] = wv[i], c_.w[k] = ww[i];
    c_.kind[k] = std::uint8_t(type[i]);
  }
}

// Verlet lists: built with radius r_lap + skin at the reference positions and kept while no
// particle has moved more than skin/2 since (so every pair within r_lap is still listed).
// Rows: all fluid particles, then the wall particles with a fluid particle in their list
// (candidates; each step decides which are wet). Each row is sorted by index, so the
// sums over a row, and with them the results, do not depend on when the list was built:
// a restarted run rebuilds its lists at other steps and still matches bit for bit.
// A row is searched in two parts, fluid (a grid of the fluid alone, in whose order the fluid
// is after a sort: contiguous candidates) and walls (fluid < wall indices: the concatenation
// of the two sorted parts is the sorted row). Wall-wall parts come from update_wall_rows; the
// fluid parts of the wall rows are the fluid-wall parts transposed (transpose_fluid_walls).
void MpsSolver::ensure_lists(PhaseTimers& timers) {
  const std::size_t nf = c_.n_fluid, n = c_.size(), nw = n - nf;
  const double skin = prm_.skin * prm_.dp;
  if (lists_valid_ && list_n_ == n && list_nf_ == nf) {
    double d2 = 0;
#pragma omp parallel for schedule(static) reduction(max : d2)
    for (std::int64_t i = 0; i < std::int64_t(n); ++i) {
      const double dx = c_.x[i] - xref_[i], dy = c_.y[i] - yref_[i], dz = c_.z[i] - zref_[i];
      d2 = std::max(d2, dx * dx + dy * dy + dz * dz);
    }
    if (4.0 * d2 <= skin * skin) return;
  }
  auto timer = timers.scope("mps.neighbours");
  const double radius = kl_.re + skin;
  const bool walls_moved = update_wall_grid();
  const PointCloud fl{c_.x.data(), c_.y.data(), c_.z.data(), nf};
  const PointCloud wl{c_.x.data() + nf, c_.y.data() + nf, c_.z.data() + nf, nw};
  grid_.build(fl.x, fl.y, fl.z, nf, 0.5 * kl_.re, box_);
  find_neighbors(grid_, fl, fl, 0, nf, radius, true, ff_);
  find_neighbors(wall_grid_, wl, fl, 0, nf, radius, false, fw_);
  active_.assign(nw, 0);
#pragma omp parallel for schedule(static)
  for (std::int64_t e = 0; e < std::int64_t(fw_.index.size()); ++e) {
    const std::uint32_t w = fw_.index[e];
    if (c_.kind[nf + w] == kWall) std::atomic_ref<std::uint8_t>(active_[w]).store(1, std::memory_order_relaxed);
  }
  update_wall_rows(radius, walls_moved);
  rows_.resize(nf);
  for (std::size_t i = 0; i < nf; ++i) rows_[i] = std::uint32_t(i);
  for (std::size_t w = 0; w < nw; ++w)
    if (active_[w]) rows_.push_back(std::uint32_t(nf + w));
  const std::size_t nr = rows_.size();
  transpose_fluid_walls(nf, nw);
  // Concatenate: fluid row = fluid part, wall part (+ nf); wall row = fluid part, cached wall part.
  wide_.start.resize(nr + 1);
  wide_.start[0] = 0;
  for (std::size_t k = 0; k < nr; ++k)
    wide_.start[k + 1] = wide_.start[k] + (k < nf ? ff_.count(k) + fw_.count(k)
                                                  : wf_.count(k - nf) + ww_.count(ww_row_[rows_[k] - nf]));
  wide_.index.resize(wide_.start[nr]);
  const std::uint32_t ordered = std::uint32_t(std::min(cell_ordered_walls_, nw));
#pragma omp parallel for schedule(dynamic, 256)
  for (std::int64_t k = 0; k < std::int64_t(nr); ++k) {
    std::uint32_t* dst = wide_.index.data() + wide_.start[k];
    const NeighborList& a = std::size_t(k) < nf ? ff_ : wf_;
    const std::size_t ka = std::size_t(k) < nf ? std::size_t(k) : std::size_t(k) - nf;
    std::uint32_t* mid = std::copy(a.index.begin() + a.start[ka], a.index.begin() + a.start[ka + 1], dst);
    if (std::size_t(k) < nf) {
      sort_nearly_sorted(dst, mid);  // sorted unless particles changed cells since the sort
      // The walls put in cell order (the case's rigid walls, indices below cell_ordered_walls_)
      // come out of the search nearly sorted; the ones appended later (a coupled structure's)
      // come in the grid's cell order, far from their index order: an insertion sort of the
      // mixed part often spent its budget of moves before it gave up for std::sort (the coupled
      // default case, docs/performance.md). They are set apart, sorted alone, and follow the
      // others (their indices are larger).
      static thread_local std::vector<std::uint32_t> later;
      later.clear();
      std::uint32_t* end = mid;
      for (std::uint32_t e = fw_.start[k]; e < fw_.start[k + 1]; ++e) {
        const std::uint32_t w = fw_.index[e];
        if (w < ordered) *end++ = std::uint32_t(nf) + w;
        else later.push_back(std::uint32_t(nf) + w);
      }
      sort_nearly_sorted(mid, end);  // sorted where the walls are in the wall grid's order
      sort_nearly_sorted(later.data(), later.data() + later.size());
      end = std::copy(later.begin(), later.end(), end);
    } else {
      const std::size_t r = ww_row_[rows_[k] - nf];
      for (std::uint32_t e = ww_.start[r]; e < ww_.start[r + 1]; ++e) *mid++ = std::uint32_t(nf) + ww_.index[e];
    }
  }
  xref_ = c_.x, yref_ = c_.y, zref_ = c_.z;
  build_short_view();
  lists_valid_ = true;
  list_n_ = n, list_nf_ = nf;
  ++tot_.list_builds;
}

// The fluid parts of the wall rows (wf_, row a for the wall rows_[nf + a]): fw_ transposed
// instead of searched. A pair is within the radius seen from either end (the squared distance
// does not depend on the signs of the differences), so these are the fluid neighbours a search
// from the wall particle finds, and filling them in ascending fluid order gives sorted rows
// without a sort. Fixed chunks of fluid rows, each with its own counts per wall row: chunk c's
// entries of a row follow those of chunks before it, the same rows for any thread count.
void MpsSolver::transpose_fluid_walls(std::size_t nf, std::size_t nw) {
  const std::size_t na = rows_.size() - nf;
  constexpr std::size_t kChunks = 8;
  wall_row_.assign(nw, std::uint32_t(-1));
  for (std::size_t a = 0; a < na; ++a) wall_row_[rows_[nf + a] - nf] = std::uint32_t(a);
  tcount_.assign(kChunks * na, 0);
  const std::uint32_t* wr = wall_row_.data();
  std::uint32_t* cnt = tcount_.data();
  // Both passes visit the fluid rows' wall entries chunk by chunk in the same order: the first
  // counts each wall row's entries per chunk, the second fills them, so the rows come out sorted.
  auto each_fluid_wall_entry = [&](auto&& visit) {
#pragma omp parallel for schedule(static)
    for (std::size_t ch = 0; ch < kChunks; ++ch) {
      std::uint32_t* cc = cnt + ch * na;
      for (std::size_t i = nf * ch / kChunks; i < nf * (ch + 1) / kChunks; ++i)
        for (std::uint32_t e = fw_.start[i]; e < fw_.start[i + 1]; ++e) {
          const std::uint32_t a = wr[fw_.index[e]];
          if (a != std::uint32_t(-1)) visit(cc[a], std::uint32_t(i));
        }
    }
  };
  each_fluid_wall_entry([](std::uint32_t& count, std::uint32_t) { ++count; });
  wf_.start.resize(na + 1);
  std::uint32_t pos = 0;
  for (std::size_t a = 0; a < na; ++a) {
    wf_.start[a] = pos;
    for (std::size_t ch = 0; ch < kChunks; ++ch) {
      const std::uint32_t c = cnt[ch * na + a];
      cnt[ch * na + a] = pos, pos += c;
    }
  }
  wf_.start[na] = pos;
  wf_.index.resize(pos);
  std::uint32_t* out = wf_.index.data();
  each_fluid_wall_entry([out](std::uint32_t& slot, std::uint32_t i) { out[slot++] = i; });
}

// After the fluid was reordered (new particle k = old perm[k]): the lists renumbered instead
// of searched again. They keep the pairs found at their reference positions, which the Verlet
// check still covers; each row is sorted again (nearly sorted: the old and the new order are
// both cell orders), so the lists are the ones a search at the same positions would give.
void MpsSolver::permute_lists(const std::vector<std::uint32_t>& perm) {
  const std::size_t nf = fluid_.size();
  if (!lists_valid_ || list_nf_ != nf || perm.size() != nf) {
    lists_valid_ = false;
    return;
  }
  const std::size_t nr = rows_.size();
  inv_perm_.resize(nf);
  for (std::size_t k = 0; k < nf; ++k) inv_perm_[perm[k]] = std::uint32_t(k);
  NeighborList& out = ff_;  // a build temporary, free between builds
  out.start.resize(nr + 1);
  out.start[0] = 0;
  for (std::size_t k = 0; k < nr; ++k) out.start[k + 1] = out.start[k] + wide_.count(k < nf ? perm[k] : k);
  out.index.resize(wide_.index.size());
#pragma omp parallel for schedule(dynamic, 256)
  for (std::int64_t k = 0; k < std::int64_t(nr); ++k) {
    const std::size_t src = std::size_t(k) < nf ? perm[k] : std::size_t(k);
    std::uint32_t* dst = out.index.data() + out.start[k];
    std::uint32_t* mid = dst;
    for (std::uint32_t e = wide_.start[src]; e < wide_.start[src + 1]; ++e) {
      const std::uint32_t j = wide_.index[e];
      if (j < nf) *mid++ = inv_perm_[j], ++dst;
      else *dst++ = j;  // walls follow the fluid part, unchanged
    }
    sort_nearly_sorted(out.index.data() + out.start[k], mid);
  }
  std::swap(out, wide_);
  for (std::vector<double>* ref : {&xref_, &yref_, &zref_}) {
    perm_tmp_.resize(nf);
    for (std::size_t k = 0; k < nf; ++k) perm_tmp_[k] = (*ref)[perm[k]];
    std::copy(perm_tmp_.begin(), perm_tmp_.end(), ref->begin());
  }
  // The fluid grid of the last build, renumbered too (scatter_pressure searches it).
  grid_.build(xref_.data(), yref_.data(), zref_.data(), nf, 0.5 * kl_.re, box_);
  build_short_view();
}

// The rows of the wide lists as the short-range pass needs them: without the dummy particles
// farther than r_pnd + skin from the row's particle at the reference positions. Dummies take no
// part in the PPE, so the pass uses them only within r_pnd (PND, asymmetry, divergence); the
// Verlet check that keeps the wide lists (no particle moved more than skin/2 since they were
// built) keeps every such pair in this view too. A subsequence of a sorted row is sorted: the
// short lists and PPE rows come out in the same order as from the whole row. The viscosity
// still sums over the whole wide rows (dummies carry the wall velocity within r_lap).
// Dummies are most of the wall neighbours of a fluid row (the outer layers), so this drops
// about a third of the entries the pass reads (docs/performance.md, "MPS fluid").
void MpsSolver::build_short_view() {
  const std::size_t nr = rows_.size(), nf = c_.n_fluid;  // = list_nf_ (permute_lists checks it)
  const double rs = kp_.re + prm_.skin * prm_.dp, rs2 = rs * rs;
  const double *X = xref_.data(), *Y = yref_.data(), *Z = zref_.data();
  const std::uint8_t* kind = c_.kind.data();
  sr_tmp_.resize(wide_.index.size());
  sr_.start.resize(nr + 1);
  sr_.start[0] = 0;
#pragma omp parallel for schedule(dynamic, 256)
  for (std::int64_t k = 0; k < std::int64_t(nr); ++k) {
    const std::uint32_t i = rows_[k], b = wide_.start[k], e = wide_.start[k + 1];
    const double xi = X[i], yi = Y[i], zi = Z[i];
    // The fluid part (sorted rows: indices below nf first) is kept whole; only walls are tested.
    const std::uint32_t* row = wide_.index.data();
    const std::uint32_t w0 = std::uint32_t(std::lower_bound(row + b, row + e, std::uint32_t(nf)) - row);
    std::copy(row + b, row + w0, sr_tmp_.begin() + b);
    std::uint32_t t = w0;
    if (std::size_t(k) >= nf) {  // a wall row: its wall part is its ww_ row, filtered already
      const std::size_t r = ww_row_[i - nf];
      for (std::uint32_t q = wws_.start[r]; q < wws_.start[r + 1]; ++q) sr_tmp_[t++] = std::uint32_t(nf) + wws_.index[q];
      sr_.start[k + 1] = t - b;
      continue;
    }
    for (std::uint32_t q = w0; q < e; ++q) {
      const std::uint32_t j = wide_.index[q];
      const double dx = X[j] - xi, dy = Y[j] - yi, dz = Z[j] - zi;
      sr_tmp_[t] = j;  // branch-free: kept entries advance the cursor
      t += std::uint32_t((kind[j] != kDummy) | (dx * dx + dy * dy + dz * dz < rs2));
    }
    sr_.start[k + 1] = t - b;
  }
  for (std::size_t k = 0; k < nr; ++k) sr_.start[k + 1] += sr_.start[k];
  sr_.index.resize(sr_.start[nr]);
  sr_split_.resize(nr);
#pragma omp parallel for schedule(static)
  for (std::int64_t k = 0; k < std::int64_t(nr); ++k) {
    std::copy(sr_tmp_.begin() + wide_.start[k], sr_tmp_.begin() + wide_.start[k] + (sr_.start[k + 1] - sr_.start[k]),
              sr_.index.begin() + sr_.start[k]);
    const auto b = sr_.index.begin() + sr_.start[k], e = sr_.index.begin() + sr_.start[k + 1];
    sr_split_[k] = std::uint32_t(std::upper_bound(b, e, rows_[k]) - sr_.index.begin());
  }
}

// Wall-wall parts of the lists of the wall particles (type kWall), sorted, as wall indices (the
// cloud index is nf + w; nf changes when fluid particles are removed).
// Walls are static in a pure MPS case: searched once. Walls that moved (a coupled structure)
// are searched again at every list build, so these parts are always built at the positions
// of the rest of the lists and the Verlet check above covers them.
bool MpsSolver::update_wall_grid() {
  const std::size_t nw = walls_.size();
  const double *x = walls_.x(), *y = walls_.y(), *z = walls_.z();
  if (wall_lists_valid_ && wxref_.size() == nw) {
    bool same = true;
#pragma omp parallel for schedule(static) reduction(&& : same)
    for (std::int64_t i = 0; i < std::int64_t(nw); ++i)
      same = same && x[i] == wxref_[i] && y[i] == wyref_[i] && z[i] == wzref_[i];
    if (same) return false;
  }
  wxref_.assign(x, x + nw), wyref_.assign(y, y + nw), wzref_.assign(z, z + nw);
  // The grid the rigid walls were put in cell order by (mps_module.cpp: the walls' own box,
  // cell r_lap/2): the grid then finds them in that order, so candidate runs are index ranges
  // (the contiguous search) and a fluid row's wall part comes out sorted. Any box holding the
  // walls and any cell find the same pairs; structural particles appended later (FSI) keep
  // their own order, and their rows are sorted after the search.
  wall_grid_.build(x, y, z, nw, 0.5 * kl_.re, nw ? walls_.bounds() : box_);
  wall_lists_valid_ = true;
  return true;
}

// The wall-wall rows, searched where they are needed: only the wall rows of the wide lists
// (kWall particles with fluid near, active_) read them. Static walls get the rows of every
// kWall particle once and keep them; once any wall moves (an FSI structure), every list
// build searches again, and then only the active rows (a few thousand of the tank's 35 000
// in the default case, where searching them all took half the run); the rows found are the
// same either way. When the walls come to rest, every row is searched once more and kept.
void MpsSolver::update_wall_rows(double radius, bool walls_moved) {
  if (!walls_moved && !ww_partial_) return;
  const bool all = !walls_moved || !ww_built_;
  const std::size_t nw = walls_.size();
  const double *x = walls_.x(), *y = walls_.y(), *z = walls_.z();
  const PointCloud wl{x, y, z, nw};
  const std::int32_t* type = walls_.integer(w_type_);
  auto wanted = [&](std::size_t w) { return type[w] == kWall && (all || active_[w]); };
  ww_row_.assign(nw, 0);
  qx_.clear(), qy_.clear(), qz_.clear();
  for (std::size_t w = 0; w < nw; ++w)
    if (wanted(w)) {
      ww_row_[w] = std::uint32_t(qx_.size());
      qx_.push_back(x[w]), qy_.push_back(y[w]), qz_.push_back(z[w]);
    }
  // A query at a wall's own position finds the wall itself at distance 0: dropped below.
  find_neighbors(wall_grid_, wl, {qx_.data(), qy_.data(), qz_.data(), qx_.size()}, 0, qx_.size(), radius, false, ww_);
  std::size_t out = 0;
  for (std::size_t w = 0, r = 0; w < nw; ++w) {
    if (!wanted(w)) continue;
    const std::uint32_t b = ww_.start[r], e = ww_.start[r + 1];
    ww_.start[r] = std::uint32_t(out);
    std::sort(ww_.index.begin() + b, ww_.index.begin() + e);
    for (std::uint32_t k = b; k < e; ++k)
      if (ww_.index[k] != w) ww_.index[out++] = ww_.index[k];
    ++r;
  }
  ww_.start[qx_.size()] = std::uint32_t(out);
  ww_.index.resize(out);
  // The short-range view of these rows (build_short_view): dummies only within r_pnd + skin.
  // Kept with ww_, so static walls filter their wall-wall parts once, not at every list build.
  const std::size_t nq = qx_.size();
  const double rs = kp_.re + prm_.skin * prm_.dp, rs2 = rs * rs;
  wws_.start.assign(nq + 1, 0);
  wws_.index.resize(ww_.index.size());
  for (std::size_t w = 0, r = 0; w < nw; ++w) {
    if (!wanted(w)) continue;
    std::uint32_t t = wws_.start[r];
    for (std::uint32_t q = ww_.start[r]; q < ww_.start[r + 1]; ++q) {
      const std::uint32_t j = ww_.index[q];
      const double dx = x[j] - x[w], dy = y[j] - y[w], dz = z[j] - z[w];
      wws_.index[t] = j;
      t += std::uint32_t((type[j] != kDummy) | (dx * dx + dy * dy + dz * dz < rs2));
    }
    wws_.start[++r] = t;
  }
  wws_.index.resize(wws_.start[nq]);
  ww_partial_ = !all;
  ww_built_ = true;
}

// One pass over the short view of the wide lists (sr_: no dummies beyond r_pnd + skin) at r*
// (each pair's distance computed once) that gives
// - the short lists (2.01 r0) of every row, in the wide lists' order;
// - PND, asymmetry |F| and div u* over the short support (the expressions of operators.cpp,
//   summed in SIMD lanes; they agree with them to rounding);
// - for wall rows, whether a fluid particle lies within the Laplacian support (wet_);
// - the PPE row of every row k: the diagonal (all fluid and wall neighbours within 4.1 r0,
//   plus the compressibility shift) and the off-diagonal candidates, stored in place in the
//   matrix arrays at the row's offset in sr_ with the neighbour's cloud index; finish_ppe()
//   maps them to unknowns once the free surface is known (no second distance pass), and
//   the slot of the row's upper part (candidates above the row's point) in the upper form.
// Per row: a branch-free scalar pass keeps the PPE pairs within 4.1 r0 (no dummies, wall-wall
// pairs only if coupled) and, apart, all pairs within 2.01 r0; the PPE weights of the kept pairs
// are computed in SIMD over contiguous arrays (no gathers) and written in place; the short support
// is gathered into row scratch and summed in SIMD the same way. A branch on the
// distance is unpredictable (a third of the wide-list entries lie beyond 4.1 r0), and a fully
// branch-free `omp simd` loop with gathers was slower (docs/performance.md, "MPS fluid").
void MpsSolver::short_range_pass(double dt) {
  const std::size_t nf = c_.n_fluid, nr = rows_.size();
  const double rp = kp_.re, rp2 = rp * rp, rl = kl_.re, rl2 = rl * rl;
  const double fscale = kDim / kp_.n0;
  const double coef = 2.0 * kDim / (kl_.n0 * kl_.lambda);
  const double shift = prm_.density * prm_.compressibility / (dt * dt);
  const bool wall_wall = prm_.wall_wall_coupling, div_all = prm_.wall_divergence_all;
  [[maybe_unused]] const bool simd8 = !prm_.portable_loops;
  const std::size_t cap = sr_.index.size();
  narrow_tmp_.resize(cap);
  a_.col.resize(cap);
  a_.val.resize(cap);
  ppe_end_.resize(nr), ppe_upper_.resize(nr), upper_off_.resize(nr + 1), ppe_diag_.resize(nr), wet_.resize(nr);
  pnd_.resize(nr), fmag_.resize(nr), div_.resize(nr), dirichlet_.resize(nr);
  narrow_.start.resize(nr + 1);
  narrow_.start[0] = 0;
  const double *X = c_.x.data(), *Y = c_.y.data(), *Z = c_.z.data();
#ifdef MPSPD_SIMD8
  // The records at r*, u* (simd8.hpp): the walls' are the predictor's of this step where it
  // packed them (nothing moves a wall within a step), the fluid's are packed again.
  pack_points(c_, c_.u.data(), c_.v.data(), c_.w.data(), packed_, walls_packed_ ? nf : kAllRows);
  const PackedPoint* P = packed_.data();
#else
  const double *U = c_.u.data(), *V = c_.v.data(), *W = c_.w.data();
#endif
  walls_packed_ = false;
  const std::uint8_t* kind = c_.kind.data();
  const std::uint32_t* idx = sr_.index.data();
  std::uint32_t* ncol = narrow_tmp_.data();
  std::uint32_t* acol = a_.col.data();
  float* aval = a_.val.data();
  constexpr std::size_t kAhead = 2;
#pragma omp parallel
  {
    // Row scratch, grown to the longest row and then reused.
    static thread_local std::vector<double> dbuf, sbuf;
#pragma omp for schedule(dynamic, 64)
    for (std::int64_t k = 0; k < std::int64_t(nr); ++k) {
      const std::uint32_t i = rows_[k], b = sr_.start[k], e = sr_.start[k + 1], m = e - b;
      if (dbuf.size() < std::size_t(m)) dbuf.resize(std::size_t(m)), sbuf.resize(5 * std::size_t(m));
      // The row writes its candidates and short list at its offset in sr_, a run apart from the
      // last row's (the unused capacity lies between): lines a few rows ahead are fetched for
      // writing, as the hardware prefetcher does not start a new run early (see finish_ppe).
      if (std::size_t(k) + kAhead < nr) {
        const std::uint32_t ba = sr_.start[k + kAhead], ea = sr_.start[k + kAhead + 1];
        for (std::uint32_t o = ba; o < ea; o += 16)
          __builtin_prefetch(acol + o, 1), __builtin_prefetch(aval + o, 1);
        __builtin_prefetch(ncol + ba, 1), __builtin_prefetch(ncol + ba + 16, 1);
      }
      double* R2 = dbuf.data();
      std::uint32_t* J = acol + b;  // the PPE candidates, in place (compacted below if needed)
      float* A = aval + b;
      std::uint32_t* N = ncol + b;  // the short list, in place
      const double xi = X[i], yi = Y[i], zi = Z[i];
#ifndef MPSPD_SIMD8
      const double ui = U[i], vi = V[i], wi = W[i];
#endif
      // Dummies take no part in the PPE; wall-wall pairs may be left out (docs/mps.md, "Walls"):
      // bit k of `accept` says whether a neighbour of kind k is a PPE pair of this row (a shift
      // instead of three compares: the loop below is bound by its instruction count).
      // Only the PPE pairs are kept: the diagonal sum below then runs over the same pairs in
      // the same order whatever the view holds beyond r_pnd (skin-independent bits).
      const std::uint32_t accept = (1u << kFluid) | ((wall_wall || kind[i] == kFluid) ? 1u << kWall : 0u);
      std::uint32_t t = 0, tn = 0;
      // Local copies: the shared ones are read through a pointer, and the stores to R2 (double)
      // could alias them, so they were loaded again at every entry.
      const double l2 = rl2, p2 = rp2;
      auto filter = [&](std::uint32_t q) {
        const std::uint32_t j = idx[q];
        const double r2 = squared_length(X[j] - xi, Y[j] - yi, Z[j] - zi);
        J[t] = j, R2[t] = r2;
        N[tn] = j;
        t += std::uint32_t(r2 < l2) & (accept >> kind[j]), tn += std::uint32_t(r2 < p2);
      };
#ifdef MPSPD_SIMD8
      // Eight entries at once: the same pairs kept in the same order with the same bits (the
      // packed kind in the records' fourth lane: accepted where below 2, or 1 for a wall row
      // without wall-wall pairs). The compressed stores write 8 lanes at the fill points,
      // within the row's part of each array while q + 8 <= e.
      const __m512d xv = _mm512_set1_pd(xi), yv = _mm512_set1_pd(yi), zv = _mm512_set1_pd(zi);
      const __m512d l2v = _mm512_set1_pd(l2), p2v = _mm512_set1_pd(p2);
      const __m512d kind_below = _mm512_set1_pd((accept >> kWall) & 1u ? 2.0 : 1.0);
      auto filter8 = [&](std::uint32_t q) {
        const Lanes8 pj = load8(P, idx + q, 0);
        const __m512d r2 = squared_length(_mm512_sub_pd(pj.a, xv), _mm512_sub_pd(pj.b, yv), _mm512_sub_pd(pj.c, zv));
        const __mmask8 ml = _mm512_cmp_pd_mask(r2, l2v, _CMP_LT_OQ) & _mm512_cmp_pd_mask(pj.d, kind_below, _CMP_LT_OQ);
        const __mmask8 mp = _mm512_cmp_pd_mask(r2, p2v, _CMP_LT_OQ);
        const __m256i jj = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(idx + q));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(J + t), _mm256_maskz_compress_epi32(ml, jj));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(N + tn), _mm256_maskz_compress_epi32(mp, jj));
        append(R2 + t, ml, r2);
        t += std::uint32_t(std::popcount(unsigned(ml))), tn += std::uint32_t(std::popcount(unsigned(mp)));
      };
#endif
      auto run = [&](std::uint32_t q, std::uint32_t end) {
#ifdef MPSPD_SIMD8
        if (simd8)
          for (; q + 8 <= end; q += 8) filter8(q);
#endif
        for (; q < end; ++q) filter(q);
      };
      // Rows are sorted: the view's entries below the row's point come first (sr_split_), and
      // the PPE candidates kept from them are the row's lower part.
      const std::uint32_t split = sr_split_[k];
      run(b, split);
      const std::uint32_t nl = t;
      run(split, e);
      const bool wet = t > 0 && J[0] < nf;  // rows are sorted: fluid neighbours first
      // The short support: gathered into contiguous arrays, then summed in SIMD (a square root
      // and three divisions a pair; scalar, they bounded this part).
      double *SR = sbuf.data(), *SX = SR + tn, *SY = SX + tn, *SZ = SY + tn, *SU = SZ + tn;
      // A wall row's div u* over its fluid pairs only (ppe.wall_divergence: fluid): the velocity
      // of a wall particle relative to other walls is no compression of water (a structure
      // sliding over the tank floor gave its wall rows sources of 1e4-1e5 Pa, docs/mps.md,
      // "Walls"); within one rigid body those terms are zero anyway. Fluid rows: every pair.
      const std::uint32_t div_below = (std::size_t(k) < nf || div_all) ? ~0u : std::uint32_t(nf);
      std::uint32_t ts = 0;
#ifdef MPSPD_SIMD8
      const Double4 pi = load4(P[i].pos), vi = load4(P[i].vel);
#endif
      for (std::uint32_t q = 0; q < tn; ++q) {
        const std::uint32_t j = N[q];
#ifdef MPSPD_SIMD8  // the records are there: two loads from one line
        const Double4 d = load4(P[j].pos) - pi, dv = load4(P[j].vel) - vi;
        const double dx = d[0], dy = d[1], dz = d[2], du = dv[0], dvv = dv[1], dw = dv[2];
#else
        const double dx = X[j] - xi, dy = Y[j] - yi, dz = Z[j] - zi, du = U[j] - ui, dvv = V[j] - vi, dw = W[j] - wi;
#endif
        const double r2 = squared_length(dx, dy, dz);
        SR[ts] = r2, SX[ts] = dx, SY[ts] = dy, SZ[ts] = dz;
        const double su = du * dx + dvv * dy + dw * dz;
        SU[ts] = j < div_below ? su : 0.0;
        ts += std::uint32_t(r2 != 0.0);  // coincident points carry no direction
      }
      double sn = 0, fx = 0, fy = 0, fz = 0, sd = 0;
#pragma omp simd reduction(+ : sn, fx, fy, fz, sd)
      for (std::uint32_t q = 0; q < ts; ++q) {
        const double r = std::sqrt(SR[q]);
        const double w = rp / (0.85 * r + 0.15 * rp) - 1.0;
        sn += w;
        const double s = w / r;
        fx += SX[q] * s, fy += SY[q] * s, fz += SZ[q] * s;
        sd += SU[q] * w / (r * r);
      }
      double d = 0;
#pragma omp simd reduction(+ : d)
      for (std::uint32_t q = 0; q < t; ++q) {
        const double r = std::sqrt(R2[q]);
        const double aij = coef * (rl / (0.85 * r + 0.15 * rl) - 1.0);
        A[q] = float(-aij);
        d += aij;
      }
      const std::uint32_t ne = b + t;
      ppe_upper_[k] = b + nl;
      upper_off_[k + 1] = t - nl;
      pnd_[k] = sn;
      fmag_[k] = fscale * std::sqrt(fx * fx + fy * fy + fz * fz);
      div_[k] = fscale * sd;
      wet_[k] = wet;
      ppe_end_[k] = ne;
      ppe_diag_[k] = shift + d;
      narrow_.start[k + 1] = tn;
    }
  }
  upper_off_[0] = 0;
  for (std::size_t k = 0; k < nr; ++k) narrow_.start[k + 1] += narrow_.start[k], upper_off_[k + 1] += upper_off_[k];
  narrow_.index.resize(narrow_.start[nr]);
#pragma omp parallel for schedule(static)
  for (std::int64_t k = 0; k < std::int64_t(nr); ++k)
    std::copy(ncol + sr_.start[k], ncol + sr_.start[k] + (narrow_.start[k + 1] - narrow_.start[k]),
              narrow_.index.begin() + narrow_.start[k]);
  if (collisions_on() && prm_.collide_before_pressure) {
    const std::size_t n = c_.size();
    nref_x_.resize(n), nref_y_.resize(n), nref_z_.resize(n);
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < std::int64_t(n); ++i) nref_x_[i] = X[i], nref_y_[i] = Y[i], nref_z_[i] = Z[i];
    narrow_reusable_ = true;
  }
}

// The PPE matrix from the candidates of short_range_pass: row u is row k = row_of_unknown_[u]
// of the wide lists, neighbours without an unknown dropped, the cloud index replaced by the
// unknown. Only the upper triangle where the solver reads no more (written into its slot of
// the upper form: no compaction of the full rows and no copy in the CG), else the full rows,
// compacted in place (they keep the wide lists' capacity: rows with gaps).
void MpsSolver::finish_ppe() {
  const std::size_t n = row_of_unknown_.size(), nf = c_.n_fluid;
  const bool full = solver_->needs_full_rows();
  a_.n = n;
  a_.diag.resize(n);
  // 16-bit columns where every unknown's index fits (PpeMatrix::upper16).
  const bool narrow = n <= 65536;
  a_.upper16 = !full && narrow;
  if (full) a_.start.resize(n), a_.end.resize(n), a_.ubegin.clear(), a_.uend.clear();
  else {
    a_.start.clear(), a_.end.clear();
    a_.ubegin.resize(n), a_.uend.resize(n);
    (narrow ? a_.ucol.clear() : a_.ucol16.clear());
    if (narrow) a_.ucol16.resize(upper_off_[rows_.size()]);
    else a_.ucol.resize(upper_off_[rows_.size()]);
    a_.uval.resize(upper_off_[rows_.size()]);
  }
  std::uint32_t* acol = a_.col.data();
  float* aval = a_.val.data();
  std::uint32_t* ucol = a_.ucol.data();
  std::uint16_t* ucol16 = a_.ucol16.data();
  float* uval = a_.uval.data();
  const std::int32_t* uop = unknown_of_point_.data();
  const std::uint8_t* neu = neumann_.data();
  constexpr std::int64_t kAhead = 4;
  bool sorted = true;
#pragma omp parallel for schedule(dynamic, 256) reduction(&& : sorted)
  for (std::int64_t u = 0; u < std::int64_t(n); ++u) {
    const std::uint32_t k = row_of_unknown_[u];
    // The candidates of a row are a short run far from the last row's (the lower parts and the
    // wide lists' spare capacity lie between): each row starts new streams, whose first lines
    // the hardware prefetcher misses (perf: the loop waited on those loads). Fetched a few rows
    // ahead instead.
    if (u + kAhead < std::int64_t(n)) {
      const std::uint32_t ka = row_of_unknown_[u + kAhead];
      const std::uint32_t ea = full || rows_[ka] >= nf ? sr_.start[ka] : ppe_upper_[ka];
      for (std::uint32_t o = 0; o < ppe_end_[ka] - ea; o += 16)
        __builtin_prefetch(acol + ea + o), __builtin_prefetch(aval + ea + o);
    }
    std::int32_t last = -1;
    double d = ppe_diag_[k];
    if (full) {
      std::uint32_t out = sr_.start[k];
      for (std::uint32_t e = sr_.start[k]; e < ppe_end_[k]; ++e) {
        const std::int32_t col = uop[acol[e]];
        if (col >= 0) acol[out] = std::uint32_t(col), aval[out] = aval[e], ++out;
        else if (neu[acol[e]]) d += double(aval[e]);  // a dry wall: no flux, its a_ij (aval = -a_ij) off the diagonal
        sorted = sorted && (col < 0 || col > last);
        last = std::max(last, col);
      }
      a_.start[u] = sr_.start[k];
      a_.end[u] = out;
    } else {
      // The lower candidates only for their dry walls (the diagonal, in the same order as the
      // full rows'); Neumann points are walls, so a fluid row's lower candidates have none.
      if (rows_[k] >= nf)
        for (std::uint32_t e = sr_.start[k]; e < ppe_upper_[k]; ++e)
          if (neu[acol[e]]) d += double(aval[e]);
      std::uint32_t out = upper_off_[k];
      auto write = [&](auto* cols) {
        using Col = std::remove_pointer_t<decltype(cols)>;
        for (std::uint32_t e = ppe_upper_[k]; e < ppe_end_[k]; ++e) {
          const std::int32_t col = uop[acol[e]];
          if (col >= 0) cols[out] = Col(col), uval[out] = aval[e], ++out;
          else if (neu[acol[e]]) d += double(aval[e]);
          sorted = sorted && (col < 0 || col > last);
          last = std::max(last, col);
        }
        sorted = sorted && (out == upper_off_[k] || cols[upper_off_[k]] > u);
      };
      if (narrow) write(ucol16);
      else write(ucol);
      a_.ubegin[u] = upper_off_[k];
      a_.uend[u] = out;
    }
    a_.diag[u] = d;
  }
  // Rows in cloud order and unknowns too: sorted rows (the CG reads the last entry as the largest).
  if (!sorted) throw std::logic_error("MPS: PPE rows not sorted by column");
  if (prm_.preconditioner != "twolevel") {
    a_.group.clear(), a_.n_groups = 0;
    return;
  }
  ux_.resize(n), uy_.resize(n), uz_.resize(n);
  for (std::size_t u = 0; u < n; ++u) {
    const std::uint32_t i = rows_[row_of_unknown_[u]];
    ux_[u] = c_.x[i], uy_[u] = c_.y[i], uz_[u] = c_.z[i];
  }
  geometric_groups(ux_.data(), uy_.data(), uz_.data(), n, box_, prm_.coarse_cell * prm_.dp, kl_.re, coarse_cells_,
                   a_);
}

void MpsSolver::step(double dt, PhaseTimers& timers) {
  const double rho = prm_.density, nu = prm_.viscosity / rho;
  const Vec3 g = prm_.gravity;
  const double r_lap = kl_.re;
  if (tot_.steps % std::max(1, prm_.sort_interval) == 0 && fluid_.size()) {
    auto s = timers.scope("mps.sort");
    sort_grid_.build(fluid_.x(), fluid_.y(), fluid_.z(), fluid_.size(), 0.5 * r_lap, box_);
    fluid_.permute(sort_grid_.sorted());
    permute_lists(sort_grid_.sorted());
    narrow_reusable_ = false;
  }
  gather();
  const std::size_t nf = c_.n_fluid;
  ensure_lists(timers);  // valid at r^n (viscosity)
  // Predictor: u* = u + dt (nu lap u + g), r* = r + dt u*.
  us_.resize(nf), vs_.resize(nf), ws_.resize(nf), lx_.resize(nf), ly_.resize(nf), lz_.resize(nf);
  {
    auto s = timers.scope("mps.predictor");
    if (nu > 0) {
      pack_points(c_, c_.u.data(), c_.v.data(), c_.w.data(), packed_);
      walls_packed_ = true;
      vector_laplacian(rows_.data(), wide_, kl_, packed_.data(), lx_.data(), ly_.data(), lz_.data(), nf,
                       prm_.portable_loops);
    } else
      std::fill(lx_.begin(), lx_.end(), 0.0), std::fill(ly_.begin(), ly_.end(), 0.0),
          std::fill(lz_.begin(), lz_.end(), 0.0);
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < std::int64_t(nf); ++i) {
      us_[i] = c_.u[i] + dt * (nu * lx_[i] + g.x);
      vs_[i] = c_.v[i] + dt * (nu * ly_[i] + g.y);
      ws_[i] = c_.w[i] + dt * (nu * lz_[i] + g.z);
      c_.u[i] = us_[i], c_.v[i] = vs_[i], c_.w[i] = ws_[i];
      c_.x[i] += dt * us_[i], c_.y[i] += dt * vs_[i], c_.z[i] += dt * ws_[i];
    }
  }
  ensure_lists(timers);  // and at r*
  if (collisions_on() && prm_.collide_before_pressure) {
    auto timer = timers.scope("mps.collision");
    if (collide_predicted(dt)) ensure_lists(timers);  // r* moved: the Verlet check again
  }
  const std::size_t nr = rows_.size();
  {
    auto s = timers.scope("mps.pnd_surface");
    short_range_pass(dt);
#pragma omp parallel for schedule(static)
    for (std::int64_t k = 0; k < std::int64_t(nr); ++k) {
      bool surf = pnd_[k] < prm_.beta * kp_.n0;
      // The asymmetry test only where the support is not full (docs/mps.md, "Free surface").
      if (std::size_t(k) < nf)
        surf = surf || (pnd_[k] < prm_.asymmetry_below * kp_.n0 && fmag_[k] > prm_.alpha * kp_.f0);
      else surf = surf || !wet_[k];  // a dry wall particle: p = 0, no unknown
      dirichlet_[k] = surf;
    }
  }
  // PPE: A p = -b with b = (1 - gamma) rho/dt div u* - gamma rho/dt^2 (n* - n0)/n0.
  {
    auto s = timers.scope("mps.ppe_assemble");
    unknown_of_point_.assign(c_.size(), -1);
    // Dry wall particles (no fluid within 4.1 r0, so they only appear in the rows of other wall
    // particles) are Neumann neighbours, like dummies: the wall layer must not conduct the
    // water's pressure through wall-wall pairs into p = 0 particles inside or behind a solid.
    // Wet wall particles without an unknown (a free face, the water line) stay p = 0.
    neumann_.assign(c_.size(), 0);
    std::fill(neumann_.begin() + std::ptrdiff_t(nf), neumann_.end(), std::uint8_t(1));
    for (std::size_t k = nf; k < nr; ++k)
      if (wet_[k]) neumann_[rows_[k]] = 0;
    row_of_unknown_.clear();
    for (std::size_t k = 0; k < nr; ++k)
      if (!dirichlet_[k]) {
        unknown_of_point_[rows_[k]] = std::int32_t(row_of_unknown_.size());
        row_of_unknown_.push_back(std::uint32_t(k));
      }
    const std::size_t nu_ = row_of_unknown_.size();
    rhs_.resize(nu_), sol_.resize(nu_);
    const double* fp = fluid_.real(f_p_);
    const double* wpp = walls_.real(w_ppe_);
    const double n0 = kp_.n0;
#pragma omp parallel for schedule(static)
    for (std::int64_t u = 0; u < std::int64_t(nu_); ++u) {
      const std::uint32_t k = row_of_unknown_[u], i = rows_[k];
      const double b = (1 - prm_.gamma) * rho / dt * div_[k] - prm_.gamma * rho / (dt * dt) * (pnd_[k] - n0) / n0;
      rhs_[u] = -b;
      sol_[u] = i < nf ? fp[i] : wpp[i - nf];  // warm start from the last pressure
    }
    finish_ppe();
  }
  SolveStats st;
  {
    auto s = timers.scope("mps.ppe_solve");
    // The coarse factor at every coarse_interval-th step (and wherever the grid of aggregates
    // changed): a function of the step count, which a checkpoint keeps, with the factor itself,
    // so a restart repeats the same bits.
    solver_->allow_reuse(tot_.steps % prm_.coarse_interval != 0);
    st = solver_->solve(a_, rhs_, sol_, prm_.tolerance, prm_.max_iterations);
  }
  tot_.preconditioner_builds += st.preconditioner_built;
  tot_.ppe_iterations += st.iterations;
  tot_.last_iterations = st.iterations;
  tot_.last_residual = st.residual;
  tot_.last_unknowns = std::int64_t(row_of_unknown_.size());
  tot_.last_nonzeros = std::int64_t(a_.nonzeros());
  tot_.ppe_residual_max = std::max(tot_.ppe_residual_max, st.residual);
  if (!st.converged || !std::isfinite(st.residual)) {
    ++tot_.ppe_nonconverged;
    if (prm_.stop_on_nonconvergence || !std::isfinite(st.residual))
      throw RunError(fmt::format("MPS: pressure solve failed at step {}: {} iterations, residual {:.3e}",
                                 tot_.steps, st.iterations, st.residual));
    log_warn("MPS: pressure solve did not converge at step {}: {} iterations, relative residual {:.3e}",
             tot_.steps, st.iterations, st.residual);
  }
  // Corrector: u = u* - dt/rho grad p, r = r* + dt (u - u*).
  {
    auto timer = timers.scope("mps.corrector");
    scatter_pressure(sol_);
    gx_.resize(nf), gy_.resize(nf), gz_.resize(nf);
    gradient(c_, rows_.data(), narrow_, kp_, c_.p.data(), gx_.data(), gy_.data(), gz_.data(), nf,
             prm_.difference_gradient);
    double *x = fluid_.x(), *y = fluid_.y(), *z = fluid_.z();
    double *fu = fluid_.real(f_vel_, 0), *fv = fluid_.real(f_vel_, 1), *fw = fluid_.real(f_vel_, 2);
    double* fpnd = fluid_.real(f_pnd_);
    std::int32_t* fs = fluid_.integer(f_surf_);
    const double s = dt / rho;
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < std::int64_t(nf); ++i) {
      const double du = -s * gx_[i], dv = -s * gy_[i], dw = -s * gz_[i];
      fu[i] = us_[i] + du, fv[i] = vs_[i] + dv, fw[i] = ws_[i] + dw;
      x[i] = c_.x[i] + dt * du, y[i] = c_.y[i] + dt * dv, z[i] = c_.z[i] + dt * dw;
      fpnd[i] = pnd_[i];
      fs[i] = dirichlet_[i];
    }
    double* wpnd = walls_.real(w_pnd_);
    std::fill(wpnd, wpnd + walls_.size(), 0.0);
    // Wet rows only: which dry walls are rows depends on when the lists were built (the skin),
    // and the output must not (a restarted run writes the same frames).
    for (std::size_t k = nf; k < nr; ++k)
      if (wet_[k]) wpnd[rows_[k] - nf] = pnd_[k];
  }
  if (collisions_on()) {
    auto timer = timers.scope("mps.collision");
    collide(dt);
  }
  ++tot_.steps;
  remove_escaped();
}

// Pressure into the fields and into the cloud (as the gradient sees it). Fluid: the PPE
// solution. Wall and dummy particles within the gradient support of the fluid: the
// fluid pressure around them extrapolated with the hydrostatic term (Adami et al. 2012,
// wall acceleration neglected), p_w = sum_f W (p_f + rho g.(x_w - x_f)) / sum_f W, so
// that still water sees exactly the gradient rho g at walls, edges and corners; the
// PPE solution of the wall particles is kept in `ppe_pressure` (warm start).
void MpsSolver::scatter_pressure(const std::vector<double>& x) {
  const std::size_t nf = c_.n_fluid, nw = walls_.size(), n = nf + nw;
  double* fp = fluid_.real(f_p_);
  double* wp = walls_.real(w_p_);
  double* wpp = walls_.real(w_ppe_);
  const double rho = prm_.density;
  const Vec3 g = prm_.gravity;
  const bool clamp = prm_.clamp_negative_pressure;
  auto seen = [clamp](double p) { return clamp ? std::max(p, 0.0) : p; };
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < std::int64_t(n); ++i) {
    const std::int32_t u = unknown_of_point_[i];
    const double p = u >= 0 ? x[u] : 0.0;
    if (std::size_t(i) < nf) {
      fp[i] = p;
      c_.p[i] = seen(p);
    } else {
      wpp[i - nf] = c_.kind[i] == kWall ? p : 0.0;
      wp[i - nf] = 0.0;
      c_.p[i] = 0.0;
    }
  }
  if (!prm_.extrapolate_wall_pressure) {  // walls: PPE; dummies: nearest wall + hydrostatic
#pragma omp parallel for schedule(static)
    for (std::int64_t i = nf; i < std::int64_t(n); ++i) {
      double p = 0;
      if (c_.kind[i] == kWall) p = wpp[i - nf];
      else if (src_[i - nf] >= 0 && wpp[src_[i - nf]] > 0) {
        const std::size_t w = nf + src_[i - nf];
        p = wpp[w - nf] + rho * (g.x * (c_.x[i] - c_.x[w]) + g.y * (c_.y[i] - c_.y[w]) + g.z * (c_.z[i] - c_.z[w]));
      }
      wp[i - nf] = p;
      c_.p[i] = seen(p);
    }
    return;
  }
  // Wall and dummy particles in the gradient support of some fluid particle.
  active_.assign(n, 0);
#pragma omp parallel for schedule(static)
  for (std::int64_t e = 0; e < std::int64_t(narrow_.start[nf]); ++e) {
    const std::uint32_t j = narrow_.index[e];
    if (j >= nf) std::atomic_ref<std::uint8_t>(active_[j]).store(1, std::memory_order_relaxed);
  }
  ext_rows_.clear();
  for (std::size_t j = nf; j < n; ++j)
    if (active_[j]) ext_rows_.push_back(std::uint32_t(j));
  const double rx = kExtrapolationRadius * prm_.dp, rx2 = rx * rx;
  search_rows(grid_, c_, ext_rows_.data(), 0, ext_rows_.size(), rx + prm_.skin * prm_.dp, ext_list_);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::int64_t k = 0; k < std::int64_t(ext_rows_.size()); ++k)
    std::sort(ext_list_.index.begin() + ext_list_.start[k], ext_list_.index.begin() + ext_list_.start[k + 1]);
#pragma omp parallel for schedule(static)
  for (std::int64_t k = 0; k < std::int64_t(ext_rows_.size()); ++k) {
    const std::uint32_t i = ext_rows_[k];
    double sw = 0, swp = 0;
    for (std::uint32_t e = ext_list_.start[k]; e < ext_list_.start[k + 1]; ++e) {
      const std::uint32_t j = ext_list_.index[e];
      if (j >= nf) continue;
      const double dx = c_.x[i] - c_.x[j], dy = c_.y[i] - c_.y[j], dz = c_.z[i] - c_.z[j];
      const double r2 = dx * dx + dy * dy + dz * dz;
      if (r2 >= rx2) continue;
      const double w = kernel_weight(std::sqrt(r2), rx);
      sw += w;
      swp += w * (c_.p[j] + rho * (g.x * dx + g.y * dy + g.z * dz));
    }
    const double p = sw > 0 ? swp / sw : 0.0;
    wp[i - nf] = p;
    c_.p[i] = seen(p);
  }
}

// Koshizuka's collision model: a pair closer than collision_distance that still
// approaches loses the approaching part of its relative velocity (restitution e);
// walls count as infinitely heavy. Corrections come from the velocities before any
// collision (Jacobi sweep), so the result does not depend on the order or thread count.
void MpsSolver::collide(double dt) {
  const std::size_t nf = c_.n_fluid;
  double *x = fluid_.x(), *y = fluid_.y(), *z = fluid_.z();
  double *fu = fluid_.real(f_vel_, 0), *fv = fluid_.real(f_vel_, 1), *fw = fluid_.real(f_vel_, 2);
  // Positions and velocities after the corrector, fluid first, walls as gathered.
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < std::int64_t(nf); ++i) {
    c_.x[i] = x[i], c_.y[i] = y[i], c_.z[i] = z[i];
    c_.u[i] = fu[i], c_.v[i] = fv[i], c_.w[i] = fw[i];
  }
  const double rc = prm_.collision_distance * prm_.dp, rc2 = rc * rc, e = prm_.restitution;
  const double rcw = wall_collision_distance() * prm_.dp, rcw2 = rcw * rcw;
  std::uint64_t hits = 0;
#pragma omp parallel for schedule(static) reduction(+ : hits)
  for (std::int64_t i = 0; i < std::int64_t(nf); ++i) {
    double du = 0, dv = 0, dw = 0;
    hits += collision_change(c_, narrow_, std::size_t(i), nf, rc2, rcw2, e, du, dv, dw);
    if (du != 0 || dv != 0 || dw != 0) {
      fu[i] += du, fv[i] += dv, fw[i] += dw;
      x[i] += dt * du, y[i] += dt * dv, z[i] += dt * dw;
    }
  }
  tot_.collisions += std::int64_t(hits);
}

// The collision model on the predicted state (u*, r*), before the pressure (Koshizuka's order:
// explicit step, collisions, pressure). A pair that the predictor brought inside the collision
// distance while approaching would otherwise enter the PPE with a divergence source of order
// v/r at r << dp, and the p_i + p_j gradient, whose weight w/r grows as r falls, answers it
// with a kick many times the approach speed when the pair has only p = 0 (surface) particles
// around it (docs/mps.md, "Spray pairs inside the collision distance"). Same rule as collide():
// Jacobi sweep over the short view of the wide lists (valid at r*), walls infinitely heavy.
// Returns whether any particle moved.
bool MpsSolver::collide_predicted(double dt) {
  const std::size_t nf = c_.n_fluid;
  const double rc = prm_.collision_distance * prm_.dp, rc2 = rc * rc, e = prm_.restitution;
  const double rcw = wall_collision_distance() * prm_.dp, rcw2 = rcw * rcw;
  const double *X = c_.x.data(), *Y = c_.y.data(), *Z = c_.z.data();
  gx_.resize(nf), gy_.resize(nf), gz_.resize(nf);  // the corrections (the gradient's buffers, free here)
  // The last step's short lists (every pair closer than r_pnd at its r*) hold every pair now
  // closer than rc if no point has moved more than (r_pnd - rc) / 2 since: a tenth of the wide
  // view's entries. Otherwise (a sort, a removal, a fast point) the wide view, valid at r*.
  const std::size_t n = c_.size();
  bool reuse = narrow_reusable_ && nref_x_.size() == n && narrow_.queries() >= nf;
  if (reuse) {
    double d2 = 0;
#pragma omp parallel for schedule(static) reduction(max : d2)
    for (std::int64_t i = 0; i < std::int64_t(n); ++i) {
      const double dx = X[i] - nref_x_[i], dy = Y[i] - nref_y_[i], dz = Z[i] - nref_z_[i];
      d2 = std::max(d2, dx * dx + dy * dy + dz * dz);
    }
    reuse = std::max(rc, rcw) + 2 * std::sqrt(d2) <= 0.99 * kp_.re;  // a margin for the rounding of r2 < r_pnd^2
  }
  const NeighborList& list = reuse ? narrow_ : sr_;
  std::uint64_t hits = 0;
#pragma omp parallel for schedule(static) reduction(+ : hits)
  for (std::int64_t i = 0; i < std::int64_t(nf); ++i) {
    double du = 0, dv = 0, dw = 0;
    hits += collision_change(c_, list, std::size_t(i), nf, rc2, rcw2, e, du, dv, dw);
    gx_[i] = du, gy_[i] = dv, gz_[i] = dw;
  }
  if (!hits) return false;
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < std::int64_t(nf); ++i) {
    if (gx_[i] == 0 && gy_[i] == 0 && gz_[i] == 0) continue;
    us_[i] += gx_[i], vs_[i] += gy_[i], ws_[i] += gz_[i];
    c_.u[i] = us_[i], c_.v[i] = vs_[i], c_.w[i] = ws_[i];
    c_.x[i] += dt * gx_[i], c_.y[i] += dt * gy_[i], c_.z[i] += dt * gz_[i];
  }
  tot_.collisions += std::int64_t(hits);
  return true;
}

void MpsSolver::remove_escaped() {
  const std::size_t nf = fluid_.size();
  const Aabb& d = prm_.domain;
  std::size_t out = 0, first = nf;
  for (std::size_t i = 0; i < nf; ++i)
    if (!d.contains(fluid_.position(i))) {
      if (first == nf) first = i;
      ++out;
    }
  if (!out) return;
  if (!prm_.remove_escaped) {
    const Vec3 p = fluid_.position(first);
    throw RunError(fmt::format("MPS: fluid particle {} left the domain at ({:.4g}, {:.4g}, {:.4g}) (escape: stop)",
                               fluid_.id()[first], p.x, p.y, p.z));
  }
  std::vector<std::uint8_t> keep(nf);
  const double *u = fluid_.real(f_vel_, 0), *v = fluid_.real(f_vel_, 1), *w = fluid_.real(f_vel_, 2);
  double v2 = 0;  // the kinetic energy that leaves with them still counts for the energy guard
  for (std::size_t i = 0; i < nf; ++i) {
    keep[i] = d.contains(fluid_.position(i));
    if (!keep[i]) v2 += u[i] * u[i] + v[i] * v[i] + w[i] * w[i];
  }
  removed_kinetic_ += 0.5 * particle_mass() * v2;
  fluid_.compact(keep);
  lists_valid_ = false;
  narrow_reusable_ = false;
  tot_.removed += std::int64_t(out);
  log_info("MPS: removed {} fluid particle(s) that left the domain ({} in all)", out, tot_.removed);
}

double MpsSolver::stable_dt(double cfl) const {
  const std::size_t nf = fluid_.size();
  if (!nf) return std::numeric_limits<double>::infinity();
  const double *u = fluid_.real(f_vel_, 0), *v = fluid_.real(f_vel_, 1), *w = fluid_.real(f_vel_, 2);
  const Vec3 gdir = normalized(prm_.gravity);
  double vmax = 0, hmin = std::numeric_limits<double>::infinity(), hmax = -hmin;
  for (std::size_t i = 0; i < nf; ++i) {
    vmax = std::max(vmax, std::sqrt(u[i] * u[i] + v[i] * v[i] + w[i] * w[i]));
    const double h = -dot(gdir, fluid_.position(i));
    hmin = std::min(hmin, h), hmax = std::max(hmax, h);
  }
  const double vref = std::max(vmax, std::sqrt(2.0 * norm(prm_.gravity) * (hmax - hmin + prm_.dp)));
  return vref > 0 ? cfl * prm_.dp / vref : std::numeric_limits<double>::infinity();
}

double MpsSolver::kinetic_energy() const {
  const std::size_t nf = fluid_.size();
  const double *u = fluid_.real(f_vel_, 0), *v = fluid_.real(f_vel_, 1), *w = fluid_.real(f_vel_, 2);
  double s = 0;
  for (std::size_t i = 0; i < nf; ++i) s += u[i] * u[i] + v[i] * v[i] + w[i] * w[i];
  return 0.5 * particle_mass() * s;
}

double MpsSolver::potential_energy() const {
  double s = 0;
  for (std::size_t i = 0; i < fluid_.size(); ++i) s -= dot(prm_.gravity, fluid_.position(i));
  return particle_mass() * s;
}

}  // namespace mpspd::mps

namespace mpspd::mps {

double MpsSolver::lowest_potential() const {
  double phi_min = std::numeric_limits<double>::infinity();
  const Aabb& d = prm_.domain;
  for (int c = 0; c < 8; ++c) {
    const Vec3 corner{(c & 1) ? d.hi.x : d.lo.x, (c & 2) ? d.hi.y : d.lo.y, (c & 4) ? d.hi.z : d.lo.z};
    phi_min = std::min(phi_min, -dot(prm_.gravity, corner));
  }
  return phi_min;
}

double MpsSolver::available_energy() const {
  return kinetic_energy() + potential_energy() - particle_mass() * double(fluid_.size()) * lowest_potential();
}

void MpsSolver::check_energy(double time, double supplied) {
  if (prm_.energy_guard <= 0) return;
  if (energy_cap_ < 0) {
    energy_cap_ = available_energy();
    removed_kinetic_ = 0;
    return;
  }
  // Particles removed at the domain's edge took their kinetic energy with them: a blow-up that
  // throws particles out within a step or two would otherwise never show in the fluid's energy.
  const double ke = kinetic_energy() + removed_kinetic_;
  const double cap = prm_.energy_guard * (energy_cap_ + std::max(supplied, 0.0));
  if (ke > cap)
    throw RunError(fmt::format(
        "MPS: the run went unstable at t = {:.6g} s: the fluid's kinetic energy {:.6g} J (with that of the particles "
        "removed at the domain's edge) exceeds the {:.6g} J it "
        "could at most have (energy_guard {:g} x (its kinetic and potential energy above the domain's floor when "
        "the run started, {:.6g} J, plus {:.6g} J other bodies could have given it)); a smaller time step or a "
        "finer structure step usually helps; `fluid.energy_guard: 0` switches the check off",
        time, ke, cap, prm_.energy_guard, energy_cap_, std::max(supplied, 0.0)));
}

}  // namespace mpspd::mps
