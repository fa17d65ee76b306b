#!/usr/bin/env bash
# The layers, checked: algo/ includes nothing from hal/, firmware_like/ or tools/; hal/ nothing from
# firmware_like/ or tools/; firmware_like/ nothing from tools/. And no file under firmware_like/ or algo/
# is longer than 500 lines. Usage: .ci/check_layers.sh [ROOT] (default: the repository). Exit 1 on any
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
