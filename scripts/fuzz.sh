#!/usr/bin/env bash
# Builds the libFuzzer targets (clang++, -fsanitize=fuzzer,address,undefined)
# in build-fuzz/ and runs each for a bounded time on a seed corpus made from
# cases/, tests/dem/data/ and examples/. Crashes are kept in
# build-fuzz/fuzz-artifacts/<target>/; the exit code is non-zero if any target
# found one. See docs/fuzzing.md.
#
#   scripts/fuzz.sh                 # every target, 60 s each
#   scripts/fuzz.sh 300             # every target, 300 s each
#   scripts/fuzz.sh 30 stl_reader   # one target (case_parser, stl_reader, io_csv, analysis_csv)
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH=${1:-60}
shift || true
TARGETS=("$@")
((${#TARGETS[@]})) || TARGETS=(case_parser stl_reader io_csv analysis_csv)
BUILD_DIR=${FUZZ_BUILD_DIR:-build-fuzz}
JOBS=${JOBS:-$(nproc)}

# clang, its sanitizer/libFuzzer runtimes and its OpenMP (the engine uses OpenMP).
PKGS=(clang libclang-rt-14-dev libomp-dev)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}"
fi

cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++ -DMILLSENSE_FUZZ=ON \
      -DMILLSENSE_TESTS=OFF -DMILLSENSE_NATIVE=OFF >/dev/null
cmake --build "$BUILD_DIR" -j"$JOBS" --target "${TARGETS[@]/#/fuzz_}"

# Seed corpora: the shipped files, plus a few small CSVs in the formats the
# readers meet (CsvAppender output, a killed run's partial last line, a
# measured-data file with "# key = value" metadata).
SEEDS="$BUILD_DIR/fuzz-seeds"
rm -rf "$SEEDS"
mkdir -p "$SEEDS"/{case_parser,stl_reader,io_csv,analysis_csv}
cp cases/*.toml "$SEEDS/case_parser/"
printf '#set operating.speed_frac=0.8;simulation.threads=1\n[mill]\n' >"$SEEDS/case_parser/override.toml"
cp tests/dem/data/*.stl cases/*.stl "$SEEDS/stl_reader/"
csv_seeds=(
  $'# wall-group loads\nt_s,drum_fx_N,drum_fy_N\n0.001,1.5,-2\n0.002,1e-3,3\n'
  $'t_s,a\n0,1\n1,2\n2,3\n3,4\n4,5\n1.0000000000000002,7'
  $'# ff_cal = 2.5  # N per unit\nt_s,mill_angle_rad,vs1_FF_fx_n\n0,0,\n0.001,0.01,nan\n0.002,0.02,+3\n0.010,0.1,4\r\n'
)
for i in "${!csv_seeds[@]}"; do
  printf '%s' "${csv_seeds[$i]}" >"$SEEDS/io_csv/seed$i.csv"
  printf '%s' "${csv_seeds[$i]}" >"$SEEDS/analysis_csv/seed$i.csv"
done
for f in examples/*/*.csv; do
  [ -f "$f" ] && head -n 40 "$f" >"$SEEDS/analysis_csv/$(basename "$f")"
done

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
declare -A DICT=([case_parser]=case.dict [stl_reader]=stl.dict [io_csv]=csv.dict [analysis_csv]=csv.dict)
failed=()
for t in "${TARGETS[@]}"; do
  corpus="$BUILD_DIR/fuzz-corpus/$t" # grows across runs; the seeds are read, never written
  artifacts="$BUILD_DIR/fuzz-artifacts/$t"
  mkdir -p "$corpus" "$artifacts"
  echo "== fuzz_$t for ${SECONDS_EACH} s"
  if ! "$BUILD_DIR/fuzz_$t" "$corpus" "$SEEDS/$t" -dict="fuzz/${DICT[$t]}" -max_total_time="$SECONDS_EACH" \
       -max_len=65536 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
       -artifact_prefix="$artifacts/" 2>"$BUILD_DIR/fuzz-$t.log"; then
    failed+=("$t")
    tail -n 40 "$BUILD_DIR/fuzz-$t.log"
  fi
  grep -E '^stat::(number_of_executed_units|peak_rss_mb)|^Done' "$BUILD_DIR/fuzz-$t.log" || true
done
if ((${#failed[@]})); then
  echo "fuzz: crashes in: ${failed[*]} (inputs in $BUILD_DIR/fuzz-artifacts/)"
  exit 1
fi
echo "fuzz: no crash in ${TARGETS[*]} (${SECONDS_EACH} s each)"
