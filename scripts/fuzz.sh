#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz with clang-14 in their own build folder and runs
# each for SECONDS (default 10) on its corpus (tests/fuzz/corpus/<target>/, read only: new
# inputs go to the build folder). `make test` runs it briefly, `make fuzz` for longer. A crash
# stops at once: its input is kept as BUILD/crashes/<target>/crash-*; add it to the target's
# corpus folder once fixed, so the regression driver of the normal build replays it for ever.
set -euo pipefail

seconds="${1:-10}"
case "$seconds" in
  '' | *[!0-9]*) echo "usage: $0 [seconds per target]" >&2; exit 2 ;;
esac
here=$(cd "$(dirname "$0")/.." && pwd)
build="${FUZZ_BUILD:-$here/build-fuzz}"
jobs="${JOBS:-$(nproc)}"
# FUZZ_TARGETS (space-separated) picks some; `make test` leaves out routes, whose build
# instruments the whole core (its corpus is replayed in ctest all the same).
read -r -a targets <<<"${FUZZ_TARGETS:-maestro_reply config json_body router_path stream_query routes}"
build_targets=()
for target in "${targets[@]}"; do build_targets+=("fuzz_$target"); done

CC=clang-14 CXX=clang++-14 cmake -S "$here" -B "$build" -DVERGENCE_FUZZ=ON -DVERGENCE_BUILD_BENCH=OFF \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j "$jobs" --target "${build_targets[@]}"

status=0
for target in "${targets[@]}"; do
  work="$build/corpus/$target"
  crashes="$build/crashes/$target"
  mkdir -p "$work" "$crashes"
  # Requests up to httplib's URI limit (8 KiB); the other inputs are small documents. One input
  # of fuzz_routes may step the instrumented loop for a calibration sample's 20 simulated seconds.
  timeout=10
  [ "$target" = routes ] && timeout=60
  echo "fuzz: $target for ${seconds}s"
  if ! (cd "$crashes" && "$build/tests/fuzz/fuzz_$target" -max_total_time="$seconds" -max_len=8192 -timeout="$timeout" \
          -rss_limit_mb=2048 -print_final_stats=1 "$work" "$here/tests/fuzz/corpus/$target" \
          >"$build/fuzz_$target.log" 2>&1); then
    echo "fuzz: $target FAILED; input and log: $crashes, $build/fuzz_$target.log" >&2
    tail -n 40 "$build/fuzz_$target.log" >&2
    status=1
  else
    grep -E '^stat::number_of_executed_units|^Done' "$build/fuzz_$target.log" | tr '\n' ' '
    echo
  fi
done
exit "$status"
