#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/: the case-file reader, the mesh
# readers) with clang, ASan and UBSan in build-fuzz/, and runs each for a
# fixed time on a copy of its seed corpus (fuzz/corpus/<target>/; the copy
# keeps the checkout unchanged). Fails on any crash, sanitizer report, leak,
# timeout (10 s for one input) or out-of-memory (2 GB); a failing input is
# kept in build-fuzz/artifacts/. Prints each target's executions.
#   ./scripts/fuzz.sh                 both targets
#   ./scripts/fuzz.sh mesh            one target (case, mesh)
# Environment: FUZZ_TIME (seconds per target, default 60), BUILD_DIR
# (default build-fuzz). Reproduce a finding with
#   tests/sanitizers/env.sh build-fuzz/fuzz/fuzz_mesh build-fuzz/artifacts/crash-...
set -euo pipefail
cd "$(dirname "$0")/.."
dir="${BUILD_DIR:-build-fuzz}"
seconds="${FUZZ_TIME:-60}"
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(case mesh)

CC=clang CXX=clang++ cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Debug -DSPHFSI_FUZZ=ON \
  -DSPHFSI_TESTS=OFF -DSPHFSI_SHARED=OFF > "$dir-configure.log" ||
  { cat "$dir-configure.log"; exit 1; }
cmake --build "$dir" -j"$(nproc)" --target "${targets[@]/#/fuzz_}"

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$dir/artifacts"
status=0
for t in "${targets[@]}"; do
  cp -r "fuzz/corpus/$t" "$work/$t"
  # The sanitizers' options and suppressions (tests/sanitizers/env.sh);
  # stdin from /dev/null: a case file naming /dev/stdin as its mesh must not
  # wait for a terminal.
  if tests/sanitizers/env.sh "$dir/fuzz/fuzz_$t" "$work/$t" -max_total_time="$seconds" \
    -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$dir/artifacts/" \
    < /dev/null > "$work/$t.log" 2>&1; then
    result="ok"
  else
    result="FAILED"
    status=1
    tail -n 60 "$work/$t.log"
  fi
  execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/$t.log" | tail -n 1)"
  echo "fuzz_$t: $result, ${execs:-?} executions in ${seconds} s" \
    "($(find "$work/$t" -type f | wc -l) corpus files after the run)"
done
exit "$status"
