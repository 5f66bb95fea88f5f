#!/usr/bin/env python3
"""When a PD body comes off its clamp, from the VTU frames alone:
    /usr/bin/python3 validation/coupling/detachment.py RUN_DIR [BODY] [--horizon-factor 3.015]

The frames hold each particle's damage, not which of its bonds are broken; but under the
critical-stretch criterion a bond whose stretch is above s0 now is broken (breaking is
irreversible), and a particle with damage 1 has lost all its bonds. Bonds are rebuilt from
x0 = x - displacement within the horizon; in each frame the bonds that may still be intact are
those with stretch <= s0 between two particles of damage < 1 (a broken bond pressed shut again
counts here as intact). The body is detached in a frame when, in the graph of those bonds, no
particle held by the clamp (bc != 0) is connected to the particle of the body's highest point
at the start (the top of the baffle): a certain separation, never a false one; a crack that
has closed again under compression may hide it.
Prints per frame: t, detached or not, the particles connected to the clamp, and those in the
top's piece; then the first frame in which it is detached."""
import argparse
import os
import sys

import numpy as np
import yaml
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vtu_tools  # noqa: E402


def pieces(x0, x, pairs, s0, damage=None):
    """component label of each particle in the graph of the bonds with stretch <= s0 (and, with
    `damage`, between particles of damage < 1)"""
    i, j = pairs[:, 0], pairs[:, 1]
    st = np.linalg.norm(x[j] - x[i], axis=1) / np.linalg.norm(x0[j] - x0[i], axis=1) - 1.0
    keep = st <= s0
    if damage is not None:
        keep &= (damage[i] < 1) & (damage[j] < 1)
    n = len(x0)
    g = coo_matrix((np.ones(int(keep.sum())), (i[keep], j[keep])), shape=(n, n))
    return connected_components(g, directed=False)[1]


def detached(labels, held, top):
    """(detached, particles connected to the held ones, particles in the top's piece)"""
    clamp_labels = np.unique(labels[held])
    on_clamp = np.isin(labels, clamp_labels)
    top_piece = labels == labels[top]
    return (not bool(on_clamp[top])), int(on_clamp.sum()), int(top_piece.sum())


def history(run, body, horizon_factor=3.015):
    """[(t, detached, n on the clamp, n in the top's piece)]"""
    case = yaml.safe_load(open(os.path.join(run, "case.yaml")))
    s = next(b for b in case["structures"] if b.get("name") == body)
    delta = float(s.get("horizon_factor", horizon_factor)) * float(s["spacing"])
    s0 = float(s["material"]["critical_stretch"])
    times = vtu_tools.frame_time(run, body)
    out, pairs, top = [], None, None
    for f in vtu_tools.frames(run, body):
        x, fields = vtu_tools.read(f)
        x0 = x - fields["displacement"]
        if pairs is None:
            pairs = cKDTree(x0).query_pairs(delta * (1 + 1e-9), output_type="ndarray")
            top = int(np.argmax(x0[:, 2]))
        held = fields["bc"] != 0
        d, n_clamp, n_top = detached(pieces(x0, x, pairs, s0, fields.get("damage")), held, top)
        out.append((times.get(os.path.basename(f), float("nan")), d, n_clamp, n_top))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    ap.add_argument("run")
    ap.add_argument("body", nargs="?", default="baffle")
    ap.add_argument("--horizon-factor", type=float, default=3.015)
    a = ap.parse_args()
    rows = history(a.run, a.body, a.horizon_factor)
    if not rows:
        print(f"{a.run}: no VTU frames of '{a.body}'", file=sys.stderr)
        return 2
    for t, d, nc, nt in rows:
        print("t = %.4f s  %s  on the clamp %d, top's piece %d" % (t, "detached" if d else "attached", nc, nt))
    first = next((t for t, d, _, _ in rows if d), None)
    print("first detached frame: %s" % ("t = %.4f s" % first if first is not None else "none"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
