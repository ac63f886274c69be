#!/usr/bin/python3
"""Cost of `vasotone network` (docs/benchmarks.md, "Networks"): per time step against the number of vessels, the
paper network's periodic solve, and the files of pipelines/networks/ side by side with svZeroDSolver.

Every figure is the median CPU time (user + system) of --repeats runs of the whole process (read the JSON, run, write the CSV: the
peer always writes one, so vasotone is given --csv too), the runs of one comparison interleaved so that the load of
this shared machine falls on all of them alike. The peer is an svZeroDSolver executable built outside the repository
(--peer; docs/benchmarks.md says how); without it, its columns are left out.

usage: bench/network_bench.py [--vasotone build/vasotone] [--peer /tmp/svzero/svzerodsolver] [--repeats 3]
                              [--sizes 11,101,1001,10001] [--part sizes,paper,files]"""
import argparse
import os
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
NET = os.path.join(ROOT, "pipelines", "networks")


def wall(cmd):
    """CPU time (user + system) of the child process: on this shared machine the wall time of a run is up to 5x its
    CPU time under load (both programs are single-threaded)."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    dt = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    if r.returncode != 0:
        raise SystemExit(f"failed ({r.returncode}): {' '.join(cmd)}\n{r.stderr}")
    return dt, r.stdout


def medians(runs, repeats):
    """runs: {label: cmd}; interleaved repeats; returns {label: (median seconds, last stdout)}."""
    times = {k: [] for k in runs}
    out = {}
    for _ in range(repeats):
        for k, cmd in runs.items():
            dt, o = wall(cmd)
            times[k].append(dt)
            out[k] = o
    return {k: (statistics.median(v), out[k]) for k, v in times.items()}


def summary(stdout):
    """The text summary line of `vasotone network` (not --json, which would also print every result row)."""
    line = stdout.splitlines()[0]
    s = {"unknowns": int(re.search(r"(\d+) unknowns", line).group(1)),
         "steps": int(re.search(r"(\d+) (radau-iia|generalized-alpha) steps", line).group(1)),
         "method": re.search(r"\d+ (radau-iia|generalized-alpha) steps", line).group(1),
         "seconds": float(re.search(r"([0-9.]+) ms$", line).group(1)) / 1e3}
    beats = re.search(r"periodic after (\d+) beats", line)
    s["cycles"] = int(beats.group(1)) if beats else None
    return s


def steps_of(stdout):
    return summary(stdout)["steps"]


def vasotone_cmd(a, path, csv, *extra):
    return [a.vasotone, "network", path, "--csv", csv, *extra]


def part_sizes(a, tmp):
    print("\n### Cost per time step against the number of vessels (binary trees of make_tree.py, RCR outlets, 201 "
          "points per cycle)\n")
    print("Per step: the difference of the CPU times of a 3-cycle and a 1-cycle run over the difference of their "
          "steps (process start, reading and output cancel).\n")
    head = "| vessels | unknowns | vasotone generalized-alpha (ms/step) | vasotone radau-iia (ms/step) |"
    if a.peer:
        head += " svZeroDSolver (ms/step) | peer / vasotone GA |"
    print(head)
    print("|" + "---|" * (head.count("|") - 1))
    for n in a.sizes:
        runs, paths = {}, {}
        for cycles in (1, 3):
            path = os.path.join(tmp, f"tree-{n}-{cycles}.json")
            subprocess.run([sys.executable, os.path.join(NET, "make_tree.py"), "-n", str(n), "--cycles", str(cycles),
                            "--points-per-cycle", "201", "--out", path], check=True, stdout=subprocess.DEVNULL)
            runs[("ga", cycles)] = vasotone_cmd(a, path, os.path.join(tmp, "ga.csv"), "--method", "generalized-alpha")
            runs[("radau", cycles)] = vasotone_cmd(a, path, os.path.join(tmp, "radau.csv"))
            if a.peer:
                runs[("peer", cycles)] = [a.peer, path, os.path.join(tmp, "peer.csv")]
        m = medians(runs, a.repeats)
        s = summary(m[("ga", 1)][1])

        def per_step(label, steps_of_label):
            d = steps_of_label(3) - steps_of_label(1)
            return (m[(label, 3)][0] - m[(label, 1)][0]) / d

        ga = per_step("ga", lambda c: steps_of(m[("ga", c)][1]))
        radau = per_step("radau", lambda c: steps_of(m[("radau", c)][1]))
        row = f"| {n} | {s['unknowns']} | {1e3 * ga:.4g} | {1e3 * radau:.4g} |"
        if a.peer:
            peer = per_step("peer", lambda c: steps_of(m[("ga", c)][1]))  # the same steps as generalized-alpha
            row += f" {1e3 * peer:.4g} | {peer / ga:.2f} |"
        print(row, flush=True)


def part_paper(a, tmp):
    path = os.path.join(NET, "paper.json")
    runs = {"radau": vasotone_cmd(a, path, os.path.join(tmp, "p1.csv"), "--periodic"),
            "ga": vasotone_cmd(a, path, os.path.join(tmp, "p2.csv"), "--periodic", "--method", "generalized-alpha")}
    m = medians(runs, a.repeats)
    print("\n### pipelines/networks/paper.json --periodic\n")
    print("| method | beats | steps | run (summary wall time, ms) | process CPU time (ms) |")
    print("|---|---|---|---|---|")
    for k in ("radau", "ga"):
        s = summary(m[k][1])
        print(f"| {s['method']} | {s['cycles']} | {s['steps']} | {1e3 * s['seconds']:.3g} | {1e3 * m[k][0]:.3g} |")


def part_files(a, tmp):
    print("\n### The files of pipelines/networks/ side by side (whole process, median CPU time)\n")
    head = ("| file | vasotone GA, file's run (s) | vasotone radau-iia, file's run (s) | "
            "vasotone default --periodic (s, beats) |")
    if a.peer:
        head += " svZeroDSolver, file's run (s) | peer / GA | peer / default --periodic |"
    print(head)
    print("|" + "---|" * (head.count("|") - 1))
    for name in ("systemic-77", "tree-255"):
        path = os.path.join(NET, name + ".json")
        runs = {"ga": vasotone_cmd(a, path, os.path.join(tmp, "f1.csv"), "--method", "generalized-alpha"),
                "radau": vasotone_cmd(a, path, os.path.join(tmp, "f2.csv")),
                "periodic": vasotone_cmd(a, path, os.path.join(tmp, "f3.csv"), "--periodic")}
        if a.peer:
            runs["peer"] = [a.peer, path, os.path.join(tmp, "f4.csv")]
        m = medians(runs, a.repeats)
        beats = summary(m["periodic"][1])["cycles"]
        row = f"| {name} | {m['ga'][0]:.3g} | {m['radau'][0]:.3g} | {m['periodic'][0]:.3g} ({beats}) |"
        if a.peer:
            row += f" {m['peer'][0]:.3g} | {m['peer'][0] / m['ga'][0]:.2f} | {m['peer'][0] / m['periodic'][0]:.2f} |"
        print(row, flush=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--vasotone", default=os.path.join(ROOT, "build", "vasotone"))
    ap.add_argument("--peer", default="/tmp/svzero/svzerodsolver")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--sizes", default="11,101,1001,10001")
    ap.add_argument("--part", default="sizes,paper,files")
    a = ap.parse_args()
    a.sizes = [int(s) for s in a.sizes.split(",")]
    if a.peer and not os.path.exists(a.peer):
        print(f"(no peer executable at {a.peer}: its columns are left out)")
        a.peer = None
    load = os.getloadavg()
    print(f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, load average {load[0]:.1f} {load[1]:.1f} "
          f"{load[2]:.1f}, {os.cpu_count()} cores; {a.repeats} interleaved repeats, medians")
    with tempfile.TemporaryDirectory(prefix="vasotone_network_bench_") as tmp:
        for part in a.part.split(","):
            {"sizes": part_sizes, "paper": part_paper, "files": part_files}[part](a, tmp)


if __name__ == "__main__":
    main()
