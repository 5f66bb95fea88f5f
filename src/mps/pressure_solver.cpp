#include "mps/pressure_solver.hpp"

#include <array>
#include <istream>
#include <ostream>

#include "core/binary_io.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <algorithm>
#include <bit>
#include <cstdint>
#include <vector>
#if defined(__SSE2__) && defined(__x86_64__)
#include <immintrin.h>
#endif
#include <Eigen/SparseCore>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace mpspd::mps {

namespace {

/// Preconditioned conjugate gradients in one parallel region (a fork/join per loop cost
/// more than the loop on a loaded machine). Rows are cut into fixed blocks of kBlock rows
/// (a function of the size only): dot products are summed per block and every thread adds
/// the block sums in block order, so the result has the same bits for any thread count and
/// each thread holds it without a broadcast.
/// The SpMV reads the upper triangle only (A is symmetric; half the bytes of the full rows,
/// and the SpMV is bound by memory traffic): row i gathers its entries j > i and scatters
/// a_ij x_i to y_j. Targets in the row's own block are added directly (one thread owns the
/// block); targets beyond it go to the block's tail buffer, added to y after a barrier in
/// block order. Preconditioners: none, Jacobi, block symmetric Gauss-Seidel (one forward
/// and one backward sweep inside each block; a block is a range of the cell-sorted unknowns),
/// or two-level (Jacobi plus the coarse correction of the aggregates; pressure_solver.hpp).
class OwnCg : public PressureSolver {
 public:
  enum class Pre { kNone, kJacobi, kBlockSgs, kTwoLevel };
  explicit OwnCg(Pre pre) : pre_(pre) {}
  bool needs_full_rows() const override { return pre_ == Pre::kBlockSgs; }
  std::string name() const override {
    return pre_ == Pre::kJacobi      ? "cg+jacobi"
           : pre_ == Pre::kBlockSgs  ? "cg+block-sgs"
           : pre_ == Pre::kTwoLevel  ? "cg+two-level"
                                     : "cg";
  }

  SolveStats solve(const PpeMatrix& a, const std::vector<double>& b, std::vector<double>& x, double tol,
                   int max_iterations) override {
    const std::size_t n = a.n;
    SolveStats st;
    if (n == 0) return st.converged = true, st;
    const bool sgs = pre_ == Pre::kBlockSgs;
    // The upper triangle the SpMV reads: the matrix's own where it has one, else extracted.
    const bool given = a.has_upper();
    if ((sgs || !given) && !a.has_rows()) throw std::invalid_argument("PPE solver: the matrix has no full rows");
    const bool two = pre_ == Pre::kTwoLevel;
    if (two && (a.group.size() != n || a.n_groups == 0 || a.group_key.size() != a.n_groups))
      throw std::invalid_argument("two-level PPE preconditioner: the matrix has no aggregates");
    const std::size_t nc = two ? a.n_groups : 0;
    if (two) {
      if (a.group_first.size() != nc) throw std::invalid_argument("two-level PPE preconditioner: no envelope");
      // Keep the coarse factor of an earlier solve where allowed and the grid of cells is the same:
      // an unknown whose cell the factor has takes that aggregate, one in a new cell none (Jacobi
      // alone there); both sets of cells are numbered in key order, so a merge matches them.
      reuse_ = may_reuse_ && coarse_ok_ && ggrid_ == a.group_grid;
      if (!reuse_) {
        fenv_.assign(a.group_first.begin(), a.group_first.end());
        gkey_.assign(a.group_key.begin(), a.group_key.end());
        ggrid_ = a.group_grid;
      }
      const std::size_t ncf = fenv_.size();
      fgrp_ = a.group.data();  // built from this matrix: its own aggregates
      if (reuse_) {
        map_.resize(nc);
        for (std::size_t c = 0, f = 0; c < nc; ++c) {
          while (f < ncf && gkey_[f] < a.group_key[c]) ++f;
          map_[c] = std::uint32_t(f < ncf && gkey_[f] == a.group_key[c] ? f : ncf);
        }
        kept_grp_.resize(n);
        for (std::size_t i = 0; i < n; ++i) kept_grp_[i] = map_[a.group[i]];
        fgrp_ = kept_grp_.data();
      }
      gstart_.resize(ncf + 2), grows_.resize(n), eoff_.resize(ncf + 1), rc_.resize(ncf + 1);
      rc_[ncf] = 0.0;  // the aggregate "none": no correction
    }
    const std::size_t ncf = two ? fenv_.size() : 0;
    const std::uint32_t* grp = fgrp_;
    double* rc = rc_.data();
    const std::int64_t nb = std::int64_t((n + kBlock - 1) / kBlock);
    r_.resize(n), z_.resize(n), p_.resize(n), q_.resize(n), inv_.resize(n);
    part_.resize(3 * std::size_t(nb));
    if (!given) ustart_.resize(n + 1);
    toff_.resize(std::size_t(nb) + 1);
    if (sgs) lend_.resize(n), uend_.resize(n), lcol_.resize(a.col.size()), lval_.resize(a.col.size());
    double *r = r_.data(), *z = z_.data(), *p = p_.data(), *q = q_.data(), *inv = inv_.data();
    // Block sums: pa for b.b and p.q, pb and pc for r.z and r.r. A buffer is written again only
    // after a barrier that follows every thread's read of it, so no extra barrier is needed.
    double *pa = part_.data(), *pb = pa + nb, *pc = pb + nb, *xx = x.data();
    const double* bv = b.data();
    const Pre pre = pre_;
    std::uint32_t* us = ustart_.data();
    // Row i's entries j > i are uc/uv[ub[i] .. ue[i]); extracted: uc/uv set after the resize below.
    const std::uint32_t *ub = given ? a.ubegin.data() : us, *ue = given ? a.uend.data() : us + 1;
    const std::uint32_t* uc = given ? a.ucol.data() : nullptr;
    // 16-bit columns (PpeMatrix::upper16): 6 B an entry instead of 8 in the SpMV's stream.
    const std::uint16_t* uc16 = given && a.upper16 ? a.ucol16.data() : nullptr;
    const float* uv = given ? a.uval.data() : nullptr;
    std::size_t* toff = toff_.data();
    // Sum of the block sums in block order (every thread, same order).
    auto total = [nb](const double* part) {
      double s = 0;
      for (std::int64_t k = 0; k < nb; ++k) s += part[k];
      return s;
    };
    auto rows = [n](std::int64_t k) {
      return std::pair{std::size_t(k) * kBlock, std::min(n, (std::size_t(k) + 1) * kBlock)};
    };
    // y = A v, in two sweeps over the blocks (call from all threads of the region); with
    // `dot`, also the block sums of v.y (saves a barrier).
    auto spmv = [&](const double* v, double* y, double* dot) {
#pragma omp for schedule(dynamic, 1)
      for (std::int64_t k = 0; k < nb; ++k) {
        const auto [i0, i1] = rows(k);
        double* tail = tail_.data() + toff[k];  // tail[j - i1] for j >= i1
        std::fill(tail, tail_.data() + toff[k + 1], 0.0);
        // Where a_ij v_i goes: y[j] in the block, else tail[j - i1] (a select, no branch).
        auto at = [y, tail, i1](std::uint32_t j) { return j < i1 ? y + j : tail + (j - i1); };
        std::fill(y + i0, y + i1, 0.0);
        auto block_rows = [&](const auto* cols) {
          for (std::size_t i = i0; i < i1; ++i) {
            const double vi = v[i];
            double s0 = 0, s1 = 0;
            std::uint32_t e = ub[i];
            const std::uint32_t e_end = ue[i];
            for (; e + 2 <= e_end; e += 2) {
              const std::uint32_t j0 = cols[e], j1 = cols[e + 1];
              const double a0 = uv[e], a1 = uv[e + 1];
              s0 += a0 * v[j0], s1 += a1 * v[j1];
              *at(j0) += a0 * vi;
              *at(j1) += a1 * vi;
            }
            if (e < e_end) {
              const std::uint32_t j0 = cols[e];
              const double a0 = uv[e];
              s0 += a0 * v[j0];
              *at(j0) += a0 * vi;
            }
            y[i] += a.diag[i] * vi + (s0 + s1);
          }
        };
        if (uc16) block_rows(uc16);
        else block_rows(uc);
      }
      // Tails of the earlier blocks into this block, in block order.
#pragma omp for schedule(static)
      for (std::int64_t k = 0; k < nb; ++k) {
        const auto [i0, i1] = rows(k);
        for (std::int64_t c = 0; c < k; ++c) {
          const std::size_t c1 = rows(c).second, end = c1 + (toff[c + 1] - toff[c]);
          if (end <= i0) continue;
          const double* tail = tail_.data() + toff[c];
          for (std::size_t j = i0; j < std::min(i1, end); ++j) y[j] += tail[j - c1];
        }
        if (!dot) continue;
        double s = 0;
        for (std::size_t i = i0; i < i1; ++i) s += v[i] * y[i];
        dot[k] = s;
      }
    };
    // z = M^-1 r on the rows [i0, i1) of one block.
    auto precondition = [&](std::size_t i0, std::size_t i1) {
      if (pre != Pre::kBlockSgs) {
        for (std::size_t i = i0; i < i1; ++i) z[i] = inv[i] * r[i];
        return;
      }
      // (D + L) y = r, then (D + U) z = D y, in place in z; L and U: the block's part of A.
      for (std::size_t i = i0; i < i1; ++i) {
        double s = r[i];
        for (std::uint32_t e = a.start[i]; e < lend_[i]; ++e) s -= double(lval_[e]) * z[lcol_[e]];
        z[i] = s * inv[i];
      }
      for (std::size_t i = i1; i-- > i0;) {
        double s = 0;
        for (std::uint32_t e = lend_[i]; e < uend_[i]; ++e) s += double(lval_[e]) * z[lcol_[e]];
        z[i] -= s * inv[i];
      }
    };
    // z += P Ac^-1 P^T r (all threads; the sums per aggregate in row order, the solve on one).
    auto coarse = [&]() {
      if (!coarse_ok_) return;
#pragma omp for schedule(static)
      for (std::int64_t c = 0; c < std::int64_t(ncf); ++c) {
        double s = 0;
        for (std::uint32_t e = gstart_[c]; e < gstart_[c + 1]; ++e) s += r[grows_[e]];
        rc[c] = s;
      }
#pragma omp single
      envelope_solve(rc);
    };
    auto add_coarse = [&](std::size_t i0, std::size_t i1) {
      if (coarse_ok_)
        for (std::size_t i = i0; i < i1; ++i) z[i] = inv[i] * r[i] + rc[grp[i]];
      else
        for (std::size_t i = i0; i < i1; ++i) z[i] = inv[i] * r[i];
    };
    int it = 0;
    double rr = 0, bb = 0;
#pragma omp parallel
    {
      // Setup: the upper triangle in compact rows where the matrix has none (counts, then
      // entries: the SpMV over the full rows' gaps ran 2.7x slower, docs/performance.md; the
      // matrix's own upper form has small gaps only), the tail extents, the preconditioner.
      if (!given) {
#pragma omp for schedule(static)
        for (std::size_t i = 0; i < n; ++i) {
          std::uint32_t c = 0;
          for (std::uint32_t e = a.start[i]; e < a.end[i]; ++e) c += std::uint32_t(a.col[e] > i);
          us[i + 1] = c;
        }
#pragma omp single
        {
          us[0] = 0;
          for (std::size_t i = 0; i < n; ++i) us[i + 1] += us[i];
          ucol_.resize(us[n]), uval_.resize(us[n]);
          uc = ucol_.data(), uv = uval_.data();
        }
      }
#pragma omp for schedule(static)
      for (std::int64_t k = 0; k < nb; ++k) {
        const auto [i0, i1] = rows(k);
        double s = 0;
        std::size_t reach = i1;  // one past the largest column of the block
        for (std::size_t i = i0; i < i1; ++i) {
          s += bv[i] * bv[i];
          inv[i] = pre == Pre::kNone ? 1.0 : 1.0 / a.diag[i];
          if (given) {  // sorted rows: the last entry is the largest column
            if (ue[i] > ub[i]) reach = std::max<std::size_t>(reach, (uc16 ? uc16[ue[i] - 1] : uc[ue[i] - 1]) + 1u);
          } else {
            const std::uint32_t* col = a.col.data();
            const float* val = a.val.data();
            std::uint32_t* oc = ucol_.data();
            float* ov = uval_.data();
            std::uint32_t o = us[i];
            for (std::uint32_t e = a.start[i]; e < a.end[i]; ++e) {
              const std::uint32_t j = col[e];
              if (j > i) oc[o] = j, ov[o] = val[e], ++o, reach = std::max<std::size_t>(reach, j + 1);
            }
          }
          if (pre != Pre::kBlockSgs) continue;
          // The block's lower part of row i, then its upper part, in the row's own space.
          std::uint32_t o = a.start[i];
          for (std::uint32_t e = a.start[i]; e < a.end[i]; ++e)
            if (a.col[e] >= i0 && a.col[e] < i) lcol_[o] = a.col[e], lval_[o] = a.val[e], ++o;
          lend_[i] = o;
          for (std::uint32_t e = a.start[i]; e < a.end[i]; ++e)
            if (a.col[e] > i && a.col[e] < i1) lcol_[o] = a.col[e], lval_[o] = a.val[e], ++o;
          uend_[i] = o;
        }
        pa[k] = s;
        toff[k + 1] = reach - i1;
      }
#pragma omp single
      {
        toff[0] = 0;
        for (std::int64_t k = 0; k < nb; ++k) toff[k + 1] += toff[k];
        tail_.resize(toff[nb]);
      }
      if (two) {
        if (uc16) coarse_setup(a, ub, ue, uc16, uv);
        else coarse_setup(a, ub, ue, uc, uv);
      }
      const double bb_l = total(pa);
      if (bb_l == 0) {  // b = 0: x = 0 exactly
#pragma omp for schedule(static)
        for (std::size_t i = 0; i < n; ++i) xx[i] = 0.0;
      } else {
        const double stop2 = tol * tol * bb_l;
        // r = b - A x, z = M^-1 r, p = z.
        spmv(xx, q, nullptr);
        if (two) {
#pragma omp for schedule(static)
          for (std::size_t i = 0; i < n; ++i) r[i] = bv[i] - q[i];
          coarse();
        }
#pragma omp for schedule(static)
        for (std::int64_t k = 0; k < nb; ++k) {
          const auto [i0, i1] = rows(k);
          if (two) add_coarse(i0, i1);
          else {
            for (std::size_t i = i0; i < i1; ++i) r[i] = bv[i] - q[i];
            precondition(i0, i1);
          }
          double s = 0, t = 0;
          for (std::size_t i = i0; i < i1; ++i) p[i] = z[i], s += r[i] * z[i], t += r[i] * r[i];
          pb[k] = s, pc[k] = t;
        }
        double rz_l = total(pb), rr_l = total(pc);
        int it_l = 0;
        while (rr_l > stop2 && it_l < max_iterations) {
          spmv(p, q, pa);
          const double pq = total(pa);
          if (!(pq > 0)) break;  // breakdown: not positive definite (should not happen); same on all threads
          const double alpha = rz_l / pq;
#pragma omp for schedule(static)
          for (std::int64_t k = 0; k < nb; ++k) {
            const auto [i0, i1] = rows(k);
            double t = 0;
            for (std::size_t i = i0; i < i1; ++i) {
              xx[i] += alpha * p[i];
              r[i] -= alpha * q[i];
              t += r[i] * r[i];
            }
            pc[k] = t;
            if (two) continue;  // the preconditioner needs all of r (below)
            precondition(i0, i1);
            double s = 0;
            for (std::size_t i = i0; i < i1; ++i) s += r[i] * z[i];
            pb[k] = s;
          }
          if (two) {
            coarse();
#pragma omp for schedule(static)
            for (std::int64_t k = 0; k < nb; ++k) {
              const auto [i0, i1] = rows(k);
              add_coarse(i0, i1);
              double s = 0;
              for (std::size_t i = i0; i < i1; ++i) s += r[i] * z[i];
              pb[k] = s;
            }
          }
          const double rz_new = total(pb);
          rr_l = total(pc);
          const double beta = rz_new / rz_l;
          rz_l = rz_new;
#pragma omp for schedule(static)
          for (std::size_t i = 0; i < n; ++i) p[i] = z[i] + beta * p[i];
          ++it_l;
        }
#pragma omp single nowait
        it = it_l, rr = rr_l;
      }
#pragma omp single nowait
      bb = bb_l;
    }
    st.preconditioner_built = !(two && reuse_);
    if (bb == 0) return st.converged = true, st;
    st.iterations = it;
    st.residual = std::sqrt(rr / bb);
    st.converged = rr <= tol * tol * bb;
    return st;
  }

 private:
  static constexpr std::size_t kBlock = 1024;  // rows per block (dot products, SpMV tails, block SGS)
  Pre pre_;
  std::vector<double> r_, z_, p_, q_, inv_, part_, tail_;
  std::vector<std::uint32_t> ustart_, ucol_;  // upper triangle, compact rows
  std::vector<float> uval_;
  std::vector<std::size_t> toff_;             // tail of block k: tail_[toff_[k], toff_[k+1])
  std::vector<std::uint32_t> lend_, uend_, lcol_;  // block parts of the rows (block SGS)
  std::vector<float> lval_;

  // Two-level: Galerkin coarse matrix Ac = P^T A P of the aggregates (P: 1 where unknown i is
  // in aggregate c), lower envelope stored by rows (row c: columns fenv_[c] .. c at eoff_[c]),
  // factorised in place (Cholesky; the envelope holds all fill). gstart_/grows_: the unknowns
  // of each aggregate in ascending order.
  template <class Col>
  void coarse_setup(const PpeMatrix& a, const std::uint32_t* ub, const std::uint32_t* ue, const Col* uc,
                    const float* uv);
  void envelope_solve(double* b) const;
  std::vector<std::uint32_t> gstart_, grows_, fenv_;
  std::vector<std::size_t> eoff_;
  std::vector<double> env_, rc_;
  static constexpr int kCoarseChunks = 8;  // fixed: the coarse sums do not depend on the thread count
  std::vector<double> part_env_;           // one copy of env_ a chunk
  bool chunk_inside_[kCoarseChunks] = {};
  bool coarse_ok_ = false;
  // Keeping the factor: allowed by the caller, done in this solve, the aggregates it was built on.
  bool may_reuse_ = false, reuse_ = false;
  std::vector<std::uint64_t> gkey_;
  std::array<double, 7> ggrid_{};
  std::vector<std::size_t> cursor_;
  // The factor's aggregate of each unknown (the matrix's own where built, else through map_:
  // aggregate of the matrix -> of the factor).
  std::vector<std::uint32_t> map_, kept_grp_;
  const std::uint32_t* fgrp_ = nullptr;

 public:
  void allow_reuse(bool may) override { may_reuse_ = may; }
  // The factor and what it was built on; the rest is rebuilt by every solve.
  void save_state(std::ostream& out) const override {
    put_raw(out, std::uint8_t(coarse_ok_));
    put_raw(out, ggrid_);
    put_vector(out, fenv_), put_vector(out, gkey_), put_vector(out, eoff_), put_vector(out, env_);
  }
  void load_state(std::istream& in) override {
    std::uint8_t ok = 0;
    take_raw(in, ok, "mps (PPE solver)");
    take_raw(in, ggrid_, "mps (PPE solver)");
    take_vector(in, fenv_, "mps (PPE solver)"), take_vector(in, gkey_, "mps (PPE solver)");
    take_vector(in, eoff_, "mps (PPE solver)"), take_vector(in, env_, "mps (PPE solver)");
    const bool none = fenv_.empty() && gkey_.empty() && !ok;  // no coarse factor yet (or not this preconditioner)
    if (!none && (eoff_.size() != fenv_.size() + 1 || gkey_.size() != fenv_.size() ||
                  (ok && env_.size() != eoff_.back() + 1)))
      throw RunError("mps (PPE solver): checkpoint state is damaged (inconsistent coarse factor)");
    coarse_ok_ = ok != 0;
  }
};

// Called by all threads of the solve's parallel region, after the upper triangle is extracted.
template <class Col>
void OwnCg::coarse_setup(const PpeMatrix& a, const std::uint32_t* ub, const std::uint32_t* ue, const Col* uc,
                         const float* uv) {
  // The unknowns of each aggregate of the factor (the last bucket: those of none); built, the
  // factor's aggregates are the matrix's own (fgrp_ = group).
  const std::size_t n = a.n, nc = fenv_.size();
  const std::uint32_t* grp = fgrp_;
#pragma omp single
  {
    std::fill(gstart_.begin(), gstart_.end(), 0u);
    for (std::size_t i = 0; i < n; ++i) ++gstart_[grp[i] + 1];
    for (std::size_t c = 0; c <= nc; ++c) gstart_[c + 1] += gstart_[c];
    cursor_.assign(gstart_.begin(), gstart_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) grows_[cursor_[grp[i]]++] = std::uint32_t(i);
    if (!reuse_) {
      eoff_[0] = 0;
      for (std::size_t c = 0; c < nc; ++c) eoff_[c + 1] = eoff_[c] + (c - fenv_[c] + 1);
      env_.resize(eoff_[nc] + 1);  // the last slot takes the pairs inside one aggregate (unused)
      part_env_.assign(kCoarseChunks * env_.size(), 0.0);
    }
  }
  if (reuse_) return;  // the factor of an earlier solve (the same on every thread: a shared flag)
  // Lower part of Ac from the upper triangle of A: a pair in aggregates (c, g) goes to row
  // max(c, g), column min(c, g); a pair inside one aggregate counts twice on its diagonal.
  // Consecutive entries mostly share an aggregate (cell-ordered unknowns): summed in a register,
  // added at each change. The rows are cut into a fixed number of chunks, each summed in row
  // order into its own copy, and the copies added in chunk order: the same sums for any thread
  // count (a single serial pass took 5 % of the benchmark's CPU, on one thread of two).
  const std::size_t ne = env_.size();
  const std::uint32_t* fe = fenv_.data();
  const std::size_t* eo = eoff_.data();
#pragma omp for schedule(dynamic, 1)
  for (int ch = 0; ch < kCoarseChunks; ++ch) {
    double* env = part_env_.data() + std::size_t(ch) * ne;
    static thread_local std::vector<double> run_sum;  // per row: its runs' sums and aggregates
    static thread_local std::vector<std::uint32_t> run_grp;
    bool inside = true;
    auto flush = [&](std::uint32_t c, std::uint32_t g, double v) {
      const std::uint32_t hi = std::max(c, g), lo = std::min(c, g);
      inside = inside && lo >= fe[hi];
      env[eo[hi] - fe[hi] + lo] += g == c ? 2.0 * v : v;
    };
    const std::size_t i0 = n * std::size_t(ch) / kCoarseChunks, i1 = n * std::size_t(ch + 1) / kCoarseChunks;
#if defined(__SSE2__) && defined(__x86_64__)
    // The runs of a row (equal aggregates) summed without a branch: at every entry the running
    // sum is written to the current run's slot of a row buffer, and the slot advances where the
    // aggregate changes (a branch there was mispredicted at most run ends, perf: 85 % of the
    // solve's own time). The same sums as summing each run from 0 and flushing it at its end:
    // masking the sum to +0 and adding is exactly 0 + v. The mask is applied in the vector
    // domain (through an integer register the chain took two transfers an entry). Two rows are
    // summed at once (two independent add chains), then their diagonals and runs are added to
    // the coarse matrix in row order, as one row at a time would.
    struct Runs {
      double* rs;
      std::uint32_t* rg;
      std::uint32_t run = 0, nr = 0;
      __m128d acc = _mm_setzero_pd();
    };
    auto step = [&](Runs& r, std::uint32_t e) {
      const std::uint32_t g = grp[uc[e]];
      const __m128d keep = _mm_castsi128_pd(_mm_cvtsi64_si128(-std::int64_t(g == r.run)));  // ones inside a run
      r.rs[r.nr] = _mm_cvtsd_f64(r.acc), r.rg[r.nr] = r.run;
      r.nr += std::uint32_t(g != r.run);
      r.acc = _mm_add_sd(_mm_and_pd(r.acc, keep), _mm_set_sd(double(uv[e])));
      r.run = g;
    };
    for (std::size_t i = i0; i < i1; i += 2) {
      const bool pair = i + 1 < i1;
      const std::uint32_t a0 = ub[i], a1 = ue[i], b0 = pair ? ub[i + 1] : 0, b1 = pair ? ue[i + 1] : 0;
      const std::size_t la = a1 - a0, lb = b1 - b0;
      if (run_sum.size() < la + lb + 2) run_sum.resize(la + lb + 2), run_grp.resize(la + lb + 2);
      Runs ra{run_sum.data(), run_grp.data()}, rb{run_sum.data() + la + 1, run_grp.data() + la + 1};
      if (la) ra.run = grp[uc[a0]];
      if (lb) rb.run = grp[uc[b0]];
      const std::uint32_t common = std::uint32_t(std::min(la, lb));
      for (std::uint32_t q = 0; q < common; ++q) step(ra, a0 + q), step(rb, b0 + q);
      for (std::uint32_t e = a0 + common; e < a1; ++e) step(ra, e);
      for (std::uint32_t e = b0 + common; e < b1; ++e) step(rb, e);
      if (la) ra.rs[ra.nr] = _mm_cvtsd_f64(ra.acc), ra.rg[ra.nr] = ra.run, ++ra.nr;
      if (lb) rb.rs[rb.nr] = _mm_cvtsd_f64(rb.acc), rb.rg[rb.nr] = rb.run, ++rb.nr;
      for (int h = 0; h < (pair ? 2 : 1); ++h) {
        const Runs& r = h ? rb : ra;
        const std::uint32_t c = grp[i + h];
        env[eo[c] + (c - fe[c])] += a.diag[i + h];
        for (std::uint32_t k = 0; k < r.nr; ++k) flush(c, r.rg[k], r.rs[k]);
      }
    }
#else
    for (std::size_t i = i0; i < i1; ++i) {
      const std::uint32_t c = grp[i];
      env[eo[c] + (c - fe[c])] += a.diag[i];
      if (ue[i] == ub[i]) continue;
      const std::size_t len = ue[i] - ub[i];
      if (run_sum.size() <= len) run_sum.resize(len + 1), run_grp.resize(len + 1);
      double* rs = run_sum.data();
      std::uint32_t* rg = run_grp.data();
      // As above, one row at a time, the mask through an integer register.
      std::uint32_t run = grp[uc[ub[i]]], nr = 0;
      const std::uint32_t e0 = ub[i], e1 = ue[i];  // locals: the stores below may alias ue
      double acc = 0;
      for (std::uint32_t e = e0; e < e1; ++e) {
        const std::uint32_t g = grp[uc[e]];
        const std::uint64_t keep = std::uint64_t(0) - std::uint64_t(g == run);
        rs[nr] = acc, rg[nr] = run;
        nr += std::uint32_t(g != run);
        acc = std::bit_cast<double>(std::bit_cast<std::uint64_t>(acc) & keep) + double(uv[e]);
        run = g;
      }
      rs[nr] = acc, rg[nr] = run, ++nr;
      for (std::uint32_t r = 0; r < nr; ++r) flush(c, rg[r], rs[r]);
    }
#endif
    chunk_inside_[ch] = inside;
  }
#pragma omp for schedule(static)
  for (std::size_t e = 0; e < ne; ++e) {
    double v = 0;
    for (int ch = 0; ch < kCoarseChunks; ++ch) v += part_env_[std::size_t(ch) * ne + e];
    env_[e] = v;
  }
#pragma omp single
  {
    for (int ch = 0; ch < kCoarseChunks; ++ch)
      if (!chunk_inside_[ch]) throw std::logic_error("two-level PPE preconditioner: a coupling outside the envelope");
    // Envelope Cholesky, row by row: L(c,j) = (Ac(c,j) - sum_k L(c,k) L(j,k)) / L(j,j).
    double* env = env_.data();
    coarse_ok_ = true;
    for (std::size_t c = 0; c < nc && coarse_ok_; ++c) {
      double* lc = env + eoff_[c] - fenv_[c];
      for (std::size_t j = fenv_[c]; j <= c; ++j) {
        const double* lj = env + eoff_[j] - fenv_[j];
        // Dot products in SIMD lanes (a fixed order: the same bits on any thread count).
        double s = 0;
        const std::size_t k0 = std::max(fenv_[c], fenv_[j]);
#pragma omp simd reduction(+ : s)
        for (std::size_t k = k0; k < j; ++k) s += lc[k] * lj[k];
        s = lc[j] - s;
        if (j < c) lc[j] = s / lj[j];
        else if (s > 0) lc[c] = std::sqrt(s);
        else coarse_ok_ = false;  // not positive (rounding on a near-singular Ac): Jacobi alone
      }
    }
  }
}

// b := Ac^-1 b with the factor of coarse_setup (L L^T).
void OwnCg::envelope_solve(double* b) const {
  const std::size_t nc = fenv_.size();
  for (std::size_t c = 0; c < nc; ++c) {
    const double* lc = env_.data() + eoff_[c] - fenv_[c];
    double s = 0;
#pragma omp simd reduction(+ : s)
    for (std::size_t k = fenv_[c]; k < c; ++k) s += lc[k] * b[k];
    b[c] = (b[c] - s) / lc[c];
  }
  for (std::size_t c = nc; c-- > 0;) {
    const double* lc = env_.data() + eoff_[c] - fenv_[c];
    b[c] /= lc[c];
    const double bc = b[c];
    for (std::size_t k = fenv_[c]; k < c; ++k) b[k] -= lc[k] * bc;
  }
}

/// Eigen's CG with an incomplete Cholesky (IC with shift, AMD ordering) preconditioner.
/// The factorisation is sequential; it is here for the comparison in docs/performance.md.
class EigenIcCg : public PressureSolver {
 public:
  std::string name() const override { return "eigen-cg+ic"; }
  SolveStats solve(const PpeMatrix& a, const std::vector<double>& b, std::vector<double>& x, double tol,
                   int max_iterations) override {
    SolveStats st;
    const Eigen::Index n = Eigen::Index(a.n);
    if (n == 0) return st.converged = true, st;
    if (!a.has_rows()) throw std::invalid_argument("PPE solver: the matrix has no full rows");
    trip_.clear();
    trip_.reserve(a.nonzeros());
    for (Eigen::Index i = 0; i < n; ++i) {
      trip_.emplace_back(i, i, a.diag[i]);
      for (std::uint32_t e = a.start[i]; e < a.end[i]; ++e) trip_.emplace_back(i, Eigen::Index(a.col[e]), a.val[e]);
    }
    m_.resize(n, n);
    m_.setFromTriplets(trip_.begin(), trip_.end());
    Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper,
                             Eigen::IncompleteCholesky<double>>
        cg;
    cg.setTolerance(tol);
    cg.setMaxIterations(max_iterations);
    cg.compute(m_);
    Eigen::Map<const Eigen::VectorXd> bv(b.data(), n);
    Eigen::Map<Eigen::VectorXd> xv(x.data(), n);
    Eigen::VectorXd guess = xv;
    xv = cg.solveWithGuess(bv, guess);
    st.iterations = int(cg.iterations());
    st.residual = cg.error();
    st.converged = cg.info() == Eigen::Success;
    return st;
  }

 private:
  std::vector<Eigen::Triplet<double>> trip_;
  Eigen::SparseMatrix<double> m_;
};

}  // namespace

std::unique_ptr<PressureSolver> make_pressure_solver(const std::string& solver, const std::string& pre) {
  if (solver != "cg") throw std::invalid_argument("unknown PPE solver '" + solver + "' (cg)");
  if (pre == "jacobi") return std::make_unique<OwnCg>(OwnCg::Pre::kJacobi);
  if (pre == "none") return std::make_unique<OwnCg>(OwnCg::Pre::kNone);
  if (pre == "sgs") return std::make_unique<OwnCg>(OwnCg::Pre::kBlockSgs);
  if (pre == "twolevel") return std::make_unique<OwnCg>(OwnCg::Pre::kTwoLevel);
  if (pre == "ic") return std::make_unique<EigenIcCg>();
  throw std::invalid_argument("unknown PPE preconditioner '" + pre + "' (jacobi, twolevel, sgs, none, ic)");
}

}  // namespace mpspd::mps
