#!/usr/bin/python3
"""Split the fluid's pressure force on a body into its parts, frame by frame.

The force on a body is the pair sum of eq. (6) over its particles b and
their fluid neighbours f (docs/method.md):

  F = -sum_b sum_f m_b m_f (p_b / rho_b^2 + p_f / rho_f^2) grad_b W_bf.

This script recomputes it from a run's frames (positions, pressure,
density, kind, body) and prints, per frame, the part carried by the body
particles' pressure (the p_b term) and by the fluid's (the p_f term), and
for each the part a uniform pressure would give (its mean times the
geometric sum of m m grad W / rho^2): what the arrangement of the
particles alone makes of the ambient pressure. The rest is the pressure's
variation over the body.

Cubic spline kernel only, masses rho0 dp^dim (as sphfsi sets them).
Usage: body_pairs.py RUN --body N --dp DP [--h-factor 1.3] [--rho0 1000]
Needs Debian's python3-numpy and python3-scipy.
"""
import argparse
import math
import os
import sys

import numpy as np
from scipy.spatial import cKDTree

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import series  # noqa: E402


def kernel_gradient_factor(r, h, dim):
    """(dW/dr) / r of the cubic spline with support 2h."""
    sigma = 10.0 / (7.0 * math.pi * h * h) if dim == 2 else 1.0 / (math.pi * h ** 3)
    q = r / h
    dw = np.where(q < 1.0, -3.0 * q + 2.25 * q * q,
                  np.where(q < 2.0, -0.75 * (2.0 - q) ** 2, 0.0)) * sigma / h
    return dw / np.maximum(r, 1e-300)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run")
    ap.add_argument("--body", type=int, required=True, help="body index (the frames' body array)")
    ap.add_argument("--dp", type=float, required=True)
    ap.add_argument("--h-factor", type=float, default=1.3)
    ap.add_argument("--rho0", type=float, default=1000.0)
    a = ap.parse_args()
    series.require_run(a.run)
    dim = series.run_dimension(a.run)
    h = a.h_factor * a.dp
    m = a.rho0 * a.dp ** dim
    frames = series.frame_files(a.run)
    if not frames:
        raise SystemExit(f"{a.run}: no frames")
    print("t, F (pairs), body part = uniform + variation, fluid part = uniform + variation  [N or N/m, x y (z)]")
    for path in frames:
        t = series.read_array(path, "TimeValue")[0]
        x = np.asarray(series.read_points(path)).reshape(-1, 3)[:, :dim]
        p = np.asarray(series.read_array(path, "pressure"))
        rho = np.asarray(series.read_array(path, "density"))
        kind = np.asarray(series.read_array(path, "kind"))
        body = np.asarray(series.read_array(path, "body"))
        b = np.where(body == a.body)[0]
        f = np.where(kind == 0)[0]
        if len(b) == 0:
            raise SystemExit(f"{path}: no particle of body {a.body}")
        near = cKDTree(x[f]).query_ball_point(x[b], 2.0 * h)
        fb, ff, gb, gf = (np.zeros(dim) for _ in range(4))
        pb_w, w_b = [], []
        for ib, js in zip(b, near):
            if not js:
                continue
            js = f[np.asarray(js, dtype=int)]
            d = x[ib] - x[js]
            g = kernel_gradient_factor(np.sqrt((d * d).sum(1)), h, dim)[:, None] * d
            gb_i = -(m * m / rho[ib] ** 2 * g).sum(0)
            gf_i = -(m * m / rho[js][:, None] ** 2 * g).sum(0)
            gb += gb_i
            gf += gf_i
            fb += p[ib] * gb_i
            ff += -(m * m * (p[js] / rho[js] ** 2)[:, None] * g).sum(0)
            pb_w.append(p[ib])
            w_b.append(np.abs(gb_i).sum())
        pb_mean = np.average(pb_w, weights=w_b)
        # The fluid within 2h of the body's particles, each once.
        nf = np.unique(np.concatenate([np.asarray(js, dtype=int) for js in near if js]))
        pf_mean = p[f[nf]].mean()
        fmt = lambda v: " ".join(f"{c:8.3f}" for c in v)  # noqa: E731
        print(f"t = {t:.4f}: F {fmt(fb + ff)} | body {fmt(pb_mean * gb)} + {fmt(fb - pb_mean * gb)}"
              f" | fluid {fmt(pf_mean * gf)} + {fmt(ff - pf_mean * gf)}"
              f"  (mean p: body {pb_mean:.0f} Pa, fluid {pf_mean:.0f} Pa)")


if __name__ == "__main__":
    main()
