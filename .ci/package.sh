#!/usr/bin/env bash
# CI: the Debian package and the installed tree (docs/deploy.md), from a configured and built BUILD folder:
#   - `cpack -G DEB`, the package unpacked with dpkg-deb -x into a temporary root, and the unpacked taskrec
#     run with --fast on the configuration it ships (found beside it, not in the source tree);
#   - `systemd-analyze verify` on the shipped unit (its paths pointed into the unpacked root);
#   - `cmake --install` into a temporary prefix and docs/examples/dbn_consumer built against it and run.
set -euo pipefail
build=${1:?usage: .ci/package.sh BUILD}
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

(cd "$build" && cpack -G DEB > "$work/cpack.log") || { cat "$work/cpack.log"; exit 1; }
deb=$(ls "$build"/taskrec_*_*.deb)
echo "package: $(basename "$deb")"
dpkg-deb -f "$deb" Package Version Architecture Depends
dpkg-deb -x "$deb" "$work/root"
test -f "$work/root/etc/taskrec/runtime.yaml"
dpkg-deb --ctrl-tarfile "$deb" | tar -xO ./conffiles | grep -qx /etc/taskrec/runtime.yaml
# The unpacked binary must find its configuration under its own prefix: run it from elsewhere, with the
# source tree out of reach of its search (a missing TASKREC_CONFIG and no /etc/taskrec on the CI machine).
if [ -e /etc/taskrec/runtime.yaml ]; then
  echo "package: /etc/taskrec/runtime.yaml exists on this machine: the prefix search is not tested" >&2
fi
(cd "$work" && env -u TASKREC_CONFIG "$work/root/usr/bin/taskrec" --fast --frames 300 --events "$work/events.jsonl" \
  > "$work/summary.txt")
grep -q "share/taskrec/runtime.yaml" "$work/summary.txt" || { cat "$work/summary.txt"; exit 1; }
tail -n 1 "$work/events.jsonl" | grep -q '"type":"stats"'
echo "package: the unpacked taskrec ran $(wc -l < "$work/events.jsonl") events on its shipped configuration"

unit="$work/root/usr/lib/systemd/system/taskrec.service"
test -f "$unit"
sed "s#/usr/bin/taskrec#$work/root/usr/bin/taskrec#; s#/etc/taskrec#$work/root/etc/taskrec#" "$unit" \
  > "$work/taskrec.service"
systemd-analyze verify "$work/taskrec.service"
echo "package: systemd-analyze verify passed on taskrec.service"

cmake --install "$build" --prefix "$work/prefix" > /dev/null
cmake -S "$root/docs/examples/dbn_consumer" -B "$work/example" -DCMAKE_PREFIX_PATH="$work/prefix" > /dev/null
cmake --build "$work/example" > /dev/null
"$work/example/dbn_consumer" "$work/prefix/share/taskrec/kitchen.yaml" "take cup" "release cup" "take tea_box" \
  | tee "$work/example.txt"
tail -n 1 "$work/example.txt" | grep -q "recognized=prepare_tea"
echo "package: the example project built against the installed tree and recognised prepare_tea"
