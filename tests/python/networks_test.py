"""The network files of pipelines/networks/ and their reference solver (docs/networks.md).

- every committed *.json is what its generator writes today (no hand edits);
- each file is consistent: names unique, every vessel end connected exactly once, every boundary condition and
  junction end used by exactly one vessel end, values finite and positive where the element needs it, time series
  of one span;
- the steady reference of each file runs, conserves mass and, for the paper's chain, gives the series-resistance
  pressures;
- reference_solve.py reproduces the 13 steady peer cases within the peer's 1e-7 (1 + |y_ref|), its
  generalized-alpha replica the stored pulsatileFlow_R_RCR within 1e-9 (1 + |y_ref|), and its exact periodic
  solution lies within the README's measured gap (1.7e-5 of the peak pressure) of the stored values;
- `vasotone network systemic-77.json --periodic` with the default integrator (Radau IIA) lies within 1e-5 of the
  exact periodic state's peak pressures and 1e-4 of its peak flows (worst vessel; docs/networks.md section 6
  measures 2.9e-7 and 1.5e-5), where generalized-alpha at the same step is off by more than 1e-3 / 1e-2.
Runs as a script (ctest, /usr/bin/python3 from the source root) or under pytest (test_* functions)."""
import glob
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
NET_DIR = os.path.join(ROOT, "pipelines", "networks")
sys.path.insert(0, NET_DIR)
import reference_solve as rs  # noqa: E402

GENERATORS = {"paper.json": ["make_paper.py"], "systemic-77.json": ["make_systemic.py"],
              "tree-255.json": ["make_tree.py"]}


def network_files():
    return sorted(glob.glob(os.path.join(NET_DIR, "*.json")))


def finite(x):
    return isinstance(x, (int, float)) and math.isfinite(x)


def consistency_problems(cfg):
    """Every problem found in one network file (empty list: consistent)."""
    bad = []
    vessels = cfg.get("vessels", [])
    bcs = {b["bc_name"]: b for b in cfg.get("boundary_conditions", [])}
    js = cfg.get("junctions", [])
    names = [v["vessel_name"] for v in vessels] + list(bcs) + [j["junction_name"] for j in js]
    if len(names) != len(set(names)) or len(bcs) != len(cfg.get("boundary_conditions", [])):
        bad.append("names not unique")
    ids = [v["vessel_id"] for v in vessels]
    if len(ids) != len(set(ids)):
        bad.append("vessel ids not unique")
    by_id = {v["vessel_id"]: v["vessel_name"] for v in vessels}
    ends = {(v["vessel_name"], e): 0 for v in vessels for e in ("inlet", "outlet")}
    bc_uses = {b: 0 for b in bcs}
    for v in vessels:
        for e, bc in v.get("boundary_conditions", {}).items():
            if bc not in bcs:
                bad.append(f"vessel {v['vessel_name']}: {e} names unknown boundary condition {bc}")
                continue
            ends[(v["vessel_name"], e)] += 1
            bc_uses[bc] += 1
    for j in js:
        ins = j.get("inlet_blocks") or [by_id.get(i) for i in j.get("inlet_vessels", [])]
        outs = j.get("outlet_blocks") or [by_id.get(i) for i in j.get("outlet_vessels", [])]
        if not ins or not outs:
            bad.append(f"junction {j['junction_name']}: needs an inlet and an outlet")
        for nm, e in [(x, "outlet") for x in ins] + [(x, "inlet") for x in outs]:
            if (nm, e) not in ends:
                bad.append(f"junction {j['junction_name']}: unknown vessel {nm}")
            else:
                ends[(nm, e)] += 1
    bad += [f"vessel {n}: {e} connected {k} times" for (n, e), k in ends.items() if k != 1]
    bad += [f"boundary condition {b} used {k} times" for b, k in bc_uses.items() if k != 1]
    for v in vessels:
        vals = v["zero_d_element_values"]
        for k in ("R_poiseuille", "C"):
            if not (finite(vals.get(k)) and vals[k] > 0):
                bad.append(f"vessel {v['vessel_name']}: {k} = {vals.get(k)} not finite and > 0")
        for k in ("L", "stenosis_coefficient"):  # zero where the network has none (paper.json)
            if not (finite(vals.get(k, 0.0)) and vals.get(k, 0.0) >= 0):
                bad.append(f"vessel {v['vessel_name']}: {k} = {vals.get(k)} not finite and >= 0")
    spans = []
    for name, b in bcs.items():
        vals = b["bc_values"]
        if b["bc_type"] == "RCR":
            for k in ("Rp", "C", "Rd"):
                if not (finite(vals.get(k)) and vals[k] > 0):
                    bad.append(f"{name}: {k} = {vals.get(k)} not finite and > 0")
            if not (finite(vals.get("Pd")) and vals["Pd"] >= 0):
                bad.append(f"{name}: Pd not finite and >= 0")
        for k in ("Q", "P"):
            if k in vals:
                series = vals[k] if isinstance(vals[k], list) else [vals[k]]
                if not all(finite(x) for x in series):
                    bad.append(f"{name}: {k} has a non-finite value")
                if len(series) > 1:
                    t = vals.get("t", [])
                    if len(t) != len(series) or any(b <= a for a, b in zip(t, t[1:])):
                        bad.append(f"{name}: t not increasing or not as long as {k}")
                    else:
                        spans.append(t[-1] - t[0])
    if spans and max(spans) - min(spans) > 1e-12:
        bad.append(f"time series of different spans {sorted(set(spans))}")
    return bad


def test_generated_files_are_current():
    out = tempfile.mkdtemp(prefix="vasotone_networks_")
    for name, cmd in GENERATORS.items():
        dst = os.path.join(out, name)
        subprocess.run(["/usr/bin/python3", os.path.join(NET_DIR, cmd[0]), "--out", dst] + cmd[1:], check=True,
                       capture_output=True)
        with open(dst) as a, open(os.path.join(NET_DIR, name)) as b:
            assert json.load(a) == json.load(b), f"{name} differs from what {cmd[0]} writes"
    assert sorted(os.path.basename(f) for f in network_files()) == sorted(GENERATORS), \
        "a network file without a generator in this test"


def test_files_consistent():
    for f in network_files():
        with open(f) as fh:
            cfg = json.load(fh)
        bad = consistency_problems(cfg)
        assert not bad, f"{os.path.basename(f)}: " + "; ".join(bad[:5])
        assert "_units" in cfg, f"{os.path.basename(f)}: no _units comment"


def test_systemic_names_for_the_studies():
    with open(os.path.join(NET_DIR, "systemic-77.json")) as fh:
        names = {v["vessel_name"] for v in json.load(fh)["vessels"]}
    for n in ("aorta_ascending", "carotid_common_left", "carotid_common_right", "iliac_external_left",
              "iliac_external_right", "femoral_left_1", "femoral_right_1"):
        assert n in names, f"systemic-77.json: no vessel {n}"


def test_consistency_check_catches_breakage():
    with open(os.path.join(NET_DIR, "paper.json")) as fh:
        cfg = json.load(fh)
    assert not consistency_problems(cfg)
    broken = json.loads(json.dumps(cfg))
    broken["vessels"][1]["zero_d_element_values"]["C"] = -1.0
    assert consistency_problems(broken), "negative C not caught"
    broken = json.loads(json.dumps(cfg))
    broken["junctions"][0]["outlet_vessels"] = []
    assert consistency_problems(broken), "one-sided junction not caught"
    broken = json.loads(json.dumps(cfg))
    broken["vessels"][2]["vessel_name"] = broken["vessels"][0]["vessel_name"]
    assert consistency_problems(broken), "duplicate name not caught"


def test_steady_reference_runs():
    for f in network_files():
        net = rs.load(f)
        y = rs.steady(net)
        assert np.all(np.isfinite(y)), f
        qin = sum(y[b.node[0]] for b in net.blocks if isinstance(b, rs.FlowBC))
        qout = sum(y[b.node[0]] for b in net.blocks if isinstance(b, (rs.RCR, rs.PressureBC, rs.ResistanceBC)))
        assert abs(qin - qout) <= 1e-10 * abs(qin), f"{os.path.basename(f)}: mass {qin} in, {qout} out"
        mean_q = [np.mean(b.Q.v) for b in net.blocks if isinstance(b, rs.FlowBC)][0]
        assert abs(qin - mean_q) <= 1e-12 * abs(mean_q)
        if os.path.basename(f) == "paper.json":
            r_total = sum(v.R for v in net.vessels)
            p_out = [b.P(0.0) for b in net.blocks if isinstance(b, rs.PressureBC)][0]
            p_in = y[net.vessels[0].nin[1]]
            assert abs(p_in - (p_out + r_total * mean_q)) <= 1e-10 * p_in, "paper.json: series pressure"


def test_peer_steady_cases():
    assert os.path.isdir(rs.PEER_DIR), f"peer cases not found at {rs.PEER_DIR} (set VASOTONE_PEER_DIR)"
    results = rs.verify_steady(rs.PEER_DIR)
    assert len(results) == 13
    for case, e in results:
        assert e <= 1e-7, f"{case}: {e:.3e} > 1e-7 (1 + |y_ref|)"


def test_peer_pulsatile_R_RCR():
    case = "pulsatileFlow_R_RCR"
    assert rs.replica_vs_stored(case, rs.PEER_DIR) <= 1e-9
    net = rs.load(os.path.join(rs.PEER_DIR, "cases", case + ".json"))
    times = rs.output_times(net)
    Y = rs.ExactLinear(net).solve(times)
    e = rs.peak_errors(net, rs.stored_last_cycle(net, case, rs.PEER_DIR, len(times)), Y)
    # README section 6: the stored pressures carry the peer's step error, 1.7e-5 of the peak; flows are prescribed
    assert 1.0e-5 < e["pressure"][0] < 2.0e-5 and e["flow"][0] < 1e-9, e


def read_vessel_csv(path, net, pts):
    """The last pts rows of every vessel of a vessel-based CSV as a (pts x n) array of the vessel columns."""
    import csv
    rows = {}
    with open(path) as fh:
        for r in csv.DictReader(fh):
            rows.setdefault(r["name"], []).append(r)
    Y = np.zeros((pts, net.n))
    for v in net.vessels:
        for k, r in enumerate(rows[v.name][-pts:]):
            Y[k, v.nin[0]], Y[k, v.nout[0]] = float(r["flow_in"]), float(r["flow_out"])
            Y[k, v.nin[1]], Y[k, v.nout[1]] = float(r["pressure_in"]), float(r["pressure_out"])
    return Y


def test_default_integrator_vs_exact_periodic_state():
    binary = os.environ.get("VASOTONE_BINARY", os.path.join(ROOT, "build", "vasotone"))
    path = os.path.join(NET_DIR, "systemic-77.json")
    net = rs.load(path)
    times = rs.output_times(net)
    exact = rs.ExactLinear(net).solve(times)
    out = tempfile.mkdtemp(prefix="vasotone_networks_")
    errors = {}
    for method in ("radau-iia", "generalized-alpha"):
        csv_path = os.path.join(out, method + ".csv")
        subprocess.run([binary, "network", path, "--periodic", "--method", method, "--csv", csv_path], check=True,
                       capture_output=True)
        errors[method] = rs.peak_errors(net, read_vessel_csv(csv_path, net, len(times)), exact)
    e = errors["radau-iia"]
    assert e["pressure"][0] <= 1e-5 and e["flow"][0] <= 1e-4, e
    g = errors["generalized-alpha"]
    assert g["pressure"][0] > 1e-3 and g["flow"][0] > 1e-2, g  # the comparison can tell the integrators apart


if __name__ == "__main__":
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from common import check, done  # noqa: E402
    for name, fn in sorted(globals().items()):
        if name.startswith("test_") and callable(fn):
            try:
                fn()
                check(True, name)
            except AssertionError as e:
                check(False, f"{name}: {e}")
    done()
