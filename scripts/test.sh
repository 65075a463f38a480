#!/usr/bin/env bash
# Set up, build and run the whole test suite (unit, verification, end-to-end).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
cd "${BUILD_DIR:-build}"
ctest --output-on-failure -j1 --timeout 600
