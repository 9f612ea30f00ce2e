#!/usr/bin/python3
"""The rubber gate's free end against Antoci et al. 2007's experiment.

    /usr/bin/python3 scripts/gate_tip.py RUN [RUN...] [--plot FILE.png]

RUN: output folders of data/cases/elastic_gate2d.toml (or variants). Reads
RUN/solids/gate.csv (probe `tip`, the free end at mid-thickness) and
prints the metrics of docs/validation/elastic_gate2d.md: the largest
horizontal displacement and its time, the largest vertical displacement
(upward, the experiment's sign), and the RMS difference of the horizontal
displacement from the experiment's over its points with t <= 0.36 s, as a
fraction of the experiment's peak. With --plot, draws both components
against the experiment and Antoci's SPH and Yang et al.'s SPH-FEM curves.
Uses Debian's python3.
"""
import argparse
import csv
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "data", "validation", "elastic_gate2d")


def read_csv(path):
    rows = []
    with open(path) as f:
        lines = [l for l in f if not l.startswith("#")]
    r = csv.reader(lines)
    header = next(r)
    for row in r:
        rows.append([float(v) for v in row])
    return header, rows


def reference(name):
    """(t, displacement) from the first point, as the Chrono plotting script
    computes it (data/validation/elastic_gate2d/README.md, 'Set-up and
    parameters')."""
    _, rows = read_csv(os.path.join(DATA, name))
    t0, x0 = rows[0]
    return [r[0] for r in rows], [r[1] - x0 for r in rows]


def interp(t, ts, xs):
    if t <= ts[0]:
        return xs[0]
    for i in range(1, len(ts)):
        if t <= ts[i]:
            a = (t - ts[i - 1]) / (ts[i] - ts[i - 1])
            return xs[i - 1] + a * (xs[i] - xs[i - 1])
    return xs[-1]


def metrics(run):
    header, rows = read_csv(os.path.join(run, "solids", "gate.csv"))
    t = [r[0] for r in rows]
    ux = [r[header.index("tip_ux")] for r in rows]
    uy = [r[header.index("tip_uy")] for r in rows]
    te, xe = reference("antoci_2007_exp_gate_tip_x.csv")
    peak = max(xe)
    if t[-1] < 0.36:
        # interp() would hold the last value over the rest of the window.
        raise SystemExit(f"{run}: the run ends at t = {t[-1]:.4g} s, before the end of the "
                         "RMS window (0.36 s): it stopped early (see its log), or its "
                         "end_time is short; no figures")
    err = [interp(a, t, ux) - b for a, b in zip(te, xe) if a <= 0.36]
    k = max(range(len(ux)), key=lambda i: ux[i])
    return {
        "t": t, "ux": ux, "uy": uy,
        "ux_max": ux[k], "t_max": t[k], "uy_max": max(uy),
        "rms": math.sqrt(sum(e * e for e in err) / len(err)) / peak,
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--plot")
    a = ap.parse_args()
    te, xe = reference("antoci_2007_exp_gate_tip_x.csv")
    ty, ye = reference("antoci_2007_exp_gate_tip_y.csv")
    print(f"experiment: max dx {1000 * max(xe):.1f} mm at {te[xe.index(max(xe))]:.3f} s, "
          f"max dy {1000 * max(ye):.1f} mm")
    ms = []
    for run in a.runs:
        m = metrics(run)
        ms.append((run, m))
        print(f"{run}: max dx {1000 * m['ux_max']:.1f} mm ({100 * (m['ux_max'] / max(xe) - 1):+.1f} %) "
              f"at {m['t_max']:.3f} s, max dy {1000 * m['uy_max']:.1f} mm "
              f"({100 * (m['uy_max'] / max(ye) - 1):+.1f} %), RMS dx error over 0-0.36 s "
              f"{100 * m['rms']:.1f} % of the peak")
    if a.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(1, 2, figsize=(10, 4))
        for k, (name, comp, lab) in enumerate([("x", "ux", "horizontal"), ("y", "uy", "vertical")]):
            t, x = reference(f"antoci_2007_exp_gate_tip_{name}.csv")
            ax[k].plot(t, [1000 * v for v in x], "ko", label="experiment (Antoci et al. 2007)")
            t, x = reference(f"antoci_2007_sph_gate_tip_{name}.csv")
            ax[k].plot(t, [1000 * v for v in x], "k--", lw=1, label="SPH, Antoci et al. 2007")
            t, x = reference(f"yang_2012_sphfem_gate_tip_{name}.csv")
            ax[k].plot(t, [1000 * v for v in x], "k:", lw=1, label="SPH-FEM, Yang et al. 2012")
            for run, m in ms:
                ax[k].plot(m["t"], [1000 * v for v in m[comp]], lw=1.5, label=f"sphfsi {os.path.basename(run.rstrip('/'))}")
            ax[k].set_xlabel("t [s]")
            ax[k].set_ylabel(f"{lab} displacement of the free end [mm]")
            ax[k].set_xlim(0, 0.4)
            ax[k].grid(alpha=0.3)
        ax[0].legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(a.plot, dpi=120)
        print("wrote", a.plot)


if __name__ == "__main__":
    main()
