#!/usr/bin/python3
"""Max relative difference per slow-time quantity between two `vasotone run --json` outputs (table vs --full).

Usage: compare_runs.py TABLE.json FULL.json [--h5 TABLE_OUT/results.h5 FULL_OUT/results.h5] [--markdown]

Per JSON key of the steps' first active segment (step fields for single-segment runs): max over the slow
steps of |x_table - x_full| / |x_full| (and where it occurs). With --h5, also the fast-time waveforms of the
active segment (p_s, q_s, r_s, tau_s): max over steps of max_t |x_table - x_full| / max_t |x_full|.
"""
import json
import sys

KEYS = ["tawss_Pa", "p_mean_mmHg", "pulse_pressure_mmHg", "r_mean_mm", "r_unloaded_mm", "no_endothelial_ratio",
        "no_media_mean_ratio", "ros_media_mean_ratio", "lambda_a_media_mean", "R_mmHg_s_per_mL", "C_mL_per_mmHg"]


def steps_of(doc):
    out = []
    for s in doc["steps"]:
        row = dict(s)
        if "segments" in s and s["segments"]:
            row.update(s["segments"][0])
        out.append(row)
    return out


def compare(a, b):
    sa, sb = steps_of(a), steps_of(b)
    n = min(len(sa), len(sb))
    res = {}
    for k in KEYS:
        worst, at = 0.0, None
        for i in range(n):
            if k not in sa[i] or k not in sb[i]:
                continue
            x, y = sa[i][k], sb[i][k]
            rel = abs(x - y) / abs(y) if y != 0 else abs(x - y)
            if rel > worst:
                worst, at = rel, sa[i]["t_min"]
        res[k] = (worst, at)
    return res, n, len(sa), len(sb)


def compare_h5(fa, fb):
    import h5py
    out = {}
    with h5py.File(fa, "r") as A, h5py.File(fb, "r") as B:
        steps = sorted(set(A["fast"].keys()) & set(B["fast"].keys()))
        for q in ["p_mmHg", "q_mL_per_s", "r_mm", "tau_Pa"]:
            worst, at = 0.0, None
            for s in steps:
                x, y = A["fast"][s]["active"][q][()], B["fast"][s]["active"][q][()]
                m = min(len(x), len(y))
                scale = max(abs(v) for v in y[:m])
                rel = max(abs(x[i] - y[i]) for i in range(m)) / scale
                if rel > worst:
                    worst, at = rel, s
            out["fast " + q] = (worst, at)
    return out


def main(argv):
    args = [a for a in argv[1:] if not a.startswith("--")]
    md = "--markdown" in argv
    a, b = json.load(open(args[0])), json.load(open(args[1]))
    res, n, na, nb = compare(a, b)
    if "--h5" in argv:
        res.update(compare_h5(args[2], args[3]))
    name = a.get("scenario", args[0])
    if md:
        print("| %s (%d steps) | max rel. diff | at |" % (name, n))
        print("|---|---|---|")
        for k, (w, at) in res.items():
            print("| %s | %.3f %% | %s |" % (k, 100 * w, at))
    else:
        print("%s: %d steps (table %d, full %d)" % (name, n, na, nb))
        for k, (w, at) in res.items():
            print("  %-22s %8.3f %%   at %s" % (k, 100 * w, at))


if __name__ == "__main__":
    main(sys.argv)
