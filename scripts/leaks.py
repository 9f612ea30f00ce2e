#!/usr/bin/python3
"""Where the water has got into the walls: fluid particles past a wall surface.

For each frame of a run (the .vtp files `sphfsi run` writes), counts the
fluid particle centres that lie outside the inner box of each `shape =
"tank"` wall of the case, per face (x-, x+, y-, y+, and the bed z- in 3D,
y- in 2D), and inside each `shape = "block"` wall and each box body (at
its initial place: for fixed bodies), and how far the deepest of them is
past the surface. A particle `lost through the domain`
has left the frames altogether and is not counted here; `sphfsi run`
reports those. Uses Debian's python3 (tomllib) and python3-numpy:
    /usr/bin/python3 scripts/leaks.py data/cases/yeh_petroff3d.toml output/yeh_petroff3d
    /usr/bin/python3 scripts/leaks.py CASE RUN 8 14      (frames 8 and 14 only)
"""
import argparse
import glob
import os
import sys
import tomllib

import numpy as np
from face_pressure import frame_times
from standoff import read_vtp

FLUID = 0  # the `kind` of a fluid particle in the frames


def boxes(case):
    """(tanks, solids): the tank walls' inner boxes and the block walls' and
    box bodies' boxes, each (label, min, max) with dimension-long lists."""
    dim = case["case"]["dimension"]
    tanks, solids = [], []
    for k, w in enumerate(case.get("wall", [])):
        entry = (f"wall[{k}]", w["min"][:dim], w["max"][:dim])
        (tanks if w["shape"] == "tank" else solids).append(entry)
    for b in case.get("body", []):
        if b.get("shape") == "box":
            solids.append((f"body {b['name']}", b["min"][:dim], b["max"][:dim]))
    return dim, tanks, solids


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("case", help="the case file the run was made from")
    ap.add_argument("run", help="the run's output directory")
    ap.add_argument("frames", type=int, nargs="*", help="frame indices (default: all)")
    a = ap.parse_args()
    try:
        with open(a.case, "rb") as f:
            case = tomllib.load(f)
    except (OSError, tomllib.TOMLDecodeError) as e:
        sys.exit(f"{a.case}: {e}")
    dim, tanks, solids = boxes(case)
    files = sorted(glob.glob(os.path.join(a.run, "frames", "*.vtp")))
    if not files:
        sys.exit(f"{a.run}: no frames/*.vtp")
    for fr in a.frames:
        if not 0 <= fr < len(files):
            sys.exit(f"{a.run}: frame {fr} asked, {len(files)} written")
    times = frame_times(a.run)
    axes = "xyz"[:dim]
    for fr in a.frames or range(len(files)):
        path = files[fr]
        d = read_vtp(path)
        x = d["Points"][d["kind"] == FLUID][:, :dim]
        parts, depth = [], np.zeros(len(x))
        for label, lo, hi in tanks:
            faces = []
            for ax in range(dim):
                past = np.maximum(lo[ax] - x[:, ax], x[:, ax] - hi[ax] if ax < dim - 1 else 0.0)
                depth = np.maximum(depth, past)
                below, above = int((x[:, ax] < lo[ax]).sum()), int((x[:, ax] > hi[ax]).sum())
                name = "bed" if ax == dim - 1 else f"{axes[ax]}-"
                faces.append(f"{name} {below}")
                if ax < dim - 1:
                    faces.append(f"{axes[ax]}+ {above}")
            parts.append(f"{label}: " + ", ".join(faces))
        for label, lo, hi in solids:
            inside = np.all((x > np.array(lo)) & (x < np.array(hi)), axis=1)
            into = np.min(np.minimum(x - np.array(lo), np.array(hi) - x), axis=1)
            depth = np.maximum(depth, np.where(inside, into, 0.0))
            parts.append(f"in {label} {int(inside.sum())}")
        t = times.get(os.path.basename(path))
        print(f"frame {fr:3d}  t = {'?' if t is None else f'{t:.3f}'} s  {len(x)} fluid;  "
              + ";  ".join(parts) + f";  deepest {1000 * depth.max():.1f} mm")


if __name__ == "__main__":
    main()
