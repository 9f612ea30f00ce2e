#!/usr/bin/python3
"""How far the flowing water stands off the Yeh-Petroff column and bed.

Reads frames (the .vtp files `sphfsi run` writes: appended, base64, zlib)
and prints, per frame, the gap between the column's upstream face
(x = 0.90 m) and the nearest fluid particle centre in front of its middle
(y 0.26-0.34 m, z 0.02-0.06 m), and the 5th percentile of the fluid
particles' height over the bed upstream (x 0.5-0.8 m, z < 5 cm), both also
in particle spacings. At rest the first fluid layer sits dp/2 off a wall.
Uses Debian's python3-numpy:
    /usr/bin/python3 scripts/standoff.py output/yeh_petroff3d 0.01 8 12
"""
import argparse
import base64
import glob
import os
import re
import struct
import zlib

import numpy as np


def read_vtp(path):
    raw = open(path, "rb").read()
    i = raw.index(b"<AppendedData")
    data = raw[raw.index(b"_", i) + 1:]
    head = raw[:i].decode()
    out = {}
    pat = (r'<DataArray type="(\w+)" Name="(\w+)"(?: NumberOfComponents="(\d+)")? '
           r'format="appended".*?offset="(\d+)"')
    types = {"Float64": "<f8", "Float32": "<f4", "Int32": "<i4", "Int64": "<i8"}
    for m in re.finditer(pat, head):
        typ, name, nc, off = m.group(1), m.group(2), int(m.group(3) or 1), int(m.group(4))
        nb = struct.unpack("<III", base64.b64decode(data[off:off + 16]))[0]
        hb = ((3 + nb) * 4 + 2) // 3 * 4  # the header, base64 on its own
        sizes = struct.unpack("<%dI" % (3 + nb), base64.b64decode(data[off:off + hb]))[3:]
        comp = base64.b64decode(data[off + hb:off + hb + (sum(sizes) + 2) // 3 * 4])
        buf, p = b"", 0
        for c in sizes:
            buf += zlib.decompress(comp[p:p + c])
            p += c
        a = np.frombuffer(buf, dtype=types[typ])
        out[name] = a.reshape(-1, nc) if nc > 1 else a
    return out


def frame_args(doc):
    """Parses `RUN SPACING FRAME...` (the command line of the frame scripts)
    and returns the arguments and the (frame index, .vtp path) pairs asked."""
    ap = argparse.ArgumentParser(description=doc.split("\n")[0])
    ap.add_argument("run")
    ap.add_argument("spacing", type=float)
    ap.add_argument("frames", type=int, nargs="+")
    a = ap.parse_args()
    files = sorted(glob.glob(os.path.join(a.run, "frames", "*.vtp")))
    if not files:
        raise SystemExit(f"{a.run}: no frames/*.vtp")
    for fr in a.frames:
        if not 0 <= fr < len(files):
            raise SystemExit(f"{a.run}: frame {fr} asked, {len(files)} written")
    return a, [(fr, files[fr]) for fr in a.frames]


def main():
    a, frames = frame_args(__doc__)
    for fr, path in frames:
        d = read_vtp(path)
        x, fluid = d["Points"], d["kind"] == 0
        face = fluid & (x[:, 1] > 0.26) & (x[:, 1] < 0.34) & (x[:, 2] > 0.02) & (x[:, 2] < 0.06) \
            & (x[:, 0] < 0.9) & (x[:, 0] > 0.85)
        bed = fluid & (x[:, 0] > 0.5) & (x[:, 0] < 0.8) & (x[:, 2] < 0.05)
        if not face.any() or not bed.any():
            print("frame %d: no water at the face or over the bed" % fr)
            continue
        gap = 0.9 - x[face, 0].max()
        low = np.percentile(x[bed, 2], 5)
        print("frame %d: face gap %.4f m (%.2f dp), bed 5th percentile %.4f m (%.2f dp)"
              % (fr, gap, gap / a.spacing, low, low / a.spacing))


if __name__ == "__main__":
    main()
