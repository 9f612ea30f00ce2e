#!/usr/bin/env bash
# Configures and builds sphfsi in build/ (Release, tuned for this CPU).
# Extra arguments go to cmake's configure step, e.g. -DSPHFSI_NATIVE=OFF.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSPHFSI_NATIVE=ON "$@" > build-configure.log \
  || { cat build-configure.log; exit 1; }
cmake --build build -j"$(nproc)"
