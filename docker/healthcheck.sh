#!/bin/bash
# Container health check: GET /api/health on the server's own port, with bash's /dev/tcp
# so that the image needs no HTTP client. Exit 0 only on a 200 answer.
set -u
port="${VERGENCE_PORT:-8080}"
exec 3<>"/dev/tcp/127.0.0.1/${port}" || exit 1
printf 'GET /api/health HTTP/1.0\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n' >&3
# A server that accepts but never answers is as unhealthy as one that is not there.
IFS= read -r -t "${VERGENCE_HEALTH_TIMEOUT_S:-5}" status <&3 || { echo "no answer on port ${port}" >&2; exit 1; }
case "${status}" in
  "HTTP/1."?" 200 "*) exit 0 ;;
esac
echo "unhealthy: ${status%$'\r'}" >&2
exit 1
