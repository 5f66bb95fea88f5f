// The viscosity's Laplacian (operators.hpp), the loop over the longest lists of a step (every
// fluid row's neighbours within r_lap + skin, dummies included).
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "mps/operators.hpp"
#include "mps/simd8.hpp"

namespace mpspd::mps {

void pack_points(const Cloud& c, const double* ux, const double* uy, const double* uz,
                 std::vector<PackedPoint>& out, std::size_t count) {
  if (out.size() != c.size()) out.resize(c.size()), count = c.size();
  const std::int64_t n = std::int64_t(std::min(count, c.size()));
  PackedPoint* o = out.data();
  const double *X = c.x.data(), *Y = c.y.data(), *Z = c.z.data();
  const std::uint8_t* kind = c.kind.data();
#pragma omp parallel for schedule(static)
  for (std::int64_t j = 0; j < n; ++j)
    o[j] = PackedPoint{{X[j], Y[j], Z[j], double(kind[j])}, {ux[j], uy[j], uz[j], 0.0}};
}

namespace {
#ifdef MPSPD_SIMD8
// AVX-512: eight list entries a block, read from their packed records and transposed into
// lanes (simd8.hpp), weights and sums in the lanes directly, with the pairs outside the
// support masked (a third of a wide row's entries): no row buffer and no compaction (whose
// compress stores bounded this loop). Entry q of a row goes to lane (q - b) mod 8; the tail
// block is padded with the row's own point (r = 0: left out, as coincident points are).
// The lanes are added in lane order at the end: a fixed order, the same for any thread count.
void laplacian_rows_simd8(const std::uint32_t* rows, const NeighborList& list, const PackedPoint* pts, double re,
                          double scale, std::int64_t n, double* lx, double* ly, double* lz) {
  const std::uint32_t* idx = list.index.data();
  const __m512d lim = _mm512_set1_pd(re * re), zero = _mm512_setzero_pd(), vre = _mm512_set1_pd(re);
  const __m512d c085 = _mm512_set1_pd(0.85), c015 = _mm512_set1_pd(0.15 * re), one = _mm512_set1_pd(1.0);
#pragma omp parallel for schedule(dynamic, 64)  // rows near walls are longer
  for (std::int64_t k = 0; k < n; ++k) {
    const std::uint32_t i = rows[k], b = list.start[k], e = list.start[k + 1];
    const Double4 pi = load4(pts[i].pos), vi = load4(pts[i].vel);
    const __m512d xi = _mm512_set1_pd(pi[0]), yi = _mm512_set1_pd(pi[1]), zi = _mm512_set1_pd(pi[2]);
    const __m512d ui = _mm512_set1_pd(vi[0]), vvi = _mm512_set1_pd(vi[1]), wi = _mm512_set1_pd(vi[2]);
    __m512d sx = zero, sy = zero, sz = zero;
    auto block = [&](const std::uint32_t* j, __mmask8 valid) {
      const Lanes8 p = load8(pts, j, 0), v = load8(pts, j, 4);
      const __m512d r2 = squared_length(_mm512_sub_pd(p.a, xi), _mm512_sub_pd(p.b, yi), _mm512_sub_pd(p.c, zi));
      // 0 < r2 < re2: coincident points carry no direction.
      const __mmask8 in = valid & _mm512_cmp_pd_mask(r2, lim, _CMP_LT_OQ) & _mm512_cmp_pd_mask(r2, zero, _CMP_NEQ_UQ);
      const __m512d r = _mm512_sqrt_pd(r2);
      const __m512d w = _mm512_sub_pd(_mm512_div_pd(vre, _mm512_fmadd_pd(c085, r, c015)), one);
      sx = _mm512_mask3_fmadd_pd(_mm512_sub_pd(v.a, ui), w, sx, in);
      sy = _mm512_mask3_fmadd_pd(_mm512_sub_pd(v.b, vvi), w, sy, in);
      sz = _mm512_mask3_fmadd_pd(_mm512_sub_pd(v.c, wi), w, sz, in);
    };
    std::uint32_t q = b;
    for (; q + 8 <= e; q += 8) block(idx + q, 0xff);
    if (q < e) {
      std::uint32_t tail[8];
      for (std::uint32_t l = 0; l < 8; ++l) tail[l] = q + l < e ? idx[q + l] : i;
      block(tail, __mmask8((1u << (e - q)) - 1u));
    }
    alignas(64) double lanes[3][8];
    _mm512_store_pd(lanes[0], sx), _mm512_store_pd(lanes[1], sy), _mm512_store_pd(lanes[2], sz);
    double t[3] = {0, 0, 0};
    for (int c = 0; c < 3; ++c)
      for (int l = 0; l < 8; ++l) t[c] += lanes[c][l];
    lx[k] = scale * t[0], ly[k] = scale * t[1], lz[k] = scale * t[2];
  }
}
#endif

// Without AVX-512, two passes per row: the pairs inside the support are kept (the distance
// test, unpredictable, does not branch) with their velocity differences in contiguous arrays,
// read one record at a time (two vector loads from one line; from six arrays the loop waited
// on their loads), then a pass over them computes the weights in SIMD (square roots and
// divisions over contiguous arrays, no gathers). Partial sums in SIMD lanes: a fixed order,
// the same for any thread count.
void laplacian_rows_portable(const std::uint32_t* rows, const NeighborList& list, const PackedPoint* pts, double re,
                             double scale, std::int64_t n, double* lx, double* ly, double* lz) {
  const std::uint64_t re2_bits = std::bit_cast<std::uint64_t>(re * re) - 1;
  const std::uint32_t* idx = list.index.data();
#pragma omp parallel
  {
    static thread_local std::vector<double> buf;  // grows to the longest row, then reused
#pragma omp for schedule(dynamic, 64)  // rows near walls are longer
    for (std::int64_t k = 0; k < n; ++k) {
      const std::uint32_t i = rows[k], b = list.start[k], e = list.start[k + 1];
      const std::size_t m = e - b;
      if (buf.size() < 4 * m) buf.resize(4 * m);
      double *R2 = buf.data(), *DU = R2 + m, *DV = DU + m, *DW = DV + m;
      const Double4 pi = load4(pts[i].pos), vi = load4(pts[i].vel);
      std::size_t t = 0;
      for (std::uint32_t q = b; q < e; ++q) {
        const PackedPoint& pj = pts[idx[q]];
        const Double4 d = load4(pj.pos) - pi, o = load4(pj.vel) - vi;
        const double r2 = squared_length(d[0], d[1], d[2]);
        R2[t] = r2, DU[t] = o[0], DV[t] = o[1], DW[t] = o[2];
        // 0 < r2 < re2 in one unsigned compare of the bits (r2 >= +0, where the bits order
        // like the values): fewer instructions in a loop bound by them.
        t += std::size_t(std::bit_cast<std::uint64_t>(r2) - 1 < re2_bits);
      }
      double sx = 0, sy = 0, sz = 0;
#pragma omp simd reduction(+ : sx, sy, sz)
      for (std::size_t s = 0; s < t; ++s) {
        const double r = std::sqrt(R2[s]);
        const double w = re / (0.85 * r + 0.15 * re) - 1.0;
        sx += DU[s] * w, sy += DV[s] * w, sz += DW[s] * w;
      }
      lx[k] = scale * sx, ly[k] = scale * sy, lz[k] = scale * sz;
    }
  }
}
}  // namespace

void vector_laplacian(const std::uint32_t* rows, const NeighborList& list, const LatticeConstants& kc,
                      const PackedPoint* pts, double* lx, double* ly, double* lz, std::size_t count, bool portable) {
  const std::int64_t n = std::int64_t(std::min(count, list.queries()));
  const double scale = 2.0 * kDim / (kc.n0 * kc.lambda);
#ifdef MPSPD_SIMD8
  if (!portable) return laplacian_rows_simd8(rows, list, pts, kc.re, scale, n, lx, ly, lz);
#endif
  (void)portable;
  laplacian_rows_portable(rows, list, pts, kc.re, scale, n, lx, ly, lz);
}

void vector_laplacian(const Cloud& c, const std::uint32_t* rows, const NeighborList& list,
                      const LatticeConstants& kc, const double* ux, const double* uy, const double* uz, double* lx,
                      double* ly, double* lz, std::size_t count) {
  std::vector<PackedPoint> pts;
  pack_points(c, ux, uy, uz, pts);
  vector_laplacian(rows, list, kc, pts.data(), lx, ly, lz, count);
}

}  // namespace mpspd::mps
