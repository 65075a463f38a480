#!/usr/bin/env bash
# Set up, build and run the main job on the built-in reduced SetupD100 case:
# simulate, analyse (virtual-sensor methodology) and report.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
OUT=${1:-runs/quick}
./build/millsense simulate cases/quick.toml --out "$OUT" --force
./build/millsense analyze "$OUT"
./build/millsense report "$OUT" || true
echo "results in $OUT (summary.json, analysis/analysis.json)"
