#!/usr/bin/env bash
# .ci/check_layers.sh passes on the repository and fails on a copy with one planted upward include (algo/
# including hal/) and on one with a file of 501 lines under firmware_like/.
set -u
root=$1
script="$root/.ci/check_layers.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
bash "$script" "$root" 2>/dev/null || { echo "the repository itself fails the layer check" >&2; exit 1; }
mkdir -p "$tmp/algo/x" "$tmp/hal" "$tmp/firmware_like" "$tmp/.ci"
echo '#include "hal/frame.hpp"' > "$tmp/algo/x/planted.hpp"
if bash "$script" "$tmp" 2> "$tmp/err"; then echo "a planted upward include passed" >&2; exit 1; fi
grep -q 'algo/x/planted.hpp:1:#include "hal/frame.hpp"' "$tmp/err" || { cat "$tmp/err" >&2; exit 1; }
rm "$tmp/algo/x/planted.hpp"
echo '#include "tools/plot/events_plot.hpp"' > "$tmp/firmware_like/planted.cpp"
if bash "$script" "$tmp" 2>/dev/null; then echo "firmware_like/ including tools/ passed" >&2; exit 1; fi
rm "$tmp/firmware_like/planted.cpp"
bash "$script" "$tmp" || { echo "a clean tree fails" >&2; exit 1; }
seq 501 | sed 's/^/\/\/ line /' > "$tmp/firmware_like/long.cpp"
if bash "$script" "$tmp" 2>/dev/null; then echo "a 501-line file passed" >&2; exit 1; fi
echo "layer check: passes on the repository, fails on a planted upward include and on a 501-line file"
