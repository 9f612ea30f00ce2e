#!/usr/bin/env bash
# The light-structure study of docs/validation/elastic_solid.md: the rubber
# gate (data/cases/elastic_gate2d.toml) at dp = 2.5 mm over 0-0.15 s, its
# density lowered to 100 and 10 kg/m^3, with explicit, Aitken and IQN-ILS
# coupling. Prints steps, sub-iterations, wall time and the free end's
# largest speed and displacements for each run.
#   ./scripts/light_gate.sh [OUTDIR]        (default output/light_gate)
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-output/light_gate}"
mkdir -p "$out"
for rho in 100 10; do
  for scheme in explicit aitken iqn_ils; do
    name="rho${rho}_${scheme}"
    sed -e "s/^spacing = .*/spacing = 0.0025/" -e "s/^end_time = .*/end_time = 0.15/" \
        -e "s/^density = 1100.0/density = ${rho}.0/" \
        -e "s/^wetted = \(.*\)/wetted = \1\ncoupling = \"${scheme}\"/" \
        data/cases/elastic_gate2d.toml > "$out/$name.toml"
    ./build/apps/sphfsi run "$out/$name.toml" -o "$out/$name" > "$out/$name.log"
    /usr/bin/python3 - "$out/$name" "$name" <<'PY'
import csv, sys
run, name = sys.argv[1], sys.argv[2]
rows = list(csv.DictReader(open(run + "/solids/gate.csv")))
log = open(run + ".log").read().splitlines()
done = [l for l in log if l.startswith("done")][0]
it = [l for l in log if "sub-iterations" in l]
vmax = max(abs(float(r["tip_vx"])) for r in rows)
def ux(t):
    return 1000 * float(min(rows, key=lambda r: abs(float(r["t"]) - t))["tip_ux"])
print(f"{name:18s} {done.split(' in ')[1].split(',')[0]}, {done.split('wall ')[1].split(',')[0]}; "
      f"{it[0].split('implicit: ')[1].split(';')[0] if it else 'explicit'}; max |vx| {vmax:.2f} m/s; "
      f"ux at 0.06/0.09/0.12/0.15 s: " + " / ".join(f"{ux(t):.1f}" for t in (0.06, 0.09, 0.12, 0.15)) + " mm")
PY
  done
done
