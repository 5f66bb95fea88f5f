"""validation/coupling/detachment.py on a synthetic PD column (4 x 3 x 20 particles, the lowest
3 layers held): undeformed it is attached; with the part above layer 10 lifted by two spacings
every bond across that plane is stretched beyond s0 and the column is detached, the clamp's
piece holding the 10 lowest layers; lifted by a tenth of a spacing (stretch below s0) it stays
attached.

Run by CTest as: /usr/bin/python3 test_detachment.py <path-to-mpspd> <source-dir>.
"""
import os
import sys

import numpy as np
from scipy.spatial import cKDTree


def main():
    sys.path.insert(0, os.path.join(sys.argv[2], "validation", "coupling"))
    import detachment as dt
    dx, s0 = 1.0e-3, 0.127
    ijk = np.array([(i, j, k) for i in range(4) for j in range(3) for k in range(20)], float)
    x0 = (ijk + 0.5) * dx
    pairs = cKDTree(x0).query_pairs(3.015 * dx, output_type="ndarray")
    held = ijk[:, 2] < 3
    top = int(np.argmax(x0[:, 2]))
    failures = []
    for lift, want in ((0.0, False), (0.1 * dx, False), (2 * dx, True)):
        x = x0.copy()
        x[ijk[:, 2] >= 10, 2] += lift
        d, n_clamp, n_top = dt.detached(dt.pieces(x0, x, pairs, s0), held, top)
        n_below = int(np.sum(ijk[:, 2] < 10))
        if d != want:
            failures.append("lift %g m: detached = %s (expected %s)" % (lift, d, want))
        if want and (n_clamp != n_below or n_top != len(x0) - n_below):
            failures.append("lift %g m: pieces %d / %d (expected %d / %d)" % (lift, n_clamp, n_top, n_below, len(x0) - n_below))
        if not want and n_clamp != len(x0):
            failures.append("lift %g m: %d particles on the clamp (expected all %d)" % (lift, n_clamp, len(x0)))
    for f in failures:
        print("FAIL", f)
    print("ok" if not failures else "%d failure(s)" % len(failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
