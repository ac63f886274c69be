#!/usr/bin/python3
"""Markdown tables of the indices of `vasotone sensitivity` analyses (docs/sensitivity.md).

Usage: pipelines/sensitivity/summarize.py DIR [DIR ...]   (each DIR holds the results.json of one analysis)
"""
import json
import os
import sys


def table(j):
    lines = [f"{j['runs']} runs (N = {j['base_samples']}), {j['failed_runs']} failed, {j['excluded_rows']} base rows "
             f"excluded, {j['wall_s']:.0f} s wall on {j['threads']} threads ({j['path']} path; "
             f"{j['runs_resumed']} runs resumed from the checkpoint)", ""]
    for o in j["outputs"]:
        lines += [f"**{o['name']}** = `{o['expression']}` [{o['units']}]: mean {o['mean']:.4g}, "
                  f"sd {o['variance'] ** 0.5:.3g}", "",
                  "| parameter | S1 | 95 % CI | ST | 95 % CI |", "|---|---|---|---|---|"]
        for i, p in enumerate(j["parameters"]):
            lines.append(f"| `{p}` | {o['S1'][i]:.3f} | [{o['S1_ci'][i][0]:.3f}, {o['S1_ci'][i][1]:.3f}] | "
                         f"{o['ST'][i]:.3f} | [{o['ST_ci'][i][0]:.3f}, {o['ST_ci'][i][1]:.3f}] |")
        lines.append("")
    return "\n".join(lines)


for d in sys.argv[1:]:
    with open(os.path.join(d, "results.json")) as f:
        j = json.load(f)
    print(f"### {os.path.basename(os.path.normpath(d))}\n")
    print(table(j))
