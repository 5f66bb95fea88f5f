"""validation/coupling/baffle_load.py's sums on synthetic particles: the force and moment over
the free particles, the momentum flux of a uniform stream through a plane (exactly
(rho u^2 + p) A on a lattice whose slab holds two layers), and the beam moment at s0.

Run by CTest as: /usr/bin/python3 test_baffle_load.py <path-to-mpspd> <source-dir>.
"""
import os
import sys

import numpy as np


def main():
    sys.path.insert(0, os.path.join(sys.argv[2], "validation", "coupling"))
    import baffle_load as bl
    failures = []

    # a column of 10 particles at z0 = 0.005 ... 0.095 m, 1 N each in x; the lowest two clamped
    z0 = (np.arange(10) + 0.5) * 0.01
    x0 = np.stack([np.zeros(10), np.zeros(10), z0], axis=1)
    force = np.zeros((10, 3))
    force[:, 0] = 1.0
    force[:2, 0] = -50.0  # the clamp's reaction: not the fluid's load
    free = z0 > 0.02
    fx, m = bl.load_on_body(x0, force, free)
    if abs(fx - 8.0) > 1e-12 or abs(m - np.sum(z0[2:])) > 1e-12:
        failures.append("load_on_body: %g N, %g N m (expected 8, %g)" % (fx, m, np.sum(z0[2:])))

    # uniform stream u = 2 m/s, p = 300 Pa, on a lattice of spacing dp; plane at x = 10 dp
    dp, rho, u, p = 0.004, 1000.0, 2.0, 300.0
    ijk = np.array([(i, j, k) for i in range(20) for j in range(15) for k in range(25)], float)
    x = (ijk + 0.5) * dp
    v = np.zeros_like(x)
    v[:, 0] = u
    pr = np.full(len(x), p)
    # the shadow y in [2 dp, 12 dp], z in [0, 20 dp]: particle centres 2.5 ... 11.5 and 0.5 ... 19.5
    flux = bl.momentum_flux(x, v, pr, 10 * dp, 2 * dp, (2 * dp, 0.0), (12 * dp, 20 * dp), rho, dp)
    area = (10 * dp) * (20 * dp)
    want = (rho * u * u + p) * area
    if abs(flux - want) > 1e-9 * want:
        failures.append("momentum_flux: %g N (expected %g)" % (flux, want))

    # beam: M c / (E I) = s0
    s0, E, b, h, c = 0.127, 1e6, 0.04, 0.012, 0.00525
    ms0 = bl.moment_at_s0(s0, E, b, h, c)
    if abs(ms0 * c / (E * b * h**3 / 12) - s0) > 1e-12:
        failures.append("moment_at_s0: %g N m" % ms0)

    for f in failures:
        print("FAIL", f)
    print("ok" if not failures else "%d failure(s)" % len(failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
