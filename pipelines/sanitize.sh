#!/usr/bin/env bash
# The sanitizer stage of CI (docs/robustness.md): a Debug tree build-asan with -fsanitize=address,undefined and
# assertions on, without the FE model (the FE sources are the bulk of the compile time: see the doc), running
# the fast unit tests (tests/common, tests/runtime) and every robustness-corpus case that needs no FE command.
# A sanitizer finding aborts the process (a signal), which fails its test. -g1: line tables only (the
# sanitizers' stack traces name file and line; no variable info), 8 % less compile time than -g.
# Usage: bash pipelines/sanitize.sh [BUILD_DIR]      (default: build-asan)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$here/build-asan}
launcher=()
command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
# The corpus inputs are written by the Release tree's generator when there is one (CI builds it first): it is
# test infrastructure, not what this stage checks, and needs a third of the CPU uninstrumented (tests/CMakeLists.txt).
generator=()
targets=(vasotone tests_common tests_runtime)
if [[ -x $here/build/tests/vasotone_make_corpus ]]; then
  generator=(-DVASOTONE_CORPUS_GENERATOR="$here/build/tests/vasotone_make_corpus")
else
  generator=(-DVASOTONE_CORPUS_GENERATOR=)
  targets+=(vasotone_make_corpus)
fi
cmake_generator=()  # Ninja for a new tree, as in pipelines/setup.sh
if [[ ! -f $build/CMakeCache.txt ]] && command -v ninja > /dev/null; then cmake_generator=(-G Ninja); fi
cmake -S "$here" -B "$build" "${cmake_generator[@]}" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG=-g1 -DVASOTONE_SANITIZE=ON -DVASOTONE_UNITY_BUILD=ON -DVASOTONE_WITH_FE=OFF \
  -DVASOTONE_WITH_MPI=OFF -DVASOTONE_BUILD_BENCH=OFF "${launcher[@]}" "${generator[@]}" >&2
cmake --build "$build" -j2 --target "${targets[@]}" >&2
export ASAN_OPTIONS=abort_on_error=1:detect_leaks=0:strict_string_checks=1:detect_stack_use_after_return=1
export UBSAN_OPTIONS=abort_on_error=1:halt_on_error=1:print_stacktrace=1
start=$(date +%s)
# One unit test is left out: coupled 8-step scenarios with a mock FE hand-over at 12 switch points (6 s in Release,
# over 13 min under ASan in Debug: measured 2026-12-20 and again 2026-12-25 in the CI rehearsals), against the
# stage's 20-minute budget. Its name since plan_step (2026-12-25); the exclusion must follow a rename.
excluded="re-plans a step after its fixed point"
if ! ctest --test-dir "$build" -N -R "$excluded" | grep -q "Total Tests: 1$"; then
  echo "sanitize: the excluded test '$excluded' is not one test of $build (renamed?): update pipelines/sanitize.sh" >&2
  exit 1
fi
ctest --test-dir "$build" --output-on-failure -j2 -R '^(common|runtime):|^robustness:' -E "$excluded"
echo "sanitize: build-asan tests passed in $(( $(date +%s) - start )) s" >&2
