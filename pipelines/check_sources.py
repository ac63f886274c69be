#!/usr/bin/env python3
"""Dependency-free checks of vasotone's C++ sources (docs/development.md).

  check_sources.py function-size [--max-lines 100] [FILE...]
      Every function body longer than --max-lines lines, counted as clang-tidy's readability-function-size does
      (line of the closing brace minus line of the opening brace; a lambda's lines belong to the enclosing
      function, a lambda outside any function is not counted). pipelines/tidy.sh runs clang-tidy itself when
      it is installed; this scan is the fallback and the ctest test (seconds instead of minutes), and agrees
      with clang-tidy on the tree (docs/development.md says how that was checked).
  check_sources.py self-test
      Both checks on snippets with known answers (a 101-line function, constructor initializer braces, lambdas,
      raw strings, templates; references that exist and that do not).
  check_sources.py layers
      Every #include "FOLDER/file.h" of the non-test sources goes to the including file's own folder or to a
      folder of a lower floor of LAYERS (the house of docs/development.md, "The source tree"): no arrow runs
      back up or sideways. A source folder not in LAYERS is a finding (declare its floor).
  check_sources.py references [FILE...]
      Every file-like name in a comment (C++ comments; '#' comments of TOML, shell, Python and CMake files) (`docs/model.md`, `table_io.cpp`, `scenario_runner.h`) must name a file
      of the repository: a path relative to the root, to the commenting file's folder or to the shared folder
      beside the repository (../shared/), or a bare file name found anywhere in the tree.

Without FILE arguments both scan the non-test sources: every .cpp/.h under common/, runtime/, offline/, app/, python/
and bench/ (references also scans tests/ and the repository's TOML, shell, Python and CMake files). Exit 1 with
one line per finding, 0 when clean.
"""
import argparse
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SOURCE_DIRS = ("common", "runtime", "offline", "app", "python", "bench")
EXTENSIONS = (".cpp", ".h", ".hpp", ".cc")


def list_sources(dirs):
    files = []
    for d in dirs:
        for base, subdirs, names in os.walk(os.path.join(ROOT, d)):
            subdirs.sort()
            files += [os.path.join(base, n) for n in sorted(names) if n.endswith(EXTENSIONS)]
    return files


# The floors of the source tree, lowest first: a folder includes only from itself and lower floors.
LAYERS = [
    ["common"],
    ["common/table"],
    ["runtime/network", "offline/materials", "offline/mesh"],
    ["runtime/global", "runtime/reduced", "offline/fe"],
    ["runtime/local", "offline/sweep", "offline/chemistry"],
    ["runtime/coupling", "offline/local"],
    ["runtime/output", "offline/tables"],
    ["runtime/analysis"],
    ["runtime/commands"],
    ["offline/calibration", "offline/commands"],
    ["app", "python", "bench"],
    ["app/fe", "app/no_fe", "python/fe", "python/no_fe"],
]
INCLUDE = re.compile(r'^\s*#\s*include\s+"([\w./-]+)/[\w.-]+"', re.M)


def check_layers(files):
    findings = []
    for path in files:
        text = open(path, encoding="utf-8", errors="replace").read()
        findings += layer_findings(path, text)
    return findings


def layer_findings(path, text):
    """The includes of one file (its path, its text) that go up or sideways, as finding lines."""
    floor = {folder: k for k, row in enumerate(LAYERS) for folder in row}
    rel = os.path.relpath(path, ROOT)
    own = os.path.dirname(rel)
    if own not in floor:
        return ["%s: folder '%s' has no floor in check_sources.py LAYERS" % (rel, own)]
    findings = []
    for m in INCLUDE.finditer(text):
        target = m.group(1)
        if target == own or target not in floor and not os.path.isdir(os.path.join(ROOT, target)):
            continue  # its own folder, or a system or third-party header
        if target not in floor:
            findings.append("%s: includes from '%s', which has no floor in LAYERS" % (rel, target))
        elif floor[target] >= floor[own]:
            findings.append("%s:%d: includes '%s/...' (floor %d) from floor %d: an arrow up or sideways"
                            % (rel, text.count("\n", 0, m.start()) + 1, target, floor[target], floor[own]))
    return findings


# --- lexer: code tokens and comments, each with its line number -------------------------------------------

TOKEN = re.compile(r"::|->|[A-Za-z_][A-Za-z_0-9]*|[0-9][0-9A-Za-z_.']*|\S")


def lex(text):
    """Returns (tokens, comments): tokens as (line, text) without comments, strings, character literals and
    preprocessor lines; comments as (line, text)."""
    tokens, comments = [], []
    i, n, line = 0, len(text), 1
    at_line_start = True
    while i < n:
        c = text[i]
        if c == "\n":
            line += 1
            i += 1
            at_line_start = True
            continue
        if c in " \t\r\f\v":
            i += 1
            continue
        if c == "#" and at_line_start:  # preprocessor directive, with continuation lines
            while i < n and text[i] != "\n":
                if text.startswith("//", i):
                    j = text.find("\n", i)
                    j = n if j < 0 else j
                    comments.append((line, text[i + 2:j]))
                    i = j
                    break
                if text.startswith("/*", i):
                    j = text.find("*/", i + 2)
                    j = n if j < 0 else j
                    comments.append((line, text[i + 2:j]))
                    line += text.count("\n", i, j)
                    i = j + 2
                    continue
                if text[i] == "\\" and i + 1 < n and text[i + 1] == "\n":
                    line += 1
                    i += 2
                    continue
                i += 1
            continue
        at_line_start = False
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            comments.append((line, text[i + 2:j]))
            i = j
            continue
        if text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j
            comments.append((line, text[i + 2:j]))
            line += text.count("\n", i, j)
            i = j + 2
            continue
        m = re.match(r'(?:u8|[uUL])?R"([^()\\ ]{0,16})\(', text[i:i + 24])
        if m:  # raw string literal
            end = text.find(")" + m.group(1) + '"', i + m.end())
            end = n if end < 0 else end + len(m.group(1)) + 2
            tokens.append((line, '""'))
            line += text.count("\n", i, end)
            i = end
            continue
        if c in "\"'":
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            tokens.append((line, '""' if c == '"' else "''"))
            i = j + 1
            continue
        m = TOKEN.match(text, i)
        tokens.append((line, m.group(0)))
        i = m.end()
    return tokens, comments


# --- function bodies ------------------------------------------------------------------------------------------

SCOPE_KEYWORDS = {"namespace", "class", "struct", "union", "enum", "extern"}
QUALIFIERS = {"const", "noexcept", "override", "final", "mutable", "volatile", "&", "&&", "try"}


def strip_template_heads(head):
    """Drops leading `template <...>` groups of a declaration head."""
    while head and head[0] == "template":
        depth, k = 0, 1
        while k < len(head):
            t = head[k]
            depth += t.count("<") if t in ("<", "<<") else 0
            depth -= {">": 1, ">>": 2}.get(t, 0)
            k += 1
            if depth <= 0 and t in (">", ">>"):
                break
        head = head[k:]
    return head


def classify(head):
    """'scope', 'function' or 'other' for the '{' that follows `head` (tokens since the last ; { or } at a
    namespace or class scope)."""
    head = strip_template_heads(head)
    if not head:
        return "other"
    if head[0] in SCOPE_KEYWORDS or (head[0] in ("inline", "typedef") and len(head) > 1 and head[1] in SCOPE_KEYWORDS):
        return "scope"
    depth, close, assign = 0, -1, False
    for k, t in enumerate(head):
        if t in ("(", "["):
            depth += 1
        elif t in (")", "]"):
            depth -= 1
            if depth == 0 and t == ")":
                close = close if close >= 0 and head[close + 1:k].count(":") else k
        elif t == "=" and depth == 0 and not (k > 0 and head[k - 1] == "operator"):
            assign = True
    if close < 0 or assign:
        return "other"
    tail = head[close + 1:]
    if not tail or all(t in QUALIFIERS for t in tail):
        return "function"
    if "->" in tail or tail[0] == ":" or tail[0] == "noexcept":
        return "function"
    return "other"


def is_member_initializer(head):
    """True if the '{' after head opens a brace initializer of a constructor's initializer list: head has
    `) :` at the top level and ends in a member or base name (an identifier or `>`)."""
    h = strip_template_heads(head)
    if not h or not (re.match(r"[A-Za-z_]", h[-1]) or h[-1] == ">"):
        return False
    depth = 0
    for k, t in enumerate(h):
        if t in ("(", "["):
            depth += 1
        elif t in (")", "]"):
            depth -= 1
        elif t == ":" and depth == 0 and k > 0 and h[k - 1] in (")", "const", "noexcept", "override", "final"):
            return h[0] not in SCOPE_KEYWORDS
    return False


def function_bodies(tokens):
    """Yields (name, first line, lines) of every function body: a '{' at namespace or class scope whose head
    reads as a function declarator."""
    stack = []  # kinds of the open braces: scope / function / init / other
    head = []
    start = {}
    for idx, (line, t) in enumerate(tokens):
        in_function = any(k == "function" for k in stack)
        if t == "{":
            if in_function:
                stack.append("nested")
                continue
            if is_member_initializer(head):  # `b_{b}` inside a constructor's initializer list
                stack.append("init")
                head.append("{")
                continue
            kind = classify(head)
            stack.append(kind)
            if kind == "function":
                start[len(stack)] = (line, function_name(head))
            head = []
        elif t == "}":
            kind = stack.pop() if stack else "other"
            if kind == "function":
                first, name = start.pop(len(stack) + 1)
                yield name, first, line - first
            if kind == "init":
                head.append("}")
            elif not in_function or kind == "function":
                head = []
        elif t == ";":
            if not in_function:
                head = []
        elif not in_function:
            head.append(t)
    if stack:
        raise ValueError("unbalanced braces (%d open at the end)" % len(stack))


def function_name(head):
    """The qualified name before the first top-level '(' of a declaration head (`Class::method`)."""
    head = strip_template_heads(head)
    depth = 0
    for k, t in enumerate(head):
        if t == "<":
            depth += 1
        elif t in (">", ">>"):
            depth = max(0, depth - len(t))
        elif t == "(" and depth == 0:
            parts, j = [], k - 1
            while j >= 0 and (re.match(r"[A-Za-z_]", head[j]) or head[j] in ("::", "~")):
                if parts and re.match(r"[A-Za-z_]", head[j]) and re.match(r"[A-Za-z_]", parts[0]):
                    break
                parts.insert(0, head[j])
                j -= 1
            return "".join(parts) or "?"
    return "?"


def check_function_size(files, max_lines):
    findings = []
    for path in files:
        with open(path, encoding="utf-8", errors="replace") as f:
            tokens, _ = lex(f.read())
        try:
            for name, line, lines in function_bodies(tokens):
                if lines > max_lines:
                    findings.append("%s:%d: function '%s' has %d lines (threshold %d)"
                                    % (os.path.relpath(path, ROOT), line, name, lines, max_lines))
        except ValueError as e:
            findings.append("%s: cannot scan: %s" % (os.path.relpath(path, ROOT), e))
    return findings


# --- file references in comments ------------------------------------------------------------------------------

REF_EXTENSIONS = "cpp|h|hpp|md|toml|py|sh|txt|csv|h5|json|cmake"
REFERENCE = re.compile(r"(?<![\w./-])((?:\.\./|\./)?(?:[\w.-]+/)*[\w.-]*[A-Za-z_][\w-]*\.(?:%s))(?![\w/])"
                       % REF_EXTENSIONS)


def repository_files():
    names, paths = set(), set()
    for base, subdirs, files in os.walk(ROOT):
        subdirs[:] = [d for d in subdirs if not d.startswith(".") and not d.startswith("build") and d != "out"]
        for n in files:
            rel = os.path.relpath(os.path.join(base, n), ROOT)
            paths.add(rel)
            names.add(n)
    return names, paths


def reference_exists(ref, path, names, paths):
    here = os.path.dirname(os.path.relpath(path, ROOT))
    if ref.startswith("../shared/"):
        # the shared folder beside the repository (the model specification, the paper) is not part of a clone:
        # checked where it is present, accepted where it is not
        shared = os.path.join(ROOT, "..", "shared")
        return not os.path.isdir(shared) or os.path.exists(os.path.join(ROOT, ref))
    candidates = [os.path.normpath(ref), os.path.normpath(os.path.join(here, ref))]
    if any(c in paths for c in candidates):
        return True
    if "/" not in ref:
        return ref in names
    # a trailing part of a repository path (`tables/builder.cpp`, `local/full_local_model.h`)
    return any(p.endswith("/" + ref) for p in paths)


def hash_comments(text):
    """Comments of a TOML, shell, Python or CMake file as (line, text): from a '#' at the start of a line or
    after a blank, outside quotes, to the end of the line."""
    out = []
    for number, line in enumerate(text.split("\n"), 1):
        quote = None
        for k, c in enumerate(line):
            if quote:
                if c == "\\":
                    continue
                if c == quote:
                    quote = None
            elif c in "\"'":
                quote = c
            elif c == "#" and (k == 0 or line[k - 1] in " \t"):
                out.append((number, line[k + 1:]))
                break
    return out


def comments_of(path):
    with open(path, encoding="utf-8", errors="replace") as f:
        text = f.read()
    if path.endswith(EXTENSIONS):
        return lex(text)[1]
    return hash_comments(text)


def script_files():
    """The TOML, shell, Python and CMake files of the repository (their '#' comments are checked too)."""
    out = []
    for base, subdirs, names in os.walk(ROOT):
        subdirs[:] = sorted(d for d in subdirs if not d.startswith(".") and not d.startswith("build") and d != "out")
        for n in sorted(names):
            if n.endswith((".toml", ".sh", ".py", ".cmake")) or n == "CMakeLists.txt":
                out.append(os.path.join(base, n))
    out.append(os.path.join(ROOT, ".ci", "run"))
    return [f for f in out if os.path.isfile(f)]


def check_references(files):
    names, paths = repository_files()
    findings = []
    for path in files:
        comments = comments_of(path)
        for line, text in comments:
            for m in REFERENCE.finditer(text):
                ref = m.group(1)
                if re.search(r"\.(h5|csv|json|txt)$", ref) or re.match(r"^[A-Z]+/", ref):
                    # data and output names (`slow.csv`, `results.h5`, `OUTDIR/summary.md`) are not references
                    continue
                if re.match(r"^[\w-]+\.(toml|py|sh)$", ref) and ref not in names:
                    continue  # a bare input name of the user's (`fit.toml`)
                if not reference_exists(ref, path, names, paths):
                    findings.append("%s:%d: comment names '%s', which is not a file of the repository"
                                    % (os.path.relpath(path, ROOT), line, ref))
    return findings


def self_test():
    """The scanner on snippets whose answer is known (so the ctest tests can fail): returns failures."""
    body = lambda n: "\n".join("  x += %d;" % k for k in range(n - 1))  # a body of n lines: { + n-1 + }
    cases = [
        ("int f(int x) {\n%s\n}\n" % body(100), [("f", 100)]),
        ("int f(int x) {\n%s\n}\n" % body(101), [("f", 101)]),
        ("namespace a {\nstruct S {\n  S(int v) : v_{v}, w_(v) {\n%s\n  }\n  int v_, w_;\n};\n}\n" % body(3),
         [("S", 3)]),
        ("auto g = [](int x) {\n%s\n};\nint h() const noexcept {\n  return 1;\n}\n" % body(120), [("h", 2)]),
        ('const char* s = R"(int f() {\n})";\nint k() {\n  auto l = [] { return \'}\'; };\n  return 0;\n}\n',
         [("k", 3)]),
        ("template <class T>\nT m(T a) {\n  if (a) {\n    return a;\n  }\n  return T{};\n}\n"
         "enum class E : int { a, b };\nint n = 1'000;\nauto t() -> int {\n  return 0;\n}\n", [("m", 5), ("t", 2)]),
    ]
    failures = []
    for code, want in cases:
        got = [(name, lines) for name, _, lines in function_bodies(lex(code)[0])]
        if got != want:
            failures.append("function-size self-test: expected %s, got %s for:\n%s" % (want, got, code[:200]))
    refs = "// see docs/model.md and no_such_file.cpp, OUTDIR/x.md, slow.csv\n"
    got = [m.group(1) for _, text in lex(refs)[1] for m in REFERENCE.finditer(text)]
    if got != ["docs/model.md", "no_such_file.cpp", "OUTDIR/x.md", "slow.csv"]:
        failures.append("references self-test: extracted %s" % got)
    names, paths = repository_files()
    if not reference_exists("docs/model.md", os.path.join(ROOT, "x.cpp"), names, paths) or \
            reference_exists("no_such_file.cpp", os.path.join(ROOT, "x.cpp"), names, paths):
        failures.append("references self-test: existence test wrong")
    layer_code = '#include "runtime/local/local_model.h"\n#include "runtime/global/network.h"\n#include <vector>\n'
    probe = os.path.join(ROOT, "runtime", "global", "layers_self_test.h")
    down = layer_findings(probe, '#include "runtime/network/model.h"\n#include "common/units.h"\n')
    up = layer_findings(probe, layer_code)
    if down or len(up) != 1 or "'runtime/local/...'" not in up[0]:
        failures.append("layers self-test: down %s, up %s" % (down, up))
    return failures


def check_test_names(files):
    """A Catch2 TEST_CASE name with a ';': catch_discover_tests cuts it into two ctest names that select nothing,
    so the test never runs (17 did not until 2026-12-25, one of them failing)."""
    findings = []
    pattern = re.compile(r'TEST_CASE\(\s*"((?:[^"\\]|\\.)*)"', re.S)
    for path in files:
        if not path.endswith(".cpp"):
            continue
        text = open(path, encoding="utf-8", errors="replace").read()
        for m in pattern.finditer(text):
            if ";" in m.group(1) or "[" in m.group(1):
                line = text.count("\n", 0, m.start()) + 1
                findings.append("%s:%d: test name %r has a ';' or '[' (ctest cannot select it)" % (path, line, m.group(1)))
    return findings


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("check", choices=("function-size", "layers", "references", "test-names", "self-test"))
    p.add_argument("--max-lines", type=int, default=100)
    p.add_argument("files", nargs="*")
    a = p.parse_args()
    if a.check == "self-test":
        failures = self_test()
        for f in failures:
            print(f)
        print("check_sources self-test: %s" % ("%d failure(s)" % len(failures) if failures else "pass"))
        return 1 if failures else 0
    if a.check == "function-size":
        files = a.files or list_sources(SOURCE_DIRS)
        findings = check_function_size(files, a.max_lines)
        what = "function(s) over %d lines" % a.max_lines
    elif a.check == "layers":
        files = a.files or list_sources(SOURCE_DIRS)
        findings = check_layers(files)
        what = "include(s) against the floors"
    elif a.check == "test-names":
        files = a.files or list_sources(("tests",))
        findings = check_test_names(files)
        what = "test name(s) ctest cannot select"
    else:
        files = a.files or list_sources(SOURCE_DIRS + ("tests",)) + script_files()
        findings = check_references(files)
        what = "stale file reference(s) in comments"
    for f in findings:
        print(f)
    if findings:
        print("check_sources %s: %d %s in %d files" % (a.check, len(findings), what, len(files)), file=sys.stderr)
        return 1
    print("check_sources %s: clean (%d files)" % (a.check, len(files)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
