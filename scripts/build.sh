#!/usr/bin/env bash
# Configures and builds sphfsi (Release).
#   ./scripts/build.sh [CMAKE ARGS...]   tuned for this CPU (-march=native), in build/
# Environment: BUILD_DIR (default build), NATIVE=OFF for a portable x86-64
# build, TARGET to build these targets only (e.g. TARGET=sphfsi: the command
# without the test suite; several separated by spaces). Extra arguments go to
# cmake's configure step.
set -euo pipefail
cd "$(dirname "$0")/.."
dir="${BUILD_DIR:-build}"
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DSPHFSI_NATIVE="${NATIVE:-ON}" "$@" \
  > "$dir-configure.log" || { cat "$dir-configure.log"; exit 1; }
# shellcheck disable=SC2086 # TARGET is a list of target names
cmake --build "$dir" -j"$(nproc)" ${TARGET:+--target $TARGET}
