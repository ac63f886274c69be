#!/usr/bin/env bash
# The full table-versus-full-model consistency report (issue 7): every shipped scenario
# (pipelines/scenarios/*.toml) and the scenarios beyond them (pipelines/scenarios/beyond/*.toml) on the table path and on the full FE path, plus random off-grid point checks,
# on tables/default.h5; writes docs/consistency.md (command, table hash, date, machine, the report tables).
#
#   pipelines/check_consistency.sh [POINTS [SEED [JOBS]]]   # default 24 points, seed 1, JOBS = nproc processes
#
# Environment: VASOTONE_BUILD (build dir, default build/), VASOTONE (the executable), VASOTONE_TABLE_FILE
# (default tables/default.h5), VASOTONE_CONSISTENCY_OUT (default docs/consistency.md), VASOTONE_CONSISTENCY_ARGS
# (more arguments, e.g. "--scenario pipelines/scenarios/basal.toml" for a subset; the report names them).
# Exit status: that of `vasotone check consistency` (0 all pass, 1 something fails: the report is written
# either way; 2 refused: nothing is written).
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${VASOTONE_BUILD:-$root/build}
exe=${VASOTONE:-$build/vasotone}
table=${VASOTONE_TABLE_FILE:-$root/tables/default.h5}
out=${VASOTONE_CONSISTENCY_OUT:-$root/docs/consistency.md}
points=${1:-24}
seed=${2:-1}
jobs=${3:-$(nproc)}
read -r -a extra <<< "${VASOTONE_CONSISTENCY_ARGS:-}"

[ -x "$exe" ] || { echo "check_consistency: no executable $exe (set VASOTONE or VASOTONE_BUILD)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work" "$out.partial"' EXIT
rel_table=${table#"$root/"}

# The scenarios split over `jobs` processes (each `check consistency` is serial): longest first onto the least
# loaded process, with a cost estimate from the scenario file (coupled slow steps cost about twice local ones);
# the point checks go to the least loaded process at the end. VASOTONE_CONSISTENCY_ARGS go to every process;
# if they name scenarios (--scenario), one process runs those.
declare -a chunk_args chunk_load
if [[ " ${extra[*]} " == *" --scenario "* ]] || [ "$jobs" -lt 2 ]; then
  jobs=1
  chunk_args[0]="--points $points --seed $seed"
  [[ " ${extra[*]} " == *" --scenario "* ]] || for f in "$root"/pipelines/scenarios/*.toml "$root"/pipelines/scenarios/beyond/*.toml; do chunk_args[0]+=" --scenario ${f#"$root/"}"; done
else
  costed=()
  for f in "$root"/pipelines/scenarios/*.toml "$root"/pipelines/scenarios/beyond/*.toml; do
    d=$(sed -n 's/^duration_min *= *\([0-9.]*\).*/\1/p' "$f" | head -1)
    m=$(sed -n 's/^mode *= *"\([a-z]*\)".*/\1/p' "$f" | head -1)
    costed+=("$(awk -v d="${d:-0}" -v m="$m" 'BEGIN { printf "%d", 10 + d * (m == "local" ? 1.5 : 3) }') ${f#"$root/"}")
  done
  mapfile -t sorted < <(printf '%s\n' "${costed[@]}" | sort -k1,1nr -k2)
  [ "$jobs" -gt ${#sorted[@]} ] && jobs=${#sorted[@]}
  for ((k = 0; k < jobs; ++k)); do chunk_args[k]=""; chunk_load[k]=0; done
  least() {
    local best=0
    for ((k = 1; k < jobs; ++k)); do [ "${chunk_load[k]}" -lt "${chunk_load[best]}" ] && best=$k; done
    echo "$best"
  }
  for entry in "${sorted[@]}"; do
    k=$(least)
    chunk_args[k]="${chunk_args[k]} --scenario ${entry#* }"
    chunk_load[k]=$(( chunk_load[k] + ${entry%% *} ))
  done
  if [ "$points" -gt 0 ]; then
    k=$(least)
    chunk_args[k]="${chunk_args[k]} --points $points --seed $seed"
  fi
fi

started=$(date -u +%Y-%m-%dT%H:%M:%SZ)
# The source state at the start (the executable is assumed to be built from it).
commit=$(git -C "$root" rev-parse --short HEAD 2> /dev/null || echo unknown)
git -C "$root" diff --quiet HEAD -- 2> /dev/null || commit="$commit (working tree with uncommitted changes)"
load=$(cut -d' ' -f1-3 /proc/loadavg)
t0=$(date +%s)
pids=()
cmd_text=""
for ((k = 0; k < jobs; ++k)); do
  chunk_args[k]="${chunk_args[k]}${extra[*]:+ ${extra[*]}}"
  read -r -a args <<< "${chunk_args[k]}"
  cmd_text+="${cmd_text:+; }\`vasotone check consistency --table $rel_table ${chunk_args[k]# } --markdown\`"
  (cd "$root" && "$exe" check consistency --table "$rel_table" "${args[@]}" --markdown > "$work/body.$k" 2> >(tee "$work/log.$k" >&2)) &
  pids+=($!)
done
status=0
for pid in "${pids[@]}"; do
  wait "$pid"
  s=$?
  if [ "$s" -gt "$status" ]; then status=$s; fi
done
sleep 1  # the tee of the last process
seconds=$(( $(date +%s) - t0 ))
if [ "$status" -ne 0 ] && [ "$status" -ne 1 ]; then
  echo "check_consistency: vasotone check consistency refused or failed (exit $status); $out not written" >&2
  exit "$status"
fi
# One report from the processes' Markdown: the summary rows joined under one header, then every section.
{
  for ((k = 0; k < jobs; ++k)); do
    awk '/^\| scenario \| slow steps/ { h = 1; next } h && /^\|---/ { next } h && /^\|/ { print } h && /^$/ { exit }' "$work/body.$k"
  done | sort > "$work/rows"
  header=$(grep -h -m1 -A1 '^| scenario | slow steps' "$work"/body.* | head -2)
  if [ -s "$work/rows" ]; then
    printf '%s\n' "$header"
    cat "$work/rows"
    echo
  fi
  for ((k = 0; k < jobs; ++k)); do  # the scenario sections; the point checks last
    awk -v pts="$work/points" 'NR <= 2 { next } /^\| scenario \| slow steps/ { s = 1; next } s && /^$/ { s = 0; next }
         s { next } /^\*\*Result: / { exit } /^### point checks/ { p = 1 } p { print > pts; next } { print }' "$work/body.$k"
  done
  [ -f "$work/points" ] && cat "$work/points"
} > "$work/body"
cat "$work"/log.* > "$work/log"
body=$work/body log=$work/log
result=PASS
[ "$status" -eq 1 ] && result=FAIL
machine=$(lscpu 2> /dev/null | sed -n 's/^Model name: *//p' | head -1)
sha=$(sha256sum "$table" | cut -d' ' -f1)
hash=$("$exe" tables info "$table" --json 2> /dev/null | sed -n 's/.*"parameter_hash": "\([0-9a-f]*\)".*/\1/p' | head -1)
built=$("$exe" tables info "$table" --json 2> /dev/null | sed -n 's/.*"build_time": "\([^"]*\)".*/\1/p' | head -1)

{
  cat << EOF
# Table-versus-full-model consistency

Generated by \`pipelines/check_consistency.sh\` (issue 7); do not edit by hand. The command is documented in
[cli.md](cli.md) (\`check consistency\`),
the table in [tables.md](tables.md).

**Result: $result** (exit status $status).

| | |
|---|---|
| command | \`pipelines/check_consistency.sh $points $seed $jobs\`: $jobs process(es), from the repository root: $cmd_text |
| table | \`$rel_table\`, SHA-256 \`$sha\`, parameter hash \`$hash\`, built $built |
| code | vasotone commit $commit |
| date | $started (UTC), $seconds s wall time |
| machine | $machine, $(nproc) cores, load average at start $load (other jobs share the machine) |

## Method

Each shipped scenario (\`pipelines/scenarios/*.toml\`) and each scenario beyond them (\`pipelines/scenarios/beyond/*.toml\`, issue 14) is run twice in-process through the scenario runner,
exactly as \`vasotone run\` does: on the table path (the table \`LocalModel\`, falling back to the full model
only for queries the table does not cover, each such reason listed below as a note) and on the full FE path
(\`vasotone run --full\`). Compared, per active segment:

- every slow-time quantity of the run summary (the \`run --json\` step keys) at every slow step, and the run's
  τ̄_b: max over the steps of |a − b| / max(|b|, 0.1 max|b|), b the full path; the denominator's floor at 10 % of
  the quantity's largest magnitude over the run keeps a quantity that passes near zero measured against its scale
  (inactive for these positive quantities);
- the fast-time waveforms p_s, q_s, r_s, τ_s over the physical beats of every slow step: per step
  max_t |a − b| / max_t |b| (peak-normalised: q_s and τ_s pass near zero in diastole), max over the steps.

Thresholds (relative): TAWSS and τ_s 1 % (steady equilibria, one slow step: TAWSS and τ̄_b 0.2 %); radii
(r_mean, r_unloaded, r_s) 0.5 %; pressures (p_mean, pulse pressure, p_s) 0.5 %; NO/ROS (N, media means) 1 %;
λa media mean 1 % (an output of the same chemistry through Eq. 25); q_s 1 % (τ_s = 4μ q_s/(π r_s³), as τ_s);
R 2 % (R ∝ r⁻⁴: four times the radius threshold); C 2 % (l dA/dp, a derivative of the surrogate).

Point checks: random off-grid queries (variant, N, p_mean) of the table against full FE solves (SplitMix64 with
the seed; an axis interval uniformly, then uniformly in its middle 80 %, so the dense parts of the axes are
sampled as densely as the grid): A(p) at the sweep pressures ≤ 0.5 % (issue 5), unloaded radius ≤ 0.5 %,
media-mean NO, ROS and λa ≤ 1 %; the Eq. 27 coefficients a, b/c, d are listed without threshold (b and c alone
are ill-conditioned where the fit meets its c > 0 bound, tables.md section 6; A(p) is what the coupling uses).

## Report

EOF
  cat "$body"
  printf '**Result: %s**\n' "$result"
  if grep -q "note:" "$log"; then
    printf '\n## Notes printed during the run\n\n```\n'
    grep "note:" "$log" | sort -u
    printf '```\n'
  fi
} > "$out.partial"
mv "$out.partial" "$out"
echo "check_consistency: $result; wrote $out" >&2
exit "$status"
