#!/usr/bin/env bash
# The sensitivity study of docs/sensitivity.md: what drives the heart-rate TAWSS rise and the calcification
# response. Runs `vasotone sensitivity` on pipelines/sensitivity/{calcification,heart-rate}.toml on the table
# path, then draws the bar charts, and prints the indices as the markdown tables of docs/sensitivity.md.
# Re-run it after tables/default.h5 is rebuilt: nothing here depends on the table's numbers.
#
# Usage: bash pipelines/sensitivity/run_study.sh [--heart-rate-fast-variant] [--base-samples N] [OUTDIR]
#   OUTDIR                 default out/sensitivity-study (git-ignored): OUTDIR/<spec>/results.h5, indices.png,
#                          results.json, checkpoint.txt (a killed study resumes when started again)
#   --base-samples N       N of both analyses (default: the specs' 1024, i.e. 10240 runs each)
#   --heart-rate-fast-variant
#                          the heart-rate analysis with --set coupling.table_transient_tolerance=1 (no hand-over to
#                          the full model at all) instead of the default table path; since the table carries the
#                          reduced transient model (docs/tables.md section 7.1) the default path is the fast one
#                          (--heart-rate-default, the earlier option, is accepted and is the default now)
# Environment: VASOTONE (default build/vasotone), THREADS (default: all cores).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
bin=${VASOTONE:-$here/build/vasotone}
out=""
n=()
hr_fast=()
while [ $# -gt 0 ]; do
  case "$1" in
    --heart-rate-default) hr_fast=() ;;
    --heart-rate-fast-variant) hr_fast=(--set coupling.table_transient_tolerance=1) ;;
    --base-samples) n=(--set "sensitivity.base_samples=$2"); shift ;;
    -h | --help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "${BASH_SOURCE[0]}"; exit 0 ;;
    -*) echo "run_study.sh: unknown option '$1'" >&2; exit 2 ;;
    *) out=$1 ;;
  esac
  shift
done
out=${out:-$here/out/sensitivity-study}
[ -x "$bin" ] || { echo "run_study.sh: no vasotone at '$bin' (bash pipelines/setup.sh, or set VASOTONE)" >&2; exit 2; }
threads=()
[ -z "${THREADS:-}" ] || threads=(--threads "$THREADS")
mkdir -p "$out"
run() {  # $1 = spec name, then extra options
  local spec=$1
  shift
  local t0=$SECONDS
  nice -n 10 "$bin" sensitivity "$here/pipelines/sensitivity/$spec.toml" --out "$out/$spec" "${threads[@]}" "${n[@]}" "$@" \
    > "$out/$spec.txt"
  echo "run_study.sh: $spec: $((SECONDS - t0)) s wall (this invocation), $out/$spec" >&2
}
mkdir -p "$out/calcification" "$out/heart-rate"
run calcification --fallback error
run heart-rate --fallback error "${hr_fast[@]}"
/usr/bin/python3 "$here/pipelines/sensitivity/summarize.py" "$out/calcification" "$out/heart-rate"
