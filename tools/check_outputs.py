#!/usr/bin/python3
"""Reads back every VTU and PVD the tests wrote: meshio must load each VTU, PVD times must parse, and
within a disc series the fields must belong to the positions: points - displacement_m of each disc id
is its reference position (the state the shake started from), the same in every snapshot that has a
displacement field (the pack and settle snapshots carry zeros). A snapshot whose fields were gathered
in another disc order fails this."""
import sys
import pathlib
import xml.etree.ElementTree as ET

import meshio
import numpy as np


def series_consistent(pvd, tree):
    """Reference positions (points - displacement) per disc id agree across the series' snapshots with displacements."""
    ref = None
    for ds in tree.iter("DataSet"):
        m = meshio.read(pvd.parent / ds.get("file"))
        if "id" not in m.point_data or "displacement_m" not in m.point_data:
            return
        if not np.any(np.asarray(m.point_data["displacement_m"])):
            continue
        ids = np.asarray(m.point_data["id"]).astype(int).ravel()
        x0 = np.asarray(m.points)[:, :2] - np.asarray(m.point_data["displacement_m"])[:, :2]
        cur = dict(zip(ids.tolist(), map(tuple, x0)))
        if ref is None:
            ref = cur
            continue
        common = [i for i in cur if i in ref]
        if not common:
            continue
        err = max(max(abs(cur[i][0] - ref[i][0]), abs(cur[i][1] - ref[i][1])) for i in common)
        if err > 1e-6:
            raise ValueError(f"{ds.get('file')}: points - displacement differ from the series' reference by {err:.3g} m "
                             "(fields and positions in different disc orders?)")


def main(root):
    root = pathlib.Path(root)
    vtus = sorted(root.rglob("*.vtu"))
    pvds = sorted(root.rglob("*.pvd"))
    bad = 0
    for f in vtus:
        try:
            m = meshio.read(f)
            if len(m.points) == 0:
                raise ValueError("no points")
        except Exception as e:  # noqa: BLE001
            print(f"check_outputs: {f}: meshio cannot read it: {e}")
            bad += 1
    for f in pvds:
        try:
            tree = ET.parse(f)
            times = [float(ds.get("timestep")) for ds in tree.iter("DataSet")]
            if any(b < a for a, b in zip(times, times[1:])):
                raise ValueError("times are not increasing")
            for ds in tree.iter("DataSet"):
                if not (f.parent / ds.get("file")).exists():
                    raise ValueError(f"missing {ds.get('file')}")
            series_consistent(f, tree)
        except Exception as e:  # noqa: BLE001
            print(f"check_outputs: {f}: {e}")
            bad += 1
    print(f"check_outputs: {len(vtus)} VTU and {len(pvds)} PVD files read back, {bad} bad")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "build/test_out"))
