#!/usr/bin/env bash
# Builds the unit tests of the readers and the engine with AddressSanitizer and
# UndefinedBehaviorSanitizer (GCC, -DMILLSENSE_SANITIZE=ON) in a separate build
# folder and runs a short subset of the suite under them. Any sanitizer report
# fails the run: UBSan halts on its first error, ASan on its first error and at
# exit on leaks. Sized for CI (about 12 minutes on 2 cores, build included).
#
#   scripts/sanitize.sh            # dem, io, analysis and run tests, slow ones left out
#   scripts/sanitize.sh -R Stl     # extra ctest arguments are passed through
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${SANITIZE_BUILD_DIR:-build-asan}
JOBS=${JOBS:-$(nproc)}
# The impact, friction and ensemble verification scenes run 1e4-1e5 steps
# each: minutes under ASan at -O1, with no reader or parser coverage. The
# engine stays covered by the mesh, STL, contact, rolling, time-step,
# drive-work and determinism tests (about 2 minutes of the test time).
EXCLUDE=${SANITIZE_EXCLUDE:-'Verification(Impact|Friction|Ensemble)'}

cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DMILLSENSE_SANITIZE=ON >/dev/null
cmake --build "$BUILD_DIR" -j"$JOBS" --target test_dem test_io test_analysis test_run

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:detect_stack_use_after_return=1:strict_string_checks=1:check_initialization_order=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
cd "$BUILD_DIR"
ctest --output-on-failure -j"$JOBS" --timeout 300 -L '^(dem|io|analysis|run)$' -E "$EXCLUDE" "$@"
