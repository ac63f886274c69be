"""Helpers of the Python tests (ctest runs them with /usr/bin/python3 from the source root; tests/CMakeLists.txt
sets VASOTONE_BINARY to this build's executable and PYTHONPATH to this build's python/ folder)."""
import json
import os
import subprocess
import sys
import tempfile

BIN = os.environ.get("VASOTONE_BINARY", "build/vasotone")


def run_cli(*args, check=True):
    """Runs the executable; returns (exit code, stdout, stderr)."""
    p = subprocess.run([BIN, *args], capture_output=True, text=True)
    if check and p.returncode != 0:
        sys.exit(f"FAIL: vasotone {' '.join(args)} exited {p.returncode}: {p.stderr}")
    return p.returncode, p.stdout, p.stderr


def vasotone_json(*args):
    return json.loads(run_cli(*args, "--json")[1])


def tmpdir(name):
    return tempfile.mkdtemp(prefix=f"vasotone_{name}_")


failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def done():
    if failures:
        sys.exit(f"{len(failures)} check(s) failed")
    print("all checks passed")
