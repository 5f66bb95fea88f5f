#pragma once
// Eight packed point records (PackedPoint, operators.hpp) at once where the build targets
// AVX-512: the list loops read a neighbour's record with one load of one cache line and
// transpose eight of them into lanes (x0..x7, y0..y7, ...) with permutes, instead of eight
// gathers (slower than scalar loads on the CPUs measured, docs/performance.md) or a scalar
// loop (bound by its instruction count: about 25 a list entry).
#include <cmath>
#include <cstdint>

#include "mps/operators.hpp"

// MPSPD_NO_SIMD8: the scalar loops only (to compare the two paths in one build's code).
#if defined(__AVX512F__) && defined(__AVX512VL__) && !defined(MPSPD_NO_SIMD8)
// g++ 12 warns that the intrinsics' own undefined start values may be used (they are not):
// a false positive reported inside the header, silenced there only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop
#define MPSPD_SIMD8 1
#endif

namespace mpspd::mps {
/// r^2 = fma(dz, dz, fma(dy, dy, dx * dx)), spelled out: left to the compiler, the contraction
/// of `dx * dx + dy * dy + dz * dz` differs between loops (a different last bit), and the SIMD
/// and the scalar loops of a row must keep the same pairs with the same bits. (Plain where the
/// target has no FMA: std::fma would be a library call there.)
inline double squared_length(double dx, double dy, double dz) {
#ifdef __FMA__
  return std::fma(dz, dz, std::fma(dy, dy, dx * dx));
#else
  return dx * dx + dy * dy + dz * dz;
#endif
}

#ifdef MPSPD_SIMD8
/// Lanes of eight records' four doubles at `offset` (0: position and kind, 4: velocity).
struct Lanes8 {
  __m512d a, b, c, d;
};

/// The records of the points j[0..7], doubles offset..offset+3 of each, transposed.
inline Lanes8 load8(const PackedPoint* pts, const std::uint32_t* j, int offset) {
  auto pair = [&](int k) {
    const double* p0 = reinterpret_cast<const double*>(pts + j[k]) + offset;
    const double* p1 = reinterpret_cast<const double*>(pts + j[k + 1]) + offset;
    return _mm512_insertf64x4(_mm512_zextpd256_pd512(_mm256_load_pd(p0)), _mm256_load_pd(p1), 1);
  };
  const __m512d r01 = pair(0), r23 = pair(2), r45 = pair(4), r67 = pair(6);
  // r01 = [a0 b0 c0 d0 a1 b1 c1 d1]: a0..a3 b0..b3 from r01, r23, then 128-bit halves combined.
  const __m512i ia = _mm512_set_epi64(13, 9, 5, 1, 12, 8, 4, 0), ic = _mm512_set_epi64(15, 11, 7, 3, 14, 10, 6, 2);
  const __m512d ab0 = _mm512_permutex2var_pd(r01, ia, r23), ab1 = _mm512_permutex2var_pd(r45, ia, r67);
  const __m512d cd0 = _mm512_permutex2var_pd(r01, ic, r23), cd1 = _mm512_permutex2var_pd(r45, ic, r67);
  return {_mm512_shuffle_f64x2(ab0, ab1, 0x44), _mm512_shuffle_f64x2(ab0, ab1, 0xEE),
          _mm512_shuffle_f64x2(cd0, cd1, 0x44), _mm512_shuffle_f64x2(cd0, cd1, 0xEE)};
}

/// r^2 of eight differences, rounded as the scalar squared_length.
inline __m512d squared_length(__m512d dx, __m512d dy, __m512d dz) {
  return _mm512_fmadd_pd(dz, dz, _mm512_fmadd_pd(dy, dy, _mm512_mul_pd(dx, dx)));
}

/// Appends the lanes of v selected by `keep` to out (in lane order); out has 8 doubles of room.
inline void append(double* out, __mmask8 keep, __m512d v) { _mm512_storeu_pd(out, _mm512_maskz_compress_pd(keep, v)); }
#endif
}  // namespace mpspd::mps
