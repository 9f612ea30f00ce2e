#!/usr/bin/env bash
# Builds sphfsi (warnings as errors) and runs the whole test suite: unit,
# integration and validation (CTest labels), in the -march=native build;
# then builds it for a generic x86-64 CPU (build-portable/), whose pair
# loops are compiled for AVX-512, AVX2 and SSE2 and picked at run time
# (docs/performance.md), and runs the unit and command-line tests there
# too, once with the variant this CPU takes and the unit tests again with
# the SSE2 one (SPHFSI_ISA=sse2), so that no build's results hinge on the
# instruction set. Then the unit and integration tests
# again, built with AddressSanitizer and UBSan (build-asan/; leaks count),
# and a short run of the fuzz targets (build-fuzz/, clang): docs/testing.md.
# Also checks the formatting. Prints each stage's wall time as it ends.
set -euo pipefail
cd "$(dirname "$0")/.."
stage_start=$SECONDS
stage() { echo "== test.sh: $1 took $((SECONDS - stage_start)) s (total ${SECONDS} s)"; stage_start=$SECONDS; }
./scripts/install-deps.sh
./scripts/check-format.sh
stage "dependencies and format"
./scripts/build.sh -DSPHFSI_WERROR=ON
stage "tuned build"
(cd build && ctest --output-on-failure -j1 --timeout 1500)
stage "tuned build's tests"
# (The shared libraries and the install test are built and run once, above;
# the portable build builds only what its tests run.)
BUILD_DIR=build-portable NATIVE=OFF TARGET=unit_integration_tests \
  ./scripts/build.sh -DSPHFSI_WERROR=ON -DSPHFSI_SHARED=OFF
stage "portable build"
(cd build-portable && ctest --output-on-failure -j2 --timeout 600 -L unit)
(cd build-portable && ctest --output-on-failure -j2 --timeout 600 -R '^(cli|Cli)\.')
(cd build-portable && SPHFSI_ISA=sse2 ctest --output-on-failure -j2 --timeout 600 -L unit)
stage "portable build's tests"
# The sanitizer build (only what the unit and integration labels run) and
# its tests: every unit test, and the integration tests of the command's
# input, output and failure paths. The other integration tests run
# simulations for minutes under ASan (all of them: 28 min on 2 cores); run
# them with SPHFSI_ASAN_ALL=1 (docs/testing.md).
BUILD_DIR=build-asan TARGET=unit_integration_tests \
  ./scripts/build.sh -DSPHFSI_WERROR=ON -DSPHFSI_SANITIZE=ON -DSPHFSI_SHARED=OFF
stage "sanitizer build"
asan_ctest() { (cd build-asan && ../tests/sanitizers/env.sh ctest --output-on-failure "$@"); }
if [ "${SPHFSI_ASAN_ALL:-0}" = 1 ]; then
  asan_ctest -j1 --timeout 3600 -L 'unit|integration'
else
  asan_ctest -j2 --timeout 600 -L unit
  asan_ctest -j2 --timeout 600 -L integration -R '^(cli|Cli|Failure)\.'
fi
stage "sanitizer build's tests"
# The fuzz targets, 30 s each (build-fuzz/, clang).
FUZZ_TIME=30 ./scripts/fuzz.sh
stage "fuzz build and run"
