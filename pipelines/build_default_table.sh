#!/usr/bin/env bash
# Builds the shipped local-model table tables/default.h5 from pipelines/grids/default.toml (docs/tables.md):
# the steady points (`tables build`), then the reduced transient model (`tables train`, section 7.1).
# Resumable: if it is interrupted, run it again (the builder continues from its checkpoints).
#
#   pipelines/build_default_table.sh [RANKS]      RANKS defaults to the number of cores
#
# Uses `mpirun -np RANKS` when RANKS > 1, mpirun exists and vasotone was built with MPI; serial otherwise.
# VASOTONE=/path/to/vasotone overrides the executable (default build/vasotone).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
exe=${VASOTONE:-$root/build/vasotone}
ranks=${1:-$(nproc)}
grid=$root/pipelines/grids/default.toml
out=$root/tables/default.h5
[ -x "$exe" ] || { echo "build_default_table: $exe not found (run pipelines/setup.sh first)" >&2; exit 2; }
mkdir -p "$root/tables"

launcher=()
mode=serial
if [ "$ranks" -gt 1 ] && command -v mpirun > /dev/null && ldd "$exe" 2> /dev/null | grep libmpi > /dev/null; then
  if [ "$(id -u)" = 0 ]; then  # Open MPI refuses root unless told (CI runs as root)
    export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
  fi
  launcher=(mpirun -np "$ranks")
  mode="mpirun -np $ranks"
elif [ "$ranks" -gt 1 ]; then
  echo "build_default_table: no MPI (mpirun or an MPI build of vasotone missing): building serially" >&2
fi

start=$(date +%s)
"${launcher[@]}" "$exe" tables build "$grid" --out "$out"
built=$(date +%s)
echo "build_default_table: steady points of $out in $(( built - start )) s ($mode, $(nproc) cores)" >&2
# The reduced transient model (docs/tables.md section 7.1): threads instead of ranks, one per core given.
"$exe" tables train "$grid" --table "$out" --threads "$ranks"
echo "build_default_table: $out in $(( $(date +%s) - start )) s in all (training $(( $(date +%s) - built )) s)" >&2
"$exe" tables info "$out"
