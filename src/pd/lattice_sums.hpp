#pragma once
// Sums over the full family of a lattice point (cubic lattice of spacing dx,
// horizon delta): what an interior particle sees. They set the bond-based
// micromodulus and the stable time step from the discrete lattice rather than
// from the continuum integrals (they differ by several percent at delta = 3 dx).
#include <cmath>

namespace mpspd::pd {

struct LatticeSums {
  int bonds = 0;          // family size (122 for delta = 3.015 dx)
  double length = 0;      // sum_b |xi| V_b
  double inv_length = 0;  // sum_b V_b / |xi|
  double weighted = 0;    // sum_b omega |xi|^2 V_b  (the interior weighted volume m)
};

inline LatticeSums lattice_sums(double dx, double delta) {
  LatticeSums s;
  const double V = dx * dx * dx;
  const int r = static_cast<int>(std::ceil(delta / dx));
  for (int i = -r; i <= r; ++i)
    for (int j = -r; j <= r; ++j)
      for (int k = -r; k <= r; ++k) {
        if (i == 0 && j == 0 && k == 0) continue;
        const double L = dx * std::sqrt(double(i * i + j * j + k * k));
        if (L >= delta) continue;
        const double w = (1 - L * L / (delta * delta)) * (1 - L * L / (delta * delta));
        ++s.bonds;
        s.length += L * V;
        s.inv_length += V / L;
        s.weighted += w * L * L * V;
      }
  return s;
}

}  // namespace mpspd::pd
