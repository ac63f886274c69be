#!/usr/bin/env bash
# Static checks of vasotone's C++ sources (docs/development.md, "Source checks").
#   bash pipelines/tidy.sh [--build DIR] [--jobs N] [--keep OUT] [--fast] [FILE...]
# With clang-tidy on the PATH and DIR/compile_commands.json (default DIR: build; every configure of this tree
# writes the database, CMAKE_EXPORT_COMPILE_COMMANDS is ON in CMakeLists.txt): clang-tidy with the root
# .clang-tidy (readability-function-size at 100 lines and the other checks listed there) over every non-test
# source of the database (or the FILEs given), N at a time (default 2, niced). Every warning in the project's own
# files is printed once (headers are seen by many sources), function-size offenders first with their line counts;
# exit 1 if there is any. Each source's CPU time is measured; the summary gives their sum and the wall time
# (docs/development.md, "Source checks", has the figures of a full run). --keep OUT: the per-source outputs go to
# OUT and stay there (read a run that was stopped, or run the summary again: --keep OUT --summary).
# Without clang-tidy or the database, or with --fast: the dependency-free scan pipelines/check_sources.py
# (function size counted as clang-tidy counts it; the ctest test source-checks:function-size runs the same).
# Both modes then check the file references in comments (check_sources.py references).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$here/build
jobs=2
fast=0
keep=
summary_only=0
files=()
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$(cd "$2" && pwd); shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --fast) fast=1; shift ;;
    --keep) mkdir -p "$2"; keep=$(cd "$2" && pwd); shift 2 ;;
    --summary) summary_only=1; shift ;;
    -h|--help) sed -n '2,14p' "${BASH_SOURCE[0]}"; exit 0 ;;
    -*) echo "tidy.sh: unknown option $1" >&2; exit 2 ;;
    *) files+=("$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"); shift ;;
  esac
done

status=0
if [ "$fast" = 0 ] && command -v clang-tidy > /dev/null && [ -f "$build/compile_commands.json" ]; then
  if grep -q '/Unity/unity_' "$build/compile_commands.json"; then  # VASOTONE_UNITY_BUILD: batches, not sources
    echo "tidy.sh: $build is a unity build (VASOTONE_UNITY_BUILD=ON), its database lists batches, not sources:" \
         "configure another tree with -DVASOTONE_UNITY_BUILD=OFF and give it with --build" >&2
    exit 2
  fi
  if [ ${#files[@]} -eq 0 ]; then
    # every non-test source of the compilation database (tests/ may have long TEST_CASEs); not the files CMake
    # writes into the tree (a precompiled-header tree lists each target's CMakeFiles/.../cmake_pch.hxx.cxx)
    mapfile -t files < <(/usr/bin/python3 -c '
import json, os, sys
db, root = sys.argv[1], sys.argv[2]
seen = set()
for e in json.load(open(db)):
    f = os.path.normpath(os.path.join(e.get("directory", ""), e["file"]))
    rel = os.path.relpath(f, root)
    if rel.startswith(("tests/", "..")) or "/CMakeFiles/" in f or f in seen:
        continue
    seen.add(f)
    print(f)
' "$build/compile_commands.json" "$here")
  fi
  if [ -n "$keep" ]; then
    out=$keep
  else
    out=$(mktemp -d)
    trap 'rm -rf "$out"' EXIT
  fi
  start=$(date +%s)
  echo "tidy.sh: clang-tidy ($(clang-tidy --version | grep -o 'version [0-9.]*')) on ${#files[@]} sources, $jobs at a time" >&2
  # GCC's precompiled headers (VASOTONE_PRECOMPILED_HEADERS, CMakeLists.txt) are not clang's: clang-tidy reads a
  # copy of the database without the forced `-include .../cmake_pch.hxx`, so each source stands on its own includes.
  /usr/bin/python3 -c '
import json, re, sys
db = json.load(open(sys.argv[1]))
pch = re.compile(r"\s+-Winvalid-pch|\s+-include\s+\S*cmake_pch\.hxx")
for e in db:
    e["command"] = pch.sub("", e["command"])
json.dump(db, open(sys.argv[2], "w"))
' "$build/compile_commands.json" "$out/compile_commands.json"
  export TIDY_OUT=$out TIDY_BUILD=$out TIDY_FILTER="^$here/(app|common|runtime|offline|python|bench)/"
  # A source already done in a kept OUT (its .time written last) is not run again.
  [ "$summary_only" = 1 ] || printf '%s\n' "${files[@]}" | xargs -P "$jobs" -n1 bash -c '
    o=$TIDY_OUT/$(printf "%s" "$1" | md5sum | cut -c1-16)
    [ -s "$o.time" ] && exit 0
    rm -f "$o.failed"
    printf "%s\n" "$1" > "$o.source"
    /usr/bin/time -f "%U %S" -o "$o.cpu" nice -n "${TIDY_NICE:-10}" clang-tidy -p "$TIDY_BUILD" --quiet --header-filter="$TIDY_FILTER" \
      "$1" > "$o.out" 2> "$o.err" || printf "%s\n" "$1" > "$o.failed"
    mv "$o.cpu" "$o.time"' _
  echo "tidy.sh: wall $(( $(date +%s) - start )) s for this call" >&2
  # Every warning once, paths relative to the root; function-size warnings with their line count (the note that
  # follows them); sources clang-tidy could not compile.
  /usr/bin/python3 -c '
import glob, os, re, sys
out, root = sys.argv[1], sys.argv[2]
warn = re.compile(r"^(/[^:]+):(\d+):(\d+): (warning|error): (.*) \[([\w.,-]+)\]$")
size_note = re.compile(r"^/[^:]+:\d+:\d+: note: (\d+) lines including")
found = {}
for path in sorted(glob.glob(os.path.join(out, "*.out"))):
    lines = open(path, errors="replace").read().splitlines()
    for k, line in enumerate(lines):
        m = warn.match(line)
        if not m:
            continue
        f, ln, col, kind, text, check = m.groups()
        if check == "readability-function-size":  # its note follows the source line and the caret
            n = next((size_note.match(x) for x in lines[k + 1:k + 6] if size_note.match(x)), None)
            text += " (%s lines)" % n.group(1) if n else ""
        rel = os.path.relpath(f, root)
        found[(check != "readability-function-size", rel, int(ln), check)] = \
            "%s:%s:%s: %s: %s [%s]" % (rel, ln, col, kind, text, check)
failed = [open(p).read().strip() for p in sorted(glob.glob(os.path.join(out, "*.failed")))]
cpu = []  # user + system seconds of each source done
for p in glob.glob(os.path.join(out, "*.time")):
    try:
        u, s = open(p).read().split()[-2:]
        cpu.append(float(u) + float(s))
    except ValueError:
        pass
if cpu:
    print("tidy.sh: %d sources done, %.0f s of CPU (user + system; %.1f s a source on average, the most %.0f s)"
          % (len(cpu), sum(cpu), sum(cpu) / len(cpu), max(cpu)), file=sys.stderr)
for key in sorted(found):
    print(found[key])
for f in failed:
    print("%s: clang-tidy exited non-zero (compile error?): clang-tidy -p BUILD %s" % (os.path.relpath(f, root), f))
sizes = sum(1 for k in found if not k[0])
if found or failed:
    print("tidy.sh: %d warning(s), %d of them readability-function-size; %d source(s) with errors"
          % (len(found), sizes, len(failed)), file=sys.stderr)
    sys.exit(1)
print("tidy.sh: clang-tidy clean", file=sys.stderr)
' "$out" "$here" || status=1
else
  [ "$fast" = 1 ] || echo "tidy.sh: no clang-tidy or no $build/compile_commands.json: the dependency-free scan" >&2
  /usr/bin/python3 "$here/pipelines/check_sources.py" function-size "${files[@]}" || status=1
fi
/usr/bin/python3 "$here/pipelines/check_sources.py" references || status=1
exit $status
