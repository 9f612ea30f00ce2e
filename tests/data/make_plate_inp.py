#!/usr/bin/python3
"""Writes plate2d.inp: the structural mesh of the loaded-plate test
(tests/integration/test_load_export.cpp), a plate 0.2 m x 0.02 m at
[0.1, 0.3] x [0.08, 0.10] in CalculiX's format: 20 x 2 squares, each split
into two CPE6 triangles (6-node, plane strain), node numbers from 1 on the
(2*20+1) x (2*2+1) grid of corners and midside nodes; node sets XMIN and
XMAX (the clamped ends) and MID (the mid-span nodes); element set EALL.

usage: make_plate_inp.py > plate2d.inp
"""
x0, x1, y0, y1, nx, ny = 0.1, 0.3, 0.08, 0.10, 20, 2
gx, gy = 2 * nx + 1, 2 * ny + 1


def nid(i, j):
    return 1 + j * gx + i


print("** plate2d.inp: written by make_plate_inp.py (see there)")
print("*NODE, NSET=NALL")
for j in range(gy):
    for i in range(gx):
        x = x0 + (x1 - x0) * i / (gx - 1)
        y = y0 + (y1 - y0) * j / (gy - 1)
        print(f"{nid(i, j)}, {x:.15g}, {y:.15g}")
print("*ELEMENT, TYPE=CPE6, ELSET=EALL")
e = 0
for cj in range(ny):
    for ci in range(nx):
        i, j = 2 * ci, 2 * cj
        bl, br, tr, tl = (i, j), (i + 2, j), (i + 2, j + 2), (i, j + 2)
        for a, b, c in ((bl, br, tr), (bl, tr, tl)):
            mid = lambda p, q: ((p[0] + q[0]) // 2, (p[1] + q[1]) // 2)
            ns = [a, b, c, mid(a, b), mid(b, c), mid(c, a)]
            e += 1
            print(f"{e}, " + ", ".join(str(nid(*p)) for p in ns))
for name, nodes in (("XMIN", [nid(0, j) for j in range(gy)]),
                    ("XMAX", [nid(gx - 1, j) for j in range(gy)]),
                    ("MID", [nid(nx, j) for j in range(gy)])):
    print(f"*NSET, NSET={name}")
    print(", ".join(map(str, nodes)))
