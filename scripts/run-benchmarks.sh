#!/usr/bin/env bash
# Runs every benchmark once, each against its own baseline in the same run, and keeps the
# output under BUILD/bench-results/. Usage: scripts/run-benchmarks.sh [BUILD]
# The figures are ratios on purpose: this machine is shared, its absolute times are not.
set -euo pipefail
build=${1:-build}
out="$build/bench-results"
mkdir -p "$out"
for bench in render detection loop streams api_latency status_load; do
  binary="$build/bench/bench_$bench"
  [ -x "$binary" ] || { echo "run-benchmarks: $binary is not built" >&2; exit 1; }
  echo "== bench_$bench"
  "$binary" | tee "$out/$bench.txt"
done
echo "run-benchmarks: results in $out/"
