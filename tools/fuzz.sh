#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz with clang++-14 (ASan + UBSan) in build-fuzz/ and runs each on
# its committed seed corpus for a budget; fails on any finding (crash, leak, timeout above 1 s, sanitizer
# report). Prints one row per target: runs, seconds, coverage (cov and ft of -print_final_stats), result.
#   tools/fuzz.sh [--runs N] [--seconds S] [--build DIR] [TARGET...]     (default --seconds 10, every target)
# With both --runs and --seconds a target stops at whichever comes first.
# Findings are kept in DIR/fuzz-artifacts/TARGET/; new inputs in DIR/fuzz-corpus/TARGET/ (the seeds under
# tests/fuzz/corpus/ are never written). Past findings, tests/fuzz/regressions/TARGET/, run first each time.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=""
seconds=""
build=build-fuzz
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs="$2"; shift 2 ;;
    --seconds) seconds="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    -h|--help) sed -n 2,8p "$0"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
[ -z "$runs" ] && [ -z "$seconds" ] && seconds=10
budget=()
budget_text=""
[ -n "$runs" ] && budget+=(-runs="$runs") && budget_text="$runs runs"
[ -n "$seconds" ] && budget+=(-max_total_time="$seconds") && budget_text="${budget_text:+$budget_text or }$seconds s"
if ! command -v clang++-14 > /dev/null; then
  echo "fuzz.sh: clang++-14 is missing (Debian: apt-get install clang-14 libfuzzer-14-dev)" >&2
  exit 2
fi
cmake -S . -B "$build" -DTASKREC_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo > /dev/null
cmake --build "$build" --target taskrec_fuzz -j2
if [ ${#targets[@]} -eq 0 ]; then
  for d in tests/fuzz/corpus/*/; do targets+=("$(basename "$d")"); done
fi
# A quarantine of 64 MB (ASan's default is 256): freed memory is still held back long enough to catch a use
# after free within an input, while each run touches fewer fresh pages (page faults cost most of a
# path-based target's time on a VM).
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:quarantine_size_mb=64
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
failed=0
scratch=""
trap '[ -n "$scratch" ] && rm -rf "$scratch"' EXIT  # a run cut short leaves no scratch folder behind
printf '%-24s %10s %7s %8s %8s  %s\n' target runs seconds cov ft result
for t in "${targets[@]}"; do
  exe="$build/bin/$t"
  [ -x "$exe" ] || { echo "fuzz.sh: $exe was not built" >&2; exit 2; }
  rm -rf "$build/fuzz-artifacts/$t"
  mkdir -p "$build/fuzz-corpus/$t" "$build/fuzz-artifacts/$t"
  log="$build/fuzz-artifacts/$t/last.log"
  start=$(date +%s%N)
  status=0
  # The targets' scratch files (their inputs as files) go to a folder removed after the run, in memory
  # (/dev/shm) where there is one: rewriting a file on ext4 flushes it at close, which costs a path-based
  # target most of its time.
  scratch=$(mktemp -d /dev/shm/taskrec-fuzz.XXXXXX 2> /dev/null || { mkdir -p "$build/fuzz-tmp/$t" && echo "$build/fuzz-tmp/$t"; })
  TMPDIR="$(cd "$scratch" && pwd)" "$exe" "${budget[@]}" -timeout=1 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$build/fuzz-artifacts/$t/" "$build/fuzz-corpus/$t" "tests/fuzz/corpus/$t" \
    $( [ -d "tests/fuzz/regressions/$t" ] && echo "tests/fuzz/regressions/$t" ) > "$log" 2>&1 || status=$?
  ms=$(( ($(date +%s%N) - start) / 1000000 ))
  rm -rf "$scratch"
  # (|| true: a target that failed before printing any figure still gets its row, and the others run.)
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1 || true)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2 || true)
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | cut -d' ' -f2 || true)
  result=ok
  if [ $status -ne 0 ] || ls "$build/fuzz-artifacts/$t/" | grep -qE '^(crash|leak|timeout|oom)-'; then
    result="FINDING (exit $status; see $log)"
    failed=1
  fi
  printf '%-24s %10s %5d.%01d %8s %8s  %s\n' "$t" "${runs:-?}" $((ms / 1000)) $((ms % 1000 / 100)) "${cov:-?}" "${ft:-?}" "$result"
done
echo "fuzz.sh: budget $budget_text per target"
exit $failed
