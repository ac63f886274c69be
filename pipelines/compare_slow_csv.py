#!/usr/bin/env python3
"""Max relative difference per active segment and slow-time quantity between two runs' slow.csv (every segment,
unlike pipelines/compare_runs.py, which compares the first one), against the thresholds of docs/consistency.md:
max over the common slow steps of |a - b| / max(|b|, 0.1 max|b|), b the reference (e.g. the `--full` run).

  /usr/bin/python3 pipelines/compare_slow_csv.py A/slow.csv REF/slow.csv [--markdown] [--no-thresholds]

Exit status 1 when a quantity is over its threshold (unless --no-thresholds: then only the table).
"""
import csv
import sys

THRESHOLDS = {"tawss_Pa": 0.01, "p_mean_mmHg": 0.005, "pulse_pressure_mmHg": 0.005, "r_mean_mm": 0.005,
              "r_unloaded_mm": 0.005, "no_endothelial_ratio": 0.01, "no_media_mean_ratio": 0.01,
              "ros_media_mean_ratio": 0.01, "lambda_a_media_mean": 0.01, "R_mmHg_s_per_mL": 0.02,
              "C_mL_per_mmHg": 0.02}


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    if len(args) != 2:
        sys.exit(__doc__)
    a, b = read(args[0]), read(args[1])
    n = min(len(a["t_min"]), len(b["t_min"]))
    if a["t_min"][:n] != b["t_min"][:n]:
        sys.exit("the runs' slow steps are at different times")
    segments = sorted({k.split(".")[0] for k in b if "." in k})
    failed = False
    rows = []
    for s in segments:
        for q, limit in THRESHOLDS.items():
            key = f"{s}.{q}"
            if key not in a or key not in b:
                continue
            scale = 0.1 * max(abs(x) for x in b[key][:n])
            worst, at = 0.0, None
            for i in range(n):
                rel = abs(a[key][i] - b[key][i]) / max(abs(b[key][i]), scale, 1e-300)
                if rel > worst:
                    worst, at = rel, a["t_min"][i]
            ok = worst <= limit
            failed = failed or not ok
            rows.append((s, q, worst, at, limit, ok))
    md = "--markdown" in sys.argv
    if md:
        print("| segment | quantity | max rel. difference | at t [min] | threshold | |")
        print("|---|---|---|---|---|---|")
    for s, q, worst, at, limit, ok in rows:
        verdict = "pass" if ok else "FAIL"
        if md:
            print(f"| {s} | {q} | {100 * worst:.4f} % | {at} | {100 * limit:g} % | {verdict} |")
        else:
            print(f"{s:24s} {q:22s} {100 * worst:9.4f} %  at {at}  (threshold {100 * limit:g} %) {verdict}")
    if "--no-thresholds" not in sys.argv:
        sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
