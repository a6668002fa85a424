#!/usr/bin/env bash
# Builds the container image (docker/Dockerfile, the repository root as context) with whichever
# engine the machine has: Docker when its daemon answers, else podman, which needs no daemon.
# podman builds with --format docker (the OCI format drops the HEALTHCHECK) and chroot isolation
# (it works where an OCI runtime cannot set up a container, e.g. inside another container).
# Usage: scripts/build-image.sh [--videoio] [--tag NAME] [-- ENGINE_BUILD_ARGS...]
#   The lean image (vergence:latest) by default; --videoio builds the one with OpenCV's videoio
#   (rtsp://, https:// and video-file cameras) as vergence:videoio.
#   VERGENCE_IMAGE_ENGINE=docker|podman chooses the engine.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
videoio=OFF
tag=""
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --videoio) videoio=ON; shift ;;
    --tag) tag=$2; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    *) echo "usage: $0 [--videoio] [--tag NAME] [-- ENGINE_BUILD_ARGS...]" >&2; exit 2 ;;
  esac
done
if [ -z "$tag" ]; then
  if [ "$videoio" = ON ]; then tag=vergence:videoio; else tag=vergence:latest; fi
fi
extra=(--build-arg "VERGENCE_VIDEOIO=$videoio" "${extra[@]}")

engine=${VERGENCE_IMAGE_ENGINE:-}
if [ -z "$engine" ]; then
  if command -v docker >/dev/null 2>&1 && docker info >/dev/null 2>&1; then
    engine=docker
  elif command -v podman >/dev/null 2>&1; then
    engine=podman
  else
    echo "build-image: no Docker engine answers and podman is not installed (apt-get install podman)" >&2
    exit 1
  fi
fi

echo "build-image: $engine build -t $tag (VERGENCE_VIDEOIO=$videoio)"
case "$engine" in
  docker) exec docker build -f "$here/docker/Dockerfile" -t "$tag" "${extra[@]}" "$here" ;;
  podman) exec podman build --format docker --isolation "${BUILDAH_ISOLATION:-chroot}" \
            -f "$here/docker/Dockerfile" -t "$tag" "${extra[@]}" "$here" ;;
  *) echo "build-image: VERGENCE_IMAGE_ENGINE=$engine is neither docker nor podman" >&2; exit 2 ;;
esac
