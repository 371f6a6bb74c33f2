#!/usr/bin/python3
"""Command-line tests of `hapnav run` and `hapnav compare`: outputs, determinism and bad input.

usage: run_cli_test.py HAPNAV SCENARIOS_DIR CASE
"""
import csv
import json
import os
import subprocess
import sys
import tempfile

MODELS = ["max_normal", "sum", "vps10", "mean", "surface_sum", "surface_mean", "tip_probe", "continuous_aura"]
BUNDLED = "facial_nerve_head_on.yaml"


def run(hapnav, *args, cwd=None, env=None):
    return subprocess.run([hapnav, *args], capture_output=True, text=True, timeout=240, cwd=cwd, env=env)


def check(cond, message):
    if not cond:
        raise SystemExit("FAIL: " + message)


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.reader(f))


def check_ticks(path, models):
    rows = read_csv(path)
    header = rows[0]
    check(header[0] == "t", "ticks.csv: first column is not t")
    check("tool_distance" in header, "ticks.csv lacks tool_distance")
    for m in models:
        for col in ["_fx", "_fy", "_fz", "_mag", "_contacts"]:
            check(m + col in header, "ticks.csv lacks " + m + col)
    # The approach is 6.75 mm at 5 mm/s, then the hold until the arm has settled (summary.json
    # "hold"), one row per 1 ms tick.
    with open(os.path.join(os.path.dirname(path), "summary.json")) as f:
        hold = json.load(f)["hold"]
    expected = round((6.75e-3 / 5e-3 + hold["hold_s"]) / 1e-3)
    check(len(rows) - 1 == expected, f"ticks.csv: {len(rows) - 1} rows, expected {expected}")
    for row in rows[1:]:
        check(len(row) == len(header), "ticks.csv: ragged row")
        [float(v) for v in row]  # every field is a number, as plot_forces.py reads them


def check_summary(path, models):
    with open(path) as f:
        s = json.load(f)
    check(s["scenario"] == "facial_nerve_head_on", "summary.json: scenario " + str(s["scenario"]))
    # The hold: at least the 0.05 s settle window, at most run.max_hold; the bundled arm settles.
    h = s["hold"]
    check(abs(h["trajectory_end_s"] - 6.75e-3 / 5e-3) < 1e-12, "summary.json: trajectory_end_s " + str(h))
    check(h["settled"] and 0.05 - 1e-12 <= h["hold_s"] <= h["max_hold_s"], "summary.json: hold " + str(h))
    check(h["final_distance_m"] <= h["settle_tolerance_m"], "summary.json: final distance " + str(h))
    check(s["ticks"] == round((h["trajectory_end_s"] + h["hold_s"]) / 1e-3), "summary.json: ticks " + str(s["ticks"]))
    check(s["trajectory_followed"] is True and s["tracking_error_max_mm"] <= s["tracking_tolerance_mm"],
          "summary.json: trajectory_followed")
    check([m["model"] for m in s["models"]] == models, "summary.json: models")
    for m in s["models"]:
        for key in ["jump_N_per_mm", "jitter_deg_per_mm", "onset_mm", "peak_N", "contact_ticks",
                    "unfelt_contact_ticks", "deepest_unfelt_m", "first_unfelt_s"]:
            check(key in m, "summary.json: model lacks " + key)
        check(0 <= m["unfelt_contact_ticks"] <= m["contact_ticks"] <= s["ticks"],
              "summary.json: unfelt_contact_ticks not within the ticks in contact")
        check((m["deepest_unfelt_m"] is None) == (m["unfelt_contact_ticks"] == 0), "summary.json: deepest_unfelt_m")
    check(s["contact_count"] == len(s["contacts"]), "summary.json: contact_count")
    check(any(c["tissue"] == "facial_nerve" for c in s["contacts"]), "summary.json: no facial_nerve contact")
    check(s["tracking"]["max_m"] < 0.5e-3, "summary.json: tracking error")


def check_unfelt_warnings(summary_path, stderr, command):
    """stderr holds one warning per model with unfelt contact ticks, naming it and its counts, and
    nothing else."""
    with open(summary_path) as f:
        s = json.load(f)
    expected = [f"hapnav {command}: warning: {m['model']}: {m['unfelt_contact_ticks']} of {m['contact_ticks']} ticks "
                "in contact with untouchable tissue unfelt" for m in s["models"] if m["unfelt_contact_ticks"] > 0]
    lines = stderr.splitlines()
    check(len(lines) == len(expected), f"{command}: {len(lines)} lines on stderr, expected {len(expected)} "
          f"unfelt-contact warnings: {stderr}")
    for line, start in zip(lines, expected):
        check(line.startswith(start) and "deepest unfelt" in line, f"{command}: warning '{line}', expected '{start}…'")
    return len(expected)


def check_png(path):
    with open(path, "rb") as f:
        check(f.read(8) == b"\x89PNG\r\n\x1a\n", path + " is not a PNG")


def run_writes_its_files(hapnav, scenarios, tmp):
    out = os.path.join(tmp, "run")
    r = run(hapnav, "run", os.path.join(scenarios, BUNDLED), "--out", out)
    check(r.returncode == 0, f"exit {r.returncode}: {r.stderr}")
    for name in ["ticks.csv", "summary.json", "forces.png"]:
        check(os.path.getsize(os.path.join(out, name)) > 0, name + " missing or empty")
        check(os.path.join(out, name) in r.stdout, "stdout does not say where " + name + " is")
    check_ticks(os.path.join(out, "ticks.csv"), MODELS)
    check_summary(os.path.join(out, "summary.json"), MODELS)
    check_png(os.path.join(out, "forces.png"))
    # stderr is not a terminal: no progress bar, only the unfelt-contact warnings.
    check_unfelt_warnings(os.path.join(out, "summary.json"), r.stderr, "run")
    check("unfelt ticks" in r.stdout, "the metrics table lacks the unfelt ticks: " + r.stdout)


def compare_writes_its_files(hapnav, scenarios, tmp):
    out = os.path.join(tmp, "compare")
    r = run(hapnav, "compare", os.path.join(scenarios, BUNDLED), "--out", out)
    check(r.returncode == 0, f"exit {r.returncode}: {r.stderr}")
    for name in ["metrics.csv", "summary.json", "ticks.csv", "forces.png"]:
        check(os.path.getsize(os.path.join(out, name)) > 0, name + " missing or empty")
    metrics = read_csv(os.path.join(out, "metrics.csv"))
    check(metrics[0] == ["model", "jump_N_per_mm", "jitter_deg_per_mm", "onset_mm", "peak_N", "contacts",
                         "contact_ticks", "unfelt_contact_ticks"],
          "metrics.csv header " + ",".join(metrics[0]))
    check([row[0] for row in metrics[1:]] == MODELS, "metrics.csv rows are not one per model")
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    check([(row[6], row[7]) for row in metrics[1:]] ==
          [(str(m["contact_ticks"]), str(m["unfelt_contact_ticks"])) for m in s["models"]],
          "metrics.csv and summary.json disagree on the unfelt contacts")
    check_unfelt_warnings(os.path.join(out, "summary.json"), r.stderr, "compare")
    check_png(os.path.join(out, "forces.png"))


def default_out_dir_is_the_scenarios(hapnav, scenarios, tmp):
    r = run(hapnav, "run", os.path.join(scenarios, BUNDLED), "--no-plot", cwd=tmp)
    check(r.returncode == 0, f"exit {r.returncode}: {r.stderr}")
    out = os.path.join(tmp, "out", "facial_nerve_head_on")
    for name in ["ticks.csv", "summary.json"]:
        check(os.path.isfile(os.path.join(out, name)), name + " not in output.dir")
    check(not os.path.exists(os.path.join(out, "forces.png")), "--no-plot drew forces.png")


def bad_scenario_exits_2_and_writes_nothing(hapnav, scenarios, tmp):
    with open(os.path.join(scenarios, BUNDLED)) as f:
        text = f.read()
    models = os.path.abspath(os.path.join(scenarios, "..", "models"))
    text = text.replace("../models", models).replace("  aura: 0.002\n", "  auro: 0.002\n")
    bad = os.path.join(tmp, "bad.yaml")
    with open(bad, "w") as f:
        f.write(text)
    line = next(i for i, l in enumerate(text.splitlines(), start=1) if "auro:" in l)
    for command in ["run", "compare"]:
        out = os.path.join(tmp, "out_" + command)
        r = run(hapnav, command, bad, "--out", out)
        check(r.returncode == 2, f"{command}: exit {r.returncode}, expected 2: {r.stderr}")
        check(f"bad.yaml:{line}:" in r.stderr and "haptics.auro" in r.stderr,
              f"{command}: message does not name file:line and key: {r.stderr}")
        check(not os.path.exists(out), f"{command}: wrote {out}")


def same_bytes_twice(hapnav, scenarios, tmp):
    outs = []
    for name in ["a", "b"]:
        out = os.path.join(tmp, name)
        r = run(hapnav, "run", os.path.join(scenarios, BUNDLED), "--no-plot", "--out", out)
        check(r.returncode == 0, r.stderr)
        outs.append(out)
    for name in ["ticks.csv", "summary.json"]:
        with open(os.path.join(outs[0], name), "rb") as a, open(os.path.join(outs[1], name), "rb") as b:
            check(a.read() == b.read(), name + " differs between two identical runs")


def shaft_scenario(scenarios, tmp, layout):
    """scenarios/shaft_on_trigeminal.yaml with `layout` (YAML lines under haptics) instead of its
    rings, and max_normal alone, written to tmp."""
    with open(os.path.join(scenarios, "shaft_on_trigeminal.yaml")) as f:
        text = f.read()
    models = os.path.abspath(os.path.join(scenarios, "..", "models"))
    rings = "  layout: rings\n  rings: 12\n  per_ring: 8\n"
    check(rings in text, "shaft_on_trigeminal.yaml no longer has its rings layout")
    text = text.replace("../models", models).replace(rings, layout + "  models: [max_normal]\n")
    path = os.path.join(tmp, "shaft_" + layout.split()[1] + ".yaml")
    with open(path, "w") as f:
        f.write(text)
    return path


def unfelt_contacts_warn(hapnav, scenarios, tmp):
    # cube26 has no satellite where the shaft meets the trigeminal nerve (17 mm up the 45 mm shaft;
    # tests/integration/unfelt_contacts_test.cc): every tick in contact is unfelt, and run says so.
    out = os.path.join(tmp, "cube26")
    r = run(hapnav, "run", shaft_scenario(scenarios, tmp, "  layout: cube26\n"), "--no-plot", "--out", out)
    check(r.returncode == 0, f"exit {r.returncode}: {r.stderr}")
    with open(os.path.join(out, "summary.json")) as f:
        m = json.load(f)["models"][0]
    check(m["model"] == "max_normal" and m["contact_ticks"] > 0, "summary.json: no contact: " + str(m))
    check(m["unfelt_contact_ticks"] == m["contact_ticks"], "summary.json: cube26 felt the shaft's contact: " + str(m))
    check(m["deepest_unfelt_m"] > 0 and m["first_unfelt_s"] > 0, "summary.json: deepest / first unfelt: " + str(m))
    check(check_unfelt_warnings(os.path.join(out, "summary.json"), r.stderr, "run") == 1, "no warning: " + r.stderr)
    check(f"{m['unfelt_contact_ticks']}/{m['contact_ticks']}" in r.stdout, "the table lacks the count: " + r.stdout)


def dense_layout_no_unfelt_warning(hapnav, scenarios, tmp):
    # 128 Fibonacci satellites cover the shaft: max_normal feels every tick in contact, no warning.
    out = os.path.join(tmp, "fibonacci")
    r = run(hapnav, "run", shaft_scenario(scenarios, tmp, "  layout: fibonacci\n  satellites: 128\n"), "--no-plot",
            "--out", out)
    check(r.returncode == 0, f"exit {r.returncode}: {r.stderr}")
    with open(os.path.join(out, "summary.json")) as f:
        m = json.load(f)["models"][0]
    check(m["contact_ticks"] > 0 and m["unfelt_contact_ticks"] == 0, "summary.json: " + str(m))
    check(m["deepest_unfelt_m"] is None and m["first_unfelt_s"] is None, "summary.json: " + str(m))
    check(r.stderr == "", "a warning without unfelt contacts: " + r.stderr)


def timings_change_no_output(hapnav, scenarios, tmp):
    # --timings prints each setup step's and the loop's wall-clock time after the summary, and
    # leaves every output file byte for byte as it is without the flag.
    scenario = os.path.join(scenarios, "facial_nerve_head_on.yaml")
    plain, timed = os.path.join(tmp, "plain"), os.path.join(tmp, "timed")
    r0 = run(hapnav, "run", scenario, "--out", plain, "--no-plot")
    r1 = run(hapnav, "run", scenario, "--out", timed, "--no-plot", "--timings")
    check(r0.returncode == 0 and r1.returncode == 0, f"exit {r0.returncode}, {r1.returncode}: {r1.stderr}")
    for name in ["ticks.csv", "summary.json"]:
        with open(os.path.join(plain, name), "rb") as a, open(os.path.join(timed, name), "rb") as b:
            check(a.read() == b.read(), f"{name} differs with --timings")
    check("timings" not in r0.stdout, "timings printed without --timings")
    lines = r1.stdout.splitlines()
    start = next((i for i, l in enumerate(lines) if l.startswith("timings (wall clock")), None)
    check(start is not None, f"no timings block: {r1.stdout}")
    setup = float(lines[start + 1].split()[1])
    steps = {}
    for line in lines[start + 2:]:
        if not line.startswith("    "):
            break
        name, seconds = line.strip().rsplit(None, 2)[0], float(line.split()[-2])
        steps[name] = seconds
    for step in ["scenario file", "robot microsurgery_arm.urdf: loading with its meshes", "mesh facial_nerve: loading",
                 "untouchable field of facial_nerve"]:
        check(step in steps, f"setup step '{step}' missing from {sorted(steps)}")
    check(all(s >= 0 for s in steps.values()), "a negative step time")
    # The steps follow one another: together they are the setup, to the printed millisecond.
    check(abs(sum(steps.values()) - setup) <= 1e-3 * (len(steps) + 1), f"steps sum {sum(steps.values())} != {setup}")
    loop = next(l for l in lines if l.startswith("  tick loop "))
    ticks = int(loop.split(" for ")[1].split()[0])
    summary = json.load(open(os.path.join(timed, "summary.json")))
    check(ticks == summary['ticks'], f"the loop's {ticks} ticks against the run's {summary['ticks']}")
    check("µs per tick" in loop and "× real time" in loop, loop)


def build_threads_change_no_output(hapnav, scenarios, tmp):
    # A volume's object fields are built on HAPNAV_BUILD_THREADS threads (all cores by default):
    # one thread or two give the same bytes, and --timings names the thread count.
    scenario = os.path.join(scenarios, "volume_only_vestibulocochlear.yaml")
    outs = {}
    for threads in ["1", "2"]:
        out = os.path.join(tmp, "threads" + threads)
        env = dict(os.environ, HAPNAV_BUILD_THREADS=threads)
        r = run(hapnav, "run", scenario, "--out", out, "--no-plot", "--timings", env=env)
        check(r.returncode == 0, f"exit {r.returncode} on {threads} threads: {r.stderr}")
        check(f"surfaces and distance fields on {threads} thread" in r.stdout, "no thread count: " + r.stdout)
        outs[threads] = out
    for name in ["ticks.csv", "summary.json"]:
        with open(os.path.join(outs["1"], name), "rb") as a, open(os.path.join(outs["2"], name), "rb") as b:
            check(a.read() == b.read(), f"{name} differs between 1 and 2 build threads")


CASES = {f.__name__: f for f in [timings_change_no_output, build_threads_change_no_output, run_writes_its_files, compare_writes_its_files, default_out_dir_is_the_scenarios,
                                  bad_scenario_exits_2_and_writes_nothing, same_bytes_twice, unfelt_contacts_warn,
                                  dense_layout_no_unfelt_warning]}


def main():
    hapnav, scenarios, case = sys.argv[1], sys.argv[2], sys.argv[3]
    with tempfile.TemporaryDirectory() as tmp:
        CASES[case](hapnav, scenarios, tmp)
    print("ok", case)
    return 0


if __name__ == "__main__":
    sys.exit(main())
