#pragma once
// The MPS kernel of Zhang et al. (2014) and the constants every operator needs
// (n0, lambda, |F0|), computed once from the initial cubic lattice.
#include <cmath>

namespace mpspd::mps {

/// w(r) = re / (0.85 r + 0.15 re) - 1 for r < re, else 0. Finite at r = 0 (= 1/0.15 - 1),
/// which is what keeps close pairs from blowing up the PPE.
inline double kernel_weight(double r, double re) {
  return r < re ? re / (0.85 * r + 0.15 * re) - 1.0 : 0.0;
}

/// Lattice sums of one support radius, taken over the full neighbourhood of a lattice
/// point of spacing r0 in `dim` dimensions (dim 2 or 3).
struct LatticeConstants {
  double re = 0;       // support radius (m)
  double n0 = 0;       // particle number density sum_j w
  double lambda = 0;   // sum_j w r^2 / sum_j w (m^2)
  double f0 = 0;       // |F| of a particle on a flat free surface (lattice half-space z <= 0)
  int neighbours = 0;  // lattice points strictly inside re (the particle itself excluded)
};

/// n0, lambda and |F0| for support `re` on a cubic lattice of spacing `r0`.
LatticeConstants lattice_constants(double r0, double re, int dim = 3);

}  // namespace mpspd::mps
