#!/usr/bin/env bash
# Builds sphfsi (warnings as errors) and runs the whole test suite: unit,
# integration and validation (CTest labels), in the -march=native build;
# then builds it for a generic x86-64 CPU (build-portable/) and runs the
# unit and command-line tests there too, so that neither build's results
# hinge on the instruction set. (The portable build's pair loops are about
# 5x slower: its validation figures are measured by hand and written on the
# validation pages, docs/validation/.) Also checks the formatting.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/check-format.sh
./scripts/build.sh -DSPHFSI_WERROR=ON
(cd build && ctest --output-on-failure -j1 --timeout 1500)
# (The shared libraries and the install test are built and run once, above.)
BUILD_DIR=build-portable NATIVE=OFF ./scripts/build.sh -DSPHFSI_WERROR=ON -DSPHFSI_SHARED=OFF
(cd build-portable && ctest --output-on-failure -j2 --timeout 600 -L unit)
(cd build-portable && ctest --output-on-failure -j2 --timeout 600 -R '^(cli|Cli)\.')
