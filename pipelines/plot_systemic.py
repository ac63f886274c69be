#!/usr/bin/env python3
"""Figures of the systemic study (issue 26 item 5, docs/results.md section 8): TAWSS, lumen radius at mean
pressure and media mean lambda_a of every active vessel over time, with the heart rate, from a run's slow.csv.

  /usr/bin/python3 pipelines/plot_systemic.py out/systemic/slow.csv docs/figures/results-systemic.png [TITLE]
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

QUANTITIES = [("tawss_Pa", "TAWSS [Pa]"), ("r_mean_mm", "lumen radius at mean pressure [mm]"),
              ("lambda_a_media_mean", "media mean $\\lambda_a$"), ("p_mean_mmHg", "mean pressure [mmHg]")]


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    cols = {k: [float(r[k]) for r in rows] for k in rows[0]}
    segments = sorted({k.split(".")[0] for k in cols if "." in k})
    return cols, segments


def main():
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    cols, segments = read(sys.argv[1])
    t = cols["t_min"]
    fig, axes = plt.subplots(len(QUANTITIES) + 1, 1, figsize=(8, 12), sharex=True)
    axes[0].plot(t, cols["heart_rate_bpm"], "k-")
    axes[0].set_ylabel("heart rate [bpm]")
    for ax, (key, label) in zip(axes[1:], QUANTITIES):
        for s in segments:
            style = "--" if s == "iliac_external_left" else "-"
            ax.plot(t, cols[f"{s}.{key}"], style, marker=".", label=s + (" (calcified)" if style == "--" else ""))
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[1].legend(fontsize=7, ncol=2)
    axes[-1].set_xlabel("t [min]")
    fig.suptitle(sys.argv[3] if len(sys.argv) > 3 else "systemic-77 with six active vessels, 60 -> 120 bpm "
                 "(pipelines/studies/systemic.toml)")
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=110)


if __name__ == "__main__":
    main()
