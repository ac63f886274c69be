#!/usr/bin/python3
"""Figures of the paper's studies (docs/results.md) from the HDF5 outputs of `vasotone run`.

Reads RESULTS_DIR/<scenario>/results.h5 for the scenarios of pipelines/scenarios/ (those present; missing ones
are skipped with a note) and writes into FIG_DIR:

  results-basal-waveforms.png         Fig. 5c: p, q of the three segments, radius and WSS of the active one
  results-tawss-ramps.png             Fig. 7:  local model under a +-50 % TAWSS ramp (NO, ROS, lambda_a, radius)
  results-tawss-ramps-pressure-radius.png      pressure-radius curves along the ramps
  results-calcification.png           Fig. 9:  pressure-radius, pressure and WSS waveforms: healthy / calcified
                                               with and without tone regulation
  results-heart-rate-schedule.png     Fig. 10: heart rate over t, inflow Q_h at 60/120/180 bpm
  results-heart-rate-waveforms.png    Fig. 11: p, q, R, C of the active segment at t = 0, 12, 26 min (alpha_dys = 0)
  results-heart-rate-slow.png         Fig. 12: mean pressure, radii, NO, ROS over t (alpha_dys = 0)
  results-heart-rate-dysfunction-waveforms.png  Fig. 13: radius and WSS waveforms for alpha_dys = 0, 0.5, 0.9
  results-heart-rate-dysfunction.png  Fig. 14: N_e, lambda_a, radius, TAWSS over t for alpha_dys = 0, 0.5, 0.9
  results-heart-rate-pressure-radius.png       Fig. 15: p-r from the unloaded state to the mean pressure

and prints a markdown summary of the numbers quoted in docs/results.md. With --compare OTHER_DIR (e.g. the
--full results of the same studies) also

  results-table-vs-full.png           slow-time series of both runs of every study present in both

Usage: pipelines/plot_results.py RESULTS_DIR [FIG_DIR] [--compare OTHER_DIR]
       (FIG_DIR default: RESULTS_DIR/figures)
Needs Debian's python3-matplotlib, python3-h5py, python3-numpy: run with /usr/bin/python3.
"""
import json
import math
import os
import sys

import h5py
import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SAMPLE_TIMES_MIN = [0, 12, 26]  # the paper's t-bar of Fig. 10-13
RATE_COLORS = ["tab:blue", "tab:orange", "tab:red"]
ALPHAS = [("heart-rate-healthy", 0.0, "tab:green"), ("heart-rate-mild", 0.5, "tab:orange"),
          ("heart-rate-severe", 0.9, "tab:red")]


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


class Run:
    """One results.h5: slow series of the first active segment, fast waveforms, parameters."""

    def __init__(self, path):
        with h5py.File(path, "r") as f:
            self.name = text(f.attrs["scenario"])
            self.complete = float(f.attrs["complete"]) == 1.0
            self.tau_b = float(f.attrs["tau_b_Pa"])
            # /parameters/json (always written); the attribute of the same name only when it fits (64 KiB)
            self.params = json.loads(text(f["parameters/json"][()] if "parameters" in f else f.attrs["parameters_json"]))
            slow = f["slow"]
            self.t = slow["t_min"][:]
            self.rate = slow["heart_rate_bpm"][:]
            self.iterations = slow["iterations"][:]
            self.segments = [k for k in slow if isinstance(slow[k], h5py.Group)]
            self.active = self.segments[0]
            self.slow = {k: slow[self.active][k][:] for k in slow[self.active]}
            self.fast = {}
            for step in f["fast"]:
                g = f["fast"][step]
                k = int(step.split("_")[1])
                self.fast[k] = {"t_s": g["t_s"][:]}
                for seg in g:
                    if isinstance(g[seg], h5py.Group):
                        self.fast[k][seg] = {q: g[seg][q][:] for q in g[seg]}

    def step_at(self, t_min):
        return int(np.argmin(np.abs(self.t - t_min)))

    def area_cm2(self, k, p_mmHg):
        """Eq. 27 lumen area of slow step k at pressure p."""
        s = self.slow
        a, b, c, d = s["surrogate_a_cm2"][k], s["surrogate_b"][k], s["surrogate_c_mmHg"][k], s["surrogate_d_cm2"][k]
        return a / (1.0 + np.exp(-b * (np.asarray(p_mmHg) / c - 1.0))) + d

    def radius_mm(self, k, p_mmHg):
        return np.sqrt(np.maximum(self.area_cm2(k, p_mmHg), 0.0) * 100.0 / math.pi)

    def one_beat(self, k, seg, key, window_s=None):
        """Fast-time series of step k from the start of the physical beats, over window_s (default: all)."""
        fs = self.fast[k]
        dt = fs["t_s"] - fs["t_s"][0]
        y = fs[seg][key]
        if window_s is not None:
            m = dt <= window_s + 1e-12
            return dt[m], y[m]
        return dt, y


def load_runs(results_dir):
    runs = {}
    for name in sorted(os.listdir(results_dir)):
        path = os.path.join(results_dir, name, "results.h5")
        if os.path.isfile(path):
            r = Run(path)
            runs[r.name] = r
    return runs


def inflow(t_s, rate_bpm, stroke_volume_mL):
    """Eq. 31: Q_h = 2 f V (1 - cos(4 pi f t)) in the first half of each beat, 0 after."""
    f = rate_bpm / 60.0
    tau = np.mod(t_s, 1.0 / f)
    q = 2.0 * f * stroke_volume_mL * (1.0 - np.cos(4.0 * math.pi * f * tau))
    return np.where(tau < 0.5 / f, q, 0.0)


def save(fig, fig_dir, name):
    fig.tight_layout()
    path = os.path.join(fig_dir, name)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"wrote {path}", file=sys.stderr)


def plot_basal(r, fig_dir):
    fig, axs = plt.subplots(2, 2, figsize=(10, 6.5))
    fs = r.fast[0]
    dt = fs["t_s"] - fs["t_s"][0]
    segs = [s for s in fs if s != "t_s"]
    order = [s for s in ("upstream", r.active, "downstream") if s in segs] + [s for s in segs if s not in
                                                                               ("upstream", r.active, "downstream")]
    for s in order:
        axs[0, 0].plot(dt, fs[s]["p_mmHg"], label=s)
        axs[0, 1].plot(dt, fs[s]["q_mL_per_s"], label=s)
    axs[1, 0].plot(dt, fs[r.active]["r_mm"], "k")
    axs[1, 1].plot(dt, fs[r.active]["tau_Pa"], "k")
    axs[1, 1].axhline(r.tau_b, color="tab:red", ls="--", lw=1, label=f"TAWSS = $\\bar\\tau_b$ = {r.tau_b:.4f} Pa")
    axs[0, 0].set_ylabel("mean segment pressure $p_s$ [mmHg]")
    axs[0, 1].set_ylabel("mean segment flow $q_s$ [mL/s]")
    axs[1, 0].set_ylabel(f"lumen radius $r_S$ ({r.active}) [mm]")
    axs[1, 1].set_ylabel(f"wall shear stress $\\tau_S$ ({r.active}) [Pa]")
    for ax in axs.flat:
        ax.set_xlabel("$t_h - \\bar t$ [s] (physical beats)")
        ax.grid(alpha=0.3)
    axs[0, 0].legend(fontsize=8)
    axs[1, 1].legend(fontsize=8)
    fig.suptitle("Basal state, uniform $\\lambda_a = \\lambda_b$ (Fig. 5c analogue)")
    save(fig, fig_dir, "results-basal-waveforms.png")


def plot_ramps(up, down, fig_dir):
    fig, axs = plt.subplots(2, 3, figsize=(13, 7))
    for r, col, lab in ((up, "tab:red", "TAWSS +50 %"), (down, "tab:blue", "TAWSS -50 %")):
        if r is None:
            continue
        s = r.slow
        axs[0, 0].plot(r.t, s["tawss_Pa"] / r.tau_b, color=col, label=lab)
        axs[0, 1].plot(r.t, s["no_endothelial_ratio"], color=col, label=f"{lab}: $C_{{NO,e}}/C_{{NO}}^b$")
        axs[0, 1].plot(r.t, s["no_media_mean_ratio"], color=col, ls="--", label=f"{lab}: media mean")
        axs[0, 2].plot(r.t, s["ros_media_mean_ratio"], color=col, label=lab)
        axs[1, 0].plot(r.t, s["lambda_a_media_mean"], color=col, label=lab)
        axs[1, 1].plot(r.t, s["r_unloaded_mm"], color=col, label=f"{lab}: unloaded")
        axs[1, 1].plot(r.t, s["r_mean_mm"], color=col, ls="--", label=f"{lab}: at the mean pressure")
        axs[1, 2].plot(r.t, s["p_mean_mmHg"], color=col, label=lab)
    labels = ["prescribed TAWSS / $\\bar\\tau_b$", "NO / $C_{NO}^b$", "ROS media mean / $C_{ROS}^b$",
              "media mean $\\lambda_a$", "lumen radius [mm]", "mean pressure [mmHg] (network, passive)"]
    for ax, lab in zip(axs.flat, labels):
        ax.set_xlabel("slow time t [min]")
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("Local model alone under a TAWSS ramp over 2 min (Sect. 3.1, Fig. 7 analogue)")
    save(fig, fig_dir, "results-tawss-ramps.png")

    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    p = np.linspace(0, 200, 201)
    ref = up or down
    ax.plot(ref.radius_mm(0, p), p, "k", label="t = 0 (basal)")
    for r, cmap, lab in ((up, plt.cm.Reds, "+50 %"), (down, plt.cm.Blues, "-50 %")):
        if r is None:
            continue
        times = [2, 5, 10, r.t[-1]]
        for i, tm in enumerate(times):
            k = r.step_at(tm)
            ax.plot(r.radius_mm(k, p), p, color=cmap(0.4 + 0.6 * i / (len(times) - 1)),
                    label=f"{lab}, t = {r.t[k]:g} min")
    ax.set_xlabel("lumen radius $(A/\\pi)^{1/2}$ [mm]")
    ax.set_ylabel("lumen pressure [mmHg]")
    ax.set_title("Pressure-radius law (Eq. 27) along the TAWSS ramps")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    save(fig, fig_dir, "results-tawss-ramps-pressure-radius.png")


def plot_calcification(basal, calc, noreg, fig_dir):
    cases = [(basal, "healthy (basal)", "k"), (calc, "calcified, tone regulation", "tab:red"),
             (noreg, "calcified, no regulation ($\\lambda_a = \\lambda_b$)", "tab:blue")]
    cases = [c for c in cases if c[0] is not None]
    fig, axs = plt.subplots(1, 3, figsize=(14, 4.6))
    p = np.linspace(0, 200, 201)
    for r, lab, col in cases:
        axs[0].plot(r.radius_mm(0, p), p, color=col, label=lab)
        dt, pp = r.one_beat(0, r.active, "p_mmHg", 1.0)
        axs[0].plot(r.radius_mm(0, [pp.min(), pp.max()]), [pp.min(), pp.max()], "o", color=col, ms=5)
        pp_s = r.slow["pulse_pressure_mmHg"][0]
        axs[1].plot(dt, pp, color=col, label=f"{lab}: pulse pressure {pp_s:.1f} mmHg")
        dt, tt = r.one_beat(0, r.active, "tau_Pa", 1.0)
        axs[2].plot(dt, tt, color=col, label=f"{lab}: TAWSS {r.slow['tawss_Pa'][0]:.3f} Pa")
    axs[0].set_xlabel("lumen radius $(A/\\pi)^{1/2}$ [mm]")
    axs[0].set_ylabel("lumen pressure [mmHg]")
    axs[0].set_title("pressure-radius at equilibrium (dots: diastole, systole)", fontsize=9)
    axs[1].set_ylabel("pressure $p_S$ [mmHg]")
    axs[2].set_ylabel("wall shear stress $\\tau_S$ [Pa]")
    for ax in axs[1:]:
        ax.set_xlabel("$t_h - \\bar t$ [s]")
    for ax in axs:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("Calcified media: equilibrium with and without tone regulation (Sect. 3.2, Fig. 9 analogue)")
    save(fig, fig_dir, "results-calcification.png")


def plot_heart_rate(hr, fig_dir):
    healthy = hr.get(0.0)
    ref = healthy or next(iter(hr.values()))
    sv = ref.params["heart"]["stroke_volume_mL"]
    fig, axs = plt.subplots(1, 2, figsize=(11, 4))
    axs[0].plot(ref.t, ref.rate, "k")
    axs[0].set_xlabel("slow time t [min]")
    axs[0].set_ylabel("heart rate $f_h$ [bpm]")
    ts = np.linspace(0, 1, 1001)
    for tm, col in zip(SAMPLE_TIMES_MIN, RATE_COLORS):
        k = ref.step_at(tm)
        axs[1].plot(ts, inflow(ts, ref.rate[k], sv), color=col, label=f"t = {tm} min, {ref.rate[k]:.0f} bpm")
        axs[0].plot(ref.t[k], ref.rate[k], "o", color=col)
    axs[1].set_xlabel("$t_h - \\bar t$ [s]")
    axs[1].set_ylabel("heart inflow $Q_h$ [mL/s] (Eq. 31, stroke volume held)")
    for ax in axs:
        ax.grid(alpha=0.3)
    axs[1].legend(fontsize=8)
    fig.suptitle("Heart-rate schedule (Sect. 3.3, Fig. 10 analogue)")
    save(fig, fig_dir, "results-heart-rate-schedule.png")

    if healthy is not None:
        r = healthy
        fig, axs = plt.subplots(2, 2, figsize=(10, 7))
        for tm, col in zip(SAMPLE_TIMES_MIN, RATE_COLORS):
            k = r.step_at(tm)
            for ax, key in zip(axs.flat, ("p_mmHg", "q_mL_per_s", "R_mmHg_s_per_mL", "C_mL_per_mmHg")):
                dt, y = r.one_beat(k, r.active, key, 1.0)
                ax.plot(dt, y, color=col, label=f"t = {tm} min ({r.rate[k]:.0f} bpm)")
        for ax, lab in zip(axs.flat, ("pressure $p_S$ [mmHg]", "flow $q_S$ [mL/s]", "resistance $R_S$ [mmHg s/mL]",
                                      "compliance $C_S$ [mL/mmHg]")):
            ax.set_xlabel("$t_h - \\bar t$ [s]")
            ax.set_ylabel(lab)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
        fig.suptitle("Segment of interest at three heart rates, responsive endothelium (Fig. 11 analogue)")
        save(fig, fig_dir, "results-heart-rate-waveforms.png")

        fig, axs = plt.subplots(2, 2, figsize=(10, 7))
        s = r.slow
        axs[0, 0].plot(r.t, s["p_mean_mmHg"], "k")
        axs[0, 0].set_ylabel("cycle-mean pressure $p_S$ [mmHg]")
        axs[0, 1].plot(r.t, s["r_mean_mm"], "k", label="loaded, at the mean pressure")
        axs[0, 1].plot(r.t, s["r_unloaded_mm"], "k--", label="unloaded")
        axs[0, 1].set_ylabel("lumen radius [mm]")
        axs[1, 0].plot(r.t, s["no_endothelial_ratio"], "k", label="endothelial $C_{NO,e}$")
        axs[1, 0].plot(r.t, s["no_media_mean_ratio"], "k--", label="media mean")
        axs[1, 0].set_ylabel("NO / $C_{NO}^b$")
        axs[1, 1].plot(r.t, s["ros_media_mean_ratio"], "k")
        axs[1, 1].set_ylabel("ROS media mean / $C_{ROS}^b$")
        for ax in axs.flat:
            ax.set_xlabel("slow time t [min]")
            ax.grid(alpha=0.3)
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=8)
        fig.suptitle("Slow-time adaptation, responsive endothelium (Fig. 12 analogue)")
        save(fig, fig_dir, "results-heart-rate-slow.png")

    fig, axs = plt.subplots(3, 2, figsize=(10, 10))
    for (name, alpha, col) in ALPHAS:
        r = hr.get(alpha)
        if r is None:
            continue
        for row, (tm, ls) in enumerate(zip(SAMPLE_TIMES_MIN, ("-", "-", "-"))):
            k = r.step_at(tm)
            dt, y = r.one_beat(k, r.active, "r_mm", 1.0)
            axs[row, 0].plot(dt, y, color=col, ls=ls, label=f"$\\alpha_{{dys}}$ = {alpha}")
            dt, y = r.one_beat(k, r.active, "tau_Pa", 1.0)
            axs[row, 1].plot(dt, y, color=col, ls=ls, label=f"$\\alpha_{{dys}}$ = {alpha}")
            axs[row, 0].set_title(f"t = {tm} min ({r.rate[k]:.0f} bpm)", fontsize=9)
            axs[row, 1].set_title(f"t = {tm} min ({r.rate[k]:.0f} bpm)", fontsize=9)
    for ax in axs[:, 0]:
        ax.set_ylabel("lumen radius $r_S$ [mm]")
    for ax in axs[:, 1]:
        ax.set_ylabel("wall shear stress $\\tau_S$ [Pa]")
    for ax in axs.flat:
        ax.set_xlabel("$t_h - \\bar t$ [s]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("Radius and WSS with endothelial dysfunction (Fig. 13 analogue)")
    save(fig, fig_dir, "results-heart-rate-dysfunction-waveforms.png")

    fig, axs = plt.subplots(2, 2, figsize=(10, 7))
    for (name, alpha, col) in ALPHAS:
        r = hr.get(alpha)
        if r is None:
            continue
        s = r.slow
        lab = f"$\\alpha_{{dys}}$ = {alpha}"
        axs[0, 0].plot(r.t, s["no_endothelial_ratio"], color=col, label=lab)
        axs[0, 1].plot(r.t, s["lambda_a_media_mean"], color=col, label=lab)
        axs[1, 0].plot(r.t, s["r_mean_mm"], color=col, label=lab)
        axs[1, 1].plot(r.t, s["tawss_Pa"], color=col,
                       label=f"{lab}: {100 * (s['tawss_Pa'][-1] / r.tau_b - 1):+.1f} % at {r.t[-1]:g} min")
    for ax, lab in zip(axs.flat, ("endothelial NO $C_{NO,e}/C_{NO}^b$", "media mean $\\lambda_a$",
                                  "lumen radius at the mean pressure [mm]", "TAWSS $\\bar\\tau_S$ [Pa]")):
        ax.set_xlabel("slow time t [min]")
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("Heart rate 60 -> 180 bpm with endothelial dysfunction (Fig. 14 analogue)")
    save(fig, fig_dir, "results-heart-rate-dysfunction.png")

    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    for (name, alpha, col) in ALPHAS:
        r = hr.get(alpha)
        if r is None:
            continue
        for tm, ls in zip(SAMPLE_TIMES_MIN, (":", "--", "-")):
            k = r.step_at(tm)
            p = np.linspace(0, r.slow["p_mean_mmHg"][k], 200)
            ax.plot(r.radius_mm(k, p), p, color=col, ls=ls,
                    label=f"$\\alpha_{{dys}}$ = {alpha}, t = {tm} min ({r.rate[k]:.0f} bpm)")
    ax.set_xlabel("lumen radius $(A/\\pi)^{1/2}$ [mm]")
    ax.set_ylabel("lumen pressure [mmHg]")
    ax.set_title("From the unloaded state to the cycle-mean pressure (Fig. 15 analogue)", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=6)
    save(fig, fig_dir, "results-heart-rate-pressure-radius.png")


def plot_compare(runs, other, fig_dir, label="table", other_label="full FE"):
    """The slow series of the same studies from two runs (table path vs full path)."""
    names = [n for n in ("tawss-ramp-up", "tawss-ramp-down", "heart-rate-healthy", "heart-rate-mild",
                         "heart-rate-severe") if n in runs and n in other]
    if not names:
        print("plot_results.py: --compare: no study in both directories", file=sys.stderr)
        return
    keys = [("tawss_Pa", "TAWSS [Pa]"), ("no_media_mean_ratio", "NO media mean / $C_{NO}^b$"),
            ("lambda_a_media_mean", "media mean $\\lambda_a$"), ("r_mean_mm", "radius at mean pressure [mm]")]
    fig, axs = plt.subplots(len(keys), len(names), figsize=(max(3.2 * len(names), 7.0), 2.4 * len(keys)), squeeze=False)
    for j, n in enumerate(names):
        for i, (k, lab) in enumerate(keys):
            ax = axs[i, j]
            ax.plot(runs[n].t, runs[n].slow[k], "k-", lw=1.5, label=label)
            ax.plot(other[n].t, other[n].slow[k], "r--", lw=1.2, label=other_label)
            if i == 0:
                ax.set_title(n, fontsize=9)
            if j == 0:
                ax.set_ylabel(lab, fontsize=8)
            if i == len(keys) - 1:
                ax.set_xlabel("t [min]")
            ax.grid(alpha=0.3)
            ax.tick_params(labelsize=7)
    axs[0, 0].legend(fontsize=7)
    fig.suptitle(f"The same studies on the {label} path and the {other_label} path")
    save(fig, fig_dir, "results-table-vs-full.png")


def pct(x, ref):
    return 100.0 * (x / ref - 1.0)


def summary(runs):
    """Markdown lines with the numbers docs/results.md quotes."""
    out = ["| study | quantity | value |", "|---|---|---|"]
    for name, r in runs.items():
        if not r.complete:
            out.append(f"| {name} | INCOMPLETE | |")
    b = runs.get("basal")
    if b:
        s = b.slow
        out += [f"| basal | tau_b | {b.tau_b:.6g} Pa |",
                f"| basal | TAWSS / tau_b - 1 | {s['tawss_Pa'][0] / b.tau_b - 1:.2e} |",
                f"| basal | lambda_a media mean - lambda_b | {s['lambda_a_media_mean'][0] - 0.75:.2e} |",
                f"| basal | N_e - 1, NO media - 1, ROS media - 1 | {s['no_endothelial_ratio'][0] - 1:.2e}, "
                f"{s['no_media_mean_ratio'][0] - 1:.2e}, {s['ros_media_mean_ratio'][0] - 1:.2e} |",
                f"| basal | p_mean, pulse pressure | {s['p_mean_mmHg'][0]:.2f} mmHg, {s['pulse_pressure_mmHg'][0]:.2f} mmHg |",
                f"| basal | r_mean, r_unloaded | {s['r_mean_mm'][0]:.4f} mm, {s['r_unloaded_mm'][0]:.4f} mm |"]
        for cname in ("calcification", "calcification-no-regulation"):
            c = runs.get(cname)
            if c:
                cs = c.slow
                out += [f"| {cname} | pulse pressure | {cs['pulse_pressure_mmHg'][0]:.2f} mmHg "
                        f"({pct(cs['pulse_pressure_mmHg'][0], s['pulse_pressure_mmHg'][0]):+.1f} %) |",
                        f"| {cname} | TAWSS | {cs['tawss_Pa'][0]:.4f} Pa ({pct(cs['tawss_Pa'][0], s['tawss_Pa'][0]):+.1f} %) |",
                        f"| {cname} | lambda_a media mean, N_e | {cs['lambda_a_media_mean'][0]:.4f}, "
                        f"{cs['no_endothelial_ratio'][0]:.4f} |",
                        f"| {cname} | r_mean | {cs['r_mean_mm'][0]:.4f} mm ({pct(cs['r_mean_mm'][0], s['r_mean_mm'][0]):+.1f} %) |",
                        f"| {cname} | iterations | {int(c.iterations[0])} |"]
    for name in ("tawss-ramp-up", "tawss-ramp-down"):
        r = runs.get(name)
        if r:
            s = r.slow
            for tm in (2, 5, 15, r.t[-1]):
                k = r.step_at(tm)
                out.append(f"| {name} | t = {r.t[k]:g} min: N_e, NO media, ROS media, lambda_a, r_unloaded | "
                           f"{s['no_endothelial_ratio'][k]:.4f}, {s['no_media_mean_ratio'][k]:.4f}, "
                           f"{s['ros_media_mean_ratio'][k]:.4f}, {s['lambda_a_media_mean'][k]:.4f}, "
                           f"{s['r_unloaded_mm'][k]:.4f} mm |")
    for name, alpha, _ in ALPHAS:
        r = runs.get(name)
        if r:
            s = r.slow
            for tm in (12, 26, r.t[-1]):
                k = r.step_at(tm)
                out.append(f"| {name} | t = {r.t[k]:g} min ({r.rate[k]:.0f} bpm): TAWSS, N_e, lambda_a, r_mean, p_mean | "
                           f"{s['tawss_Pa'][k]:.4f} Pa ({pct(s['tawss_Pa'][k], r.tau_b):+.1f} %), "
                           f"{s['no_endothelial_ratio'][k]:.4f}, {s['lambda_a_media_mean'][k]:.4f}, "
                           f"{s['r_mean_mm'][k]:.3f} mm, {s['p_mean_mmHg'][k]:.1f} mmHg |")
            out.append(f"| {name} | iterations per step (max, total) | {int(r.iterations.max())}, "
                       f"{int(r.iterations.sum())} |")
    return "\n".join(out)


def main():
    if len(sys.argv) < 2 or sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        sys.exit(0 if len(sys.argv) > 1 else 2)
    args = sys.argv[1:]
    compare = None
    if "--compare" in args:
        i = args.index("--compare")
        if i + 1 >= len(args):
            print("plot_results.py: --compare needs a directory", file=sys.stderr)
            sys.exit(2)
        compare = args[i + 1]
        del args[i:i + 2]
    results_dir = args[0]
    fig_dir = args[1] if len(args) > 1 else os.path.join(results_dir, "figures")
    if not os.path.isdir(results_dir):
        print(f"plot_results.py: '{results_dir}' is not a directory", file=sys.stderr)
        sys.exit(2)
    os.makedirs(fig_dir, exist_ok=True)
    runs = load_runs(results_dir)
    if not runs:
        print(f"plot_results.py: no <scenario>/results.h5 under '{results_dir}'", file=sys.stderr)
        sys.exit(2)
    for r in runs.values():
        if "surrogate_a_cm2" not in r.slow:
            print(f"plot_results.py: {r.name}: results.h5 has no surrogate coefficients (written by an older "
                  "vasotone); rerun it", file=sys.stderr)
            sys.exit(2)
    g = runs.get
    if g("basal"):
        plot_basal(g("basal"), fig_dir)
    else:
        print("plot_results.py: no basal run, skipping Fig. 5", file=sys.stderr)
    if g("tawss-ramp-up") or g("tawss-ramp-down"):
        plot_ramps(g("tawss-ramp-up"), g("tawss-ramp-down"), fig_dir)
    if g("calcification") or g("calcification-no-regulation"):
        plot_calcification(g("basal"), g("calcification"), g("calcification-no-regulation"), fig_dir)
    hr = {alpha: g(name) for name, alpha, _ in ALPHAS if g(name)}
    if hr:
        plot_heart_rate(hr, fig_dir)
    if compare:
        plot_compare(runs, load_runs(compare), fig_dir)
    print(summary(runs))


if __name__ == "__main__":
    main()
