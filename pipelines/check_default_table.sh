#!/usr/bin/env bash
# Accuracy of the shipped table against full-model solves at off-grid points (docs/tables.md error table):
# builds tables/default-check.h5 from pipelines/grids/default-check.toml (resumable, like any table build)
# and compares with bench/table_accuracy_bench.
#
#   pipelines/check_default_table.sh [RANKS]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${VASOTONE_BUILD:-$root/build}
exe=${VASOTONE:-$build/vasotone}
bench=${VASOTONE_ACCURACY_BENCH:-$build/bench/table_accuracy_bench}
ranks=${1:-$(nproc)}
[ -n "${VASOTONE_ACCURACY_BENCH:-}" ] || cmake --build "$build" -j2 --target table_accuracy_bench >&2  # not in the default build
ref=${VASOTONE_CHECK_TABLE:-/tmp/vasotone-default-check.h5}
launcher=()
if [ "$ranks" -gt 1 ] && command -v mpirun > /dev/null && ldd "$exe" 2> /dev/null | grep libmpi > /dev/null; then
  [ "$(id -u)" = 0 ] && export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
  launcher=(mpirun -np "$ranks")
fi
"${launcher[@]}" "$exe" tables build "$root/pipelines/grids/default-check.toml" --out "$ref"
"$bench" "$root/tables/default.h5" "$ref" --markdown
