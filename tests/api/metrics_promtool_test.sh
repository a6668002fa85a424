#!/usr/bin/env bash
# /metrics as Prometheus itself parses and lints it (`promtool check metrics`, Debian's
# prometheus package), on a running server with a converged fixation, a stream client and
# counted requests, so that every metric family is in the document.
# Args: <server binary> <build dir>
set -euo pipefail
SERVER=$1 BUILD=$2 NAME=metrics_promtool
. "$(dirname "$0")/server_helpers.sh"
command -v promtool >/dev/null || fail "promtool missing (Debian package prometheus; scripts/install-deps.sh installs it)"

write_config "$WORK/config.json"
start_server "$WORK/config.json"

# A depth reading first (vergence_depth_meters only exists once there is one); bounded.
for _ in $(seq 1 300); do
  curl -sf "$(URL /api/status)" | python3 -c 'import json,sys; sys.exit(json.load(sys.stdin)["depth_mm"] is None)' && break
  sleep 0.1
done
curl -sf -o /dev/null "$(URL /api/nothing-here)" || true   # a 404 in the request counters
curl -s -o /dev/null --max-time 3 "$(URL /stream/left.mjpg)" &
stream_pid=$!
sleep 1
curl -sf -o "$WORK/metrics.txt" "$(URL /metrics)"
wait "$stream_pid" || true

for family in vergence_loop_hz vergence_frames_total vergence_detect_seconds vergence_depth_meters \
              vergence_stream_clients 'vergence_http_requests_total{code="404"}'; do
  grep -qF "$family" "$WORK/metrics.txt" || fail "/metrics has no $family"
done
if ! promtool check metrics <"$WORK/metrics.txt" >"$WORK/promtool.out" 2>&1; then
  fail "promtool check metrics: $(cat "$WORK/promtool.out")"
fi
# The checker itself refuses what it should: the same document with one value broken.
sed '0,/^vergence_loop_hz /s/^vergence_loop_hz .*/vergence_loop_hz fast/' "$WORK/metrics.txt" >"$WORK/broken.txt"
if promtool check metrics <"$WORK/broken.txt" >/dev/null 2>&1; then fail "promtool accepted a broken document"; fi
echo "ok: /metrics passes promtool check metrics ($(grep -c '^# TYPE' "$WORK/metrics.txt") families)"
