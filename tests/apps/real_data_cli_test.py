#!/usr/bin/python3
"""`hapnav run` and `hapnav compare` on scenarios built from the real files in ../shared/data/real.

usage: real_data_cli_test.py HAPNAV SCENARIO REAL_DATA_DIR
Exits 77 (ctest: skipped) with a message when REAL_DATA_DIR is absent, as in a user's clone.
"""
import csv
import json
import math
import os
import re
import subprocess
import sys
import tempfile


def check(cond, message):
    if not cond:
        raise SystemExit("FAIL: " + message)


def main():
    hapnav, scenario, real_dir = sys.argv[1:4]
    if not os.path.isdir(real_dir):
        print(f"SKIP: real data not present: {real_dir}")
        sys.exit(77)
    with tempfile.TemporaryDirectory() as tmp:
        for command in ["run", "compare"]:
            out = os.path.join(tmp, command)
            r = subprocess.run([hapnav, command, scenario, "--out", out], capture_output=True, text=True, timeout=600)
            check(r.returncode == 0, f"{command}: exit {r.returncode}: {r.stderr}")
            for name in ["ticks.csv", "summary.json", "forces.png"]:
                check(os.path.getsize(os.path.join(out, name)) > 0, f"{command}: {name} missing or empty")
            summary = json.load(open(os.path.join(out, "summary.json")))
            # Both scenarios drive the tool into the untouchable tissue: the monitor must see it.
            check(summary["contact_count"] >= 1, f"{command}: no contact recorded")
            check(summary["untouchable_lipschitz"] >= 1.0, f"{command}: Lipschitz bound below 1")
            with open(os.path.join(out, "ticks.csv"), newline="") as f:
                rows = csv.reader(f)
                header = next(rows)
                force_cols = [i for i, h in enumerate(header) if h.endswith(("_fx", "_fy", "_fz"))]
                check(force_cols, f"{command}: no force columns")
                for row in rows:
                    check(all(math.isfinite(float(row[i])) for i in force_cols), f"{command}: non-finite force at t={row[0]}")
            peaks = {m["model"]: m["peak_N"] for m in summary["models"]}
            check(peaks.get("max_normal", 0) > 0, f"{command}: max_normal never felt the tissue")
        check_every_contact_felt(hapnav, scenario, tmp)
    print("ok")


def check_every_contact_felt(hapnav, scenario, tmp):
    """Issue 12's rule on real data: with satellites dense enough to leave no gap (128 Fibonacci
    satellites on the 2 mm aura) and with the gap-free continuous aura, no tick in contact with
    the untouchable tissue goes unfelt (force below half of g(m + δ + d))."""
    here = os.path.dirname(os.path.abspath(scenario))
    with open(scenario) as f:
        text = f.read()
    # The copy lives in tmp: its file paths are made absolute.
    text = re.sub(r"(\b(?:urdf|file): )(\S+)", lambda m: m.group(1) + os.path.normpath(os.path.join(here, m.group(2))), text)
    text = re.sub(r"layout: \S+", "layout: fibonacci\n  satellites: 128", text)
    text = re.sub(r"models: \[[^]]*\]", "models: [max_normal, continuous_aura]", text)
    dense = os.path.join(tmp, "dense.yaml")
    with open(dense, "w") as f:
        f.write(text)
    out = os.path.join(tmp, "dense")
    r = subprocess.run([hapnav, "run", dense, "--out", out, "--no-plot"], capture_output=True, text=True, timeout=600)
    check(r.returncode == 0, f"dense run: exit {r.returncode}: {r.stderr}")
    summary = json.load(open(os.path.join(out, "summary.json")))
    for m in summary["models"]:
        check(m["contact_ticks"] > 0, f"dense run: {m['model']}: no tick in contact")
        check(m["unfelt_contact_ticks"] == 0,
              f"dense run: {m['model']}: {m['unfelt_contact_ticks']} of {m['contact_ticks']} contact ticks unfelt")
        check(m["peak_N"] > 0, f"dense run: {m['model']} never felt the tissue")


if __name__ == "__main__":
    main()
