#!/usr/bin/env bash
# Installs what taskrec needs to build and test on Debian 12, as root; installs nothing that is present.
set -euo pipefail
# clang-14 and libfuzzer-14-dev build the fuzz targets of .ci/run (tools/fuzz.sh); the g++ build needs neither.
packages=(cmake g++ make pkg-config libeigen3-dev libfreenect-dev libfreenect-bin libopencv-dev doctest-dev zlib1g-dev
  clang-14 libfuzzer-14-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
