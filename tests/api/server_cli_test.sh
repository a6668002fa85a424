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

# Access: a bind beyond loopback needs a token (or --insecure-no-auth); the token never shows.
set +e; "$SERVER" --config "$WORK/config.json" --bind 0.0.0.0 --check-config >/dev/null 2>"$WORK/open.err"; rc=$?; set -e
[ "$rc" -eq 2 ] && grep -q "http.token" "$WORK/open.err" || fail "0.0.0.0 without a token: exit $rc, $(cat "$WORK/open.err")"
"$SERVER" --config "$WORK/config.json" --bind 0.0.0.0 --insecure-no-auth --check-config >/dev/null \
  || fail "--insecure-no-auth does not allow the bind"
VERGENCE_TOKEN=s3cret-from-env "$SERVER" --config "$WORK/config.json" --bind 0.0.0.0 --check-config >"$WORK/env.json" \
  || fail "VERGENCE_TOKEN does not count as a token"
python3 -c 'import json,sys; assert json.load(open(sys.argv[1]))["http"]["token"] == "(set)"' "$WORK/env.json" \
  || fail "the token is not shown as (set)"
! grep -q "s3cret-from-env" "$WORK/env.json" || fail "--check-config shows the token"
python3 - "$WORK/config.json" "$WORK/token.json" "$WORK/state/token" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))
c["http"].update({"token_file": sys.argv[3], "generate_token": True})
json.dump(c, open(sys.argv[2], "w"))
PY
rm -rf "$WORK/state"
"$SERVER" --config "$WORK/token.json" --check-config >/dev/null || fail "--check-config with a token to generate"
[ ! -e "$WORK/state/token" ] || fail "--check-config wrote the token file"
start_server "$WORK/token.json"
[ -f "$WORK/state/token" ] || fail "no token file generated"
[ "$(stat -c %a "$WORK/state/token")" = 600 ] || fail "the token file's mode is $(stat -c %a "$WORK/state/token")"
token=$(head -n 1 "$WORK/state/token")
[ "$(grep -c -- "$token" "$WORK/server.out")" -ge 1 ] || fail "the generated token is not shown at first start"
code=$(curl -s -o /dev/null -w '%{http_code}' -X POST "$(URL /api/recenter)")
[ "$code" = 401 ] || fail "a change without the token answers $code"
code=$(curl -s -o /dev/null -w '%{http_code}' -X POST -H "Authorization: Bearer $token" "$(URL /api/recenter)")
[ "$code" = 200 ] || fail "a change with the generated token answers $code"
code=$(curl -s -o /dev/null -w '%{http_code}' -X PUT -H "Authorization: Bearer $token" -d '{"mode":"manual"}' "$(URL /api/mode)")
[ "$code" = 415 ] || fail "curl -d (a form body) answers $code, not 415"
kill -TERM "$SERVER_PID"; wait "$SERVER_PID" || true; SERVER_PID=""
start_server "$WORK/token.json"
[ "$(head -n 1 "$WORK/state/token")" = "$token" ] || fail "the token file changed at the second start"
! grep -q -- "$token" "$WORK/server.out" "$WORK/server.err" || fail "the token is shown again at the second start"
grep -q "access token from $WORK/state/token" "$WORK/server.out" || fail "the second start does not say where the token is"
kill -TERM "$SERVER_PID"; wait "$SERVER_PID" || true; SERVER_PID=""

for signal in TERM INT; do
  start_server "$WORK/config.json"
  curl -sf -X PUT -H "Content-Type: application/json" -d '{"mode":"manual"}' "$(URL /api/mode)" >/dev/null
  curl -sf -X POST -H "Content-Type: application/json" -d '{"joint":"pan","delta_deg":5}' "$(URL /api/jog)" >/dev/null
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
echo "ok: CLI arguments, config check, token rules and clean stop on SIGTERM/SIGINT"
