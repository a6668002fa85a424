#!/usr/bin/env bash
# vergence-experiment's command line: bad arguments exit 2 naming them; a short run (two
# distances, one sample, stepped) prints its table and progress and writes CSV that parses, JSON
# that parses and SVG that is well-formed XML.
# Args: <server binary> <build dir>
set -euo pipefail
SERVER=$1 BUILD=$2 NAME=experiment_cli
. "$(dirname "$0")/server_helpers.sh"
EXP="$BUILD/vergence-experiment"

"$EXP" --help | grep -q -- "--distances" || fail "--help does not list --distances"
set +e
"$EXP" --frobnicate >/dev/null 2>&1; rc=$?
[ "$rc" -eq 2 ] || fail "an unknown argument exits $rc, not 2"
"$EXP" --distances 15,abc >/dev/null 2>"$WORK/bad.err"; rc=$?
[ "$rc" -eq 2 ] && grep -q '"abc" is not a distance' "$WORK/bad.err" || fail "a bad distance is not refused by name"
"$EXP" --mode manual >/dev/null 2>"$WORK/manual.err"; rc=$?
[ "$rc" -eq 2 ] && grep -q "not an automatic mode" "$WORK/manual.err" || fail "manual mode is not refused"
"$EXP" --protocol moving --scenario nothing >/dev/null 2>"$WORK/scenario.err"; rc=$?
[ "$rc" -eq 2 ] && grep -q "no moving scenario matches" "$WORK/scenario.err" || fail "a scenario matching none is not refused"
set -e

write_config "$WORK/config.json"
rm -rf "$WORK/out"
"$EXP" --config "$WORK/config.json" --mode geometric --samples 1 --distances 30,60 --out "$WORK/out" \
  >"$WORK/stdout" 2>"$WORK/stderr" || { cat "$WORK/stderr" >&2; fail "the short run failed"; }
grep -q "equation 5.1: ours" "$WORK/stdout" || fail "no table on stdout: $(cat "$WORK/stdout")"
grep -q "sample 1/1" "$WORK/stderr" && grep -q "ETA" "$WORK/stderr" && grep -q "done in" "$WORK/stderr" \
  || fail "no progress on stderr: $(cat "$WORK/stderr")"

python3 - "$WORK/out" <<'PY' || fail "the files written"
import csv, json, sys, xml.etree.ElementTree as ET
from pathlib import Path
out = Path(sys.argv[1])
run = out / "geometric-100mm-ideal"
result = json.loads((run / "result.json").read_text())
assert result["complete"] is True, result["error"]
assert [t["true_mm"] for t in result["trials"]] == [300, 600], result["trials"]
for t in result["trials"]:
    assert t["result"]["converged"] and abs(t["result"]["depth_mm"] - t["true_mm"]) < 0.03 * t["true_mm"], t
summary = result["summary"]
assert summary["failures"] == 0 and 0 <= summary["equation_5_1_cm"] < 1, summary
assert summary["seed_equation_5_1_cm"] > 0 and summary["distances"][0]["floor_mm"]["total"] > 0, summary
trials = list(csv.DictReader((run / "trials.csv").open()))
assert [float(r["true_cm"]) for r in trials] == [30.0, 60.0], trials
assert all(float(r["reading_cm"]) > 0 and r["converged"] == "1" for r in trials), trials
rows = list(csv.DictReader((run / "summary.csv").open()))
assert len(rows) == 2 and float(rows[1]["seed_mean_cm"]) == 56.6, rows
assert float(rows[1]["floor_cm"]) > float(rows[0]["floor_cm"]) > 0, rows
overview = json.loads((out / "summary.json").read_text())
assert overview["runs"][0]["folder"] == run.name, overview
for svg in (run / "figure_4_2.svg", out / "figure_5_1.svg"):
    root = ET.parse(svg).getroot()
    assert root.tag == "{http://www.w3.org/2000/svg}svg", (svg, root.tag)
    assert len(root.findall(".//{http://www.w3.org/2000/svg}circle")) > 0 or svg.name == "figure_5_1.svg"
bars = ET.parse(out / "figure_5_1.svg").getroot().findall(".//{http://www.w3.org/2000/svg}rect")
assert len(bars) >= 1 + 4 + 1, len(bars)  # background, the seed's four, ours
PY
# The moving protocol calibrates first when asked to, as the depth protocol does (it once took
# --calibrate and ignored it).
"$EXP" --config "$WORK/config.json" --protocol moving --mode pursuit --scenario step --profile seed-like \
  --calibrate 30,60 >"$WORK/moving.out" 2>"$WORK/moving.err" || { cat "$WORK/moving.err" >&2; fail "the calibrated moving run failed"; }
grep -q "calibration sample at 60 cm" "$WORK/moving.err" || fail "the moving run took no calibration sample: $(cat "$WORK/moving.err")"
grep -q "pursuit (seed-like, calibrated) | step" "$WORK/moving.out" || fail "the moving table does not say it ran calibrated: $(cat "$WORK/moving.out")"
# Calibrated from 22, 45 and 110 cm, a still face at 60 cm is held in the middle of both images:
# the face point followed once stayed 6.5 px off the face's centre there (anchored afresh on
# the point at each new scale), and calibration learnt the offset as a tilt offset.
"$EXP" --config "$(dirname "$0")/../../config/seed-100mm.json" --protocol moving --mode geometric \
  --scenario still --profile seed-like --calibrate 22,45,110 --quiet --out "$WORK/still" \
  >"$WORK/still.out" 2>"$WORK/still.err" || { cat "$WORK/still.err" >&2; fail "the calibrated still run failed"; }
python3 - "$WORK/still/moving.json" <<'PY' || fail "the calibrated still face: $(cat "$WORK/still.out")"
import json, sys
run = json.load(open(sys.argv[1]))["runs"][0]
assert run["error"] is None and run["scenario"] == "still at 60 cm", run
assert run["rms_px"]["left"] < 2 and run["rms_px"]["right"] < 2, run["rms_px"]
assert run["depth_rms_mm"] < 5, run["depth_rms_mm"]
PY
echo "PASS experiment_cli"
