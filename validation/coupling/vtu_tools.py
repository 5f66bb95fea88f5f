"""Helpers that read a run's VTU frames (vtk module of /usr/bin/python3)."""
import glob
import os

import numpy as np
from scipy.spatial import cKDTree
import vtk
from vtk.util.numpy_support import vtk_to_numpy


def read(path):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    o = r.GetOutput()
    x = vtk_to_numpy(o.GetPoints().GetData()) if o.GetNumberOfPoints() else np.zeros((0, 3))
    fields = {}
    pd = o.GetPointData()
    for i in range(pd.GetNumberOfArrays()):
        fields[pd.GetArrayName(i)] = vtk_to_numpy(pd.GetArray(i))
    return x, fields


def frames(run, body):
    return sorted(glob.glob(os.path.join(run, "vtu", "%s_*.vtu" % body)))


def frame_time(run, body):
    """time of each frame from the .pvd file"""
    import re
    try:
        txt = open(os.path.join(run, "%s.pvd" % body)).read()
    except OSError:
        return {}
    return {os.path.basename(f): float(t) for t, f in re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', txt)}


def spacing(x):
    d, _ = cKDTree(x).query(x, k=2)
    return float(np.median(d[:, 1]))


def fluid_inside_structure(run, body, fill=0.75):
    """For each frame: (time, number of fluid particles inside the body). A fluid particle is
    inside when the PD particles within 2 dx of it number more than `fill` times those
    around the body's most surrounded particle (a point of a face has about half), and its
    nearest PD particle is closer than dx: the body's current configuration, cracks
    included (a crack has no PD particles in it). None if the run wrote no frames."""
    ff, fb = frames(run, "fluid"), frames(run, body)
    if not ff or not fb:
        return None
    times = frame_time(run, "fluid")
    out = []
    dx = None
    for a, b in zip(ff, fb):
        xf, _ = read(a)
        xs, _ = read(b)
        if len(xf) == 0 or len(xs) == 0:
            continue
        if dx is None:
            dx = spacing(xs)
        tree = cKDTree(xs)
        full = max(len(n) for n in tree.query_ball_point(xs, 2 * dx))
        near, _ = tree.query(xf, k=1, distance_upper_bound=dx)
        cand = np.where(np.isfinite(near))[0]
        n = 0
        if len(cand):
            counts = np.array([len(c) for c in tree.query_ball_point(xf[cand], 2 * dx)])
            n = int(np.sum(counts > fill * full))
        out.append((times.get(os.path.basename(a), float("nan")), n))
    return out
