#!/usr/bin/python3
"""Reads back every VTU and PVD the tests wrote: meshio must load each VTU, PVD times must parse."""
import sys
import pathlib
import xml.etree.ElementTree as ET

import meshio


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
        except Exception as e:  # noqa: BLE001
            print(f"check_outputs: {f}: {e}")
            bad += 1
    print(f"check_outputs: {len(vtus)} VTU and {len(pvds)} PVD files read back, {bad} bad")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "build/test_out"))
