#!/usr/bin/env bash
# Run every paper study (pipelines/scenarios/*.toml) with `vasotone run` on the shipped table, optionally
# also on the full FE model, then draw the figures (pipelines/plot_results.py, docs/results.md).
#
# Usage: bash pipelines/run_studies.sh [--fast] [--full] [--docs] [OUTDIR]
#   OUTDIR   where results go (default: out/studies, git-ignored): OUTDIR/table/<scenario>/results.h5,
#            OUTDIR/table/figures/*.png, OUTDIR/table/summary.md, OUTDIR/table/timings.txt
#   --fast   the table path with the table's own transient model throughout, never the full model (with the
#            reduced transient model of the shipped table the same answers unless a state leaves its training
#            envelope: docs/tables.md section 7.1), i.e. `--set coupling.table_transient_tolerance=1`
#   --full   also run every study with `--full` (the FE model at every evaluation, up to ~4 min CPU each)
#            into OUTDIR/full/ (same layout)
#   --docs   also write the table-path figures into docs/figures/ (the figures of docs/results.md; with
#            --full also results-table-vs-full.png)
#   --set K=V  passed to every `vasotone run` (repeatable), e.g. --set surrogate.law=eq27
# Environment: VASOTONE (default build/vasotone), PYTHON (default /usr/bin/python3, Debian's matplotlib).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
full=0
docs=0
fast=()
sets=()
out=""
want_set=0
for arg in "$@"; do
  if [ "$want_set" = 1 ]; then sets+=(--set "$arg"); want_set=0; continue; fi
  case "$arg" in
    --set) want_set=1 ;;
    --full) full=1 ;;
    --fast) fast=(--set coupling.table_transient_tolerance=1) ;;
    --docs) docs=1 ;;
    -h | --help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "${BASH_SOURCE[0]}"; exit 0 ;;
    -*) echo "run_studies.sh: unknown option '$arg' (use --fast, --full, --docs, OUTDIR)" >&2; exit 2 ;;
    *) [ -z "$out" ] || { echo "run_studies.sh: more than one OUTDIR given" >&2; exit 2; }; out=$arg ;;
  esac
done
out=${out:-$here/out/studies}
bin=${VASOTONE:-$here/build/vasotone}
python=${PYTHON:-/usr/bin/python3}
[ -x "$bin" ] || { echo "run_studies.sh: no vasotone at '$bin' (run bash pipelines/setup.sh, or set VASOTONE)" >&2; exit 2; }

run_all() {  # $1 = table|full, extra vasotone options after
  local path=$1
  shift
  local dir=$out/$path
  mkdir -p "$dir"
  : > "$dir/timings.txt"
  for toml in "$here"/pipelines/scenarios/*.toml; do
    local name
    name=$(basename "$toml" .toml)
    rm -rf "${dir:?}/$name"
    local t0 t1
    t0=$(date +%s.%N)
    if ! "$bin" run "$toml" --out "$dir/$name" "$@" > "$dir/$name.log" 2>&1; then
      echo "run_studies.sh: $name ($path) FAILED, see $dir/$name.log:" >&2
      tail -3 "$dir/$name.log" >&2
      exit 1
    fi
    t1=$(date +%s.%N)
    awk -v n="$name" -v a="$t0" -v b="$t1" 'BEGIN { printf "%-30s %8.2f s\n", n, b - a }' | tee -a "$dir/timings.txt" >&2
  done
  "$python" "$here/pipelines/plot_results.py" "$dir" "$dir/figures" > "$dir/summary.md" 2> "$dir/plot.log" || {
    echo "run_studies.sh: plotting failed, see $dir/plot.log" >&2
    cat "$dir/plot.log" >&2
    exit 1
  }
  echo "$path path: results in $dir/<scenario>/results.h5 (+ slow.csv), numbers in $dir/summary.md"
  echo "$path path: figures in $dir/figures/"
}

echo "run_studies.sh: table path ($bin, shipped table${fast[*]:+, transient model of the table only})" >&2
[ "$want_set" = 0 ] || { echo "run_studies.sh: --set needs KEY=VALUE" >&2; exit 2; }
run_all table "${fast[@]}" "${sets[@]}"
compare=()
if [ "$full" = 1 ]; then
  echo "run_studies.sh: full FE path (--full)" >&2
  run_all full --full "${sets[@]}"
  compare=(--compare "$out/full")
  "$python" "$here/pipelines/plot_results.py" "$out/table" "$out/compare" "${compare[@]}" > /dev/null 2> "$out/compare.log"
  echo "table vs full: $out/compare/results-table-vs-full.png"
fi
if [ "$docs" = 1 ]; then
  "$python" "$here/pipelines/plot_results.py" "$out/table" "$here/docs/figures" "${compare[@]}" > /dev/null \
    2> "$out/table/plot-docs.log"
  echo "docs: figures written to $here/docs/figures/results-*.png"
fi
