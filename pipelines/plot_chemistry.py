#!/usr/bin/env python3
"""The chemistry figures of docs/verification-chemistry.md (paper Sect. 3.1, Fig. 7; Sect. 3.2, Fig. 8).

Runs `vasotone local chem` / `vasotone local sweep` for the paper's +-50 % TAWSS ramp (2 min, then held)
and the calcified wall, keeps their JSON in OUT (default out/chemistry) and draws docs/figures/chemistry-*.png.

    python3 pipelines/plot_chemistry.py [--vasotone build/vasotone] [--out out/chemistry]
                                         [--figures docs/figures] [--rerun]

Every number plotted comes from the JSON of a run; the script computes nothing but unit conversions.
"""
import argparse
import json
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402
from matplotlib.colors import Normalize, TwoSlopeNorm  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
RED, BLUE, GREY = "#c0392b", "#2c5aa0", "#777777"


def run(vasotone, args, path, rerun):
    """Run vasotone with args (JSON on stdout) unless path exists; return the parsed JSON."""
    if rerun or not os.path.exists(path):
        cmd = [vasotone] + args + ["--json"]
        print("running:", " ".join(cmd), file=sys.stderr)
        out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
        with open(path, "w") as f:
            f.write(out)
    with open(path) as f:
        return json.load(f)


def cases(vasotone, out, rerun):
    os.makedirs(out, exist_ok=True)
    times = "1,2,3,5,10,20"
    tau_b = ["--tau-basal-Pa", "1.74"]  # the paper's Table 2 value (the commands' default is the global model's)
    r = {}
    for name, ratio in (("up", "1.5"), ("down", "0.5")):
        r[name] = run(vasotone, ["local", "chem", "--tawss-ratio", ratio, "--ramp-min", "2", "--duration-min", "30"] + tau_b + [
                                 "--profile-times-min", times, "--element-fields"], f"{out}/ramp_{name}.json", rerun)
        r[name + "_1min"] = run(vasotone, ["local", "chem", "--tawss-ratio", ratio, "--ramp-min", "2"] + tau_b + [
                                           "--duration-min", "1", "--element-fields"], f"{out}/ramp_{name}_1min.json", rerun)
        r[name + "_steady"] = run(vasotone, ["local", "chem", "--tawss-ratio", ratio, "--steady"] + tau_b,
                                  f"{out}/steady_{name}.json", rerun)
        r[name + "_sweep"] = run(vasotone, ["local", "sweep", "--tawss-ratio", ratio] + tau_b, f"{out}/sweep_{name}.json", rerun)
    r["basal_sweep"] = run(vasotone, ["local", "sweep"], f"{out}/sweep_basal.json", rerun)
    for la in ("0.59", "1.3"):
        r["sweep_" + la] = run(vasotone, ["local", "sweep", "--lambda-a", la], f"{out}/sweep_lambda_{la}.json", rerun)
    calc = ["--set", "calcification.enabled=true"]
    r["calc"] = run(vasotone, ["local", "chem", "--steady", "--element-fields"] + tau_b + calc, f"{out}/calcified_basal.json", rerun)
    r["calc_up"] = run(vasotone, ["local", "chem", "--steady", "--tawss-ratio", "1.28", "--element-fields"] + tau_b + calc,
                       f"{out}/calcified_tawss128.json", rerun)
    r["calc_noreg"] = run(vasotone, ["local", "chem", "--steady", "--element-fields", "--set", "tone.regulation=false"]
                          + tau_b + calc, f"{out}/calcified_noreg.json", rerun)
    return r


def transient_figure(r, path):
    fig, ax = plt.subplots(1, 3, figsize=(13, 3.8))
    for name, color, label in (("up", RED, "+50 % TAWSS"), ("down", BLUE, "-50 % TAWSS")):
        ts = r[name]["time_series"]
        st = r[name + "_steady"]
        ax[0].plot(ts["t_min"], ts["media_mean_no_ratio"], color=color, label=label + ", media")
        ax[0].plot(ts["t_min"], ts["wall_mean_no_ratio"], color=color, ls=":", label=label + ", whole wall")
        ax[0].axhline(st["media_mean_no_ratio"], color=color, ls="--", lw=0.8)
        ax[1].plot(ts["t_min"], ts["media_mean_ros_ratio"], color=color, label=label)
        ax[1].axhline(st["media_mean_ros_ratio"], color=color, ls="--", lw=0.8)
        ax[2].plot(ts["t_min"], ts["media_mean_lambda_a"], color=color, label=label)
    for a in ax:
        a.axvline(2.0, color=GREY, lw=0.6)
        a.set_xlabel("t [min]")
        a.grid(alpha=0.3)
    ax[0].set_ylabel("mean C_NO / C_NO^b")
    ax[1].set_ylabel("mean C_ROS / C_ROS^b")
    ax[2].set_ylabel("media mean lambda_a")
    ax[0].legend(fontsize=7)
    ax[0].set_title("NO (dashed: steady solve)", fontsize=9)
    ax[1].set_title("ROS (dashed: steady solve)", fontsize=9)
    ax[2].set_title("SMC active stretch (Eq. 25)", fontsize=9)
    fig.suptitle("Sect. 3.1: TAWSS ramped over 2 min (grey line), then held; lobed wall at 94 mmHg", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def profiles_figure(r, path):
    fig, ax = plt.subplots(1, 3, figsize=(13, 3.8))
    for name, color in (("up", RED), ("down", BLUE)):
        profs = r[name].get("profiles", []) + [dict(r[name]["profile"], t_min=r[name]["duration_min"])]
        n = len(profs)
        for k, pr in enumerate(profs):
            alpha = 0.25 + 0.75 * (k + 1) / n
            lab = f"{pr['t_min']:g} min" if name == "up" else None
            ax[0].plot(pr["depth_fraction"], pr["no_ratio"], color=color, alpha=alpha, label=lab)
            ax[1].plot(pr["depth_fraction"], pr["ros_ratio"], color=color, alpha=alpha)
            um = [1000 * d for d in pr["depth_mm"]]
            ax[2].plot(um, pr["no_ratio"], color=color, alpha=alpha)
            ax[2].plot(um, pr["ros_ratio"], color=color, alpha=alpha, ls="--")
        st = r[name + "_steady"]["profile"]
        ax[0].plot(st["depth_fraction"], st["no_ratio"], color="k", ls="--", lw=0.8)
        ax[1].plot(st["depth_fraction"], st["ros_ratio"], color="k", ls="--", lw=0.8)
    for a in ax[:2]:
        a.axvline(r["up"]["profile"]["interface_fraction"], color=GREY, lw=0.6)
    ax[0].set_ylabel("C_NO / C_NO^b")
    ax[1].set_ylabel("C_ROS / C_ROS^b")
    for a in ax[:2]:
        a.set_xlabel("depth / wall thickness along theta = 0 (reference)")
        a.grid(alpha=0.3)
    ax[2].set_xlim(0, 60)
    ax[2].set_xlabel("depth from the intima [um]")
    ax[2].set_ylabel("ratio to basal (solid NO, dashed ROS)")
    ax[2].grid(alpha=0.3)
    ax[2].set_title("the intima layer (chemistry sub-layers)", fontsize=9)
    ax[0].legend(fontsize=7, title="+50 % (red) / -50 % (blue)", title_fontsize=7)
    ax[0].set_title("NO profile (black dashed: steady)", fontsize=9)
    ax[1].set_title("ROS profile (grey: media/adventitia)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def patches(ef):
    xs, ys, conn = ef["nodes_x_mm"], ef["nodes_y_mm"], ef["element_nodes"]
    polys = []
    for e in range(len(conn) // 4):
        idx = [int(conn[4 * e + a]) for a in range(4)]
        polys.append([(xs[i], ys[i]) for i in idx])
    return polys


def field_map(ax, ef, values, vmin, vmax, cmap, title, only_media=True, vcenter=None):
    polys = patches(ef)
    keep = [e for e in range(len(polys)) if not only_media or int(ef["tissue"][e]) == 0]
    norm = TwoSlopeNorm(vcenter=vcenter, vmin=vmin, vmax=vmax) if vcenter is not None else Normalize(vmin, vmax)
    pc = PolyCollection([polys[e] for e in keep], array=[values[e] for e in keep], cmap=cmap, norm=norm,
                        edgecolors="none")
    ax.add_collection(pc)
    other = [polys[e] for e in range(len(polys)) if e not in set(keep)]
    if other:
        ax.add_collection(PolyCollection(other, facecolors="#a9cfa4", edgecolors="none"))
    ax.autoscale()
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=9)
    ax.set_xticks([])
    ax.set_yticks([])
    return pc


def lambda_figure(r, path):
    fig, ax = plt.subplots(1, 4, figsize=(14, 3.9))
    panels = (("up_1min", "+50 %, t = 1 min"), ("up", "+50 %, t = 30 min"), ("down_1min", "-50 %, t = 1 min"),
              ("down", "-50 %, t = 30 min"))
    for a, (key, title) in zip(ax, panels):
        ef = r[key]["element_fields"]
        pc = field_map(a, ef, ef["lambda_a"], 0.59, 1.3, "coolwarm", title, vcenter=0.75)
    fig.colorbar(pc, ax=ax, shrink=0.8, label="lambda_a")
    fig.suptitle("SMC active stretch in the media (Eq. 25 of the element-mean NO; reference configuration; "
                 "white: basal 0.75, green: adventitia)", fontsize=10)
    fig.savefig(path, dpi=130, bbox_inches="tight")
    plt.close(fig)


def pressure_radius_figure(r, path):
    fig, ax = plt.subplots(1, 2, figsize=(10, 3.9))
    curves = (("basal_sweep", "k", "basal (lambda_a = 0.75)"), ("up_sweep", RED, "+50 % TAWSS, steady chemistry"),
              ("down_sweep", BLUE, "-50 % TAWSS, steady chemistry"),
              ("sweep_1.3", GREY, "uniform lambda_a = 1.3"), ("sweep_0.59", GREY, "uniform lambda_a = 0.59"))
    base = r["basal_sweep"]["radius_mm"]
    for key, color, label in curves:
        s = r[key]
        ls = ":" if key.startswith("sweep_") else "-"
        ax[0].plot(s["pressure_mmHg"], s["radius_mm"], color=color, ls=ls, marker="o" if ls == "-" else None, ms=3,
                   label=label)
        if not key.startswith("sweep_") and key != "basal_sweep":
            ax[1].plot(s["pressure_mmHg"], [100 * (a / b - 1) for a, b in zip(s["radius_mm"], base)], color=color,
                       marker="o", ms=3, label=label)
    ax[0].set_xlabel("lumen pressure [mmHg]")
    ax[0].set_ylabel("mean lumen radius sqrt(A/pi) [mm]")
    ax[0].legend(fontsize=7)
    ax[1].set_xlabel("lumen pressure [mmHg]")
    ax[1].set_ylabel("radius change from basal [%]")
    ax[1].axhline(0, color="k", lw=0.6)
    ax[1].legend(fontsize=7)
    for a in ax:
        a.grid(alpha=0.3)
    fig.suptitle("Pressure sweeps on the chemically determined lambda_a field (chemistry at 94 mmHg)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def calcified_figure(r, path):
    fig, ax = plt.subplots(2, 3, figsize=(12, 7.6))
    for row, key, label in ((0, "calc", "basal TAWSS"), (1, "calc_up", "TAWSS +28 %")):
        ef = r[key]["element_fields"]
        pc0 = field_map(ax[row, 0], ef, ef["lambda_a"], 0.59, 1.3, "coolwarm", f"lambda_a, {label}", vcenter=0.75)
        dno = [x - 1 for x in ef["no_ratio"]]
        dros = [x - 1 for x in ef["ros_ratio"]]
        pc1 = field_map(ax[row, 1], ef, dno, -0.3, 0.3, "PuOr", f"dNO = C_NO/C_NO^b - 1, {label}", only_media=False)
        pc2 = field_map(ax[row, 2], ef, dros, -0.3, 0.3, "PuOr", f"dROS, {label}", only_media=False)
        fig.colorbar(pc0, ax=ax[row, 0], shrink=0.7)
        fig.colorbar(pc1, ax=ax[row, 1], shrink=0.7)
        fig.colorbar(pc2, ax=ax[row, 2], shrink=0.7)
    fig.suptitle("Calcified sector (120 deg at theta = 0, whole media thickness; green: no SMC) - steady chemistry at "
                 "94 mmHg, reference configuration; dNO, dROS colour scale saturated at +-0.3", fontsize=10)
    fig.savefig(path, dpi=130, bbox_inches="tight")
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--vasotone", default=os.path.join(ROOT, "build", "vasotone"))
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "chemistry"))
    ap.add_argument("--figures", default=os.path.join(ROOT, "docs", "figures"))
    ap.add_argument("--rerun", action="store_true", help="run the cases even if their JSON exists")
    a = ap.parse_args()
    r = cases(a.vasotone, a.out, a.rerun)
    os.makedirs(a.figures, exist_ok=True)
    transient_figure(r, os.path.join(a.figures, "chemistry-transient.png"))
    profiles_figure(r, os.path.join(a.figures, "chemistry-profiles.png"))
    lambda_figure(r, os.path.join(a.figures, "chemistry-lambda-a.png"))
    pressure_radius_figure(r, os.path.join(a.figures, "chemistry-pressure-radius.png"))
    calcified_figure(r, os.path.join(a.figures, "chemistry-calcified.png"))
    print("figures in", a.figures, file=sys.stderr)


if __name__ == "__main__":
    main()
