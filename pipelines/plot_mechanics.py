#!/usr/bin/python3
"""Table 4 / Fig. 4 comparison of the FE cross-section (docs/verification-mechanics.md).

Runs `vasotone local sweep --json` on the paper's lobed geometry for lambda_a = 0.59, 0.75, 1.0, 1.3
(plus the circular variant and the calcified case), writes

  docs/figures/mechanics-pressure-radius.png   pressure vs mean lumen radius (like Fig. 4, top)
  docs/figures/mechanics-pressure-area.png     lumen area vs pressure with Table 4's curves (like Fig. 16)

and prints the markdown tables used in the doc. Usage:
  pipelines/plot_mechanics.py [path/to/vasotone]   (default: build/vasotone)
Needs matplotlib (Debian: python3-matplotlib; run with /usr/bin/python3).
"""
import json
import math
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build", "vasotone")
FIG = os.path.join(ROOT, "docs", "figures")
LAMBDAS = [0.59, 0.75, 1.0, 1.3]
TABLE4 = {0.59: (1.483, 2.696, 95.625, 0.306), 0.75: (1.749, 1.669, 73.509, 0.273),
          1.0: (2.864, 0.274, 17.008, -0.476), 1.3: (3.463, 0.013, 0.748, -0.765)}
COLORS = {0.59: "tab:red", 0.75: "tab:orange", 1.0: "tab:green", 1.3: "tab:blue"}


def sweep(lam, *sets):
    cmd = [BIN, "local", "sweep", "--lambda-a", str(lam), "--json"]
    for s in sets:
        cmd += ["--set", s]
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


def eq27(p, a, b, c, d):
    return a / (1.0 + math.exp(-b * (p / c - 1.0))) + d


def main():
    runs = {lam: sweep(lam) for lam in LAMBDAS}
    circ = {lam: sweep(lam, "geometry.shape=circular") for lam in LAMBDAS}
    calc = sweep(0.75, "calcification.enabled=true")
    fine = {lam: sweep(lam, "geometry.mesh_refinement=2") for lam in LAMBDAS}
    ps = [k * 2.5 for k in range(101)]

    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    for lam in LAMBDAS:
        j = runs[lam]
        ax.plot(j["radius_mm"], j["pressure_mmHg"], "o", color=COLORS[lam], label=f"FE, $\\lambda_a$ = {lam}")
        f = j["fit"]
        r = [math.sqrt(eq27(p, f["a_cm2"], f["b"], f["c_mmHg"], f["d_cm2"]) / math.pi) * 10 for p in ps]
        ax.plot(r, ps, "-", color=COLORS[lam], lw=1)
        rt = [math.sqrt(max(eq27(p, *TABLE4[lam]), 0) / math.pi) * 10 for p in ps]
        ax.plot(rt, ps, "--", color=COLORS[lam], lw=1, alpha=0.7)
    ax.plot([], [], "k-", lw=1, label="Eq. 27 fit of the FE points")
    ax.plot([], [], "k--", lw=1, label="Table 4 (paper)")
    ax.set_xlabel("mean lumen radius $r = (A/\\pi)^{1/2}$ [mm]")
    ax.set_ylabel("lumen pressure [mmHg]")
    ax.set_title("Lobed cross-section (Appendix A), $\\lambda_z$ = 1.3, $\\xi_c$ = 0.15")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(FIG, "mechanics-pressure-radius.png"), dpi=120)

    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    for lam in LAMBDAS:
        j = runs[lam]
        ax.plot(j["pressure_mmHg"], j["area_cm2"], "o", color=COLORS[lam], label=f"FE lobed, $\\lambda_a$ = {lam}")
        ax.plot(circ[lam]["pressure_mmHg"], circ[lam]["area_cm2"], "x", color=COLORS[lam], ms=5)
        ax.plot(ps, [eq27(p, *TABLE4[lam]) for p in ps], "--", color=COLORS[lam], lw=1, alpha=0.7)
    ax.plot(calc["pressure_mmHg"], calc["area_cm2"], "s", mfc="none", color="k", label="FE lobed, calcified, $\\lambda_a$ = 0.75")
    ax.plot([], [], "kx", label="FE circular")
    ax.plot([], [], "k--", lw=1, label="Table 4 (paper)")
    ax.set_xlabel("lumen pressure [mmHg]")
    ax.set_ylabel("lumen area [cm$^2$]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(FIG, "mechanics-pressure-area.png"), dpi=120)

    print("| lambda_a | source | a (cm^2) | b | c (mmHg) | d (cm^2) | rms (cm^2) |")
    print("|---|---|---|---|---|---|---|")
    for lam in LAMBDAS:
        a, b, c, d = TABLE4[lam]
        print(f"| {lam} | Table 4 | {a:.3f} | {b:.3f} | {c:.3f} | {d:.3f} | |")
        for name, j in (("vasotone, lobed", runs[lam]), ("vasotone, circular", circ[lam])):
            f = j["fit"]
            print(f"| {lam} | {name} | {f['a_cm2']:.3f} | {f['b']:.3f} | {f['c_mmHg']:.3f} | {f['d_cm2']:.3f} | {f['rms_cm2']:.4f} |")
    print()
    print("| p (mmHg) | " + " | ".join(f"A FE {lam}" for lam in LAMBDAS) + " | " + " | ".join(f"A T4 {lam}" for lam in LAMBDAS) + " |")
    print("|---" * (1 + 2 * len(LAMBDAS)) + "|")
    for k, p in enumerate(runs[0.75]["pressure_mmHg"]):
        fe = " | ".join(f"{runs[lam]['area_cm2'][k]:.4f}" for lam in LAMBDAS)
        t4 = " | ".join(f"{eq27(p, *TABLE4[lam]):.4f}" for lam in LAMBDAS)
        print(f"| {p:.0f} | {fe} | {t4} |")
    print()
    print("mesh convergence (lobed): max |A_default / A_refined - 1| over the sweep")
    for lam in LAMBDAS:
        worst = max(abs(a / b - 1) for a, b in zip(runs[lam]["area_cm2"], fine[lam]["area_cm2"]))
        print(f"  lambda_a = {lam}: {100 * worst:.3f} %  (refined: {fine[lam]['elements']} elements)")
    print()
    h, c = runs[0.75]["area_cm2"], calc["area_cm2"]
    print(f"calcified vs healthy at lambda_a = 0.75: A(0) {c[0]:.4f} vs {h[0]:.4f}, A(250) {c[-1]:.4f} vs {h[-1]:.4f} cm^2, "
          f"dA {c[-1] - c[0]:.4f} vs {h[-1] - h[0]:.4f} cm^2")
    for lam in LAMBDAS:
        j = runs[lam]
        print(f"lambda_a = {lam}: {j['newton_iterations']} Newton iterations, FE {j['fe_seconds']:.3f} s")


if __name__ == "__main__":
    main()
