#!/usr/bin/env bash
# Table benchmarks for docs/benchmarks.md ("Tables"): parallel speed-up of a table build (1 rank vs 2 ranks
# on GRID, default pipelines/grids/speedup.toml, fresh each time, into a temporary folder) and the cost of one
# interpolated query on the shipped table. The default table from scratch is timed by
# pipelines/build_default_table.sh itself; `pipelines/bench_tables.sh pipelines/grids/default.toml` times its
# speed-up (≈ 16 min) without touching tables/default.h5.
#
#   pipelines/bench_tables.sh [GRID]   (VASOTONE_BUILD=build dir, default build/)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${VASOTONE_BUILD:-$root/build}
exe=$build/vasotone
grid=${1:-$root/pipelines/grids/speedup.toml}
cmake --build "$build" -j2 --target vasotone table_query_bench >&2  # the benchmarks are not in the default build
[ -f "$grid" ] || { echo "bench_tables: grid file $grid not found" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
[ "$(id -u)" = 0 ] && export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
echo "machine: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores; $(date -u +%Y-%m-%dT%H:%MZ); load $(cut -d' ' -f1-3 /proc/loadavg)"
# VASOTONE_BENCH_REPEATS=K (default 1): K alternating serial / 2-rank pairs (the machine's speed drifts by
# ±15 % over minutes, so a single pair can be off by that much), each pair's ratio and the median.
repeats=${VASOTONE_BENCH_REPEATS:-1}
ratios=()
for ((r = 1; r <= repeats; r++)); do
  rm -f "$tmp"/serial.h5* "$tmp"/mpi.h5*
  t0=$(date +%s.%N)
  "$exe" tables build "$grid" --out "$tmp/serial.h5" 2> "$tmp/serial.log" > /dev/null
  t1=$(date +%s.%N)
  mpirun -np 2 "$exe" tables build "$grid" --out "$tmp/mpi.h5" 2> "$tmp/mpi.log" > /dev/null
  t2=$(date +%s.%N)
  ratios+=("$(awk -v a="$t0" -v b="$t1" -v c="$t2" 'BEGIN { printf "%.3f", (b - a) / (c - b) }')")
  awk -v g="$(basename "$grid")" -v a="$t0" -v b="$t1" -v c="$t2" 'BEGIN { s = b - a; m = c - b; printf "%s: 1 rank %.1f s, 2 ranks %.1f s, speed-up %.2f\n", g, s, m, s / m }'
  for f in serial mpi; do
    echo "  $f: $(grep -E 'points computed|surrogate lines|wrote' "$tmp/$f.log" | sed 's/^tables: //' | tr '\n' ';')" \
      "sum of point times $("$exe" tables info "$tmp/$f.h5" --json | sed -n 's/.*"build_seconds": *\([0-9.]*\).*/\1/p') s"
  done
done
[ "$repeats" -gt 1 ] && printf '%s\n' "${ratios[@]}" | sort -n | awk '{ v[NR] = $1 } END { printf "speed-up over %d pairs: median %.2f (min %.2f, max %.2f)\n", NR, v[int((NR + 1) / 2)], v[1], v[NR] }'
h5diff -q --exclude-path /build --exclude-attribute / "$tmp/serial.h5" "$tmp/mpi.h5" > /dev/null 2>&1 && echo "serial and 2-rank tables: identical datasets (h5diff, /build excluded)" || echo "serial and 2-rank tables DIFFER"
"$build/bench/table_query_bench" "$root/tables/default.h5"
