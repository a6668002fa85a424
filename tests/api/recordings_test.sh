#!/usr/bin/env bash
# Recordings against the real binaries: record through the API, read both streams with
# ffprobe and ffmpeg, re-run the loop on it with vergence-replay, play it back as the cameras
# of a second server (a relative replay:DIR), and refuse what is not a recording.
# Args: <server binary> <build dir>
set -euo pipefail
SERVER=$1 BUILD=$2 NAME=recordings
. "$(dirname "$0")/server_helpers.sh"
WORK=$(cd "$WORK" && pwd)  # absolute: the replay below runs from inside it
REPLAY="$(dirname "$SERVER")/vergence-replay"
command -v ffprobe >/dev/null || fail "ffprobe missing (Debian package ffmpeg; scripts/install-deps.sh installs it)"
[ -x "$REPLAY" ] || fail "vergence-replay not built next to the server ($REPLAY)"
rm -rf "$WORK/state" "$WORK/broken"

json() {  # json FILE-OR-STDIN EXPRESSION: a value out of a JSON document
  python3 -c 'import json,sys; d=json.load(sys.stdin); print(eval(sys.argv[1], {"d": d}))' "$1"
}

write_config "$WORK/config.json"
python3 - "$WORK/config.json" "$WORK/state" <<'PY'
import json, sys
c = json.load(open(sys.argv[1])); c["state"] = {"dir": sys.argv[2]}
json.dump(c, open(sys.argv[1], "w"))
PY
start_server "$WORK/config.json"

started=$(curl -sf -X POST -H 'Content-Length: 0' "$(URL /api/recordings)") || fail "POST /api/recordings"
folder=$(echo "$started" | json 'd["folder"]')
id=$(echo "$started" | json 'd["id"]')
[ "$folder" = "$WORK/state/recordings/$id" ] || fail "folder $folder is not under state.dir"
for _ in $(seq 1 200); do
  frames=$(curl -sf "$(URL /api/recordings)" | json 'd["current"]["frames"]')
  [ "$frames" -ge 30 ] && break
  sleep 0.05
done
[ "$frames" -ge 30 ] || fail "the recording did not reach 30 frames"
curl -sf -X DELETE "$(URL /api/recordings/current)" >/dev/null || fail "DELETE /api/recordings/current"
stop_server
lines=$(wc -l <"$folder/frames.jsonl")

# Both streams as players see them: found by their extension, every frame decodes.
for eye in left right; do
  probe=$(ffprobe -v error -count_frames -show_entries stream=codec_name,width,height,nb_read_frames -of csv=p=0 "$folder/$eye.mjpeg")
  [ "$probe" = "mjpeg,320,240,$lines" ] || fail "$eye.mjpeg probes as '$probe', not mjpeg,320,240,$lines"
  ffmpeg -nostdin -y -v error -i "$folder/$eye.mjpeg" -f framemd5 "$WORK/$eye.md5" 2>"$WORK/$eye.err" || fail "ffmpeg $eye: $(cat "$WORK/$eye.err")"
  [ ! -s "$WORK/$eye.err" ] || fail "ffmpeg reported on $eye.mjpeg: $(cat "$WORK/$eye.err")"
  [ "$(grep -vc '^#' "$WORK/$eye.md5")" -eq "$lines" ] || fail "ffmpeg decoded a different number of $eye frames"
done

# The loop re-run on it in another mode, side by side with what was recorded.
"$REPLAY" "$folder" --mode gradual >"$WORK/report.txt" 2>"$WORK/report.err" || fail "vergence-replay: $(cat "$WORK/report.err")"
grep -q "replayed in gradual mode" "$WORK/report.txt" || fail "report: no mode line"
grep -q "^summary: $lines recorded frames, $lines replayed$" "$WORK/report.txt" || fail "report summary: $(grep summary "$WORK/report.txt")"
[ "$(grep -c '| *geometric .*| *gradual ' "$WORK/report.txt")" -eq "$lines" ] || fail "report: not one row per frame with both sides"
"$REPLAY" "$folder" --mode gradual --json --summary >"$WORK/report.json" || fail "vergence-replay --json"
[ "$(json 'd["summary"]["replay"]["modes"]' <"$WORK/report.json")" = "gradual" ] || fail "replayed mode"
[ "$(json 'd["summary"]["recorded"]["modes"]' <"$WORK/report.json")" = "geometric" ] || fail "recorded mode"
[ "$(json 'd["summary"]["faces"]["left"]["both"] > 0' <"$WORK/report.json")" = "True" ] || fail "no face found by both"
[ "$(json '"rows" in d' <"$WORK/report.json")" = "False" ] || fail "--summary keeps the rows out"

# Played back as a second server's cameras, the folder given relative to the working directory.
cat >"$WORK/replay.json" <<JSON
{ "http": { "bind": "127.0.0.1", "port": 0 },
  "cameras": { "left": "replay:state/recordings/$id", "right": "replay:state/recordings/$id" },
  "servos": { "device": "sim" }, "control": { "mode": "geometric" }, "state": { "dir": "$WORK/state2" } }
JSON
pushd "$WORK" >/dev/null
start_server "$WORK/replay.json"
status=$(curl -sf "$(URL /api/status)")
[ "$(echo "$status" | json 'd["cameras"]["left"]["source"]')" = "replay:state/recordings/$id" ] || fail "replay source: $status"
[ "$(echo "$status" | json 'd["servo_controller"]["dry_run"]')" = "True" ] || fail "replay servos are not a dry run"
for _ in $(seq 1 200); do
  faces=$(curl -sf "$(URL /api/status)" | json 'd["faces"]["left"] is not None and d["frame"] > 5')
  [ "$faces" = "True" ] && break
  sleep 0.05
done
[ "$faces" = "True" ] || fail "the replayed cameras show no face"
stop_server
popd >/dev/null

# Not a recording: the start is refused naming cameras.left, and so is --check-config.
sed "s|state/recordings/$id|$WORK/nothing-here|g" "$WORK/replay.json" >"$WORK/bad.json"
set +e
"$SERVER" --config "$WORK/bad.json" --check-config >/dev/null 2>"$WORK/bad.err"; rc=$?
set -e
[ "$rc" -eq 2 ] || fail "--check-config on a missing recording exited $rc, not 2"
grep -q "^vergence-server: cameras.left: \"replay:$WORK/nothing-here\" is not a recording" "$WORK/bad.err" || fail "refusal: $(cat "$WORK/bad.err")"
set +e
timeout 20 "$SERVER" --config "$WORK/bad.json" >/dev/null 2>"$WORK/bad-start.err"; rc=$?
set -e
[ "$rc" -eq 2 ] || fail "starting on a missing recording exited $rc, not 2"
grep -q "cameras.left" "$WORK/bad-start.err" || fail "start refusal: $(cat "$WORK/bad-start.err")"

# A recording cut short: vergence-replay names the file and the line and exits 1.
cp -r "$folder" "$WORK/broken"
truncate -s -5000 "$WORK/broken/right.mjpeg"
set +e
"$REPLAY" "$WORK/broken" >/dev/null 2>"$WORK/broken.err"; rc=$?
set -e
[ "$rc" -eq 1 ] || fail "vergence-replay on a truncated recording exited $rc, not 1"
grep -q "frames.jsonl line [0-9]*: right.mjpeg bytes .* lie past its end" "$WORK/broken.err" || fail "truncation: $(cat "$WORK/broken.err")"
echo "ok: recorded $lines frames, read by ffprobe and ffmpeg, replayed by vergence-replay and as cameras; bad input refused"
