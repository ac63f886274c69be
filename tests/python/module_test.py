"""The Python module `vasotone` (docs/python.md): run, global_solve, Table.query and the exceptions, each against
the `vasotone` executable's --json output for the same input."""
import math
import signal
import subprocess
import sys
import time

import numpy as np

import vasotone
from common import check, done, run_cli, vasotone_json


def same(a, b):
    """Equal up to the 12 significant digits of the CLI's JSON."""
    return abs(a - b) <= 1e-11 * max(abs(a), abs(b), 1e-300)


cli = vasotone_json("run", "pipelines/scenarios/basal.toml", "--out", "/tmp/vasotone_module_test_basal")
r = vasotone.run("pipelines/scenarios/basal.toml")
check(same(r.tau_b_Pa, cli["tau_b_Pa"]), f"run: tau_b {r.tau_b_Pa} Pa = the CLI's {cli['tau_b_Pa']}")
check(isinstance(r.slow["tawss_Pa"], np.ndarray) and r.slow["tawss_Pa"].shape == (len(cli["steps"]),),
      "run: slow steps as numpy arrays")
check(same(r.slow["tawss_Pa"][0], cli["steps"][0]["tawss_Pa"]), "run: TAWSS of step 0 = the CLI's")
check(same(r.slow["r_mean_mm"][0], cli["steps"][0]["r_mean_mm"]), "run: r_mean of step 0 = the CLI's")
w = r.waveforms[0]
check(isinstance(w["t_s"], np.ndarray) and w["t_s"].size > 10 and w["active"]["p_mmHg"].shape == w["t_s"].shape,
      "run: waveforms of the step (t_s, active p_mmHg) as numpy arrays")
check(abs(np.mean(w["active"]["r_mm"]) - r.slow["r_mean_mm"][0]) < 0.01, "run: the waveform radius averages to r_mean")

s = vasotone.run("pipelines/scenarios/basal.toml", set={"heart.rate_bpm": 72})
cli72 = vasotone_json("run", "pipelines/scenarios/basal.toml", "--set", "heart.rate_bpm=72", "--out",
                      "/tmp/vasotone_module_test_basal72")
check(same(s.tau_b_Pa, cli72["tau_b_Pa"]) and s.tau_b_Pa != r.tau_b_Pa, "run: set={...} acts as --set")

try:
    vasotone.run("pipelines/scenarios/basal.toml", set={"heart.bogus": 1})
    check(False, "run: unknown key raises")
except vasotone.InputError as e:
    _, _, err = run_cli("run", "pipelines/scenarios/basal.toml", "--set", "heart.bogus=1", check=False)
    check(str(e) in err and isinstance(e, ValueError), f"run: InputError (a ValueError) with the CLI's message: {e}")
try:
    vasotone.run("no/such/file.toml")
    check(False, "run: missing file raises")
except vasotone.InputError as e:
    check("no/such/file.toml" in str(e), f"run: missing file: {e}")

g = vasotone.global_solve(set={"heart.rate_bpm": 120})
gc = vasotone_json("global", "--set", "heart.rate_bpm=120")
check(same(g["tawss_Pa"], gc["tawss_Pa"]), f"global_solve: TAWSS {g['tawss_Pa']} = the CLI's {gc['tawss_Pa']}")
check(abs(g["heart_rate_bpm"] - 120) < 1e-9, "global_solve: heart rate")
check(g["waveforms"]["active"]["q_mL_per_s"].shape == g["waveforms"]["t_s"].shape, "global_solve: waveforms")

t = vasotone.Table("tables/default.h5")
q = t.query(1.05, mean_pressure_mmHg=95)
qc = vasotone_json("tables", "query", "tables/default.h5", "--no-ratio", "1.05", "--mean-pressure-mmHg", "95")
check(q["source"] == qc["source"] == "table", "Table.query: answered by the table")
check(same(q["a_cm2"], qc["fit"]["a_cm2"]) and same(q["c_mmHg"], qc["fit"]["c_mmHg"]), "Table.query: Eq. 27 fit = the CLI's")
check(same(q["lambda_a_media_mean"], qc["lambda_a_media_mean"]), "Table.query: lambda_a mean = the CLI's")
check(np.all(np.diff(q["area_cm2"]) > 0), "Table.query: A(p) increasing")
try:
    t.query(-1)
    check(False, "Table.query: N < 0 raises")
except vasotone.InputError as e:
    check("--no-ratio" in str(e), f"Table.query: InputError: {e}")
try:
    vasotone.Table("/no/such/table.h5", fallback="error")
    check(False, "Table: missing file raises")
except vasotone.InputError as e:
    check("/no/such/table.h5" in str(e), f"Table: missing file: {e}")
# Ctrl-C ends a long run after the current slow step and raises KeyboardInterrupt (issue 27 item 6): a child
# Python runs 3000 slow steps (tens of seconds), SIGINT 1 s after it has started them (a SIGINT during the import,
# on a loaded machine, would be Python's own), it must end within 3 s more.
child = subprocess.Popen([sys.executable, "-c", (
    "import vasotone, sys\n"
    "print('started', flush=True)\n"
    "try:\n"
    "    vasotone.run('pipelines/scenarios/heart-rate-severe.toml', set={'scenario.duration_min': 3000}, quiet=True)\n"
    "    print('completed')\n"
    "except KeyboardInterrupt:\n"
    "    print('KeyboardInterrupt')\n")], stdout=subprocess.PIPE, text=True)
check(child.stdout.readline().strip() == "started", "run: the child started")
time.sleep(1)
child.send_signal(signal.SIGINT)
t_signal = time.time()
try:
    out, _ = child.communicate(timeout=30)
except subprocess.TimeoutExpired:
    child.kill()
    out, _ = child.communicate()
waited = time.time() - t_signal
check("KeyboardInterrupt" in out and waited < 3, f"run: Ctrl-C raises KeyboardInterrupt ({out.strip()!r}, {waited:.2f} s)")

# Two threads running at once right after the import (probe 2026-12-25: they deadlocked in the lazy numpy
# initialisation of the first result's arrays): both finish, with equal answers.
child = subprocess.run([sys.executable, "-c", (
    "import threading, vasotone\n"
    "out = {}\n"
    "def work(k): out[k] = vasotone.run('pipelines/scenarios/basal.toml').tau_b_Pa\n"
    "ts = [threading.Thread(target=work, args=(k,)) for k in range(2)]\n"
    "[t.start() for t in ts]\n"
    "[t.join(120) for t in ts]\n"
    "print('done' if len(out) == 2 and out[0] == out[1] else 'hung or differ', out)\n")],
    stdout=subprocess.PIPE, text=True, timeout=300)
check(child.stdout.startswith("done"), f"two threads right after import: both finish ({child.stdout.strip()})")

# Ctrl-C within a slow step (issue 27 item 6): a run of ONE slow step on the full model (the FE basal state and
# step 0: 16 s of CPU at mesh_refinement 2, 2026-12-25), SIGINT once the child has started it. Stopping between slow
# steps would raise KeyboardInterrupt only when the step is done, 15 s later; it must end inside the step, within
# 5 s (one Newton iteration is well under a second even on a loaded machine). Skipped where the module has no FE
# model (the run then raises InputError at once).
child = subprocess.Popen([sys.executable, "-c", (
    "import vasotone, sys\n"
    "print('started', flush=True)\n"
    "try:\n"
    "    vasotone.run('pipelines/scenarios/basal.toml', set={'geometry.mesh_refinement': 2}, full=True)\n"
    "    print('completed')\n"
    "except KeyboardInterrupt as e:\n"
    "    print('KeyboardInterrupt')\n"
    "except vasotone.InputError as e:\n"
    "    print('no FE: ' + str(e))\n")], stdout=subprocess.PIPE, text=True)
check(child.stdout.readline().strip() == "started", "run --full: the child started")
time.sleep(0.5)
child.send_signal(signal.SIGINT)
t_signal = time.time()
try:
    out, _ = child.communicate(timeout=120)
except subprocess.TimeoutExpired:
    child.kill()
    out, _ = child.communicate()
waited = time.time() - t_signal
if "no FE" not in out:
    check("KeyboardInterrupt" in out and waited < 5,
          f"run --full: Ctrl-C within the one slow step raises KeyboardInterrupt ({out.strip()!r}, {waited:.2f} s)")

# vasotone.network: the `vasotone network --json` table as numpy arrays, from a path or from the JSON as a dict.
import json  # noqa: E402
import os  # noqa: E402
peer = os.environ.get("VASOTONE_PEER_DIR", os.path.join("..", "shared", "peers", "svzerodsolver"))
case = os.path.join(peer, "cases", "pulsatileFlow_R_RCR.json")
net_cli = vasotone_json("network", case)
net = vasotone.network(case)
rows = [i for i, n in enumerate(net_cli["results"]["name"]) if n == "branch0_seg0"]
check(net.layout == "vessel" and list(net.results) == ["branch0_seg0"], "network: one vessel-based row name")
col = net.results["branch0_seg0"]
check(isinstance(col["pressure_in"], np.ndarray) and col["pressure_in"].shape == (len(rows),),
      f"network: pressure_in as a numpy array of the {len(rows)} rows")
check(all(same(col[k][j], net_cli["results"][k][i]) for k in ("flow_in", "pressure_in", "pressure_out")
          for j, i in enumerate(rows)), "network: every value equals the CLI's")
with open(case) as f:
    as_dict = vasotone.network(json.load(f), periodic=True)
check(as_dict.summary["periodic"] and as_dict.summary["cycles"] >= 2, f"network: a dict, periodic ({as_dict.summary['cycles']} beats)")
check(as_dict.summary["method"] == "radau-iia", "network: the default integrator is radau-iia")
check(vasotone.network(case, method="generalized-alpha").summary["method"] == "generalized-alpha",
      "network: method='generalized-alpha' is passed through")
try:
    vasotone.network({"vessels": []})
    check(False, "network: a dict without simulation_parameters raises")
except vasotone.InputError as e:
    check("simulation_parameters" in str(e), f"network: InputError naming the key ({e})")
done()
