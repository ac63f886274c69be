#!/usr/bin/python3
"""Study-level gap analysis of docs/results.md section 0.2 (issue 15, item 4).

Re-runs every candidate reading/setting on the paper's studies and prints one table row per candidate:
tau_b | heart-rate TAWSS rise healthy / severe | calcification pulse pressure / WSS with / without regulation.

Usage:
  /usr/bin/python3 pipelines/gap_analysis.py [--full] [--only NAME,...] [--out DIR] [--jobs N] [--json]

  (default)  the table-path candidates (shipped tables/default.h5, ~0.5 s per heart-rate run): the ways of
             measuring the rise (post-processing of one set of runs), the heart-rate schedules, constant cardiac
             output, the alpha_dys readings.
  --full     also the candidates whose keys are in the table's parameter hash (tone map, calcified region): they
             run with `vasotone run --full` (FE model at every evaluation). The heart-rate rise is then the
             180-bpm equilibrium of a two-step schedule (60 bpm, then 180 bpm from 0.5 min, held to 30 min in
             three 10-min slow steps),
             which agrees with the 60-min value of the shipped schedule to 0.05 point on the default (see the
             'check: two-step' rows). Measured 2026-12-19 on the shared 2-core machine: 15-160 s per --full run,
             ~30 min for all --full rows.
  --only     run only the candidates whose names are listed (comma separated).
Environment: VASOTONE (default build/vasotone).

Every number is the first active segment's value from `vasotone run SCEN --json`; the exact command of each run
is printed with --verbose and written to OUT/commands.txt.
"""
import argparse
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCEN = os.path.join(HERE, "pipelines", "scenarios")

PAPER = {"tau_b": 1.74, "hr_healthy": 25.0, "hr_severe": 50.0, "pp": 17.0, "wss_reg": 28.0, "wss_noreg": 55.0}

# The shipped heart-rate schedule (../shared/MODEL.md section 2) and the two-step equilibrium used on --full.
SHIPPED_T, SHIPPED_B = [0, 5, 10, 17, 22, 60], [60, 60, 120, 120, 180, 180]
TWO_STEP = ["scenario.heart_rate_times_min=[0,0.5]", "scenario.heart_rate_bpm=[60,180]",
            "scenario.duration_min=30", "coupling.slow_time_step_min=10"]


def schedule(times, bpm):
    return ["scenario.heart_rate_times_min=[%s]" % ",".join(str(t) for t in times),
            "scenario.heart_rate_bpm=[%s]" % ",".join(str(b) for b in bpm)]


class Runner:
    def __init__(self, binary, out, verbose):
        self.binary, self.out, self.verbose = binary, out, verbose
        self.cache = {}
        self.commands = []
        os.makedirs(out, exist_ok=True)

    def run(self, scen, sets, full=False):
        key = (scen, tuple(sets), full)
        if key in self.cache:
            return self.cache[key]
        tag = "%03d-%s" % (len(self.cache), scen)
        odir = os.path.join(self.out, tag)
        cmd = [self.binary, "run", os.path.join(SCEN, scen + ".toml"), "--json", "--out", odir]
        if full:
            cmd.append("--full")
        for s in sets:
            cmd += ["--set", s]
        shown = " ".join(("'%s'" % c if "[" in c else c) for c in cmd).replace(HERE + "/", "")
        t0 = time.time()
        res = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        dt = time.time() - t0
        self.commands.append("%s   # %.1f s, rc %d" % (shown, dt, res.returncode))
        with open(os.path.join(self.out, "commands.txt"), "a") as f:
            f.write(self.commands[-1] + "\n")
        if self.verbose:
            print("  %s  (%.1f s)" % (shown, dt), file=sys.stderr)
        if res.returncode != 0:
            msg = (res.stderr.strip().splitlines() or ["?"])[-1]
            print("gap_analysis: run failed (rc %d): %s\n  %s" % (res.returncode, shown, msg), file=sys.stderr)
            self.cache[key] = None
            return None
        j = json.loads(res.stdout)
        j["_dir"] = odir
        j["_seconds"] = dt
        self.cache[key] = j
        return j


def pct(x):
    return None if x is None else 100.0 * (x - 1.0)


def hr_metrics(run, passive=None):
    """TAWSS rise of a heart-rate run, measured the ways the paper could have measured it."""
    if run is None:
        return {}
    tb = run["tau_b_Pa"]
    st = run["steps"]
    tau = [s["tawss_Pa"] for s in st]
    t = [s["t_min"] for s in st]

    def at(tm):
        return min(zip(t, tau), key=lambda z: abs(z[0] - tm))[1]

    m = {"tau_b": tb, "end": pct(tau[-1] / tb), "peak": pct(max(tau) / tb), "t_peak": t[tau.index(max(tau))],
         "at26": pct(at(26) / tb), "from120": pct(tau[-1] / at(12)), "at12": pct(at(12) / tb)}
    if passive is not None:
        pt = passive["steps"][-1]["tawss_Pa"]
        m["share_of_passive"] = 100.0 * (tau[-1] - tb) / (pt - tb)
        m["vs_passive"] = pct(tau[-1] / pt)
    return m


def calc_metrics(basal, calc, noreg):
    if basal is None or calc is None or noreg is None:
        return {}
    b = basal["steps"][0]
    c = calc["steps"][0]
    n = noreg["steps"][0]
    tb = basal["tau_b_Pa"]
    return {"tau_b": tb, "pp": pct(c["pulse_pressure_mmHg"] / b["pulse_pressure_mmHg"]),
            "pp_noreg": pct(n["pulse_pressure_mmHg"] / b["pulse_pressure_mmHg"]),
            "wss_reg": pct(c["tawss_Pa"] / tb), "wss_noreg": pct(n["tawss_Pa"] / tb),
            "r_reg": pct(c["r_mean_mm"] / b["r_mean_mm"]), "r_noreg": pct(n["r_mean_mm"] / b["r_mean_mm"])}


def fast_peak_metrics(basal, calc, noreg):
    """Beat-resolved readings of the calcification study (results.h5 /fast): systolic pressure, peak WSS."""
    try:
        import h5py
    except ImportError:
        return {}

    def peaks(run):
        with h5py.File(os.path.join(run["_dir"], "results.h5"), "r") as f:
            seg = run["active_segments"][0]
            g = f["fast/step_0000/" + seg]
            return max(g["p_mmHg"][()]), max(g["tau_Pa"][()])

    if basal is None or calc is None or noreg is None:
        return {}
    pb, tb = peaks(basal)
    pc, tc = peaks(calc)
    pn, tn = peaks(noreg)
    return {"sys": pct(pc / pb), "sys_noreg": pct(pn / pb), "wss_reg": pct(tc / tb), "wss_noreg": pct(tn / tb)}


def fmt(x, d=1):
    return "—" if x is None else ("%+.*f %%" % (d, x))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--full", action="store_true", help="also the --full candidates (minutes each)")
    ap.add_argument("--only", default="", help="comma-separated candidate names")
    ap.add_argument("--out", default=os.path.join(HERE, "out", "gap"))
    ap.add_argument("--json", action="store_true", help="print the rows as JSON instead of the table")
    ap.add_argument("--verbose", action="store_true", help="print each command as it runs")
    a = ap.parse_args()
    binary = os.environ.get("VASOTONE", os.path.join(HERE, "build", "vasotone"))
    if not os.access(binary, os.X_OK):
        print("gap_analysis: no vasotone at '%s' (build it, or set VASOTONE)" % binary, file=sys.stderr)
        return 2
    R = Runner(binary, a.out, a.verbose)
    only = set(x for x in a.only.split(",") if x)
    rows = []

    def want(name, full=False):
        return (not only or name in only) and (a.full or not full)

    def hr_pair(sets, full=False, hr_sets=None):
        hs = hr_sets if hr_sets is not None else ([] if not full else TWO_STEP)
        h = R.run("heart-rate-healthy", sets + hs, full)
        s = R.run("heart-rate-severe", sets + hs, full)
        return h, s

    def calc_triple(sets, full=False):
        return (R.run("basal", sets, full), R.run("calcification", sets, full),
                R.run("calcification-no-regulation", sets, full))

    def row(name, setting, source, h=None, s=None, calc=None, hkey="end", path="table", note=""):
        hm, sm = hr_metrics(h), hr_metrics(s)
        cm = calc_metrics(*calc) if calc else {}
        tb = hm.get("tau_b") or cm.get("tau_b")
        r = {"candidate": name, "setting": setting, "path": path, "tau_b_Pa": tb,
             "hr_healthy": hm.get(hkey), "hr_severe": sm.get(hkey), "pp": cm.get("pp"),
             "wss_reg": cm.get("wss_reg"), "wss_noreg": cm.get("wss_noreg"), "source": source, "note": note}
        rows.append(r)
        return r

    # ---- 0. the paper and today's default ----------------------------------------------------------
    base_h, base_s = hr_pair([])
    base_calc = calc_triple([])
    passive = R.run("heart-rate-healthy", ["tone.regulation=false"])
    if want("default"):
        row("default", "shipped scenarios, rise at 60 min / τ̄_b", "docs/model.md 4, results.md 0", base_h, base_s,
            base_calc)

    # ---- 1. how the rise is measured (post-processing of the default runs) ------------------------
    if want("measure"):
        hm, sm = hr_metrics(base_h, passive), hr_metrics(base_s, passive)
        for key, label in [("peak", "peak of TAWSS(t) / τ̄_b over 0-60 min"), ("at26", "TAWSS(26 min) / τ̄_b (Fig. 10, 13 sample)"),
                           ("from120", "TAWSS(60) / TAWSS(12 min, 120 bpm)"),
                           ("share_of_passive", "(TAWSS(60) − τ̄_b) / (passive TAWSS(60) − τ̄_b)"),
                           ("vs_passive", "TAWSS(60) / passive TAWSS(60)")]:
            rows.append({"candidate": "measure: " + key, "setting": label, "path": "table", "tau_b_Pa": hm.get("tau_b"),
                         "hr_healthy": hm.get(key), "hr_severe": sm.get(key), "pp": None, "wss_reg": None,
                         "wss_noreg": None, "source": "Sect. 3.3.1, Fig. 14d", "note": ""})
        fp = fast_peak_metrics(*base_calc)
        if fp:
            rows.append({"candidate": "measure: beat peaks", "setting": "systolic pressure, peak WSS over the beat",
                         "path": "table", "tau_b_Pa": base_calc[0]["tau_b_Pa"], "hr_healthy": None,
                         "hr_severe": None, "pp": fp["sys"], "wss_reg": fp["wss_reg"], "wss_noreg": fp["wss_noreg"],
                         "source": "Sect. 3.2.1-3.2.2, Fig. 9", "note": ""})
        if passive:
            rows.append({"candidate": "measure: passive", "setting": "tone.regulation=false (no tone at all)",
                         "path": "table", "tau_b_Pa": passive["tau_b_Pa"], "hr_healthy": hr_metrics(passive)["end"],
                         "hr_severe": None, "pp": None, "wss_reg": None, "wss_noreg": None,
                         "source": "scale of the passive rise", "note": ""})

    # ---- 2. heart-rate schedule and what is held -----------------------------------------------------
    schedules = [("schedule: ramps end at 12/26", [0, 10, 12, 24, 26, 60], [60, 60, 120, 120, 180, 180]),
                 ("schedule: steps at 5/17", [0, 5, 5.01, 17, 17.01, 60], [60, 60, 120, 120, 180, 180]),
                 ("schedule: continuous ramp", [0, 12, 26, 60], [60, 120, 180, 180]),
                 ("schedule: steps at 10 and 24", [0, 10, 10.01, 24, 24.01, 60], [60, 60, 120, 120, 180, 180])]
    for name, tt, bb in schedules:
        if want(name):
            h, s = hr_pair([], hr_sets=schedule(tt, bb))
            for key in ("end", "peak"):
                row(name + (" (peak)" if key == "peak" else ""), "times %s bpm %s" % (tt, bb), "Fig. 10 (not readable)",
                    h, s, hkey=key)
    if want("cardiac output held"):
        h, s = hr_pair(["heart.held_constant=cardiac_output"])
        row("cardiac output held", "heart.held_constant=cardiac_output", "Eq. 31b, Table 3 'cardiac output'", h, s)

    # ---- 3. alpha_dys ----------------------------------------------------------------------------------
    if want("alpha_dys total production"):
        h, s = hr_pair(["endothelium.dysfunction=total_production"])
        row("alpha_dys total production", "endothelium.dysfunction=total_production: P = (1−α) P_24b",
            "Eq. 29 alternative (reduced bioavailability)", h, s)
    for alpha in (0.95, 0.97, 1.0):
        name = "alpha_dys %.2f" % alpha
        if want(name):
            s = R.run("heart-rate-severe", ["endothelium.alpha_dys=%g" % alpha])
            row(name, "endothelium.alpha_dys=%g (severe case only)" % alpha, "Eq. 29 (which α gives +50 %)", None, s)

    # ---- 4-5. --full candidates -----------------------------------------------------------------------
    if a.full:
        if want("check: two-step", True):
            h, s = hr_pair([], full=False, hr_sets=TWO_STEP)
            row("check: two-step (table)", "two-step 180-bpm equilibrium, table path", "shortcut check", h, s)
            h, s = hr_pair([], full=True)
            row("check: two-step (full)", "two-step 180-bpm equilibrium, --full", "shortcut check", h, s, path="full")
        # (name, --set keys, source, runs): "tone" candidates change only the regulated wall, so the heart-rate
        # pair and the regulated calcification run on --full while tau_b, the basal pulse pressure and the
        # calcification without regulation (lambda_a held at lambda_b: the tone map and the chemistry do not
        # enter the mechanics) are the default's by construction; "calcified" candidates change only the
        # calcified section, so both calcification runs are on --full and the heart-rate studies are the default's.
        full_cands = [
            ("k_lambda 10", ["tone.k_lambda=10"], "Eq. 25a slope at basal (Table 2: 100, 'imposed')", "tone"),
            ("k_lambda 30", ["tone.k_lambda=30"], "Eq. 25a slope at basal", "tone"),
            ("k_lambda 5", ["tone.k_lambda=5"], "Eq. 25a slope at basal", "tone"),
            ("k_lambda 8", ["tone.k_lambda=8"], "Eq. 25a slope at basal", "tone"),
            ("lambda_max 1.1", ["tone.lambda_max=1.1"], "Eq. 25a upper plateau (Table 2: 1.3, 'imposed')", "tone"),
            ("printed ROS pair", ["chemistry.ros_basal=printed"], "Table 2 C_ROS^b, P_ROS^b as printed (MODEL.md 1)",
             "tone"),
            ("calcified span 180", ["calcification.span_deg=180"], "Sect. 2.4.1 'one third', Fig. 2f", "calcified"),
            ("calcified inner third 360", ["calcification.span_deg=360", "calcification.radial_end_fraction=0.3333"],
             "'one third of its extension' as a ring", "calcified"),
            ("calcified Yeoh x3", ["calcification.yeoh_c1_kPa=906", "calcification.yeoh_c2_kPa=-684",
                                   "calcification.yeoh_c3_kPa=783"], "stiffer calcification", "calcified"),
            # one consistent setting: the tone gain that reproduces both heart-rate rises, with calcified readings
            ("k_lambda 8 + span 180", ["tone.k_lambda=8", "calcification.span_deg=180"], "combination", "combo"),
            ("k_lambda 8 + span 180 + Yeoh x3", ["tone.k_lambda=8", "calcification.span_deg=180",
                                                "calcification.yeoh_c1_kPa=906", "calcification.yeoh_c2_kPa=-684",
                                                "calcification.yeoh_c3_kPa=783"], "combination", "combo"),
        ]
        for name, sets, source, kind in full_cands:
            if not want(name, True):
                continue
            if kind == "tone":
                h, s = hr_pair(sets, full=True)
                calc = (base_calc[0], R.run("calcification", sets, True), base_calc[2])
                note = "τ̄_b, basal PP and WSS without regulation are the default's (independent of these keys)"
            elif kind == "combo":  # heart-rate rises: the row of its tone keys alone
                h, s = None, None
                calc = (base_calc[0], R.run("calcification", sets, True),
                        R.run("calcification-no-regulation", sets, True))
                note = "heart-rate rises: the row of its tone.k_lambda alone (calcification keys do not enter them)"
            else:
                h, s = base_h, base_s
                calc = (base_calc[0], R.run("calcification", sets, True),
                        R.run("calcification-no-regulation", sets, True))
                note = "heart-rate rises are the default's (healthy section)"
            row(name, " ".join(sets), source, h, s, calc, path="full", note=note)

    if a.json:
        json.dump(rows, sys.stdout, indent=1)
        print()
        return 0
    print("| candidate | setting | path | τ̄_b [Pa] | HR rise healthy / severe | calc. PP | calc. WSS with / without regulation | source |")
    print("|---|---|---|---|---|---|---|---|")
    print("| **paper** | | | 1.74 | ≈ +25 / ≈ +50 % | +17 % | +28 / +55 % | Sect. 2.4.2, 3.2, 3.3.1 |")
    for r in rows:
        tb = "—" if r["tau_b_Pa"] is None else "%.4f" % r["tau_b_Pa"]
        print("| %s | %s | %s | %s | %s / %s | %s | %s / %s | %s |" % (
            r["candidate"], r["setting"], r["path"], tb, fmt(r["hr_healthy"]), fmt(r["hr_severe"]), fmt(r["pp"]),
            fmt(r["wss_reg"]), fmt(r["wss_noreg"]), r["source"]))
        if r.get("note"):
            print("|  | ↳ %s | | | | | | |" % r["note"])
    print("\ncommands: %s" % os.path.join(a.out, "commands.txt"), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
