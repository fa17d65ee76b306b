#!/usr/bin/env bash
# Installs what taskrec needs to build and test on Debian 12, as root; installs nothing that is present.
#   tools/setup.sh               the native build and its tests
#   tools/setup.sh --cross arm64 also the aarch64 cross toolchain, qemu to run its tests, and the arm64
#                                libraries through multiarch (cmake/aarch64-linux-gnu.cmake)
set -euo pipefail
# clang-14 and libfuzzer-14-dev build the fuzz targets of .ci/run (tools/fuzz.sh); the g++ build needs neither.
packages=(cmake g++ make pkg-config libeigen3-dev libfreenect-dev libfreenect-bin libopencv-dev libpng-dev doctest-dev zlib1g-dev
  libsystemd-dev clang-14 libfuzzer-14-dev)
cross=""
while [ $# -gt 0 ]; do
  case "$1" in
    --cross)
      [ $# -ge 2 ] || { echo "setup: --cross needs an architecture (arm64)" >&2; exit 2; }
      cross="$2"
      shift 2
      ;;
    *)
      echo "setup: unknown option \`$1\` (expected --cross arm64)" >&2
      exit 2
      ;;
  esac
done
if [ -n "$cross" ]; then
  if [ "$cross" != arm64 ]; then
    echo "setup: --cross $cross: only arm64 is supported" >&2
    exit 2
  fi
  # OpenCV is left out: Debian's libopencv-dev cannot be installed for arm64 beside the amd64 one.
  packages+=(crossbuild-essential-arm64 qemu-user-static libfreenect-dev:arm64 zlib1g-dev:arm64 libsystemd-dev:arm64)
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  if [ -n "$cross" ] && ! dpkg --print-foreign-architectures | grep -qx "$cross"; then
    dpkg --add-architecture "$cross"
  fi
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
