#!/usr/bin/env bash
# Installs what taskrec needs to build and test on Debian 12, as root; installs nothing that is present.
set -euo pipefail
packages=(cmake g++ make pkg-config libeigen3-dev libfreenect-dev libfreenect-bin libopencv-dev doctest-dev zlib1g-dev libsystemd-dev)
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
