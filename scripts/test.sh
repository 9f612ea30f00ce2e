#!/usr/bin/env bash
# Builds sphfsi (warnings as errors) and runs the whole test suite:
# unit, integration and validation (CTest labels). Idempotent.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh -DSPHFSI_WERROR=ON
cd build
ctest --output-on-failure -j1 --timeout 1500
