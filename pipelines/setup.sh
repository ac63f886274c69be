#!/usr/bin/env bash
# Install vasotone's Debian dependencies (idempotent) and configure + build with -j2.
# Usage: bash pipelines/setup.sh [BUILD_DIR]      (default: build)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$here/build}
packages=(build-essential cmake pkg-config libeigen3-dev libsuitesparse-dev libnlopt-cxx-dev libhdf5-dev
  hdf5-tools libsundials-dev libcli11-dev catch2 libtomlplusplus-dev libopenmpi-dev openmpi-bin
  python3-matplotlib python3-h5py python3-numpy)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release >&2
cmake --build "$build" -j2 >&2
echo "setup: built $build/vasotone" >&2
