#!/usr/bin/python3
"""Tests of scripts/plot_study.py: figures from a tiny per-trial CSV, determinism, help, and exit
status 2 naming file and line for bad input.

usage: plot_study_test.py PLOT_STUDY_PY CASE
"""
import os
import subprocess
import sys
import tempfile

HEADER = ("operator,group,procedure,order,phase,condition,model,errors,error_time_s,deepest_mm,elapsed_s,"
          "reached_targets,completed,contact_ticks,unfelt_contact_ticks,deepest_unfelt_mm,max_applied_force_N,device_faults")
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
OUTPUTS = ["study_errors.png", "study_time.png"]


def trial_rows(models):
    """Three operators in groups 1 and 2, a practice and a task block per condition."""
    rows = []
    for op, group in [(1, "1"), (2, "2"), (3, "1")]:
        first, second = (1, 2) if group == "1" else (2, 1)
        rows.append(f"{op},{group},{first},{first},practice,without,none,4,1.5,0.8,75.0,5,1,1500,none,none,0,0")
        rows.append(f"{op},{group},{first + 2},{first},task,without,none,{2 + op},1.2,0.6,{60 + op}.5,5,1,1200,none,none,"
                    f"0,0")
        for m in models:
            rows.append(f"{op},{group},{second},{second},practice,with,{m},2,0.4,0.2,70.0,5,1,400,12,0.25,1.75,0")
            rows.append(f"{op},{group},{second + 2},{second},task,with,{m},{op - 1},0.3,0.1,{65 + op}.25,5,{op % 2},"
                        f"300,0,0,3.3,{op % 2}")
    return rows


def write(path, lines):
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return path


def run(script, *args):
    return subprocess.run([sys.executable, script, *args], capture_output=True, text=True, timeout=120)


def check(cond, message):
    if not cond:
        raise SystemExit("FAIL: " + message)


def check_pngs(out):
    for name in OUTPUTS:
        path = os.path.join(out, name)
        check(os.path.isfile(path) and os.path.getsize(path) > 0, name + " missing or empty")
        with open(path, "rb") as f:
            check(f.read(8) == PNG_MAGIC, name + " is not a PNG")


def writes_both_figures(script, tmp):
    csv_path = write(os.path.join(tmp, "trials.csv"), [HEADER] + trial_rows(["max_normal"]))
    out = os.path.join(tmp, "new", "plots")  # created by the script
    r = run(script, csv_path, out)
    check(r.returncode == 0, f"exit {r.returncode}: {r.stderr}")
    check_pngs(out)
    for name in OUTPUTS:
        check(os.path.join(out, name) in r.stdout, "stdout does not say where " + name + " is")


def several_models_same_bytes_twice(script, tmp):
    csv_path = write(os.path.join(tmp, "trials.csv"), [HEADER] + trial_rows(["max_normal", "sum", "mean"]))
    outs = [os.path.join(tmp, name) for name in ["a", "b"]]
    for out in outs:
        r = run(script, csv_path, out)
        check(r.returncode == 0, f"exit {r.returncode}: {r.stderr}")
        check_pngs(out)
    for name in OUTPUTS:
        with open(os.path.join(outs[0], name), "rb") as a, open(os.path.join(outs[1], name), "rb") as b:
            check(a.read() == b.read(), name + " differs between two identical runs")
    # Three models draw more than one: the figure must not be the one-model figure.
    single = os.path.join(tmp, "single")
    r = run(script, write(os.path.join(tmp, "one.csv"), [HEADER] + trial_rows(["max_normal"])), single)
    check(r.returncode == 0, r.stderr)
    with open(os.path.join(single, OUTPUTS[0]), "rb") as a, open(os.path.join(outs[0], OUTPUTS[0]), "rb") as b:
        check(a.read() != b.read(), "one and three force models give the same figure")


def help_documents_outputs(script, tmp):
    r = run(script, "--help")
    check(r.returncode == 0, "--help exits " + str(r.returncode))
    for word in OUTPUTS + ["TRIALS_CSV", "OUT_DIR", "mean", "SD", "task", "exit status"]:
        check(word in r.stdout, "--help does not mention " + word)
    r = run(script)
    check(r.returncode == 2, "no arguments should exit 2, got " + str(r.returncode))


def missing_file_exits_2(script, tmp):
    missing = os.path.join(tmp, "no_such_trials.csv")
    out = os.path.join(tmp, "out")
    r = run(script, missing, out)
    check(r.returncode == 2, f"missing file exits {r.returncode}")
    check(missing in r.stderr, "the message does not name the file: " + r.stderr)
    check(not os.path.exists(out), "a failed run created the output folder")


def good():
    return [HEADER] + trial_rows(["max_normal"])


# (what is wrong, the lines of the file, the line number the message must name, a word it must hold)
def malformed_cases():
    cases = [("empty file", [""], 1, "header"),
             ("wrong header", [HEADER.replace("elapsed_s", "time_s")] + good()[1:], 1, "header"),
             ("no task rows", [l for l in good() if ",task," not in l], None, "no task rows")]
    for line, broken, word in [
            (3, good()[2].replace(",61.5", ""), "fields"),                    # a field missing
            (2, good()[1].replace(",1,", ",C,", 1), "group"),
            (3, good()[2].replace(",3,1,task,", ",5,1,task,"), "procedure"),
            (3, good()[2].replace(",1,task,", ",3,task,"), "order"),
            (3, good()[2].replace(",task,", ",trial,"), "phase"),
            (3, good()[2].replace(",without,", ",maybe,"), "condition"),
            (3, good()[2].replace(",none,", ",sum,"), "model"),            # without + a model
            (5, good()[4].replace(",max_normal,", ",none,"), "model"),     # with + none
            (3, good()[2].replace(",none,3,", ",none,2.5,"), "errors"),    # not an integer
            (3, good()[2].replace(",none,3,", ",none,-1,"), "errors"),
            (3, good()[2].replace(",61.5,", ",nan,"), "elapsed_s"),
            (3, good()[2].replace(",61.5,", ",abc,"), "elapsed_s"),
            (5, good()[4].replace(",5,1", ",5,2"), "completed"),
            (3, good()[2].replace(",1200,", ",-3,"), "contact_ticks"),
            (3, good()[2].replace(",1200,none,", ",1200,0,"), "unfelt_contact_ticks"),  # without + a count
            (5, good()[4].replace(",300,0,", ",300,none,"), "unfelt_contact_ticks"),    # with + none
            (4, good()[3].replace(",12,0.25", ",12,nan"), "deepest_unfelt_mm"),
            (4, good()[3].replace(",1.75,0", ",-1.75,0"), "max_applied_force_N"),
            (5, good()[4].replace(",3.3,1", ",3.3,x"), "device_faults"),
    ]:
        lines = good()
        check(lines[line - 1] != broken, f"case {word} at line {line} did not change the line")
        lines[line - 1] = broken
        cases.append((f"bad {word} at line {line}", lines, line, word))
    return cases


def malformed_csv_exits_2(script, tmp):
    for i, (what, lines, line, word) in enumerate(malformed_cases()):
        csv_path = write(os.path.join(tmp, f"bad{i}.csv"), lines)
        out = os.path.join(tmp, f"out{i}")
        r = run(script, csv_path, out)
        check(r.returncode == 2, f"{what}: exit {r.returncode}, expected 2 ({r.stderr})")
        where = csv_path + (f":{line}:" if line is not None else ":")
        check(where in r.stderr, f"{what}: the message does not name {where}: {r.stderr}")
        check(word in r.stderr, f"{what}: the message does not mention {word}: {r.stderr}")
        check("Traceback" not in r.stderr, f"{what}: a traceback instead of a message")
        check(not os.path.exists(out), f"{what}: a failed run wrote {out}")
    # The good file, to be sure the cases fail for the change made and not for the rest.
    r = run(script, write(os.path.join(tmp, "good.csv"), good()), os.path.join(tmp, "good"))
    check(r.returncode == 0, "the unbroken file fails: " + r.stderr)


def main():
    script, case = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory() as tmp:
        globals()[case](script, tmp)
    print("ok", case)


if __name__ == "__main__":
    main()
