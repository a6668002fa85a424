#!/usr/bin/env bash
# Installs every Debian 12 package the build, the tests and the browser tests need.
# Idempotent: packages already present are left alone, and apt is only updated when
# something is missing. Used by the README, .ci/run and docker/Dockerfile alike.
set -euo pipefail

# Build toolchain and the libraries the core links.
build_packages=(
  build-essential cmake pkg-config git
  libopencv-dev opencv-data
  libcpp-httplib-dev nlohmann-json3-dev
  libturbojpeg0-dev libjpeg62-turbo-dev libpng-dev
  libmosquitto-dev
  libgtest-dev libgmock-dev
)
# What the tests and benchmarks drive the server with: stream readers, a pty peer, the browser, an
# MQTT broker and its command-line clients, Prometheus's own metrics parser (promtool), clang with
# its libFuzzer and sanitizer runtimes for the fuzz targets (scripts/fuzz.sh), and wrk for the
# load benchmark (bench_status_load).
test_packages=(
  ffmpeg socat curl python3 python3-yaml wrk
  chromium fonts-dejavu-core systemd
  mosquitto mosquitto-clients prometheus
  clang-14 libclang-rt-14-dev
)

# `make test-image` only: an engine that needs no daemon (podman builds with chroot isolation),
# the Debian base made from the mirror, and the test's runner.
image_packages=(
  podman mmdebstrap python3
)

case "${1:-}" in
  "" | "--build-only" | "--image") ;;
  *) echo "usage: $0 [--build-only | --image]" >&2; exit 2 ;;
esac
if [ "${1:-}" = "--image" ]; then
  want=("${image_packages[@]}")
else
  want=("${build_packages[@]}")
fi
if [ -z "${1:-}" ]; then
  want+=("${test_packages[@]}")
  # Node.js may come from elsewhere on the machine (its own npm bundled); only ask Debian
  # for it when there is none, since Debian's nodejs and a foreign npm conflict.
  command -v node >/dev/null 2>&1 || want+=(nodejs)
  command -v npm >/dev/null 2>&1 || want+=(npm)
fi

missing=()
for p in "${want[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ "${#missing[@]}" -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "install-deps: all ${#want[@]} packages present"
fi

# playwright-core drives Debian's chromium in the browser tests; it brings no browser of its own.
if [ -z "${1:-}" ]; then
  here=$(cd "$(dirname "$0")/.." && pwd)
  if [ ! -d "$here/tests/browser/node_modules/playwright-core" ] && [ -f "$here/tests/browser/package.json" ]; then
    echo "install-deps: npm install in tests/browser"
    (cd "$here/tests/browser" && npm install --no-audit --no-fund --loglevel=error)
  fi
fi
