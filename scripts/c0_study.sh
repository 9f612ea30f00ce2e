#!/bin/bash
# Are the impact peaks physics or acoustics? Runs each impact case at
# c0 = 10 and 20 x its largest flow speed U_max and prints its metrics side
# by side: a figure that moves with c0 is the weakly compressible model's,
# not the water's (docs/validation/README.md#peaks-and-the-sound-speed).
#
#     scripts/c0_study.sh OUT [CASE...]
#
# CASE: buchner2d (H/30), elastic_gate2d (2.5 mm), lobovsky3d (H/30; its tank
# is no whole number of coarser spacings),
# yeh_petroff3d (2 cm); all four when none is named. Each runs the shipped
# case through `sphfsi run` with only its spacing (the CI resolution) and
# fluid.max_velocity (c0 = 10 max_velocity) changed, into OUT/<case>_c<N>.
# U_max: the Ritter front's 2 sqrt(g H) = 3.43 m/s for the dam breaks
# (H = 0.3 m), the reservoir's sqrt(2 g H) = 1.66 m/s for the gate
# (H = 0.14 m). SPHFSI (default build/apps/sphfsi) and THREADS (default 2)
# choose the binary and its threads. Run nothing else CPU-heavy meanwhile.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
sphfsi=${SPHFSI:-$root/build/apps/sphfsi}
threads=${THREADS:-2}
out=${1:?usage: scripts/c0_study.sh OUT [CASE...]}
shift
cases=("$@")
[ ${#cases[@]} -gt 0 ] || cases=(buchner2d elastic_gate2d lobovsky3d yeh_petroff3d)
mkdir -p "$out"

# case -> "spacing U_max"
declare -A setup=(
  [buchner2d]="0.01 3.43"
  [elastic_gate2d]="0.0025 1.66"
  [lobovsky3d]="0.01 3.43"
  [yeh_petroff3d]="0.02 3.43"
)

for c in "${cases[@]}"; do
  [ -n "${setup[$c]:-}" ] || { echo "c0_study: unknown case '$c'" >&2; exit 2; }
  read -r spacing umax <<<"${setup[$c]}"
  runs=()
  for n in 10 20; do
    v=$(awk -v u="$umax" -v n="$n" 'BEGIN { printf "%.4g", u * n / 10 }')
    toml="$out/${c}_c$n.toml"
    # The shipped case with max_velocity alone replaced (the case's name,
    # and so the files it writes, stay its own).
    sed -E "s/^max_velocity = [0-9.eE+-]+/max_velocity = $v/" "$root/data/cases/$c.toml" >"$toml"
    grep -q "^max_velocity = $v" "$toml" || { echo "c0_study: no max_velocity in $c" >&2; exit 2; }
    echo "== $c at c0 = $n U_max (max_velocity = $v m/s, c0 = 10 x that), dp = $spacing m"
    start=$(date +%s)
    "$sphfsi" run "$toml" --spacing "$spacing" --threads "$threads" --progress 60 \
      --output "$out/${c}_c$n" >"$out/${c}_c$n.log" 2>&1 || {
      echo "c0_study: $c at c0 = $n U_max failed (exit $?); see $out/${c}_c$n.log" >&2
      exit 1
    }
    echo "   $(($(date +%s) - start)) s; $(grep -m1 -E '^(done|finished|summary)' "$out/${c}_c$n.log" || tail -1 "$out/${c}_c$n.log")"
    runs+=("$out/${c}_c$n")
  done
  case $c in
    buchner2d) /usr/bin/python3 "$here/wall_pressure.py" buchner "${runs[@]}" ;;
    lobovsky3d) /usr/bin/python3 "$here/wall_pressure.py" lobovsky "${runs[@]}" ;;
    elastic_gate2d) /usr/bin/python3 "$here/gate_tip.py" "${runs[@]}" ;;
    yeh_petroff3d)
      for r in "${runs[@]}"; do
        echo "-- $r"
        /usr/bin/python3 "$here/yeh_petroff.py" "$r" --body column
      done
      ;;
  esac
done
