#pragma once
// The interpolation kernel of KFBI (paper eqs 26-28 leave W open): Wendland's C2
// function in 3D, W(q) = (1 - q)^4 (1 + 4 q) for q = r / r_ei < 1, else 0.
// Smooth (its derivative vanishes at q = 0 and q = 1, so weights do not jump as
// particles cross the support edge), positive, compact, and free of the MPS
// kernel's peak at r = 0 that would let the nearest particle dominate. Its
// normalisation constant is left out: every sum that uses it is normalised.
namespace mpspd::coupling {

inline double kernel_weight(double r, double radius) {
  const double q = r / radius;
  if (q >= 1) return 0;
  const double t = 1 - q, t2 = t * t;
  return t2 * t2 * (1 + 4 * q);
}

}  // namespace mpspd::coupling
