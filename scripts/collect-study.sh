#!/usr/bin/env bash
# Adds what a reader needs from a sweep folder to the collected study in the repository:
#   scripts/collect-study.sh [SWEEP_DIR] [DEST]   (defaults: runs/sweep docs/results/setupd100)
# Runs sweep-merge (summary of the finished conditions), joins them to the
# conditions DEST already holds (scripts/study_merge.py: a condition in both is
# the sweep's), reports the union and copies summary.csv/json, the report
# figures (PNG + SVG), index.html and its tables, progress.json (conditions
# done, their simulate/analyze wall time, the machine) and conditions.md. So a
# study spans sittings on machines that do not keep their run folders: a later
# sweep over the missing conditions is collected into the same DEST. Safe to run
# while the sweep is still running: it only reads the finished cases (DONE
# markers). Large per-case files (signals, VTK) stay out.
set -euo pipefail
cd "$(dirname "$0")/.."
SWEEP=${1:-runs/sweep}
DEST=${2:-docs/results/setupd100}
BIN=${MILLSENSE:-build/millsense}
PY=${PYTHON:-/usr/bin/python3}
[ -x "$BIN" ] || { echo "collect-study: $BIN not built (scripts/setup.sh)" >&2; exit 2; }
[ -f "$SWEEP/sweep.json" ] || { echo "collect-study: $SWEEP is not a sweep folder (no sweep.json)" >&2; exit 2; }
mkdir -p "$DEST/report"
NAME=$(basename "$(cd "$DEST" && pwd)") # the report is titled by the study folder
STAGE=$(mktemp -d "${TMPDIR:-/tmp}/collect-study.XXXXXX")
trap 'rm -rf "$STAGE"' EXIT

"$BIN" sweep-merge "$SWEEP" || true # exit 1 while conditions are missing; the summary is written anyway
"$PY" scripts/study_merge.py stage "$SWEEP" "$DEST" "$STAGE/$NAME"
"$BIN" report "$STAGE/$NAME" || echo "collect-study: report exited $?" >&2

cp "$STAGE/$NAME/summary.csv" "$STAGE/$NAME/summary.json" "$DEST/"
find "$DEST/report" -maxdepth 1 -type f -delete
for f in "$STAGE/$NAME"/report/*.png "$STAGE/$NAME"/report/*.svg "$STAGE/$NAME"/report/index.html \
  "$STAGE/$NAME"/report/findings.json "$STAGE/$NAME"/report/summary_errors.csv \
  "$STAGE/$NAME"/report/average_forces_all.csv; do
  [ -f "$f" ] && cp "$f" "$DEST/report/"
done

# One condition's run report (Figs. 11-15, 21, 24) goes along, so the sweep
# index's link to it works in the repository: the finished case nearest
# 75 % speed / 35 % fill, the middle of Table 1, unless REPRESENTATIVE names one
# or the one DEST already holds is as near (a sweep over other conditions).
REP=${REPRESENTATIVE:-$("$PY" - "$SWEEP" "$DEST" <<'PYEOF'
import glob, json, os, sys
sweep, dest = sys.argv[1:]
def dist(s):
    return abs(s["speed_frac"] - 0.75) + abs(s["fill_frac"] - 0.35)
best = None
for c in json.load(open(os.path.join(sweep, "sweep.json")))["cases"]:
    d = os.path.join(sweep, "cases", c["name"])
    if not os.path.isfile(os.path.join(d, "DONE")):
        continue
    s = json.load(open(os.path.join(d, "summary.json")))
    if best is None or dist(s) < best[0]:
        best = (dist(s), c["name"])
for p in glob.glob(os.path.join(dest, "cases", "*", "summary.json")):
    if best is not None and dist(json.load(open(p))) <= best[0]:
        best = None  # DEST keeps its own
        break
print(best[1] if best else "")
PYEOF
)}
if [ -n "$REP" ]; then
  # (re)made when missing or older than the case's analysis (a case analysed again)
  if [ ! -f "$SWEEP/cases/$REP/report/index.html" ] ||
    [ "$SWEEP/cases/$REP/analysis/analysis.json" -nt "$SWEEP/cases/$REP/report/index.html" ]; then
    "$BIN" report "$SWEEP/cases/$REP" || echo "collect-study: report of $REP exited $?" >&2
  fi
  if [ -f "$SWEEP/cases/$REP/report/index.html" ]; then
    rm -rf "$DEST/cases"
    mkdir -p "$DEST/cases/$REP/report"
    cp "$SWEEP/cases/$REP"/report/*.png "$SWEEP/cases/$REP"/report/*.svg "$SWEEP/cases/$REP/report/index.html" \
      "$DEST/cases/$REP/report/"
    for f in summary_errors.csv anim_window_revolution.gif; do
      [ -f "$SWEEP/cases/$REP/report/$f" ] && cp "$SWEEP/cases/$REP/report/$f" "$DEST/cases/$REP/report/"
    done
    # the run's small files; signals.csv and vtk/ stay in the sweep folder (docs/results stays lean)
    cp "$SWEEP/cases/$REP/summary.json" "$DEST/cases/$REP/"
    for f in case.resolved.toml log.txt; do
      [ -f "$SWEEP/cases/$REP/$f" ] && cp "$SWEEP/cases/$REP/$f" "$DEST/cases/$REP/"
    done
    if [ -f "$SWEEP/cases/$REP/analysis/analysis.json" ]; then
      cp "$SWEEP/cases/$REP/analysis/analysis.json" "$DEST/cases/$REP/"
    fi
  fi
fi

# The sweep index links every case folder; in the repository only the copied
# case exists, so the other names stay as plain text instead of dead links.
# The copied case's page links the run's files: those left in the sweep
# folder (signals.csv, vtk/) become plain text too.
/usr/bin/env python3 - "$DEST" <<'EOF'
import glob, os, re, sys
dest = sys.argv[1]
for page in glob.glob(os.path.join(dest, "cases", "*", "report", "index.html")):
    here = os.path.dirname(page)
    text = open(page).read()
    def keep(m):
        return m.group(0) if os.path.isfile(os.path.join(here, m.group(1))) else m.group(2)
    text = re.sub(r'<a href="([^"#:]+)"[^>]*>(.*?)</a>', keep, text)
    open(page, "w").write(text)
page = os.path.join(dest, "report", "index.html")
if os.path.isfile(page):
    text = open(page).read()
    def fix(m):
        name, label = m.group(1), m.group(3)
        if os.path.isfile(os.path.join(dest, "cases", name, "report", "index.html")):
            return f'<a href="../cases/{name}/report/index.html">{label}</a>'
        return label
    text = re.sub(r'<a href="\.\./cases/([^/"]+)/([^"]*)">([^<]*)</a>', fix, text)
    open(page, "w").write(text)
EOF

"$PY" - "$SWEEP" "$STAGE/$NAME/progress.json" <<'EOF'
import json, os, platform, sys
sweep, out = sys.argv[1], sys.argv[2]
manifest = json.load(open(os.path.join(sweep, "sweep.json")))
done, sim, ana = [], 0.0, 0.0
for c in manifest["cases"]:
    p = os.path.join(sweep, "cases", c["name"], "DONE")
    if os.path.isfile(p):
        d = json.load(open(p))
        done.append(c["name"])
        # summary.json's wall_s counts every sitting of a resumed case; DONE only the last one
        try:
            summ = json.load(open(os.path.join(sweep, "cases", c["name"], "summary.json")))
            sim += summ.get("wall_s", d.get("simulate_wall_s", 0.0))
        except (OSError, ValueError):
            sim += d.get("simulate_wall_s", 0.0)
        ana += d.get("analyze_wall_s", 0.0)
cpu = "unknown"
try:
    for line in open("/proc/cpuinfo"):
        if line.startswith("model name"):
            cpu = line.split(":", 1)[1].strip()
            break
except OSError:
    pass
json.dump({"conditions_total": len(manifest["cases"]), "conditions_done": len(done), "done": done,
           "simulate_wall_s_sum": round(sim, 1), "analyze_wall_s_sum": round(ana, 1),
           "note": "simulate wall times of every sitting of each case (summary.json wall_s), summed",
           "machine": {"cpu": cpu, "cores": os.cpu_count(), "system": platform.platform()}},
          open(out, "w"), indent=2)
print(f"collect-study: {len(done)} of {len(manifest['cases'])} conditions finished in {sweep}")

# conditions.md: one row per finished condition, in grid order, for the README, with the standard
# error of P_DEM,Ring the report computed (findings.json: per fill, per speed; docs/compare.md)
ring_se = {}
try:
    for pf in json.load(open(os.path.join(os.path.dirname(out), "report", "findings.json")))["per_fill"]:
        for sp, se in zip(pf["speeds_pct"], pf.get("power_stderr_w") or []):
            ring_se[(round(sp, 3), round(pf["fill_pct"], 3))] = se
except (OSError, ValueError, KeyError, TypeError):
    pass
rows = []
for c in manifest["cases"]:
    d = os.path.join(sweep, "cases", c["name"])
    if c["name"] not in done:
        continue
    s = json.load(open(os.path.join(d, "summary.json")))
    try:
        a = json.load(open(os.path.join(d, "analysis", "analysis.json")))
    except (OSError, ValueError):
        a = {}
    def f(v, fmt):
        return fmt.format(v) if isinstance(v, (int, float)) and v == v else "–"
    rows.append("| " + " | ".join([
        f(100 * s["speed_frac"], "{:.0f}"), f(100 * s["fill_frac"], "{:g}"), f(s.get("ball_count"), "{:d}"),
        f(s.get("p_dem_ring_w"), "{:.1f}"),
        f(ring_se.get((round(100 * s["speed_frac"], 3), round(100 * s["fill_frac"], 3))), "{:.1f}"),
        f(s.get("p_dem_covers_w"), "{:.1f}"), f(s.get("p_dem_mill_w"), "{:.1f}"),
        f(s.get("t_dem_ring_nm"), "{:.2f}"), f(a.get("t_ff_nm"), "{:.1f}"), f(a.get("t_bf_nm"), "{:.1f}"),
        f(a.get("p_forces_w"), "{:.1f}"), f(a.get("diff_forces_dem_pct"), "{:.2f}"),
        f(a.get("diff_forces_exact_dem_pct"), "{:.2f}"), f(a.get("toe_deg"), "{:.1f}"),
        f(a.get("shoulder_deg"), "{:.1f}"), f(a.get("impact_deg"), "{:.1f}"),
        f(100 * s.get("energy_balance_rel_err", float("nan")), "{:+.2f}"),
        f(s.get("wall_s"), "{:.0f}")]) + " |")
head = ("| speed % | fill % | balls | P_DEM,Ring W | ± W (standard error) | P_DEM,Covers W | P_DEM,Mill W | "
        "T_DEM,Ring N m | T_FF N m | T_BF N m | P_Forces W | diff % | diff exact % | toe ° | shoulder ° | "
        "impact ° | energy bal. % | wall s |\n"
        "|" + "---|" * 18 + "\n")
open(os.path.join(os.path.dirname(out), "conditions.md"), "w").write(
    "<!-- written by scripts/collect-study.sh -->\n" + head + "\n".join(rows) + "\n")
EOF
"$PY" scripts/study_merge.py finish "$SWEEP" "$DEST" "$STAGE/$NAME"
