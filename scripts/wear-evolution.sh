#!/usr/bin/env bash
# Liner-profile evolution: N wear steps of H hours each from a mill case.
#   scripts/wear-evolution.sh CASE.toml N HOURS OUT [simulate options, e.g. --threads 2 --set KEY=VALUE]
# OUT/step0 is the case as given; step k+1 is step k's ring worn by HOURS of
# the wear measured in step k's run (millsense wear-step). Each step is a run
# folder (analysed), OUT/wear_k/ holds the worn case, and OUT/compare/ is
# `millsense compare` of all steps against step 0: powers, face torques and
# forces; OUT/profile_evolution.csv (scripts/wear_table.py) adds lifter 0 as measured on each
# step's mesh (wear_k/wear_step.json: height, top width, face angles) and the depths per face.
# Resumable: a finished step (summary.json present) is not run again; a run
# folder already at OUT/step0 (a finished run of CASE) is taken as step 0. The last
# step's worn case (OUT/wear_{N+1}) is written too, so a longer chain can go on from it.
# WEAR_STEP_OPTIONS passes options to every wear step, e.g. calibrated
# coefficients: WEAR_STEP_OPTIONS="--shear-coefficient 6e-13 --impact-coefficient 6e-14".
# WEAR_KEEP=DIR (a folder in the repository) makes the chain outlive the machine: each
# finished step's lean files (summary.json, log.txt, case.resolved.toml, analysis.json and
# average_forces.csv: what compare and the table read) and each worn case (wear_k: case.toml,
# geometry/*.stl, wear_step.json) are copied there, and a step or worn case missing in OUT is
# taken from there, so a later sitting on a new machine goes on from the last kept step.
set -euo pipefail
# the files of a finished, analysed step that compare and wear_table.py read
KEPT=(summary.json log.txt case.resolved.toml analysis/analysis.json analysis/average_forces.csv)
copy_kept() { # FROM TO: the KEPT files that FROM has
  local f
  for f in "${KEPT[@]}"; do
    [ -f "$1/$f" ] || continue
    mkdir -p "$2/$(dirname "$f")" && cp "$1/$f" "$2/$f"
  done
}
restore_step() { # KEEP_DIR RUN: only into a step that has no run of its own
  [ -f "$1/summary.json" ] && [ ! -e "$2" ] || return 0
  copy_kept "$1" "$2"
  echo "wear evolution: $2 taken from $1"
}
# the whole script is one function, parsed before it runs: bash reads a script as it goes,
# and an edit during a chain of runs would otherwise change what the rest of it does
main() {
  [ $# -ge 4 ] || { sed -n '2,19p' "$0"; exit 2; }
  case_file=$1 steps=$2 hours=$3 out=$4
  shift 4
  ms=${MILLSENSE:-$(dirname "$0")/../build/millsense}
  mkdir -p "$out"
  keep=${WEAR_KEEP:-}
  current=$case_file
  runs=()
  for ((k = 0; k <= steps; k++)); do
    run="$out/step$k" worn="$out/wear_$((k + 1))"
    [ -z "$keep" ] || restore_step "$keep/step$k" "$run"
    if [ ! -f "$run/summary.json" ]; then
      if [ -f "$run/checkpoint.bin" ]; then "$ms" simulate --resume "$run"
      else "$ms" simulate "$current" --out "$run" --force "$@"; fi
    fi
    [ -f "$run/analysis/analysis.json" ] || "$ms" analyze "$run"
    [ -z "$keep" ] || copy_kept "$run" "$keep/step$k"
    runs+=("$run")
    # the last step's worn case too: a later, longer chain goes on from it
    [ -z "$keep" ] || [ -f "$worn/case.toml" ] || [ ! -f "$keep/wear_$((k + 1))/case.toml" ] ||
      cp -r "$keep/wear_$((k + 1))" "$worn"
    # a restored step has no wear_triangles.csv: its worn case comes from the keep folder too
    if [ -f "$run/wear_triangles.csv" ] || [ ! -f "$worn/case.toml" ]; then
      # shellcheck disable=SC2086 # the options are words
      "$ms" wear-step "$run" --hours "$hours" --out "$worn" --force ${WEAR_STEP_OPTIONS:-}
    fi
    if [ -n "$keep" ]; then
      rm -rf "$keep/wear_$((k + 1))" && mkdir -p "$keep/wear_$((k + 1))"
      cp -r "$worn/case.toml" "$worn/wear_step.json" "$worn/geometry" "$keep/wear_$((k + 1))/"
    fi
    current="$worn/case.toml"
  done
  labels=()
  for ((k = 0; k <= steps; k++)); do labels+=(--label "$((k * ${hours%.*})) h"); done
  "$ms" compare "${runs[@]}" --out "$out/compare" "${labels[@]}"
  # lifter 0's measured profile, the depths and the powers and torques of every step in one table
  python3 "$(dirname "$0")/wear_table.py" "$out" "$hours"
  echo "wear evolution: $out/compare/index.html"
}
main "$@"
exit
