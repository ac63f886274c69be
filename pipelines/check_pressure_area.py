#!/usr/bin/env python3
"""Accuracy of the shipped table's lumen law between the sweep points and off the N grid (docs/model.md section 5).

For each N (default 1.137 and 0.613, in the tone-switch region, off the table's N nodes) and p_mean (default
94 mmHg, the basal mean, off the p_mean nodes): a refined FE sweep (`vasotone local sweep --no-ratio N
--set sweep.steps=40`), then `vasotone tables query --pressures-mmHg` at the refined pressures with both laws.
Prints the largest relative area error over (0, p_max] of the runtime law (pchip) and of Eq. 27, and writes
a Markdown table with --markdown FILE. Exit 1 if the pchip law misses any point by more than --tolerance (1 %).

  pipelines/check_pressure_area.py [--vasotone build/vasotone] [--table tables/default.h5] [--no-ratio 1.137,0.613]
"""
import argparse, json, subprocess, sys


def run(cmd):
    out = subprocess.run(cmd, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"check_pressure_area: {' '.join(cmd)} failed ({out.returncode}): {out.stderr.strip()[-400:]}")
    return json.loads(out.stdout)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--vasotone", default="build/vasotone")
    ap.add_argument("--table", default="tables/default.h5")
    ap.add_argument("--no-ratio", default="1.137,0.613")
    ap.add_argument("--mean-pressure-mmHg", type=float, default=94.0)
    ap.add_argument("--steps", type=int, default=40)
    ap.add_argument("--tolerance", type=float, default=0.01)
    ap.add_argument("--markdown")
    a = ap.parse_args()
    rows, ok = [], True
    for n in [float(x) for x in a.no_ratio.split(",")]:
        fe = run([a.vasotone, "local", "sweep", "--no-ratio", str(n), "--mean-pressure-mmHg", str(a.mean_pressure_mmHg),
                  "--set", f"sweep.steps={a.steps}", "--json"])
        ps = [p for p in fe["pressure_mmHg"] if p > 0]
        area = dict(zip(fe["pressure_mmHg"], fe["area_cm2"]))
        err = {}
        for law in ("pchip", "eq27"):
            q = run([a.vasotone, "tables", "query", a.table, "--no-ratio", str(n), "--mean-pressure-mmHg",
                     str(a.mean_pressure_mmHg), "--pressures-mmHg", ",".join(repr(p) for p in ps),
                     "--set", f"surrogate.law={law}", "--fallback", "error", "--json"])
            e = [abs(A - area[p]) / area[p] for p, A in zip(q["pressure_mmHg"], q["area_cm2"])]
            worst = max(range(len(e)), key=lambda i: e[i])
            err[law] = (e[worst], ps[worst])
        ok = ok and err["pchip"][0] <= a.tolerance
        rows.append((n, len(ps), err))
        print(f"N = {n}: {len(ps)} refined pressures in (0, {ps[-1]:.0f}] mmHg; worst relative area error "
              f"pchip {100 * err['pchip'][0]:.3f} % (at {err['pchip'][1]:.1f} mmHg), "
              f"eq27 {100 * err['eq27'][0]:.3f} % (at {err['eq27'][1]:.1f} mmHg)")
    if a.markdown:
        with open(a.markdown, "w") as f:
            f.write(f"| N | refined pressures | table law (pchip): worst error | Eq. 27 from the table: worst error |\n|---|---|---|---|\n")
            for n, k, err in rows:
                f.write(f"| {n} | {k} | {100 * err['pchip'][0]:.3f} % at {err['pchip'][1]:.1f} mmHg | "
                        f"{100 * err['eq27'][0]:.3f} % at {err['eq27'][1]:.1f} mmHg |\n")
    sys.exit(0 if ok else 1)


main()
