#!/usr/bin/env bash
# The layers, checked: algo/ includes nothing from hal/, firmware_like/ or tools/; hal/ nothing from
# firmware_like/ or tools/; firmware_like/ nothing from tools/, and nothing from the simulator (hal/fake/)
# outside app/, the backend selection. The loop library does not link the simulator nor the scoring: no
# taskrec_hal_fake or taskrec_score among the libraries taskrec_loop links, directly or through others
# (CMake's target_link_libraries in algo/, hal/ and firmware_like/), and the loop's code includes nothing of
# firmware_like/score/. And no file under firmware_like/ or algo/ is longer than 500 lines. Usage: .ci/check_layers.sh [ROOT] (default: the repository). Exit 1 on any
# violation, each named with its file and line.
set -uo pipefail
root=${1:-"$(dirname "$0")/.."}
cd "$root" || exit 2
status=0

# layer: the folders its files may not include from
check() {
  local layer=$1; shift
  [ -d "$layer" ] || return 0
  local pattern
  pattern=$(printf '%s/\\|' "$@")
  pattern=${pattern%\\|}
  local hits
  hits=$(grep -rn --include='*.cpp' --include='*.hpp' --include='*.h' "^[[:space:]]*#[[:space:]]*include[[:space:]]*[\"<]\\($pattern\\)" "$layer" || true)
  if [ -n "$hits" ]; then
    echo "layers: $layer/ may not include from $*:" >&2
    echo "$hits" >&2
    status=1
  fi
}
check algo hal firmware_like tools
check hal firmware_like tools
check firmware_like tools

# forbid DIR PATH EXCEPT WHY: no file under DIR (but those matching the grep pattern EXCEPT) includes PATH.
forbid() {
  local dir=$1 path=$2 except=$3 why=$4
  [ -d "$dir" ] || return 0
  local hits
  hits=$(grep -rn --include='*.cpp' --include='*.hpp' --include='*.h' "^[[:space:]]*#[[:space:]]*include[[:space:]]*[\"<]$path" "$dir" | grep -v "$except" || true)
  if [ -n "$hits" ]; then
    echo "layers: $why:" >&2
    echo "$hits" >&2
    status=1
  fi
}
forbid firmware_like hal/fake/ '^firmware_like/app/' \
  "firmware_like/ outside app/ may not include from hal/fake/ (the simulator is the app's backend)"
forbid firmware_like firmware_like/score/ '^firmware_like/\(app\|score\)/' \
  "the loop may not include the scoring (firmware_like/score/): it never compares with the truth"

# The libraries taskrec_loop links, followed through every target_link_libraries of algo/, hal/ and
# firmware_like/: taskrec_hal_fake may not be among them.
links=$(find algo hal firmware_like -name CMakeLists.txt -print0 2>/dev/null | xargs -0 -r cat |
  sed 's/#.*//' | tr '\n' ' ' | grep -o 'target_link_libraries([^)]*)' |
  sed 's/target_link_libraries(//; s/)//; s/\<\(PUBLIC\|PRIVATE\|INTERFACE\)\>//g' || true)
reached=" taskrec_loop "
queue="taskrec_loop"
while [ -n "$queue" ]; do
  next=""
  for t in $queue; do
    deps=$(printf '%s\n' "$links" | awk -v t="$t" '$1 == t { for (i = 2; i <= NF; ++i) print $i }')
    for d in $deps; do
      case "$reached" in *" $d "*) ;; *) reached="$reached$d "; next="$next $d" ;; esac
    done
  done
  queue=$next
done
case "$reached" in
  *" taskrec_hal_fake "*)
    echo "layers: taskrec_loop links taskrec_hal_fake (the simulator), through:$reached" >&2
    status=1 ;;
esac
case "$reached" in
  *" taskrec_score "*)
    echo "layers: taskrec_loop links taskrec_score (the scoring against the truth, outside the loop), through:$reached" >&2
    status=1 ;;
esac

# Files longer than 500 lines: none, without exceptions.
for dir in firmware_like algo; do
  [ -d "$dir" ] || continue
  while IFS= read -r -d '' f; do
    n=$(wc -l < "$f")
    if [ "$n" -gt 500 ]; then
      echo "layers: $f has $n lines, more than 500" >&2
      status=1
    fi
  done < <(find "$dir" -type f \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' \) -print0)
done
exit $status
