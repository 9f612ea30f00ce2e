#!/usr/bin/python3
"""Is the water in front of the Yeh-Petroff column hydrostatic?

For each frame and each strip of the channel (in front of the column's
upstream face, y 0.26-0.34 m, and further upstream), prints the depth of
water the strip holds by its fluid particle count (count x dp^3 / strip
area: the water column's weight per area over rho0 g, bubbles and spray
included), the mean pressure of its bottom fluid layer (z < 1.5 dp), and the
pressure that layer would carry under the weight of the water above it,
rho0 g (depth - z). A bottom pressure well under that means the water there
is held up by something other than the pressure (or is accelerating
downwards). Reads the frames `sphfsi run` writes; uses Debian's
python3-numpy:
    /usr/bin/python3 scripts/face_pressure.py output/yeh_petroff3d 0.01 16
"""
import os

from standoff import frame_args, read_vtp

RHO0_G = 1000.0 * 9.81
STRIPS = [  # (label, x0, x1, y0, y1) [m]
    ("face 0-3 cm", 0.87, 0.90, 0.26, 0.34),
    ("6-10 cm upstream", 0.80, 0.84, 0.26, 0.34),
    ("x 0.6-0.7 m", 0.60, 0.70, 0.10, 0.50),
]


def main():
    a, frames = frame_args(__doc__)
    dp = a.spacing
    for fr, path in frames:
        d = read_vtp(path)
        x, p, fluid = d["Points"], d["pressure"], d["kind"] == 0
        print(f"frame {fr} ({os.path.basename(path)})")
        for label, x0, x1, y0, y1 in STRIPS:
            s = fluid & (x[:, 0] >= x0) & (x[:, 0] < x1) & (x[:, 1] >= y0) & (x[:, 1] < y1)
            depth = s.sum() * dp**3 / ((x1 - x0) * (y1 - y0))
            bottom = s & (x[:, 2] < 1.5 * dp)
            if not bottom.any():
                print(f"  {label:18s} depth {depth:.3f} m, no bottom layer")
                continue
            pb, zb = p[bottom].mean(), x[bottom, 2].mean()
            weight = RHO0_G * (depth - zb)
            print(f"  {label:18s} depth {depth:.3f} m, bottom layer {pb:6.0f} Pa, "
                  f"weight above it {weight:6.0f} Pa ({(pb / weight - 1) * 100:+.0f} %)")


if __name__ == "__main__":
    main()
