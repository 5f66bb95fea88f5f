#include "mps/kernel.hpp"

namespace mpspd::mps {

LatticeConstants lattice_constants(double r0, double re, int dim) {
  LatticeConstants c;
  c.re = re;
  const int m = int(std::ceil(re / r0)) + 1;
  const int mz = dim == 3 ? m : 0;
  double sum_w = 0, sum_wr2 = 0, fz = 0, fx = 0, fy = 0;
  for (int k = -mz; k <= mz; ++k)
    for (int j = -m; j <= m; ++j)
      for (int i = -m; i <= m; ++i) {
        if (i == 0 && j == 0 && k == 0) continue;
        const double r = r0 * std::sqrt(double(i * i + j * j + k * k));
        const double w = kernel_weight(r, re);
        if (w <= 0) continue;
        ++c.neighbours;
        sum_w += w;
        sum_wr2 += w * r * r;
        // Surface particle of the half-space below it (last axis <= 0): F collects r_ij/|r| w.
        const int up = dim == 3 ? k : j;
        if (up <= 0) {
          fx += r0 * i / r * w;
          fy += r0 * j / r * w;
          fz += r0 * (dim == 3 ? k : 0) / r * w;
        }
      }
  c.n0 = sum_w;
  c.lambda = sum_wr2 / sum_w;
  c.f0 = dim / c.n0 * std::sqrt(fx * fx + fy * fy + fz * fz);
  return c;
}

}  // namespace mpspd::mps
