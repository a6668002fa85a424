#!/bin/bash
# Stages everything the runtime image holds under one root: the CMake install (binary, tools,
# web/, config/) plus the container's default config, the simulated face and the health check.
# The Dockerfile's build stage and tests/deploy run this same script, so the tests check the
# very tree the image copies. Usage: stage-install.sh BUILD_DIR STAGE_DIR
set -euo pipefail
build_dir=$1
stage=$2
source_dir=$(cd "$(dirname "$0")/.." && pwd)
prefix=/usr/local

DESTDIR="${stage}" cmake --install "${build_dir}" --prefix "${prefix}" --strip
# The image's own configuration: the simulated rig, so `docker run IMAGE` works on any host.
# compose.yaml mounts the host's file over it.
install -D -m 644 "${source_dir}/config/container-sim.json" "${stage}/etc/vergence/config.json"
# The simulated rig's face texture: the server's default looks next to the sources, which
# the image does not hold; config/container-sim.json names this path.
install -D -m 644 "${source_dir}/tests/data/astronaut-head.png" \
  "${stage}${prefix}/share/vergence/sim/astronaut-head.png"
install -D -m 755 "${source_dir}/docker/healthcheck.sh" "${stage}${prefix}/bin/vergence-healthcheck"
