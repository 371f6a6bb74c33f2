#!/usr/bin/python3
"""Command-line tests of `hapnav study`: outputs, determinism, --help and bad input.

usage: study_cli_test.py HAPNAV STUDIES_DIR CASE
"""
import csv
import json
import os
import subprocess
import sys
import tempfile

BUNDLED = "cpa_tumour_study.yaml"
# A short study: two operators, no practice, one model (4 trials) keeps the test quick.
SHORT = ["--operators", "2", "--no-practice", "--models", "max_normal", "--no-plot"]
TRIAL_COLUMNS = ["operator", "group", "procedure", "order", "phase", "condition", "model", "errors",
                 "error_time_s", "deepest_mm", "elapsed_s", "reached_targets", "completed", "contact_ticks",
                 "unfelt_contact_ticks", "deepest_unfelt_mm", "max_applied_force_N", "device_faults"]


def run(hapnav, *args, cwd=None):
    return subprocess.run([hapnav, *args], capture_output=True, text=True, timeout=600, cwd=cwd)


def check(cond, message):
    if not cond:
        raise SystemExit("FAIL: " + message)


def study_writes_its_files(hapnav, studies):
    with tempfile.TemporaryDirectory() as out:
        r = run(hapnav, "study", os.path.join(studies, BUNDLED), "--out", out, *SHORT)
        check(r.returncode == 0, "study failed: " + r.stderr)
        check("Table 2" in r.stdout and "Number of errors" in r.stdout and "Wilcoxon" in r.stdout,
              "no Table 2 printed: " + r.stdout)
        with open(os.path.join(out, "trials.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        check(list(rows[0].keys()) == TRIAL_COLUMNS, "trials.csv header: " + str(list(rows[0].keys())))
        # Table 1 without practice: each operator has one task trial per condition.
        check(len(rows) == 4, f"trials.csv: {len(rows)} rows, expected 4")
        check(sorted((r["operator"], r["condition"]) for r in rows) ==
              [("0", "with"), ("0", "without"), ("1", "with"), ("1", "without")], "trials.csv: conditions")
        check(all(r["completed"] == "1" for r in rows), "a trial did not complete")
        # Unfelt contacts: counted with support, `none` without (no model, nothing owed).
        for row in rows:
            check(int(row["contact_ticks"]) >= 0, "trials.csv: contact_ticks")
            if row["condition"] == "without":
                check(row["unfelt_contact_ticks"] == "none" and row["deepest_unfelt_mm"] == "none",
                      "trials.csv: a trial without support has unfelt contacts")
            else:
                check(0 <= int(row["unfelt_contact_ticks"]) <= int(row["contact_ticks"]),
                      "trials.csv: unfelt_contact_ticks not within the ticks in contact")
        with open(os.path.join(out, "summary.json")) as f:
            s = json.load(f)
        check(s["operators"] == 2 and s["trials"] == 4, "summary.json: counts")
        check([m["model"] for m in s["models"]] == ["max_normal"], "summary.json: models")
        unfelt = s["models"][0]["unfelt"]
        with_rows = [row for row in rows if row["condition"] == "with"]
        check(unfelt["trials"] == len(with_rows), "summary.json: unfelt.trials")
        check(unfelt["contact_ticks"] == sum(int(row["contact_ticks"]) for row in with_rows) and
              unfelt["unfelt_contact_ticks"] == sum(int(row["unfelt_contact_ticks"]) for row in with_rows),
              "summary.json: unfelt counts are not the trials' sums")
        check("Unfelt contact ticks:" in r.stdout, "Table 2 lacks the unfelt contact ticks: " + r.stdout)
        unfelt_warned = any(l.startswith("hapnav study: warning: max_normal:") and "unfelt" in l
                            for l in r.stderr.splitlines())
        check(unfelt_warned == (unfelt["unfelt_contact_ticks"] > 0),
              "the warning does not follow the unfelt count: " + r.stderr)
        # Targets: the warning says how many the task trials missed, exactly when they missed some.
        targets = s["models"][0]["targets"]
        owed = targets["owed"]
        # Two operators (SHORT) times the six targets and the return to the start.
        check(owed == 2 * 7 and s["models"][0]["comparable"] is True, "summary.json: targets " + str(targets))
        missed = targets["reached_without"] < owed or targets["reached_with"] < owed
        check(("the task trials reached" in r.stderr) == missed, "the targets warning does not follow the counts")
        check(f"Targets reached: {targets['reached_without']} of {owed} without support" in r.stdout,
              "Table 2 lacks the targets reached: " + r.stdout)
        for key in ["errors", "elapsed_s"]:
            c = s["models"][0][key]
            for field in ["t_test_p", "wilcoxon_p", "without", "with"]:
                check(field in c, f"summary.json: {key} lacks {field}")
        with open(os.path.join(out, "table2.csv"), newline="") as f:
            table = list(csv.DictReader(f))
        check([(t["model"], t["measure"]) for t in table] == [("max_normal", "elapsed_s"), ("max_normal", "errors")],
              "table2.csv rows")


def same_bytes_twice(hapnav, studies):
    with tempfile.TemporaryDirectory() as a, tempfile.TemporaryDirectory() as b:
        for out, threads in [(a, "1"), (b, "2")]:
            r = run(hapnav, "study", os.path.join(studies, BUNDLED), "--out", out, "--threads", threads, *SHORT)
            check(r.returncode == 0, "study failed: " + r.stderr)
        for name in ["trials.csv", "table2.csv", "summary.json"]:
            with open(os.path.join(a, name), "rb") as fa, open(os.path.join(b, name), "rb") as fb:
                check(fa.read() == fb.read(), name + " differs between one and two threads")


def help_documents_flags(hapnav, studies):
    r = run(hapnav, "study", "--help")
    check(r.returncode == 0, "--help failed")
    for flag in ["--out", "--operators", "--models", "--threads", "--no-practice", "--no-plot", "docs/study.md"]:
        check(flag in r.stdout, "--help lacks " + flag)


def bad_input_exits_2_and_writes_nothing(hapnav, studies):
    with tempfile.TemporaryDirectory() as tmp:
        bad = os.path.join(tmp, "bad.yaml")
        with open(os.path.join(studies, BUNDLED)) as f:
            text = f.read()
        text = text.replace("scenario: cpa_tumour_world.yaml",
                            "scenario: " + os.path.join(studies, "cpa_tumour_world.yaml"))
        with open(bad, "w") as f:
            f.write(text.replace("operators: 16", "operators: 15"))
        out = os.path.join(tmp, "out")
        r = run(hapnav, "study", bad, "--out", out)
        check(r.returncode == 2, f"odd operators: exit {r.returncode}")
        check("bad.yaml:" in r.stderr and "operators" in r.stderr, "message lacks file/key: " + r.stderr)
        check(not os.path.exists(out), "a failed study wrote its output folder")
        r = run(hapnav, "study", os.path.join(studies, BUNDLED), "--out", out, "--models", "bogus")
        check(r.returncode == 2 and "bogus" in r.stderr, "unknown --models: " + r.stderr)
        r = run(hapnav, "study", os.path.join(tmp, "missing.yaml"))
        check(r.returncode == 2 and "missing.yaml" in r.stderr, "missing file: " + r.stderr)
        check(not os.path.exists(out), "a failed study wrote its output folder")


def unfelt_contacts_warn(hapnav, studies):
    # A short study on the world of scenarios/shaft_on_trigeminal.yaml with the paper's cube26: the
    # operators lower the horizontal tool 1.5 mm into the trigeminal nerve, where the shaft has no
    # cube26 satellite (tests/sim/study/closed_loop_test.cc), so every support trial has unfelt contact
    # ticks and the study warns. (study_writes_its_files checks that a study without them does not.)
    scenarios = os.path.abspath(os.path.join(studies, ".."))
    models = os.path.abspath(os.path.join(scenarios, "..", "models"))
    with open(os.path.join(scenarios, "shaft_on_trigeminal.yaml")) as f:
        world = f.read().replace("../models", models)
    rings = "  layout: rings\n  rings: 12\n  per_ring: 8\n"
    check(rings in world, "shaft_on_trigeminal.yaml no longer has its rings layout")
    study = "\n".join([
        "scenario: world.yaml", "operators: 2", "seed: 1", "practice: false", "models: [max_normal]",
        "task:", "  start: [0.016, -0.010, 0.0205]", "  targets:", "    - [0.016, -0.010, 0.014]",
        "  return_to_start: true", "  dwell: 0.5", "  tool_axis: [0, 1, 0]", "  max_duration: 20", ""])
    with tempfile.TemporaryDirectory() as tmp:
        with open(os.path.join(tmp, "world.yaml"), "w") as f:
            f.write(world.replace(rings, "  layout: cube26\n"))
        with open(os.path.join(tmp, "shaft_study.yaml"), "w") as f:
            f.write(study)
        out = os.path.join(tmp, "out")
        r = run(hapnav, "study", os.path.join(tmp, "shaft_study.yaml"), "--out", out, "--no-plot")
        check(r.returncode == 0, "study failed: " + r.stderr)
        with open(os.path.join(out, "summary.json")) as f:
            unfelt = json.load(f)["models"][0]["unfelt"]
        with open(os.path.join(out, "trials.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        with_rows = [row for row in rows if row["condition"] == "with"]
        check(len(with_rows) == unfelt["trials"] == 2, "summary.json: unfelt.trials " + str(unfelt))
        check(all(0 < int(row["unfelt_contact_ticks"]) <= int(row["contact_ticks"]) for row in with_rows),
              "trials.csv: a support trial without unfelt contact ticks")
        check(unfelt["trials_with_unfelt"] == 2 and unfelt["deepest_unfelt_m"] > 0, "summary.json: " + str(unfelt))
        warning = (f"hapnav study: warning: max_normal: {unfelt['unfelt_contact_ticks']} of "
                   f"{unfelt['contact_ticks']} ticks in contact with untouchable tissue unfelt")
        check(r.stderr.startswith(warning) and r.stderr.count("\n") == 1, "the warning is not printed: " + r.stderr)
        check(f"Unfelt contact ticks: {unfelt['unfelt_contact_ticks']} of" in r.stdout,
              "Table 2 lacks the count: " + r.stdout)


if __name__ == "__main__":
    hapnav, studies, case = sys.argv[1:4]
    globals()[case](hapnav, studies)
    print("ok")
