#!/usr/bin/python3
"""Compares the heave history of an external example (t, y, v, Fy rows)
with sphfsi's own run of the same plate as a rigid body
(loads/plate_motion.csv): the metric is the largest difference of the
heave over the run, relative to the largest heave of the reference, and
must not exceed the bound given.

usage: compare_heave.py MOTION.csv EXAMPLE.csv BOUND
"""
import sys

import numpy as np

ref = np.genfromtxt(sys.argv[1], delimiter=",", names=True)
ext = np.loadtxt(sys.argv[2], delimiter=",")
bound = float(sys.argv[3])
y_ref = ref["y"] - ref["y"][0]
# Both sample at the first step past each 5 ms; interpolate the example's
# rows onto the reference's times (their steps agree to round-off).
y_ext = np.interp(ref["t"], ext[:, 0], ext[:, 1])
err = np.max(np.abs(y_ext - y_ref)) / np.max(np.abs(y_ref))
print(f"heave: {len(ref)} rows, peak {np.max(y_ref):.6g} m (sphfsi) and {np.max(ext[:, 1]):.6g} m "
      f"(example); max difference {100 * err:.4f} % of the peak (bound {100 * bound:g} %)")
sys.exit(0 if err <= bound else 1)
