#!/usr/bin/env bash
# vergence-server's command line: --help, --version, --check-config (0, or 2 with the key named),
# --bind/--port overrides, and a clean stop on SIGTERM and SIGINT (servos as on_exit says).
# Args: <server binary> <build dir>
set -euo pipefail
SERVER=$1 BUILD=$2 NAME=server_cli
. "$(dirname "$0")/server_helpers.sh"

"$SERVER" --help | grep -q -- "--check-config" || fail "--help does not list --check-config"
"$SERVER" --version | grep -Eq '^vergence-server [0-9]+\.[0-9]+' || fail "--version"
set +e; "$SERVER" --frobnicate >/dev/null 2>&1; rc=$?; set -e
[ "$rc" -eq 2 ] || fail "an unknown argument exits $rc, not 2"

write_config "$WORK/config.json"
"$SERVER" --config "$WORK/config.json" --port 9123 --bind 127.0.0.2 --check-config >"$WORK/effective.json"
python3 - "$WORK/effective.json" <<'PY' || fail "--check-config output"
import json, sys
c = json.load(open(sys.argv[1]))
assert c["http"]["port"] == 9123 and c["http"]["bind"] == "127.0.0.2", c["http"]
assert c["cameras"]["width"] == 320 and c["servos"]["on_exit"] == "neutral"
PY

echo '{ "rig": { "baseline_mm": -1 } }' >"$WORK/bad.json"
set +e; "$SERVER" --config "$WORK/bad.json" --check-config >/dev/null 2>"$WORK/bad.err"; rc=$?; set -e
[ "$rc" -eq 2 ] || fail "a bad config exits $rc, not 2"
grep -q "rig.baseline_mm" "$WORK/bad.err" || fail "the error does not name the key: $(cat "$WORK/bad.err")"
echo '{ "rig": { "baseline_mm": 100 }, "colour": "red" }' >"$WORK/unknown.json"
set +e; "$SERVER" --config "$WORK/unknown.json" --check-config >/dev/null 2>"$WORK/unknown.err"; rc=$?; set -e
[ "$rc" -eq 2 ] && grep -q "colour" "$WORK/unknown.err" || fail "an unknown key is not refused by name"

for signal in TERM INT; do
  start_server "$WORK/config.json"
  curl -sf -X PUT -d '{"mode":"manual"}' "$(URL /api/mode)" >/dev/null
  curl -sf -X POST -d '{"joint":"pan","delta_deg":5}' "$(URL /api/jog)" >/dev/null
  # A stream client is connected while the server stops: it must not hold the stop up.
  curl -s -o /dev/null --max-time 30 "$(URL /stream/left.mjpg)" &
  curl_pid=$!
  sleep 0.5
  kill -"$signal" "$SERVER_PID"
  set +e; wait "$SERVER_PID"; rc=$?; set -e
  SERVER_PID=""
  [ "$rc" -eq 0 ] || fail "SIG$signal: the server exited $rc"
  grep -q "stopping" "$WORK/server.out" || fail "SIG$signal: no stop message"
  wait "$curl_pid" || true
done
echo "ok: CLI arguments, config check and clean stop on SIGTERM/SIGINT"
