#!/usr/bin/env bash
# Install vasotone's Debian dependencies (idempotent) and configure + build with -j2.
# Usage: bash pipelines/setup.sh [BUILD_DIR]      (default: build)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$here/build}
packages=(build-essential cmake ninja-build pkg-config libeigen3-dev libsuitesparse-dev libnlopt-cxx-dev libhdf5-dev
  hdf5-tools libsundials-dev libcli11-dev libfmt-dev catch2 libtomlplusplus-dev nlohmann-json3-dev libopenmpi-dev openmpi-bin
  python3-matplotlib python3-h5py python3-numpy python3-dev python3-pybind11)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
sudo_cmd=""
[ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi
# A unity build (CMakeLists.txt, VASOTONE_UNITY_BUILD): this is a cold build; -DVASOTONE_UNITY_BUILD=OFF for a tree
# you edit and rebuild often. A new tree uses Ninja: it compiles a target's sources while the libraries they link
# are still being built, so both cores stay busy (the same cold build 15 % faster than with Make, docs/development.md
# "CI time"); an existing tree keeps the generator it was configured with.
generator=()
if [[ ! -f $build/CMakeCache.txt ]] && command -v ninja > /dev/null; then generator=(-G Ninja); fi
cmake -S "$here" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DVASOTONE_UNITY_BUILD=ON >&2
cmake --build "$build" -j2 >&2
echo "setup: built $build/vasotone" >&2
# The tests write ~1 GB (the robustness corpus, 0.74 GB, and as much again in the sanitizer stage's tree): say how
# much room there is, so a run that fills the disk is recognised from its log.
if free_kb=$(df -Pk "$build" 2> /dev/null | awk 'NR == 2 {print $4}') && [[ -n $free_kb ]]; then
  echo "setup: $((free_kb / 1048576)) GiB free beside $build" >&2
  if ((free_kb < 4 * 1048576)); then echo "setup: warning: under 4 GiB free; the tests need ~2 GiB" >&2; fi
fi
# The Python module (build/python/vasotone*.so, docs/python.md): a .pth file in the first site-packages folder
# of Debian's /usr/bin/python3 (/usr/local/lib/python3.X/dist-packages) puts that folder on its path, so
# `import vasotone` works without PYTHONPATH (the last setup.sh run decides which build is imported).
if compgen -G "$build/python/vasotone*.so" > /dev/null; then
  pydir=$(cd "$build/python" && pwd)
  pth=$(/usr/bin/python3 -c 'import site; print(site.getsitepackages()[0])')/vasotone.pth
  if ${sudo_cmd:-} mkdir -p "$(dirname "$pth")" 2> /dev/null && echo "$pydir" | ${sudo_cmd:-} tee "$pth" > /dev/null 2>&1; then
    echo "setup: python module: $pydir (via $pth)" >&2
  else
    echo "setup: could not write $pth: use PYTHONPATH=$pydir for 'import vasotone'" >&2
  fi
fi
