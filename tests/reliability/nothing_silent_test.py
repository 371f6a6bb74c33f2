#!/usr/bin/python3
"""Nothing silent (issue 13): runs that would have answered wrongly and quietly must say so.

- An unreachable first waypoint: `check`, `run` and `compare` exit 2 with the same one line,
  naming the waypoint's file:line:column:key and the cause, and write nothing.
- An unreachable later waypoint: `check` warns, naming the waypoint; `run` writes its outputs and
  warns that the tool did not follow its trajectory (summary.json trajectory_followed false),
  exits 0, and with --strict exits 3 (docs/scenarios.md "Exit statuses").
- A study with 100 % packet loss, 10 s latency or motion scale 1e6, or 2000 operators (in the
  file or by --operators): exit 2 with one line naming the key and its range, nothing written.
- A study whose start the arm cannot reach: exit 2 at the study's task.start, with the cause.
- A study whose task trials reach no target: it says so on stderr, in summary.json and table2.csv
  (comparable false) and marks Table 2 NOT MEANINGFUL without p-values.

usage: nothing_silent_test.py HAPNAV REPO_DIR CASE
"""
import csv
import json
import os
import re
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from hostile_inputs_test import TIMEOUT_S, check, expect_refusal, previous_output, run_case  # noqa: E402

# The bundled approach's trajectory section, replaced by the cases below.
APPROACH = """trajectory:
  kind: approach
  # Over the facial nerve at x = 23 mm (its top at z = 4.25 mm): from 6.25 mm above it to 0.5 mm in.
  from: [0.023, 0.0035, 0.0105]
  to: [0.023, 0.0035, 0.00375]
  speed: 0.005
  tool_axis: [0, 0, 1]
"""

# The arm's chain from its shoulder (0.067 m above the world origin, models/robot/
# microsurgery_arm.urdf) is 0.415 m long: 0.5 m above the nerve is out of its reach.
FAR_UP = "[0.023, 0.0035, 0.5105]"


def run(hapnav, *args):
    try:
        return subprocess.run([hapnav, *args], capture_output=True, text=True, timeout=TIMEOUT_S)
    except subprocess.TimeoutExpired:
        raise SystemExit("FAIL: %s did not return within %d s" % (" ".join(args), TIMEOUT_S))


def unreachable_first_waypoint(hapnav, world):
    world.swap("from: [0.023, 0.0035, 0.0105]", "from: " + FAR_UP)
    expect_refusal(hapnav, world, world.write(), "trajectory.from",
                   "the arm cannot reach the first target (tip [0.023, 0.0035, 0.5105] m, tool along [0, 0, 1]): "
                   "the tip comes no closer than", only=("check", "run", "compare"))


def unreachable_first_waypoint_orientation(hapnav, world):
    # The tool pointing up (its tip above its shaft): the tip reaches the point, the wrist cannot
    # turn the tool over; the cause is the orientation, with the joints on their limits.
    world.swap("  tool_axis: [0, 0, 1]\n", "  tool_axis: [0, 0, -1]\n")
    expect_refusal(hapnav, world, world.write(), "trajectory.from",
                   "the tip reaches it, but the tool cannot point along [0, 0, -1] there", only=("check", "run"))


def unreachable_later_waypoint(hapnav, world):
    # Three waypoints: the bundled start, 2.5 mm lower, then far up (0.25 m/s, under the 1 m/s limit).
    check(APPROACH in world.text, "the bundled trajectory changed; update APPROACH")
    world.swap(APPROACH, """trajectory:
  kind: waypoints
  points:
    - {t: 0.0, tip: [0.023, 0.0035, 0.0105]}
    - {t: 0.5, tip: [0.023, 0.0035, 0.0080]}
    - {t: 2.5, tip: %s}
  tool_axis: [0, 0, 1]
""" % FAR_UP)
    scenario = world.write()
    with open(scenario) as f:
        line = next(i for i, l in enumerate(f, 1) if FAR_UP in l)

    r = run(hapnav, "check", scenario)
    check(r.returncode == 0, "check: exit %d: %s" % (r.returncode, r.stderr))
    warnings = [l for l in r.stderr.splitlines() if "warning" in l]
    check(len(warnings) == 1, "check: expected one warning: " + r.stderr)
    check(re.search(re.escape(scenario) + ":%d:\\d+: trajectory.points\\[2\\].tip: the arm cannot reach the later "
                    "target" % line, warnings[0]), "check: the warning does not name the waypoint: " + warnings[0])
    check("2 of 3 waypoints within the arm's reach" in r.stdout, "check: no reach line: " + r.stdout)

    out = os.path.join(world.tmp, "out")
    for strict, status in [(False, 0), (True, 3)]:
        shutil.rmtree(out, ignore_errors=True)
        r = run(hapnav, "run", scenario, "--out", out, "--no-plot", *(["--strict"] if strict else []))
        check(r.returncode == status, "run%s: exit %d, expected %d: %s" % (" --strict" if strict else "", r.returncode,
                                                                           status, r.stderr))
        followed = [l for l in r.stderr.splitlines() if "did not follow its trajectory" in l]
        check(len(followed) == 1, "run: expected one tracking warning: " + r.stderr)
        check("run.tracking_tolerance (1 mm)" in followed[0] and "cannot reach the target" in followed[0],
              "run: the warning lacks the tolerance or the cause: " + followed[0])
        check(any("did not settle" in l for l in r.stderr.splitlines()), "run: no settle warning: " + r.stderr)
        with open(os.path.join(out, "summary.json")) as f:
            s = json.load(f)
        check(s["trajectory_followed"] is False, "summary.json: trajectory_followed")
        check(s["tracking_error_max_mm"] > s["tracking_tolerance_mm"] == 1.0, "summary.json: tracking error vs tolerance")
        check(s["tracking"]["cause"] and s["hold"]["settled"] is False, "summary.json: cause, hold")
        # The last waypoint is out of reach: the hold ran to run.max_hold, one tick per 1 ms.
        check(abs(s["hold"]["hold_s"] - s["hold"]["max_hold_s"]) < 1e-9, "summary.json: hold_s " + str(s["hold"]))
        check(s["ticks"] == round((s["hold"]["trajectory_end_s"] + s["hold"]["hold_s"]) / 1e-3), "summary.json: ticks")
    print("check warns, run warns, run --strict exits 3: " + followed[0])


def study_file(world, teleop=None, operators=2, extra=""):
    with open(os.path.join(world.repo, "scenarios", "studies", "cpa_tumour_study.yaml")) as f:
        text = f.read()
    text = text.replace("scenario: cpa_tumour_world.yaml",
                        "scenario: " + os.path.join(world.repo, "scenarios", "studies", "cpa_tumour_world.yaml"))
    text = text.replace("operators: 16", "operators: %d" % operators)
    text = text.replace("models: [max_normal, sum, mean]", "models: [max_normal]")
    if teleop:
        old = "teleop: {motion_scale: 0.2, force_scale: 1.0}"
        check(old in text, "the bundled study's teleop line changed")
        text = text.replace(old, "teleop: {%s}" % teleop)
    return world.write(text + extra, "study.yaml")


def expect_study_refusal(hapnav, world, study, key, reason, flags=()):
    out, files = previous_output(world.tmp)
    r = run(hapnav, "study", study, "--out", out, "--no-plot", "--threads", "1", *flags)
    check(r.returncode == 2, "study: exit %d, expected 2: %s" % (r.returncode, r.stderr))
    err = [l for l in r.stderr.splitlines() if l.strip()]
    check(len(err) == 1, "study: %d lines on stderr, expected one: %s" % (len(err), r.stderr))
    place = (re.escape(study) + r":\d+:\d+: " if not key.startswith("--") else "hapnav: ") + re.escape(key) + ": "
    check(re.search(place, err[0]), "study: no '%s' in: %s" % (place, err[0]))
    check(reason in err[0], "study: no '%s' in: %s" % (reason, err[0]))
    check(r.stdout == "", "study: printed on stdout: " + r.stdout)
    check(sorted(os.listdir(out)) == sorted(files), "study: the output folder changed")
    for f, data in files.items():
        with open(os.path.join(out, f), "rb") as h:
            check(h.read() == data, "study: %s changed" % f)
    print("study → " + err[0])


def study_packet_loss_1(hapnav, world):
    expect_study_refusal(hapnav, world, study_file(world, "motion_scale: 0.2, loss: 1.0"), "teleop.loss",
                         "must lie in [0, 0.5], got 1")


def study_latency_10s(hapnav, world):
    expect_study_refusal(hapnav, world, study_file(world, "motion_scale: 0.2, latency: 10"), "teleop.latency",
                         "must lie in [0, 1] s, got 10")


def study_motion_scale_1e6(hapnav, world):
    expect_study_refusal(hapnav, world, study_file(world, "motion_scale: 1e6"), "teleop.motion_scale",
                         "must lie in [0.01, 1], got 1e+06")


def study_operators_2000(hapnav, world):
    reason = "must be even, between 2 and 1000 (two equal groups, Table 1), got 2000"
    expect_study_refusal(hapnav, world, study_file(world), "--operators", reason, flags=("--operators", "2000"))
    expect_study_refusal(hapnav, world, study_file(world, operators=2000), "operators", reason)


def edited_study(world, original, replacement):
    """The bundled study file, copied with `original` replaced once by `replacement`."""
    study = study_file(world)
    with open(study) as f:
        text = f.read()
    check(original in text, "the bundled study no longer holds %r" % original)
    with open(study, "w") as f:
        f.write(text.replace(original, replacement, 1))
    return study


def study_unreachable_start(hapnav, world):
    # The tool pointing up at the start: refused at the study's own task.start, with the cause.
    study = edited_study(world, "  tool_axis: [0, 0, 1]\n", "  tool_axis: [0, 0, -1]\n")
    expect_study_refusal(hapnav, world, study, "task.start",
                         "the tip reaches it, but the tool cannot point along [0, 0, -1] there", flags=("--no-practice",))


def study_reaching_no_target(hapnav, world):
    # A reach tolerance of 1 nm: no trial comes that close to a target, so none is reached.
    study = edited_study(world, "reach_tolerance: 0.001", "reach_tolerance: 0.000000001")
    out = os.path.join(world.tmp, "out")
    r = run(hapnav, "study", study, "--out", out, "--no-plot", "--no-practice")
    check(r.returncode == 0, "study: exit %d: %s" % (r.returncode, r.stderr))
    check("NOT MEANINGFUL" in r.stdout and "n/a" in r.stdout, "Table 2 is not marked: " + r.stdout)
    check("Targets reached: 0 of 14 without support, 0 of 14 with" in r.stdout, "no targets line: " + r.stdout)
    check("warning: max_normal: the task trials reached 0 of 14 targets" in r.stderr, "no warning: " + r.stderr)
    with open(os.path.join(out, "summary.json")) as f:
        m = json.load(f)["models"][0]
    check(m["comparable"] is False and m["targets"] == {"owed": 14, "reached_without": 0, "reached_with": 0},
          "summary.json: " + str(m.get("targets")))
    with open(os.path.join(out, "table2.csv"), newline="") as f:
        check(all(row["comparable"] == "false" for row in csv.DictReader(f)), "table2.csv: comparable")
    print("study with no target reached → " + r.stderr.strip())


CASES = {f.__name__: f for f in [unreachable_first_waypoint, unreachable_first_waypoint_orientation,
                                 unreachable_later_waypoint, study_packet_loss_1, study_latency_10s,
                                 study_motion_scale_1e6, study_operators_2000, study_unreachable_start,
                                 study_reaching_no_target]}


if __name__ == "__main__":
    run_case(CASES, "hapnav_silent_")
