#!/usr/bin/python3
"""Plots time series of a run: the loads on a body, its motion, the probes, or the diagnostics.

One of
  --body NAME     RUN/loads/NAME.csv (default columns Fx, Fy; and Fz in 3D)
  --motion NAME   RUN/loads/NAME_motion.csv (default columns x, y; and z in 3D)
  --probes        RUN/probes.csv (default: every column)
  --diagnostics   RUN/diagnostics.csv (default: kinetic_energy, max_speed)
  --solid NAME    RUN/solids/NAME.csv, an elastic solid's energies and probes
                  (default columns: each probe's <probe>_ux, <probe>_uy[, _uz])
with --columns A,B,... to choose. Columns of different units go to separate
panels. Units: forces N in 3D and N/m in 2D, moments N m in 3D and N m/m in
2D; the dimension comes from --dimension, else from --case, else from the
run's first frame (all z = 0 in 2D). Probe units need the probe types: give
--case CASE.toml (without it only velocity columns, <name>_vx..., get one).
--window W adds a centred moving average over W seconds (a WCSPH load
carries acoustic noise). Prints, per column, its minimum, maximum and mean
over the time range plotted, and writes a PNG. Uses Debian's
python3-matplotlib:
    /usr/bin/python3 scripts/plot_series.py output/floating_box2d --body box --columns Fy
    /usr/bin/python3 scripts/plot_series.py output/floating_box2d --motion box --columns y,wz
    /usr/bin/python3 scripts/plot_series.py output/dambreak2d --probes --case data/cases/dambreak2d.toml
    /usr/bin/python3 scripts/plot_series.py output/elastic_gate2d --solid gate
"""
import argparse
import glob
import math
import os
import sys
import tomllib

from series import read_columns, read_header, require_run, run_dimension

VELOCITY_SUFFIXES = ("_vx", "_vy", "_vz")
PROBE_UNITS = {"pressure": "Pa", "velocity": "m/s", "surface_height": "m", "front": "m"}


def load_unit(col, dim):
    """Unit of a loads/<body>.csv column: F... a force, M... a moment."""
    if col.startswith("F"):
        return "N" if dim == 3 else "N/m"
    if col.startswith("M"):
        return "N m" if dim == 3 else "N m/m"
    return None


def motion_unit(col, dim):
    """Unit of a loads/<body>_motion.csv column."""
    return {"x": "m", "y": "m", "z": "m", "vx": "m/s", "vy": "m/s", "vz": "m/s",
            "wx": "rad/s", "wy": "rad/s", "wz": "rad/s"}.get(col, "" if col.startswith("q") else None)


def diagnostics_unit(col, dim):
    per_m = "" if dim == 3 else "/m"
    return {"dt": "s", "kinetic_energy": "J" + per_m, "fluid_mass": "kg" + per_m,
            "max_speed": "m/s", "boundary_gap": "m", "lost_fluid": "particles",
            "lost_boundary": "particles", "outflow_fluid": "particles",
            "penetrations": "steps"}.get(col)


def solid_unit(col, dim):
    """Unit of a solids/<solid>.csv column: energies, probe displacements and velocities."""
    if col.endswith("_energy"):
        return "J" if dim == 3 else "J/m"
    if col.endswith(("_ux", "_uy", "_uz")):
        return "m"
    if col.endswith(VELOCITY_SUFFIXES):
        return "m/s"
    return None


def read_case(path):
    try:
        with open(path, "rb") as f:
            return tomllib.load(f)
    except FileNotFoundError:
        raise SystemExit(f"{path}: no such case file") from None
    except (OSError, tomllib.TOMLDecodeError) as e:
        raise SystemExit(f"{path}: {e}") from None


def probe_units(case, header, csv_path, case_path):
    """Column -> unit from the case's [[probe]] blocks; exits if they do not
    name the columns of probes.csv (a case file other than the run's)."""
    dim = case.get("case", {}).get("dimension")
    units = {}
    for pr in case.get("probe", []):
        name, unit = pr.get("name"), PROBE_UNITS.get(pr.get("type"))
        if pr.get("type") == "velocity":
            for s in VELOCITY_SUFFIXES[:dim or 3]:
                units[name + s] = unit
        else:
            units[name] = unit
    if set(units) != set(header[1:]):
        raise SystemExit(f"{case_path}: its probes ({', '.join(sorted(units)) or 'none'}) are not "
                         f"the columns of {csv_path} ({', '.join(header[1:])}): "
                         "is it the case file of this run?")
    return units


def smooth(t, f, window):
    """Centred moving average over `window` seconds; nan values are left out
    of the sums (a point with only nan around it stays nan)."""
    out, lo, hi, s, n = [], 0, 0, 0.0, 0
    for ti in t:
        while hi < len(t) and t[hi] <= ti + 0.5 * window:
            if not math.isnan(f[hi]):
                s, n = s + f[hi], n + 1
            hi += 1
        while t[lo] < ti - 0.5 * window:
            if not math.isnan(f[lo]):
                s, n = s - f[lo], n - 1
            lo += 1
        out.append(s / n if n else math.nan)
    return out


def summary(name, unit, t, f):
    pts = [(ti, fi) for ti, fi in zip(t, f) if math.isfinite(fi)]
    u = f" {unit}" if unit else ""
    if not pts:
        return f"{name}: no finite value"
    tmin, fmin = min(pts, key=lambda p: p[1])
    tmax, fmax = max(pts, key=lambda p: p[1])
    mean = sum(p[1] for p in pts) / len(pts)
    return (f"{name}: min {fmin:.6g}{u} at t = {tmin:.4g} s, max {fmax:.6g}{u} at t = {tmax:.4g} s, "
            f"mean {mean:.6g}{u} over {pts[0][0]:.4g}-{pts[-1][0]:.4g} s ({len(pts)} rows)")


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run", help="output directory of the run (--output of sphfsi run)")
    what = ap.add_mutually_exclusive_group(required=True)
    what.add_argument("--body", help="plot RUN/loads/BODY.csv")
    what.add_argument("--motion", metavar="BODY", help="plot RUN/loads/BODY_motion.csv")
    what.add_argument("--probes", action="store_true", help="plot RUN/probes.csv")
    what.add_argument("--diagnostics", action="store_true", help="plot RUN/diagnostics.csv")
    what.add_argument("--solid", help="plot RUN/solids/SOLID.csv")
    ap.add_argument("--columns", help="comma-separated column names (default: see above)")
    ap.add_argument("--window", type=float, help="moving average over this many seconds")
    ap.add_argument("--tmin", type=float, help="start of the time range plotted [s]")
    ap.add_argument("--tmax", type=float, help="end of the time range plotted [s]")
    ap.add_argument("--dimension", type=int, choices=(2, 3), help="2 or 3 (default: from the run)")
    ap.add_argument("--case", help="the run's case file: probe units and the dimension")
    ap.add_argument("--out", help="PNG to write (default: beside the CSV, NAME.png)")
    a = ap.parse_args()
    if a.window is not None and not a.window > 0:
        ap.error("--window must be > 0 seconds")

    require_run(a.run)
    case = read_case(a.case) if a.case else None
    body = a.body or a.motion
    if body:
        path = os.path.join(a.run, "loads", body + (".csv" if a.body else "_motion.csv"))
        if not os.path.exists(path):
            found = glob.glob(os.path.join(a.run, "loads", "*.csv"))
            bodies = sorted(os.path.basename(p)[:-4] for p in found if not p.endswith("_motion.csv"))
            raise SystemExit(f"{path}: no such file; " + (
                f"bodies in this run: {', '.join(bodies)}" if bodies else
                "this run has no loads (only a [[body]] gets loads, a [[wall]] does not)"))
        title = f"loads on body '{body}'" if a.body else f"motion of body '{body}'"
    elif a.solid:
        path = os.path.join(a.run, "solids", a.solid + ".csv")
        if not os.path.exists(path):
            found = sorted(os.path.basename(p)[:-4]
                           for p in glob.glob(os.path.join(a.run, "solids", "*.csv")))
            raise SystemExit(f"{path}: no such file; " + (
                f"solids in this run: {', '.join(found)}" if found else
                "this run has no [[solid]]"))
        title = f"elastic solid '{a.solid}'"
    elif a.probes:
        path = os.path.join(a.run, "probes.csv")
        if not os.path.exists(path):
            raise SystemExit(f"{path}: no such file (the case has no [[probe]])")
        title = "probes"
    else:
        path = os.path.join(a.run, "diagnostics.csv")
        title = "diagnostics"

    dim = a.dimension
    if dim is None and case is not None:
        dim = case.get("case", {}).get("dimension")
    needs_dim = a.body or a.motion or a.diagnostics or a.solid
    if dim is None and needs_dim:
        dim = run_dimension(a.run)
        if dim is None:
            raise SystemExit(f"{a.run}: cannot tell whether the run is 2D or 3D (no frames); "
                             "give --dimension 2 or 3, or --case")

    header = read_header(path)
    if a.columns:
        cols = [c.strip() for c in a.columns.split(",") if c.strip()]
    elif a.body:
        cols = ["Fx", "Fy", "Fz"][:dim]
    elif a.motion:
        cols = ["x", "y", "z"][:dim]
    elif a.diagnostics:
        cols = ["kinetic_energy", "max_speed"]
    elif a.solid:
        cols = [c for c in header[1:] if c.endswith(("_ux", "_uy") + (("_uz",) if dim == 3 else ()))]
        if not cols:  # a solid without probes: its energies
            cols = ["kinetic_energy", "strain_energy"]
    else:
        cols = header[1:]
    _, t, values = read_columns(path, cols)

    if a.body:
        units = {c: load_unit(c, dim) for c in cols}
    elif a.motion:
        units = {c: motion_unit(c, dim) for c in cols}
    elif a.diagnostics:
        units = {c: diagnostics_unit(c, dim) for c in cols}
    elif a.solid:
        units = {c: solid_unit(c, dim) for c in cols}
    elif case is not None:
        units = probe_units(case, header, path, a.case)
    else:
        units = {c: "m/s" if c.endswith(VELOCITY_SUFFIXES) else None for c in cols}
        if any(units[c] is None for c in cols):
            print("note: give --case CASE.toml for the units of pressure, surface_height and "
                  "front probes", file=sys.stderr)

    keep = [k for k, ti in enumerate(t)
            if (a.tmin is None or ti >= a.tmin) and (a.tmax is None or ti <= a.tmax)]
    if not keep:
        raise SystemExit(f"{path}: no row in the time range asked "
                         f"(the file covers {t[0]:.4g}-{t[-1]:.4g} s)")
    smoothed = {c: smooth(t, values[c], a.window) for c in cols} if a.window else {}
    tt = [t[k] for k in keep]
    for c in cols:
        print(summary(c, units[c], tt, [values[c][k] for k in keep]))
        if a.window:
            print("  " + summary(f"{c}, {a.window:g} s average", units[c], tt,
                                 [smoothed[c][k] for k in keep]))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    groups = []  # (unit, [columns]) in the order asked; a column of unknown unit alone
    for c in cols:
        for g in groups:
            if units[c] is not None and g[0] == units[c]:
                g[1].append(c)
                break
        else:
            groups.append((units[c], [c]))
    fig, axes = plt.subplots(len(groups), 1, sharex=True, squeeze=False,
                             figsize=(7, 2.2 + 1.8 * len(groups)))
    for ax, (unit, group) in zip(axes[:, 0], groups):
        for k, c in enumerate(group):
            color = f"C{k}"
            f = [values[c][j] for j in keep]
            if a.window:
                ax.plot(tt, f, "-", color=color, lw=0.5, alpha=0.4, label=f"{c} (rows)")
                ax.plot(tt, [smoothed[c][j] for j in keep], "-", color=color, lw=1.5,
                        label=f"{c} ({a.window:g} s average)")
            else:
                ax.plot(tt, f, "-", color=color, lw=1.0, label=c)
        ax.set_ylabel(f"[{unit}]" if unit else "(unit: see --case)" if unit is None else "[-]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    axes[-1, 0].set_xlabel("t [s]")
    dims = f", {dim}D" if dim else ""
    axes[0, 0].set_title(f"{os.path.basename(os.path.normpath(a.run))}: {title}{dims}", fontsize=10)
    out = a.out or os.path.splitext(path)[0] + ".png"
    fig.tight_layout()
    try:
        fig.savefig(out, dpi=120)
    except OSError as e:
        raise SystemExit(f"{out}: cannot write ({e.strerror})") from None
    print("wrote", out)


if __name__ == "__main__":
    main()
