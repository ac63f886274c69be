#!/usr/bin/python3
"""Bar chart of the Sobol' indices of a `vasotone sensitivity` analysis (docs/sensitivity.md).

Reads DIR/results.h5 and writes DIR/indices.png: one panel per output, for every parameter the first-order
index S1 and the total index ST as bars with their bootstrap confidence intervals as error bars.

Usage: pipelines/sensitivity/plot_sensitivity.py DIR [OUT.png]
Needs Debian's python3-matplotlib, python3-h5py, python3-numpy: run with /usr/bin/python3.
"""
import json
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    d = argv[1]
    out = argv[2] if len(argv) > 2 else os.path.join(d, "indices.png")
    with h5py.File(os.path.join(d, "results.h5"), "r") as f:
        names = [n.decode() if isinstance(n, bytes) else n for n in f["/parameters/names"][()]]
        outputs = list(f["/outputs"].keys())
        js = os.path.join(d, "results.json")
        if os.path.exists(js):  # the spec's order (HDF5 lists groups alphabetically)
            with open(js) as jf:
                order = [o["name"] for o in json.load(jf)["outputs"]]
            outputs = [o for o in order if o in outputs] + [o for o in outputs if o not in order]
        conf = float(f.attrs["confidence"])
        runs = int(f.attrs["runs"])
        data = {}
        for o in outputs:
            g = f["/outputs/" + o]
            data[o] = dict(S1=g["S1"][()], ST=g["ST"][()], S1_ci=g["S1_ci"][()], ST_ci=g["ST_ci"][()],
                           expr=text(g.attrs["expression"]), units=text(g.attrs["units"]))
    n = len(outputs)
    fig, axes = plt.subplots(n, 1, figsize=(max(6, 0.9 * len(names) + 2), 2.8 * n), squeeze=False)
    x = np.arange(len(names))
    w = 0.38
    for ax, o in zip(axes[:, 0], outputs):
        r = data[o]
        for k, (key, colour, dx) in enumerate((("S1", "tab:blue", -w / 2), ("ST", "tab:orange", w / 2))):
            v, ci = r[key], r[key + "_ci"]
            err = np.vstack([np.maximum(v - ci[:, 0], 0), np.maximum(ci[:, 1] - v, 0)])
            ax.bar(x + dx, v, w, yerr=err, capsize=3, color=colour, label=key)
        ax.axhline(0, color="k", lw=0.5)
        ax.set_ylim(min(-0.05, ax.get_ylim()[0]), max(1.05, ax.get_ylim()[1]))
        ax.set_xticks(x)
        ax.set_xticklabels([n.replace("network.segments.", "") for n in names], rotation=20, ha="right", fontsize=8)
        ax.set_title(f"{o} = {r['expr']}", fontsize=9)
        ax.set_ylabel("Sobol' index")
        ax.legend(fontsize=8, loc="upper right")
    fig.suptitle(f"{runs} runs, {100 * conf:.0f} % bootstrap intervals", fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"plot_sensitivity: wrote {out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
