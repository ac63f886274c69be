#!/usr/bin/env python3
"""The systemic study's cost against the number of active segments (issue 26 item 5, docs/benchmarks.md).

Writes pipelines/studies/systemic.toml's study with N active vessels of systemic-77.json, every one with the
abdominal-aorta preset (so that the shipped table answers all of them and they share one loaded table), each
with the file's vessel_length, and the same network, schedule and integration; optionally runs each with
/usr/bin/time and prints wall, CPU and peak memory.

  /usr/bin/python3 pipelines/systemic_scaling.py OUT_DIR [--counts 1,2,4,8,16,32] [--run build/vasotone]
                                                 [--set KEY=VALUE ...] [--repeats K]
"""
import argparse
import json
import os
import re
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
NETWORK = os.path.join(ROOT, "pipelines", "networks", "systemic-77.json")
STUDY = os.path.join(ROOT, "pipelines", "studies", "systemic.toml")
PRESET = os.path.join(ROOT, "pipelines", "arteries", "abdominal-aorta.toml")
# The six vessels of the systemic study first, then the large arteries of the file from the heart outwards.
ORDER = ["aorta_abdominal_4", "carotid_common_left", "carotid_common_right", "femoral_left_1", "femoral_right_1",
         "iliac_external_left", "aorta_arch_3", "aorta_thoracic_5", "aorta_abdominal_5",
         "iliac_common_left", "iliac_common_right", "iliac_external_right", "brachiocephalic",
         "subclavian_left_2", "subclavian_right_2", "axillary_left", "axillary_right", "brachial_left",
         "brachial_right", "carotid_internal_left", "carotid_internal_right", "carotid_external_left",
         "carotid_external_right", "vertebral_left", "vertebral_right", "renal_left", "renal_right",
         "mesenteric_superior", "celiac", "hepatic_common", "splenic_2", "popliteal_left_1", "popliteal_right_1",
         "aorta_ascending"]  # last: with it among 8 vessels the periodic solve did not converge at 120 bpm


def study_text(count, lengths):
    """The [scenario], [integration] and [network] of systemic.toml with `count` active vessels."""
    head = []
    with open(STUDY) as f:
        for line in f:
            if line.startswith("[network.segments."):
                break
            if line.startswith("#"):
                continue
            head.append(line)
    text = "".join(head).replace('"../networks/systemic-77.json"', json.dumps(NETWORK))
    text = re.sub(r'name = "systemic"', f'name = "systemic-{count}"', text)
    for name in ORDER[:count]:
        text += (f"\n[network.segments.{name}]\nactive = true\nlength_cm = {lengths[name]!r}\n"
                 f"local = {json.dumps(PRESET)}\n")
    return text


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("--counts", default="1,2,4,8,16,32")
    ap.add_argument("--run", help="the vasotone executable: run each study and time it")
    ap.add_argument("--set", action="append", default=[], help="passed to vasotone run")
    ap.add_argument("--repeats", type=int, default=1)
    a = ap.parse_args()
    with open(NETWORK) as f:
        lengths = {v["vessel_name"]: v["vessel_length"] for v in json.load(f)["vessels"]}
    os.makedirs(a.out, exist_ok=True)
    counts = [int(c) for c in a.counts.split(",")]
    if max(counts) > len(ORDER):
        sys.exit(f"at most {len(ORDER)} active vessels")
    print("active | wall s | user s | sys s | maxrss MiB | slow steps | evaluations | load (1 min)")
    for n in counts:
        path = os.path.join(a.out, f"systemic-{n}.toml")
        with open(path, "w") as f:
            f.write(study_text(n, lengths))
        if not a.run:
            continue
        for _ in range(a.repeats):
            res = os.path.join(a.out, f"run-{n}")
            cmd = ["/usr/bin/time", "-f", "%e %U %S %M", a.run, "run", path, "--fallback", "error", "--json",
                   "--out", res] + [x for s in a.set for x in ("--set", s)]
            load = os.getloadavg()[0]
            p = subprocess.run(cmd, capture_output=True, text=True)
            if p.returncode != 0:
                sys.exit(f"{path}: exit {p.returncode}: {p.stderr[-2000:]}")
            wall, user, sys_s, rss = p.stderr.strip().splitlines()[-1].split()
            steps = json.loads(p.stdout)["steps"]
            evals = sum(s.get("evaluations", 0) for s in steps)
            print(f"{n} | {wall} | {user} | {sys_s} | {int(rss) / 1024:.0f} | {len(steps)} | {evals} | {load:.1f}",
                  flush=True)


if __name__ == "__main__":
    main()
