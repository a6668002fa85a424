#!/usr/bin/env bash
# MQTT against the real server binary and a real broker that wants a login: the password file
# works and its secret appears nowhere (output, --check-config, GET /api/config), a bad payload
# gives a log line, kill -9 makes the broker publish the last will ("offline", retained), and a
# wrong password is refused by the broker while the server keeps serving.
# Args: <server binary> <build dir>
set -euo pipefail
SERVER=$1 BUILD=$2 NAME=mqtt_server
. "$(dirname "$0")/server_helpers.sh"
for tool in /usr/sbin/mosquitto mosquitto_passwd mosquitto_sub mosquitto_pub; do
  command -v "$tool" >/dev/null || fail "$tool missing (Debian packages mosquitto, mosquitto-clients; scripts/install-deps.sh)"
done

SECRET='pw-Zq8!k2 x'
BROKER_PID=""
stop_all() {
  stop_server
  if [ -n "$BROKER_PID" ]; then kill -TERM "$BROKER_PID" 2>/dev/null || true; wait "$BROKER_PID" 2>/dev/null || true; fi
}
trap stop_all EXIT

BROKER_PORT=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
rm -f "$WORK/passwd"
mosquitto_passwd -b -c "$WORK/passwd" head "$SECRET" 2>/dev/null
mosquitto_passwd -b "$WORK/passwd" watcher watcher-pw 2>/dev/null
cat >"$WORK/mosquitto.conf" <<CONF
listener $BROKER_PORT 127.0.0.1
allow_anonymous false
password_file $WORK/passwd
persistence false
log_dest stderr
# Run as root, mosquitto drops to its own user, which cannot read a password file in a private
# folder (a clean clone in a mktemp -d): stay who we are.
user $(id -un)
CONF
/usr/sbin/mosquitto -c "$WORK/mosquitto.conf" 2>"$WORK/mosquitto.log" &
BROKER_PID=$!
sub() {  # sub TOPIC -> the first message (retained or new) within 20 s
  mosquitto_sub -h 127.0.0.1 -p "$BROKER_PORT" -u watcher -P watcher-pw -t "$1" -C 1 -W 20 2>/dev/null || true
}
for _ in $(seq 1 100); do
  mosquitto_pub -h 127.0.0.1 -p "$BROKER_PORT" -u watcher -P watcher-pw -t probe -m x 2>/dev/null && break
  sleep 0.1
done

printf '%s\nthe second line is not read\n' "$SECRET" >"$WORK/mqtt-password"
server_config() {  # server_config FILE PASSWORD_FILE
  write_config "$1"
  python3 - "$1" "$BROKER_PORT" "$2" <<'PY'
import json, sys
path, port, password_file = sys.argv[1], int(sys.argv[2]), sys.argv[3]
config = json.load(open(path))
config["mqtt"] = {"port": port, "prefix": "script/head", "username": "head", "password_file": password_file,
                  "rate_hz": 5, "reconnect_max_s": 2}
json.dump(config, open(path, "w"))
PY
}
server_config "$WORK/config.json" "$WORK/mqtt-password"

"$SERVER" --config "$WORK/config.json" --check-config >"$WORK/check.out" 2>&1 || fail "--check-config: $(cat "$WORK/check.out")"
grep -q '"password_file"' "$WORK/check.out" || fail "--check-config does not echo mqtt.password_file"
start_server "$WORK/config.json"
[ "$(sub script/head/availability)" = "online" ] || fail "no retained online from the server: $(cat "$WORK/server.err")"
# The first status can go out before the loop has cycled (health "down": 0 Hz); within the
# next ten (two seconds at rate_hz 5) the head is up.
status=$(mosquitto_sub -h 127.0.0.1 -p "$BROKER_PORT" -u watcher -P watcher-pw -t script/head/status -C 10 -W 20 2>/dev/null || true)
python3 -c '
import json, sys
docs = [json.loads(line) for line in sys.argv[1].splitlines() if line.strip()]
assert docs and all("servos" in d for d in docs)
assert any(d["health"]["state"] in ("ok", "degraded") for d in docs)' "$status" \
  || fail "status on script/head/status: $status"

# A bad payload: ignored, and the log says why.
mosquitto_pub -h 127.0.0.1 -p "$BROKER_PORT" -u watcher -P watcher-pw -t script/head/set/mode -m sideways
for _ in $(seq 1 100); do grep -q 'mqtt: ignored script/head/set/mode: "sideways" is not one of' "$WORK/server.err" && break; sleep 0.1; done
grep -q 'mqtt: ignored script/head/set/mode: "sideways" is not one of' "$WORK/server.err" || fail "no log line for a bad mode: $(cat "$WORK/server.err")"

curl -sf "$(URL /api/config)" >"$WORK/api-config.json" || fail "GET /api/config"
for file in "$WORK/server.out" "$WORK/server.err" "$WORK/check.out" "$WORK/api-config.json"; do
  if grep -qF "$SECRET" "$file"; then fail "the MQTT password appears in $(basename "$file")"; fi
done

# kill -9: no clean goodbye, so the broker publishes the server's last will.
kill -KILL "$SERVER_PID"
wait "$SERVER_PID" 2>/dev/null || true
SERVER_PID=""
[ "$(sub script/head/availability)" = "offline" ] || fail "no last will (offline) after kill -9"

# A wrong password: the broker refuses, the server says so and goes on serving.
printf 'not-the-password\n' >"$WORK/wrong-password"
server_config "$WORK/config-wrong.json" "$WORK/wrong-password"
start_server "$WORK/config-wrong.json"
for _ in $(seq 1 100); do grep -q 'mqtt: the broker refused the connection' "$WORK/server.err" && break; sleep 0.1; done
grep -q 'mqtt: the broker refused the connection' "$WORK/server.err" || fail "no log line for a refused login: $(cat "$WORK/server.err")"
curl -sf -o /dev/null "$(URL /api/status)" || fail "the server stopped serving after a refused login"
sleep 3  # a few more attempts (the pause is at most 2 s): the same refusal is logged once
[ "$(grep -c 'mqtt: ' "$WORK/server.err")" -eq 1 ] || fail "a repeated refusal is logged more than once: $(cat "$WORK/server.err")"
[ "$(sub script/head/availability)" = "offline" ] || fail "a refused client changed the availability"
echo "ok: MQTT login from a password file, secret kept, bad payload logged, last will, refused login survived"
