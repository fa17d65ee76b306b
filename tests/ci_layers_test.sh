#!/usr/bin/env bash
# .ci/check_layers.sh passes on the repository and fails on a copy with one planted upward include (algo/
# including hal/), on firmware_like/loop/ including the simulator (hal/fake/; app/ may), on a loop library
# linking taskrec_hal_fake through another library, and on one with a file of 501 lines under firmware_like/.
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
mkdir -p "$tmp/firmware_like/loop" "$tmp/firmware_like/app"
echo '#include "hal/fake/kitchen.hpp"' > "$tmp/firmware_like/app/backend.cpp"
bash "$script" "$tmp" || { echo "app/ including hal/fake/ fails" >&2; exit 1; }
echo '#include "hal/fake/kitchen.hpp"' > "$tmp/firmware_like/loop/planted.cpp"
if bash "$script" "$tmp" 2> "$tmp/err"; then echo "firmware_like/loop/ including hal/fake/ passed" >&2; exit 1; fi
grep -q 'firmware_like/loop/planted.cpp:1:#include "hal/fake/kitchen.hpp"' "$tmp/err" || { cat "$tmp/err" >&2; exit 1; }
rm "$tmp/firmware_like/loop/planted.cpp"
printf 'add_library(taskrec_loop STATIC a.cpp)\ntarget_link_libraries(taskrec_loop PUBLIC taskrec_io\n  taskrec_x)\n' > "$tmp/firmware_like/CMakeLists.txt"
printf 'target_link_libraries(taskrec_x PUBLIC taskrec_hal_common)  # not taskrec_hal_fake\ntarget_link_libraries(taskrec_app PUBLIC taskrec_loop taskrec_hal_fake)\n' > "$tmp/hal/CMakeLists.txt"
bash "$script" "$tmp" || { echo "the app linking taskrec_hal_fake fails" >&2; exit 1; }
printf 'target_link_libraries(taskrec_x PRIVATE taskrec_hal_fake)\n' >> "$tmp/hal/CMakeLists.txt"
if bash "$script" "$tmp" 2> "$tmp/err"; then echo "the loop linking taskrec_hal_fake through taskrec_x passed" >&2; exit 1; fi
grep -q 'taskrec_loop links taskrec_hal_fake' "$tmp/err" || { cat "$tmp/err" >&2; exit 1; }
rm "$tmp/firmware_like/CMakeLists.txt" "$tmp/hal/CMakeLists.txt"
mkdir -p "$tmp/firmware_like/stages"
echo '#include "firmware_like/score/observation_scorer.hpp"' > "$tmp/firmware_like/stages/planted.cpp"
if bash "$script" "$tmp" 2>/dev/null; then echo "a stage including the scoring passed" >&2; exit 1; fi
rm "$tmp/firmware_like/stages/planted.cpp"
bash "$script" "$tmp" || { echo "a clean tree fails" >&2; exit 1; }
seq 501 | sed 's/^/\/\/ line /' > "$tmp/firmware_like/long.cpp"
if bash "$script" "$tmp" 2>/dev/null; then echo "a 501-line file passed" >&2; exit 1; fi
echo "layer check: passes on the repository, fails on a planted upward include, on the loop including or linking the simulator and on a 501-line file"
