#!/usr/bin/env bash
# CI: the aarch64 build (docs/deploy.md). Cross-compiles the core with Debian's crossbuild-essential-arm64
# (cmake/aarch64-linux-gnu.cmake, without OpenCV) and runs its tests under qemu-aarch64-static: the DBN, the
# object segmentation and descriptor, the actions, Algorithm 1 (scene and hand), the loop's allocation test,
# and the golden events of Prepare Tea II and Prepare Food, live and replayed: the same bytes as on x86 (the
# digests in tests/loop/golden/ were made there), and the same recognition (the summaries they hold). The
# other two scenarios' goldens pass too but cost about a minute each under qemu on 2 cores.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-arm64}
cmake -S "$root" -B "$build" -DCMAKE_TOOLCHAIN_FILE="$root/cmake/aarch64-linux-gnu.cmake" > "$build.configure.log" ||
  { cat "$build.configure.log"; exit 1; }
# Only what runs below: the tools are built and tested on x86, and their cross build would double this step.
targets=(taskrec taskrec_dbn_tests taskrec_alloc_tests taskrec_actions_tests taskrec_actions_alloc_tests
         taskrec_objects_core_tests taskrec_scene_tests taskrec_loop_alloc_tests taskrec_loop_tests)
cmake --build "$build" -j2 --target "${targets[@]}" > "$build.build.log" ||
  { tail -n 50 "$build.build.log"; exit 1; }
file "$build/bin/taskrec" | grep -q "ARM aarch64"
run() {
  local start=$(date +%s)
  echo "cross: $*"
  qemu-aarch64-static -L /usr/aarch64-linux-gnu "$@" 2>&1 | tail -n 3
  local rc=${PIPESTATUS[0]}
  echo "cross: $(basename "$1") exit $rc in $(( $(date +%s) - start )) s"
  return "$rc"
}
bin="$build/bin"
run "$bin/taskrec_dbn_tests"
run "$bin/taskrec_alloc_tests"
run "$bin/taskrec_actions_tests"
run "$bin/taskrec_actions_alloc_tests"
run "$bin/taskrec_objects_core_tests"
run "$bin/taskrec_scene_tests"
run "$bin/taskrec_loop_alloc_tests"
run "$bin/taskrec_loop_tests" -tc='golden events: prepare_tea_2*,golden events: prepare_food*'
run "$bin/taskrec" --fast --frames 90 --quiet --events /dev/null
echo "cross: the aarch64 core passed its tests under qemu"
