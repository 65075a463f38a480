#!/usr/bin/env bash
# Mutation check (issue 22): plants one deliberate fault at a time in a
# scratch checkout of HEAD, rebuilds, runs the tests that guard that part of
# the code, and reports whether they failed. A fault that no test catches is
# a hole in the suite. The table goes to stdout (and to $1 if given);
# docs/verification.md holds the last result.
#
#   scripts/mutation-check.sh [OUT.md]      # about 10 min on 2 cores
#   FULL=1 scripts/mutation-check.sh        # the whole suite per fault (~1 h)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
work=${MUT_DIR:-/tmp/millsense-mutation-$$}
out=${1:-}
jobs=$(nproc)

cleanup() { git -C "$root" worktree remove --force "$work" >/dev/null 2>&1 || rm -rf "$work"; }
trap cleanup EXIT
git -C "$root" worktree add --detach "$work" HEAD >/dev/null
cmake -S "$work" -B "$work/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
echo "building the unmutated tree once ..." >&2
cmake --build "$work/build" -j"$jobs" >/dev/null

# name | file | text to find (exactly once) | replacement | ctest -R regex of the guarding tests
mutations=(
  "BF torque sign flipped (eq. 29)|src/analysis/face_geometry.cpp|return -lf.normal_n * arms.bf_m; // eq. 29|return lf.normal_n * arms.bf_m; // eq. 29|FaceGeometry|RunAnalysis|E2E|e2e"
  "FF lever arm 1 % long (centroid arms)|src/analysis/face_geometry.cpp|arms.ff_m = 0.5 * (d - h) / std::cos(fa.epsilon_rad);|arms.ff_m = 1.01 * 0.5 * (d - h) / std::cos(fa.epsilon_rad);|FaceGeometry|RunAnalysis|E2E|e2e"
  "mu_static used as mu_dynamic for pairs of two materials|src/dem/world.cpp|c.mu_dynamic = in.mu_dynamic;|c.mu_dynamic = a != b ? in.mu_static : in.mu_dynamic;|Verification"
  "rolling couple of wall contacts dropped|src/dem/world_forces.cpp|t += cross(arm, r.force) + r.rolling;|t += cross(arm, r.force);|Verification"
  "signal sample interval one step long|src/sensors/virtual_sensors.cpp|if (t_acc_ + 0.5 * dt < interval_s_) return false;|if (t_acc_ + 0.5 * dt < interval_s_ + dt) return false;|SignalRecorder|VirtualSensors|MillCheckpoint"
  "pair history not reversed when a sort swaps the pair|src/dem/neighbor_list.cpp|out.tangential_spring = -out.tangential_spring;|(void)0;|Verification|NeighborList"
)

table="| planted fault | file | tests run | result | failing tests |
|---|---|---|---|---|"
missed=0
for m in "${mutations[@]}"; do
  IFS='|' read -r name file find repl regex_rest <<<"$m"
  regex=${regex_rest}
  [[ -n "${FULL:-}" ]] && regex="."
  python3 - "$work/$file" "$find" "$repl" <<'PY'
import sys
path, find, repl = sys.argv[1:4]
s = open(path).read()
if s.count(find) != 1:
    sys.exit(f"{path}: the text to mutate occurs {s.count(find)} times: {find!r}")
open(path, "w").write(s.replace(find, repl))
PY
  echo "== $name: building ..." >&2
  if ! cmake --build "$work/build" -j"$jobs" >"$work/build.log" 2>&1; then
    result="caught (does not compile)"; failing="-"
  else
    echo "== $name: ctest -R '$regex' ..." >&2
    if (cd "$work/build" && ctest -R "$regex" -j1 --timeout 600 >"$work/ctest.log" 2>&1); then
      result="**MISSED**"; failing="-"; missed=$((missed + 1))
    else
      result="caught"
      failing=$(grep -E "^\s+[0-9]+ - " "$work/ctest.log" | sed -E 's/^\s+[0-9]+ - ([^ ]+).*/\1/' | head -6 | paste -sd ' ' -)
    fi
  fi
  git -C "$work" checkout -- "$file"
  table+="
| $name | \`$file\` | \`$regex\` | $result | $failing |"
done
echo "$table"
[[ -n "$out" ]] && echo "$table" >"$out"
echo "$missed fault(s) missed" >&2
exit $((missed > 0))
