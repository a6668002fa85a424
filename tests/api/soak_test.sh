#!/usr/bin/env bash
# The soak of `make soak`, short (35 s): stream and event clients coming and going and the status
# polled. It checks only what a short run can tell: no client failed and the server's file
# descriptors are back to their count once the clients have left (memory needs the long run's
# flat minutes, see scripts/soak.py). Args: <server binary> <build dir>
set -euo pipefail
SERVER=$1 BUILD=$2
exec python3 "$(dirname "$0")/../../scripts/soak.py" --server "$SERVER" --seconds 35 --check fds \
  --csv "$BUILD/test-output/soak/soak.csv"
