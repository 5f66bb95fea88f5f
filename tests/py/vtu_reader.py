"""Read mpspd's ParaView output back with VTK's own reader (Debian python3-vtk9).

Tests and validation scripts import this module instead of parsing VTU files
themselves, so what they check is what ParaView sees.

    from vtu_reader import read_vtu, read_pvd
    for time, path in read_pvd("out/fluid.pvd"):
        d = read_vtu(path)           # d["points"] (N, 3), d["fields"]["pressure"] (N,), d["time"]
"""
import os
import xml.etree.ElementTree as ET

import numpy as np
import vtk
from vtk.util import numpy_support


def read_vtu(path):
    """Points, point-data fields and the TimeValue of one .vtu file.

    Returns dict(points=(N, 3) float64 array, fields={name: (N,) or (N, ncomp) array},
    time=float or None when the file has no TimeValue).
    """
    if not os.path.isfile(path):
        raise FileNotFoundError(path)
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    if reader.GetErrorCode() != 0:
        raise RuntimeError(f"VTK could not read {path} (error code {reader.GetErrorCode()})")
    grid = reader.GetOutput()
    n = grid.GetNumberOfPoints()
    if n > 0 and grid.GetPoints() is not None:
        points = numpy_support.vtk_to_numpy(grid.GetPoints().GetData()).reshape(n, 3)
    else:
        points = np.zeros((0, 3))
    fields = {}
    pd = grid.GetPointData()
    for k in range(pd.GetNumberOfArrays()):
        arr = pd.GetArray(k)
        fields[arr.GetName()] = numpy_support.vtk_to_numpy(arr)
    time = None
    fd = grid.GetFieldData()
    tv = fd.GetArray("TimeValue") if fd is not None else None
    if tv is not None and tv.GetNumberOfTuples() > 0:
        time = float(tv.GetValue(0))
    return dict(points=points, fields=fields, time=time)


def read_pvd(path):
    """The series of a .pvd file: [(time, path of the .vtu)], in file order.

    The .vtu paths are joined to the .pvd's folder, ready for read_vtu.
    """
    root = ET.parse(path).getroot()
    folder = os.path.dirname(os.path.abspath(path))
    return [(float(ds.get("timestep")), os.path.join(folder, ds.get("file")))
            for ds in root.iter("DataSet")]
