#!/usr/bin/env bash
# The MJPEG streams and snapshots as ffprobe, ffmpeg and curl see them, against the real server
# binary: sizes match, frames decode without errors, several ffmpeg clients at once.
# Args: <server binary> <build dir>
set -euo pipefail
SERVER=$1 BUILD=$2 NAME=streams_ffmpeg
. "$(dirname "$0")/server_helpers.sh"
command -v ffprobe >/dev/null || fail "ffprobe missing (Debian package ffmpeg; scripts/install-deps.sh installs it)"

write_config "$WORK/config.json"
start_server "$WORK/config.json"

probe_size() {  # probe_size URL -> WIDTHxHEIGHT
  timeout 30 ffprobe -v error -f mpjpeg -select_streams v:0 -show_entries stream=width,height -of csv=s=x:p=0 "$1" | head -1
}
[ "$(probe_size "$(URL /stream/left.mjpg)")" = "320x240" ] || fail "left stream size"
[ "$(probe_size "$(URL /stream/stereo.mjpg)")" = "640x240" ] || fail "stereo stream size"
[ "$(probe_size "$(URL '/stream/right.mjpg?width=160&overlay=1')")" = "160x120" ] || fail "scaled stream size"
[ "$(probe_size "$(URL '/?action=stream&eye=stereo')")" = "640x240" ] || fail "mjpg-streamer URL size"

# Three decoders at once, 20 frames each, with no decode error reported.
pids=()
for i in 1 2 3; do
  timeout 60 ffmpeg -nostdin -y -v error -f mpjpeg -i "$(URL /stream/left.mjpg)" -frames:v 20 -f framemd5 "$WORK/ffmpeg-$i.md5" \
    2>"$WORK/ffmpeg-$i.err" &
  pids+=($!)
done
for pid in "${pids[@]}"; do wait "$pid" || fail "an ffmpeg client failed: $(cat "$WORK"/ffmpeg-*.err)"; done
for i in 1 2 3; do
  frames=$(grep -vc '^#' "$WORK/ffmpeg-$i.md5")
  [ "$frames" -eq 20 ] || fail "ffmpeg client $i decoded $frames frames, not 20"
  [ ! -s "$WORK/ffmpeg-$i.err" ] || fail "ffmpeg client $i reported: $(cat "$WORK/ffmpeg-$i.err")"
done

# Snapshots: a JPEG of the camera size.
curl -sf -o "$WORK/left.jpg" "$(URL /snapshot/left.jpg)"
[ "$(ffprobe -v error -show_entries stream=width,height -of csv=s=x:p=0 "$WORK/left.jpg")" = "320x240" ] || fail "snapshot size"
curl -sf -o "$WORK/right.jpg" "$(URL '/?action=snapshot&eye=right')"
[ "$(ffprobe -v error -show_entries stream=codec_name -of csv=p=0 "$WORK/right.jpg")" = "mjpeg" ] || fail "snapshot is not a JPEG"

# curl sees the multipart headers the way Home Assistant and browsers do.
headers=$(curl -s -D - -o /dev/null --max-time 2 "$(URL /stream/left.mjpg)" || true)
echo "$headers" | grep -qi '^content-type: multipart/x-mixed-replace;boundary=vergenceframe' || fail "stream content type: $headers"
echo "ok: streams read by ffprobe, ffmpeg (3 at once) and curl"
