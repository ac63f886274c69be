#!/usr/bin/env python3
"""The table path's cost per slow step, its ratio to --full, and its cost against the number of active segments
(issue 26 item 6, docs/benchmarks.md "The table path near its floor"). Prints markdown tables headed by the
machine, the date, the commit and the load average.

  /usr/bin/python3 bench/table_path_bench.py [--exe build/vasotone] [--repeats 3] [--scenarios a,b,...]
                                             [--full] [--scaling 1,2,4,8,16,32] [--skip-steps]

Per slow step: CPU time (user + sys from wait4, best of --repeats) of `vasotone run SCENARIO` minus that of
the same run with `--set scenario.duration_min=0` (start-up, table read, basal step and output of one step),
divided by the transient slow steps. CPU, not wall: on a shared machine the wall time is several times the CPU
time, the CPU time only drifts (docs/benchmarks.md "Tables"). --full: each scenario once more with `--full`
right after its table runs (minutes per scenario; the ratio full / table of whole runs, CPU and wall).
--scaling: pipelines/systemic_scaling.py's study (systemic-77, N vessels on the abdominal-aorta preset, all
answered by tables/default.h5) on a 3-min schedule (3 transient slow steps, 60 -> 120 bpm) and at duration 0;
per slow step = the difference / 3, peak RSS of the 3-min run.
"""
import argparse
import csv
import datetime
import os
import platform
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "pipelines"))
SCENARIOS = ["basal", "calcification", "calcification-no-regulation", "heart-rate-healthy", "heart-rate-mild",
             "heart-rate-severe", "tawss-ramp-up", "tawss-ramp-down", "beyond/heart-rate-calcified",
             "beyond/heart-rate-fast", "beyond/tawss-fast-reversal", "beyond/tawss-up-down",
             "beyond/two-active-segments"]
SCALING_SCHEDULE = ["scenario.duration_min=3", "scenario.heart_rate_times_min=[0,1,2,3]",
                    "scenario.heart_rate_bpm=[60,60,120,120]"]


def machine():
    model = "?"
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    with open("/proc/meminfo") as f:
        mem = int(f.readline().split()[1]) / 2**20
    commit = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"], capture_output=True,
                            text=True).stdout.strip()
    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    return f"{model}, {os.cpu_count()} cores, {mem:.0f} GiB, {platform.system()}; {now}; commit {commit}"


def load():
    return os.getloadavg()[0]


def run(exe, target, args, out):
    """(wall s, cpu s, max RSS MiB) of one `vasotone run` (os.wait4: CPU to the microsecond); exits on failure."""
    cmd = [exe, "run", target, "--out", out] + args
    t0 = time.monotonic()
    with open(out + ".err", "w") as err:
        p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=err)
        _, status, ru = os.wait4(p.pid, 0)
    wall = time.monotonic() - t0
    if os.waitstatus_to_exitcode(status) != 0:
        with open(out + ".err") as f:
            sys.exit(f"{' '.join(cmd)}: exit {os.waitstatus_to_exitcode(status)}: {f.read()[-1500:]}")
    return wall, ru.ru_utime + ru.ru_stime, ru.ru_maxrss / 1024


def best(exe, target, args, out, repeats):
    runs = [run(exe, target, args, out) for _ in range(repeats)]
    return min(runs, key=lambda r: r[1])


def slow_steps(out):
    with open(os.path.join(out, "slow.csv")) as f:
        return len({row["t_min"] for row in csv.DictReader(f)})


def sets(items):
    return [x for s in items for x in ("--set", s)]


def scenario_table(a, work):
    print("\n| scenario | slow steps | table: CPU of the run [s] | at duration 0 [s] | per slow step [ms] |"
          + (" full: wall / CPU [s] | full / table (CPU) | full / table (wall) |" if a.full else "") + " load |")
    print("|---|---|---|---|---|" + ("---|---|---|" if a.full else "") + "---|")
    for s in a.scenarios:
        toml = os.path.join(ROOT, "pipelines", "scenarios", s + ".toml")
        out = os.path.join(work, s.replace("/", "_"))
        l0 = load()
        w, c, _ = best(a.exe, toml, [], out, a.repeats)
        n = slow_steps(out)
        _, c0, _ = best(a.exe, toml, sets(["scenario.duration_min=0"]), out + "-0", a.repeats)
        per = 1e3 * (c - c0) / (n - 1) if n > 1 else float("nan")
        row = f"| {s} | {n} | {c:.2f} | {c0:.2f} | {per:.2f} |"
        if a.full:
            fw, fc, _ = run(a.exe, toml, ["--full"], out + "-full")
            row += f" {fw:.1f} / {fc:.1f} | {fc / c:.0f} | {fw / w:.0f} |"
        print(row + f" {l0:.1f}–{load():.1f} |", flush=True)


def scaling_table(a, work):
    import systemic_scaling as sc  # pipelines/systemic_scaling.py
    import json
    with open(sc.NETWORK) as f:
        lengths = {v["vessel_name"]: v["vessel_length"] for v in json.load(f)["vessels"]}
    print("\n| active segments | CPU, 3-min run [s] | at duration 0 [s] | per slow step [ms] | per segment and "
          "slow step [ms] | peak RSS [MiB] | load |")
    print("|---|---|---|---|---|---|---|")
    for n in [int(x) for x in a.scaling.split(",")]:
        path = os.path.join(work, f"systemic-{n}.toml")
        with open(path, "w") as f:
            f.write(sc.study_text(n, lengths))
        l0 = load()
        _, c, rss = best(a.exe, path, ["--fallback", "error"] + sets(SCALING_SCHEDULE), path + ".out", a.repeats)
        _, c0, _ = best(a.exe, path, ["--fallback", "error"] + sets(["scenario.duration_min=0"]), path + ".out0",
                        a.repeats)
        per = 1e3 * (c - c0) / 3
        print(f"| {n} | {c:.2f} | {c0:.2f} | {per:.0f} | {per / n:.1f} | {rss:.0f} | {l0:.1f}–{load():.1f} |",
              flush=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "vasotone"))
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--scenarios", default=",".join(SCENARIOS))
    ap.add_argument("--full", action="store_true", help="also run each scenario with --full (minutes each)")
    ap.add_argument("--scaling", default="", help="active-segment counts, e.g. 1,2,4,8,16,32")
    ap.add_argument("--skip-steps", action="store_true", help="only the scaling table")
    a = ap.parse_args()
    a.scenarios = [s for s in a.scenarios.split(",") if s]
    print(f"Machine: {machine()}; load average at the start {load():.1f}")
    with tempfile.TemporaryDirectory() as work:
        os.chdir(ROOT)  # the scenarios name tables/default.h5 relative to the repository
        if not a.skip_steps:
            scenario_table(a, work)
        if a.scaling:
            scaling_table(a, work)


if __name__ == "__main__":
    main()
