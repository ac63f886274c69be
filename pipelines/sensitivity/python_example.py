#!/usr/bin/python3
"""docs/python.md's example: TAWSS at 180 bpm relative to tau_b against alpha_dys, with the Python module.

Usage (from the repository root): /usr/bin/python3 pipelines/sensitivity/python_example.py [OUT.png]
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import vasotone  # noqa: E402

out = sys.argv[1] if len(sys.argv) > 1 else "alpha_dys_study.png"
alphas = np.linspace(0, 0.9, 7)
fig, ax = plt.subplots(1, 2, figsize=(9, 3.5))
rise = []
for a in alphas:
    r = vasotone.run("pipelines/scenarios/heart-rate-healthy.toml",
                     set={"endothelium.alpha_dys": a, "coupling.table_transient_tolerance": 1})
    ax[0].plot(r.slow["t_min"], r.slow["tawss_Pa"] / r.tau_b_Pa, label=f"α_dys = {a:.2f}")
    rise.append(r.slow["tawss_Pa"][-1] / r.tau_b_Pa)
    print(f"alpha_dys = {a:.2f}: TAWSS / tau_b at 60 min = {rise[-1]:.4f}")
ax[0].set_xlabel("t [min]")
ax[0].set_ylabel("TAWSS / τ_b")
ax[0].legend(fontsize=7)
ax[1].plot(alphas, rise, "o-")
ax[1].set_xlabel("α_dys")
ax[1].set_ylabel("TAWSS / τ_b at 60 min")
fig.tight_layout()
fig.savefig(out, dpi=120)
print(f"wrote {out}")
