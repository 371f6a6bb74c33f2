#!/usr/bin/python3
"""Command-line tests of `hapnav curve`: outputs, determinism, help and bad input.

usage: curve_cli_test.py HAPNAV CASE
"""
import csv
import os
import subprocess
import sys
import tempfile

MODELS = ["max_normal", "sum", "vps10", "mean", "surface_sum", "surface_mean", "tip_probe", "continuous_aura"]
METRICS = ["model", "count_spread", "shape_spread", "ripple", "jump_N_per_mm", "jitter_deg_per_mm",
           "onset_mm", "loop_energy_J", "peak_N"]


def run(hapnav, *args):
    return subprocess.run([hapnav, *args], capture_output=True, text=True, timeout=240)


def check(cond, message):
    if not cond:
        raise SystemExit("FAIL: " + message)


def default_run_writes_all_outputs(hapnav, tmp):
    out = os.path.join(tmp, "curve")
    r = run(hapnav, "curve", "--out", out)
    check(r.returncode == 0, f"exit {r.returncode}: {r.stderr}")
    for name in ["forces.csv", "metrics.csv", "forces.png"]:
        check(os.path.getsize(os.path.join(out, name)) > 0, name + " missing or empty")
        check(os.path.join(out, name) in r.stdout, "stdout does not say where " + name + " is")
    with open(os.path.join(out, "forces.csv"), newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    check(header[0] == "t", "first column is not t")
    for m in MODELS:
        for col in ["_fx", "_fy", "_fz", "_mag", "_contacts"]:
            check(m + col in header, "forces.csv lacks " + m + col)
    # Default: 5 mm/s from 6 mm above to 0.5 mm into the nerve, sampled at 1 kHz: 6.5 mm / 5 µm
    # steps + the start sample.
    check(len(rows) - 1 == 1301, f"{len(rows) - 1} samples, expected 1301")
    with open(os.path.join(out, "metrics.csv"), newline="") as f:
        metrics = list(csv.reader(f))
    check(metrics[0] == METRICS, "metrics.csv header " + ",".join(metrics[0]))
    check([row[0] for row in metrics[1:]] == MODELS, "metrics.csv rows are not one per model")
    with open(os.path.join(out, "forces.png"), "rb") as f:
        check(f.read(8) == b"\x89PNG\r\n\x1a\n", "forces.png is not a PNG")


def same_run_gives_same_bytes(hapnav, tmp):
    outs = []
    for name in ["a", "b"]:
        out = os.path.join(tmp, name)
        r = run(hapnav, "curve", "--region", "gap", "--no-plot", "--out", out)
        check(r.returncode == 0, r.stderr)
        outs.append(out)
    for name in ["forces.csv", "metrics.csv"]:
        with open(os.path.join(outs[0], name), "rb") as a, open(os.path.join(outs[1], name), "rb") as b:
            check(a.read() == b.read(), name + " differs between two identical runs")


def help_documents_flags(hapnav, tmp):
    r = run(hapnav, "curve", "--help")
    check(r.returncode == 0, "help exits " + str(r.returncode))
    for flag in ["--region", "--voxel-size", "--layout", "--satellites", "--aura", "--margin", "--stiffness",
                 "--models", "--out", "--speed", "--start", "--end", "--path", "--axis"]:
        check(flag in r.stdout, "--help does not document " + flag)
    r = run(hapnav)
    check(r.returncode == 2, "no subcommand should exit 2")


BAD = [
    (["--region", "torus"], "--region"),
    (["--voxel-size", "-1"], "--voxel-size"),
    (["--voxel-size", "nan"], "--voxel-size"),
    (["--voxel-size", "0.25"], "--voxel-size"),  # millimetres typed as metres: no voxel inside the region
    (["--voxel-size", "1e300"], "--voxel-size"),
    (["--satellites", "0", "--layout", "fibonacci"], "--satellites"),
    (["--satellites", "30"], "--satellites"),  # cube26 has exactly 26
    (["--aura", "-0.001"], "--aura"),
    (["--margin", "inf"], "--margin"),
    (["--stiffness", "0"], "--stiffness"),
    (["--models", "max_normal,magic"], "--models"),
    (["--layout", "cube27"], "--layout"),
    (["--speed", "0"], "--speed"),
    (["--start", "0,0"], "--start"),
    (["--start", "0,0,0.006", "--end", "0,0,0.006"], "--end"),
    (["--axis", "0,0,0"], "--axis"),
    (["--tool-radius", "abc"], "--tool-radius"),
    (["--tool-radius", "1e300"], "--tool-radius"),
    (["--tool-length", "45"], "--tool-length"),  # millimetres typed as metres
    (["--mapping-table", "0.001:0.5,0.0005:0.6"], "--mapping-table"),
]


def bad_flags_exit_2_and_write_nothing(hapnav, tmp):
    for args, flag in BAD:
        out = os.path.join(tmp, "bad")
        r = run(hapnav, "curve", "--no-plot", "--out", out, *args)
        check(r.returncode == 2, f"{args}: exit {r.returncode}, expected 2 ({r.stderr.strip()})")
        check(flag in r.stderr, f"{args}: message does not name {flag}: {r.stderr.strip()}")
        check(len(r.stderr.strip().splitlines()) <= 2, f"{args}: message is not short: {r.stderr}")
        leftovers = os.listdir(out) if os.path.isdir(out) else []
        check(not leftovers, f"{args}: left files behind: {leftovers}")


def unwritable_out_dir_exits_2(hapnav, tmp):
    blocker = os.path.join(tmp, "file")
    with open(blocker, "w") as f:
        f.write("not a directory")
    r = run(hapnav, "curve", "--no-plot", "--out", os.path.join(blocker, "sub"))
    check(r.returncode == 2, f"exit {r.returncode}")
    check("--out" in r.stderr, "message does not name --out: " + r.stderr)
    # An earlier run's outputs survive a failed run into the same directory.
    out = os.path.join(tmp, "keep")
    check(run(hapnav, "curve", "--no-plot", "--out", out).returncode == 0, "first run failed")
    with open(os.path.join(out, "forces.csv"), "rb") as f:
        before = f.read()
    r = run(hapnav, "curve", "--no-plot", "--out", out, "--region", "nowhere")
    check(r.returncode == 2, "bad region should exit 2")
    with open(os.path.join(out, "forces.csv"), "rb") as f:
        check(f.read() == before, "a failed run changed an earlier output")


def analytic_and_voxel_regions_run(hapnav, tmp):
    for region in ["plane", "sphere", "cylinder", "corner", "gap", "oblique"]:
        for voxel in ["0", "0.0005"]:
            out = os.path.join(tmp, region + voxel)
            r = run(hapnav, "curve", "--no-plot", "--region", region, "--voxel-size", voxel,
                    "--models", "max_normal,sum", "--out", out)
            check(r.returncode == 0, f"{region} {voxel}: {r.stderr}")
            with open(os.path.join(out, "metrics.csv"), newline="") as f:
                rows = list(csv.DictReader(f))
            peak = float(rows[0]["peak_N"])
            # Every default approach ends with the tool's surface inside the region, so the
            # paper's model must have felt it.
            check(peak > 0.0, f"{region} {voxel}: no force")


def main():
    hapnav, case = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory() as tmp:
        globals()[case](hapnav, tmp)
    print("ok", case)


if __name__ == "__main__":
    main()
