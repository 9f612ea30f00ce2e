#!/usr/bin/python3
"""Wall pressure of a dam break against the experiment's wall sensors.

    /usr/bin/python3 scripts/wall_pressure.py buchner  RUN [RUN...]
    /usr/bin/python3 scripts/wall_pressure.py lobovsky RUN [RUN...]

`buchner`: runs of data/cases/buchner2d.toml against Buchner's sensor
(data/validation/buchner2d), the wall_pressure probe `p_wall` (and, for
comparison, the pressure probe `p` one dp in front of the wall).
`lobovsky`: runs of data/cases/lobovsky3d.toml against Lobovsky et al.'s
sensors P1, P3, P4 (data/validation/lobovsky3d), the probes of those names.

Both in p/(rho0 g H) against T = t sqrt(g/H), H = 0.3 m. For each sensor it
prints the means over windows of 0.5 in T, then the metrics of
docs/validation/buchner2d.md and lobovsky3d.md: the arrival (first T >= 2
at which p/(rho0 g H) reaches 0.1), the impact peak (the largest value over
2 <= T < 3.5) and the sustained pressure after it (the mean over
4 <= T < 5.5, before the plunging jet's return), each with the run's
difference from the experiment's, and the impulse of the impact (the
integral of p/(rho0 g H) over the impact window, in T).

A run's series are its sensors' interval means (sensors.csv,
`<sensor>_mean`: the time average of every step's reading over each
output interval, 1 ms in lobovsky3d, 2 ms in buchner2d), and the impact
peak is also given as the largest single step's reading (`<sensor>_max`).
A run written before sensors.csv existed is read from probes.csv (a
sample each interval) and says so. Uses Debian's python3.
"""
import argparse
import math
import os

from series import read_header, read_series

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "data", "validation")
H, G, RHO0 = 0.3, 9.81, 1000.0  # both cases
IMPACT, SUSTAINED, ARRIVAL = (2.0, 3.5), (4.0, 5.5), 0.1


def reference(case):
    """{sensor: [(T, p/(rho g H))]} of the experiment."""
    if case == "buchner":
        t, p = read_series(os.path.join(DATA, "buchner2d", "buchner_2002_p_pysph.csv"),
                           "p_over_rho_g_H")
        return {"p_wall": sorted(zip(t, p))}
    out = {}
    path = os.path.join(DATA, "lobovsky3d", "lobovsky_2014_pressure_pysph.csv")
    with open(path) as f:
        for line in f:
            if line.startswith("#") or line.startswith("sensor"):
                continue
            s, t, p = line.strip().split(",")
            out.setdefault(s, []).append((float(t), float(p)))
    return {k: sorted(v) for k, v in out.items()}


def run_series(run, col, which="mean"):
    """[(T, p/(rho g H))] of a run's sensor: its interval means (or, with
    which = "max", maxima) from sensors.csv, else its samples from
    probes.csv (an older run, or a probe that is no sensor)."""
    sensors = os.path.join(run, "sensors.csv")
    if os.path.exists(sensors) and f"{col}_{which}" in read_header(sensors):
        path, name = sensors, f"{col}_{which}"
    else:
        path, name = os.path.join(run, "probes.csv"), col
        if which != "mean":
            return []
        if not os.path.exists(path):
            raise SystemExit(f"{run}: no sensors.csv or probes.csv")
        print(f"({run}: {col} from probes.csv, one sample per interval)")
    t, p = read_series(path, name, drop_nan=True)
    scale = math.sqrt(G / H)
    return [(a * scale, b / (RHO0 * G * H)) for a, b in zip(t, p)]


def impulse(s, lo, hi):
    """The integral of p over lo <= T < hi (trapezoids between the points;
    for interval means this is the integral of the readings to within the
    window's two end intervals)."""
    v = [(t, p) for t, p in s if lo <= t < hi]
    if len(v) < 2:
        return float("nan")
    return sum(0.5 * (p0 + p1) * (t1 - t0) for (t0, p0), (t1, p1) in zip(v, v[1:]))


def mean(s, lo, hi):
    v = [p for t, p in s if lo <= t < hi]
    return sum(v) / len(v) if v else float("nan")


def peak(s, lo, hi):
    v = [(p, t) for t, p in s if lo <= t < hi]
    return max(v) if v else (float("nan"), float("nan"))


def arrival(s):
    # From the impact window on: the digitized Buchner record oscillates
    # around 0 by up to 0.16 before the water arrives.
    return next((t for t, p in s if t >= IMPACT[0] and p >= ARRIVAL), float("nan"))


def rel(a, b):
    return f"{(a / b - 1) * 100:+4.0f}%"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("case", choices=["buchner", "lobovsky"])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--plot", metavar="PNG",
                    help="also plot each sensor's p/(rho g H) against T with the experiment")
    a = ap.parse_args()
    ref = reference(a.case)
    names = [os.path.basename(os.path.normpath(r)) for r in a.runs]
    cols = list(ref)
    if a.case == "buchner":
        cols = ["p_wall", "p"]
    plotted = []
    for col in cols:
        exp = ref.get(col, ref.get("p_wall"))
        sims = [run_series(r, col) for r in a.runs]
        plotted.append((col, exp, sims))
        print(f"== {col}" + ("  (pressure probe dp in front of the wall)" if col == "p" else ""))
        print("T            experiment " + " ".join(f"{n:>12s}" for n in names))
        for k in range(4, 15):
            lo = 0.5 * k
            print(f"{lo:4.1f}-{lo + 0.5:4.1f}    {mean(exp, lo, lo + 0.5):10.3f} "
                  + " ".join(f"{mean(s, lo, lo + 0.5):12.3f}" for s in sims))
        ea, (ep, et), em = arrival(exp), peak(exp, *IMPACT), mean(exp, *SUSTAINED)
        print(f"arrival T      {ea:8.2f}   " + " ".join(f"{arrival(s):8.2f} ({arrival(s) - ea:+.2f})"
                                                     for s in sims))
        print(f"impact peak    {ep:8.3f}   "
              + " ".join(f"{peak(s, *IMPACT)[0]:8.3f} ({rel(peak(s, *IMPACT)[0], ep)}) "
                         f"at T {peak(s, *IMPACT)[1]:.2f}" for s in sims) + f"   (exp at T {et:.2f})")
        maxima = [run_series(r, col, "max") for r in a.runs]
        print("peak reading   " + " " * 11 + " ".join(
            f"{peak(m, *IMPACT)[0]:8.3f} ({rel(peak(m, *IMPACT)[0], ep)})" if m else "     n/a"
            for m in maxima) + "   (the largest step's reading)")
        ei = impulse(exp, *IMPACT)
        print(f"impulse        {ei:8.3f}   "
              + " ".join(f"{impulse(s, *IMPACT):8.3f} ({rel(impulse(s, *IMPACT), ei)})"
                         for s in sims) + "   (integral of p/(rho g H) dT over the impact window)")
        print(f"sustained      {em:8.3f}   "
              + " ".join(f"{mean(s, *SUSTAINED):8.3f} ({rel(mean(s, *SUSTAINED), em)})"
                         for s in sims))
    if a.plot:
        plot(a.plot, a.case, plotted, names)


def plot(path, case, plotted, names):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(len(plotted), 1, figsize=(7, 2.6 * len(plotted)), sharex=True,
                             squeeze=False)
    for ax, (col, exp, sims) in zip(axes[:, 0], plotted):
        ax.plot(*zip(*exp), "k.-", lw=0.8, ms=3, label="experiment")
        for name, s in zip(names, sims):
            ax.plot(*zip(*s), lw=0.7, label=name)
        ax.axvspan(*SUSTAINED, color="0.9", zorder=0)
        ax.set_ylabel(f"{col}: p/(ρgH)")
        ax.set_xlim(1.5, 7.5)
        ax.legend(fontsize=7, loc="upper right")
    axes[-1, 0].set_xlabel("T = t sqrt(g/H)")
    fig.suptitle(f"{case}: wall pressure (shaded: the sustained window)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
