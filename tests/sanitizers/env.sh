#!/usr/bin/env bash
# Runs a command (ctest, a test, a fuzz target) with the sanitizers' options
# of the sanitizer and fuzz builds (docs/testing.md): ASan with leak
# detection, UBSan halting with a stack trace, and the suppressions of this
# directory, which name third-party code only.
#   (cd build-asan && ../tests/sanitizers/env.sh ctest -L 'unit|integration')
# Options already in the environment come first; these are appended, so
# they win (the sanitizers read the last of a repeated option).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# fast_unwind_on_malloc=0: Debian's OpenMPI, hwloc and libevent keep no
# frame pointers, so the fast unwinder stops at their first frame and
# their leaks (lsan.supp) could not be told by their callers.
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=1:fast_unwind_on_malloc=0:check_initialization_order=1:strict_init_order=1"
export LSAN_OPTIONS="${LSAN_OPTIONS:+$LSAN_OPTIONS:}suppressions=$here/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:+$UBSAN_OPTIONS:}print_stacktrace=1:halt_on_error=1:suppressions=$here/ubsan.supp"
# PETSc's own SIGSEGV handler would catch a crash before ASan (or
# libFuzzer) could report it, and abort through MPI.
export PETSC_OPTIONS="${PETSC_OPTIONS:+$PETSC_OPTIONS }-no_signal_handler"
# libgomp's spinning waits, with ASan and on a busy machine, made the SPH
# tests 20-70 times slower (a unit test: 33 s against 0.5 s passive).
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}"
exec "$@"
