# Shared by the *_test.sh scripts: start the real server binary on a free loopback port with a
# config written under the build folder, wait for it, and stop it by its PID on exit.
# Not a test itself (no _test suffix). Needs: SERVER (binary), BUILD (folder), NAME (test name).

WORK="$BUILD/test-output/$NAME"
mkdir -p "$WORK"
SERVER_PID=""
PORT=""

fail() { echo "FAIL: $*" >&2; exit 1; }

write_config() {  # write_config FILE [extra json for "sim"/"http"...]
  cat >"$1" <<JSON
{
  "http":    { "bind": "127.0.0.1", "port": 0 },
  "cameras": { "left": "sim", "right": "sim", "width": 320, "height": 240, "fps": 30, "hfov_deg": 75.0 },
  "servos":  { "device": "sim", "on_exit": "neutral" },
  "control": { "mode": "geometric" },
  "sim":     { "realtime": true, "target": { "motion": "fixed", "position_mm": [0, 0, 600] } }
}
JSON
}

start_server() {  # start_server CONFIG ; sets SERVER_PID and PORT
  "$SERVER" --config "$1" --port 0 >"$WORK/server.out" 2>"$WORK/server.err" &
  SERVER_PID=$!
  for _ in $(seq 1 200); do
    PORT=$(sed -n 's|.*listening on http://127.0.0.1:\([0-9]*\).*|\1|p' "$WORK/server.out")
    [ -n "$PORT" ] && break
    kill -0 "$SERVER_PID" 2>/dev/null || { cat "$WORK/server.err" >&2; fail "server exited at start"; }
    sleep 0.1
  done
  [ -n "$PORT" ] || fail "server did not say which port it listens on"
  # The first frame: a snapshot answers once the rig has produced one.
  for _ in $(seq 1 200); do
    curl -sf -o /dev/null "http://127.0.0.1:$PORT/snapshot/left.jpg" && return 0
    sleep 0.1
  done
  fail "no snapshot within 20 s"
}

stop_server() {
  if [ -n "$SERVER_PID" ] && kill -0 "$SERVER_PID" 2>/dev/null; then
    kill -TERM "$SERVER_PID"
    wait "$SERVER_PID" || true
  fi
  SERVER_PID=""
}
trap stop_server EXIT

URL() { echo "http://127.0.0.1:$PORT$1"; }
