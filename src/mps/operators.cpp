#include "mps/operators.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cmath>
#include <vector>

namespace mpspd::mps {

namespace {
// Calls f(j, dx, dy, dz, r, w) for the neighbours of row k inside the support.
template <class F>
inline void for_pairs(const Cloud& c, const std::uint32_t* rows, const NeighborList& list, std::size_t k,
                      double re, F&& f) {
  const std::uint32_t i = rows[k];
  const double xi = c.x[i], yi = c.y[i], zi = c.z[i], re2 = re * re;
  for (std::uint32_t e = list.start[k]; e < list.start[k + 1]; ++e) {
    const std::uint32_t j = list.index[e];
    const double dx = c.x[j] - xi, dy = c.y[j] - yi, dz = c.z[j] - zi;
    const double r2 = dx * dx + dy * dy + dz * dz;
    if (r2 >= re2 || r2 == 0.0) continue;  // coincident points carry no direction
    const double r = std::sqrt(r2);
    f(j, dx, dy, dz, r, re / (0.85 * r + 0.15 * re) - 1.0);
  }
}
}  // namespace

void number_density(const Cloud& c, const std::uint32_t* rows, const NeighborList& list, double re, double* out,
                    std::size_t count) {
  const std::int64_t n = std::int64_t(std::min(count, list.queries()));
#pragma omp parallel for schedule(static)
  for (std::int64_t k = 0; k < n; ++k) {
    double s = 0;
    for_pairs(c, rows, list, k, re, [&](std::uint32_t, double, double, double, double, double w) { s += w; });
    out[k] = s;
  }
}

void asymmetry(const Cloud& c, const std::uint32_t* rows, const NeighborList& list, const LatticeConstants& kc,
               double* out, std::size_t count) {
  const std::int64_t n = std::int64_t(std::min(count, list.queries()));
  const double scale = kDim / kc.n0;
#pragma omp parallel for schedule(static)
  for (std::int64_t k = 0; k < n; ++k) {
    double fx = 0, fy = 0, fz = 0;
    for_pairs(c, rows, list, k, kc.re, [&](std::uint32_t, double dx, double dy, double dz, double r, double w) {
      const double s = w / r;
      fx += dx * s, fy += dy * s, fz += dz * s;
    });
    out[k] = scale * std::sqrt(fx * fx + fy * fy + fz * fz);
  }
}

void divergence(const Cloud& c, const std::uint32_t* rows, const NeighborList& list, const LatticeConstants& kc,
                const double* ux, const double* uy, const double* uz, double* out, std::size_t count) {
  const std::int64_t n = std::int64_t(std::min(count, list.queries()));
  const double scale = kDim / kc.n0;
#pragma omp parallel for schedule(static)
  for (std::int64_t k = 0; k < n; ++k) {
    const std::uint32_t i = rows[k];
    double s = 0;
    for_pairs(c, rows, list, k, kc.re, [&](std::uint32_t j, double dx, double dy, double dz, double r, double w) {
      s += ((ux[j] - ux[i]) * dx + (uy[j] - uy[i]) * dy + (uz[j] - uz[i]) * dz) * w / (r * r);
    });
    out[k] = scale * s;
  }
}

// Two passes per row, as vector_laplacian below: a branch-free gather of the pairs inside the
// support into contiguous arrays, then the weights in SIMD (a square root and two divisions a
// pair: scalar, they bounded the corrector). Partial sums in SIMD lanes: a fixed order for any
// thread count.
void gradient(const Cloud& c, const std::uint32_t* rows, const NeighborList& list, const LatticeConstants& kc,
              const double* phi, double* gx, double* gy, double* gz, std::size_t count, bool difference) {
  const std::int64_t n = std::int64_t(std::min(count, list.queries()));
  const double scale = kDim / kc.n0, re = kc.re, re2 = re * re;
  const double *X = c.x.data(), *Y = c.y.data(), *Z = c.z.data();
#pragma omp parallel
  {
    static thread_local std::vector<double> buf;  // grows to 5x the longest row, then reused
#pragma omp for schedule(static)
    for (std::int64_t k = 0; k < n; ++k) {
      const std::uint32_t i = rows[k], b = list.start[k], e = list.start[k + 1];
      const std::size_t m = e - b;
      if (buf.size() < 5 * m) buf.resize(5 * m);
      double *R2 = buf.data(), *DX = R2 + m, *DY = DX + m, *DZ = DY + m, *PH = DZ + m;
      const double xi = X[i], yi = Y[i], zi = Z[i], pi = phi[i];
      double pm = pi;
      std::size_t t = 0;
      for (std::uint32_t q = b; q < e; ++q) {
        const std::uint32_t j = list.index[q];
        const double dx = X[j] - xi, dy = Y[j] - yi, dz = Z[j] - zi;
        const double r2 = dx * dx + dy * dy + dz * dz;
        const bool in = (r2 < re2) & (r2 != 0.0);  // coincident points carry no direction
        R2[t] = r2, DX[t] = dx, DY[t] = dy, DZ[t] = dz, PH[t] = phi[j];
        pm = in ? std::min(pm, phi[j]) : pm;
        t += std::size_t(in);
      }
      const double off = difference ? -pm : pi;  // phi_j - min or phi_j + phi_i
      double sx = 0, sy = 0, sz = 0;
#pragma omp simd reduction(+ : sx, sy, sz)
      for (std::size_t q = 0; q < t; ++q) {
        const double r = std::sqrt(R2[q]);
        const double w = re / (0.85 * r + 0.15 * re) - 1.0;
        const double s = (PH[q] + off) * w / (r * r);
        sx += DX[q] * s, sy += DY[q] * s, sz += DZ[q] * s;
      }
      gx[k] = scale * sx, gy[k] = scale * sy, gz[k] = scale * sz;
    }
  }
}

void laplacian(const Cloud& c, const std::uint32_t* rows, const NeighborList& list, const LatticeConstants& kc,
               const double* phi, double* out, std::size_t count) {
  const std::int64_t n = std::int64_t(std::min(count, list.queries()));
  const double scale = 2.0 * kDim / (kc.n0 * kc.lambda);
#pragma omp parallel for schedule(static)
  for (std::int64_t k = 0; k < n; ++k) {
    const double pi = phi[rows[k]];
    double s = 0;
    for_pairs(c, rows, list, k, kc.re,
              [&](std::uint32_t j, double, double, double, double, double w) { s += (phi[j] - pi) * w; });
    out[k] = scale * s;
  }
}

}  // namespace mpspd::mps
