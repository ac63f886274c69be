#!/usr/bin/env bash
# Wall and CPU time of the paper studies on the table path and on the full FE path, side by side in one run
# (docs/benchmarks.md, "Paper studies"): for each study, the table path best of 3, then the full path once.
#   bench/paper_studies.sh [STUDY ...]      (default: the three heart-rate studies)
# Environment: VASOTONE (default build/vasotone), VASOTONE_TABLE_FILE (default: the shipped table).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
exe=${VASOTONE:-$root/build/vasotone}
table=()
[ -n "${VASOTONE_TABLE_FILE:-}" ] && table=(--table "$VASOTONE_TABLE_FILE")
studies=("$@")
[ ${#studies[@]} -gt 0 ] || studies=(heart-rate-healthy heart-rate-mild heart-rate-severe)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
measure() {  # prints "wall cpu" of one run
  /usr/bin/time -f "%e %U %S" -o "$work/t" "$exe" run "$root/pipelines/scenarios/$1.toml" "${@:2}" --out "$work/out" > /dev/null 2> "$work/err" ||
    { cat "$work/err" >&2; exit 1; }
  awk '{printf "%.3f %.3f", $1, $2 + $3}' "$work/t"
}
echo "# $(date -u +%FT%TZ), $(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p'), load $(cut -d' ' -f1 /proc/loadavg)"
echo "| study | table: wall / CPU [s] | full: wall / CPU [s] | full / table (wall) |"
echo "|---|---|---|---|"
for s in "${studies[@]}"; do
  best=""
  for _ in 1 2 3; do
    r=$(measure "$s" "${table[@]}")
    if [ -z "$best" ] || awk -v a="$r" -v b="$best" 'BEGIN{split(a,x," ");split(b,y," ");exit !(x[1]<y[1])}'; then best=$r; fi
  done
  full=$(measure "$s" --full)
  read -r tw tc <<< "$best"
  read -r fw fc <<< "$full"
  echo "| $s | $tw / $tc | $fw / $fc | $(awk -v a="$fw" -v b="$tw" 'BEGIN{printf "%.0f", a/b}') |"
done
