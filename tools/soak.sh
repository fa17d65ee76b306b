#!/usr/bin/env bash
# The faulted soak of the loop (tools/soak/soak_main.cpp): builds taskrec-soak in BUILD (default build/) and
# runs it for N frames of stream (default 108000: an hour at 30 Hz), the four scenarios in turn with HAL
# faults injected, then a recorded, truncated, replayed run. Prints each property (peak RSS, allocations
# after start, injected vs counted faults, seq gaps, overruns first vs last window, DBN belief normalised)
# with PASS or FAIL and its figures; exits 1 when any fails.
#   tools/soak.sh [--frames N] [--build DIR]          (.ci/run: --frames 9000, five minutes of stream)
set -euo pipefail
cd "$(dirname "$0")/.."
build=build
frames=108000
while [ $# -gt 0 ]; do
  case "$1" in
    --frames) frames="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    -h|--help) sed -n 2,7p "$0"; exit 0 ;;
    *) echo "soak.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
[ -f "$build/CMakeCache.txt" ] || cmake -S . -B "$build" > /dev/null
cmake --build "$build" --target taskrec-soak -j2 > /dev/null
start=$(date +%s)
"$build/bin/taskrec-soak" --frames "$frames"
status=$?
echo "soak.sh: $frames frames in $(( $(date +%s) - start )) s"
exit $status
