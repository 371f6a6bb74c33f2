#!/usr/bin/python3
"""Nothing lost (issue 13): the files of one command replace the previous ones together or not at
all (docs/scenarios.md, "Outputs are replaced whole"). Each case puts a previous output in the
output directory (with a file of the user's that hapnav does not write), then interrupts, breaks
or re-runs a command, and checks what the directory holds afterwards byte for byte:

- a signal (SIGINT, SIGTERM) during the run (ticks.csv half streamed into the staging
  directory), while the tables are written or during the plot leaves the previous output whole,
  no staging directory and no partial file, kills the plot;
- a plot that fails (a script that writes half a PNG and exits 1, a python that cannot start, a
  plot process killed) is reported on stderr naming the plot, exits 1 and leaves the new tables
  without any forces.png; `--no-plot` leaves no old forces.png beside new tables;
- a label named "nerve, left\\n#2" gives one header line of identifier columns in ticks.csv that
  summary.json maps back to the name, a plot drawn from it, and a regions.csv that quotes it;
- a study whose force scale exceeds the device's limit writes max_applied_force_N (the device's
  limit exactly) and device_faults in trials.csv and summary.json.

usage: nothing_lost_test.py HAPNAV REPO_DIR CASE
"""
import csv
import json
import os
import re
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from hostile_inputs_test import check, run_case  # noqa: E402

TIMEOUT_S = 600
STAGING = ".hapnav-staging-"
USER_FILE = "notes.txt"  # a file of the user's in the output directory: never touched


def previous_output(out, names):
    """Fills `out` with a previous output of `names` (distinct bytes each) and a file of the
    user's; returns {name: bytes} of everything in it."""
    os.makedirs(out, exist_ok=True)
    files = {name: ("previous %s\n" % name).encode() for name in names}
    files[USER_FILE] = b"the user's notes\n"
    for name, data in files.items():
        with open(os.path.join(out, name), "wb") as f:
            f.write(data)
    return files


def contents(out):
    """{name: bytes} of every entry of `out` (a directory shows as None)."""
    found = {}
    for name in os.listdir(out):
        path = os.path.join(out, name)
        if os.path.isdir(path):
            found[name] = None
        else:
            with open(path, "rb") as f:
                found[name] = f.read()
    return found


def check_whole(out, files, what):
    """`out` holds exactly `files`, byte for byte: no staging directory, no partial file."""
    found = contents(out)
    check(sorted(found) == sorted(files), "%s: the output folder holds %s, expected %s" % (what, sorted(found),
                                                                                          sorted(files)))
    for name, data in files.items():
        check(found[name] == data, "%s: %s changed" % (what, name))


def default_signals():
    # A test started with SIGINT ignored (a background job) would pass that on to hapnav.
    for s in (signal.SIGINT, signal.SIGTERM):
        signal.signal(s, signal.SIG_DFL)


def start(hapnav, args, env=None):
    return subprocess.Popen([hapnav, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            preexec_fn=default_signals, env=env)


def children(pid):
    try:
        with open("/proc/%d/task/%d/children" % (pid, pid)) as f:
            return [int(c) for c in f.read().split()]
    except FileNotFoundError:
        return []


def cpu_seconds(pid):
    with open("/proc/%d/stat" % pid) as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def staging_dirs(out):
    return [n for n in os.listdir(out) if n.startswith(STAGING)] if os.path.isdir(out) else []


def staging_path(out):
    dirs = staging_dirs(out)
    return os.path.join(out, dirs[0]) if dirs else os.path.join(out, STAGING + "none")


def staged_rows(out):
    """Rows of the ticks.csv being streamed into `out`'s staging directory (0 when none yet)."""
    try:
        with open(os.path.join(staging_path(out), "ticks.csv"), "rb") as f:
            return f.read().count(b"\n")
    except FileNotFoundError:
        return 0


def wait_for(proc, condition, what, timeout=TIMEOUT_S):
    """Polls `condition` every 2 ms until it holds; fails if hapnav ends first."""
    deadline = time.monotonic() + timeout
    while not condition():
        if proc.poll() is not None:
            raise SystemExit("FAIL: hapnav ended (exit %s) before %s: %s" % (proc.returncode, what,
                                                                            proc.stderr.read().decode()[-2000:]))
        check(time.monotonic() < deadline, "no %s within %d s" % (what, timeout))
        time.sleep(0.002)


def finish(proc, what):
    try:
        out, err = proc.communicate(timeout=TIMEOUT_S)
    except subprocess.TimeoutExpired:
        proc.kill()
        raise SystemExit("FAIL: %s: hapnav did not end after the signal" % what)
    return proc.returncode, out.decode(), err.decode()


def long_scenario(world):
    # The bundled approach at a fifth of its speed: 6.75 s simulated, long enough to be caught in.
    world.swap("speed: 0.005", "speed: 0.001")
    return world.write(name="long.yaml")


RUN_FILES = ["ticks.csv", "summary.json", "forces.png"]


def sigint_during_run(hapnav, world):
    scenario = long_scenario(world)
    for sig in (signal.SIGINT, signal.SIGTERM):
        out = os.path.join(world.tmp, "out_run_%d" % sig)
        files = previous_output(out, RUN_FILES)
        proc = start(hapnav, ["run", scenario, "--out", out])
        # In the simulation, with ticks.csv streamed into the staging directory (rows written, the
        # run not done): a signal then removes the partial table with the staging directory.
        wait_for(proc, lambda: cpu_seconds(proc.pid) > 1.0 and staged_rows(out) > 100, "rows streamed during the run")
        check(not os.path.exists(os.path.join(staging_path(out), "summary.json")), "the run ended before the signal")
        proc.send_signal(sig)
        code, _, err = finish(proc, "run")
        check(code == -sig, "run: exit %s after signal %d, expected death by it: %s" % (code, sig, err[-2000:]))
        check_whole(out, files, "signal %d during the run" % sig)
    # curve stages its output before it runs: a signal then removes the folder it created.
    out = os.path.join(world.tmp, "new", "curve")
    proc = start(hapnav, ["curve", "--rate", "20000", "--out", out, "--no-plot"])
    wait_for(proc, lambda: staging_dirs(out), "curve's staging directory")
    proc.send_signal(signal.SIGINT)
    code, _, err = finish(proc, "curve")
    check(code == -signal.SIGINT, "curve: exit %s: %s" % (code, err[-2000:]))
    check(not os.path.exists(os.path.join(world.tmp, "new")), "an interrupted curve left the folder it created")
    print("ok: SIGINT and SIGTERM during run and curve leave the previous output whole")


def sigint_while_writing(hapnav, world):
    scenario = long_scenario(world)
    out = os.path.join(world.tmp, "out")
    files = previous_output(out, ["ticks.csv", "summary.json", "metrics.csv", "forces.png"])
    # compare writes eight models' columns: the biggest ticks.csv, the longest to write.
    proc = start(hapnav, ["compare", scenario, "--out", out])
    wait_for(proc, lambda: staging_dirs(out), "the staging directory")
    proc.send_signal(signal.SIGINT)
    code, _, err = finish(proc, "compare")
    check(code == -signal.SIGINT, "compare: exit %s: %s" % (code, err[-2000:]))
    check_whole(out, files, "SIGINT while writing")
    print("ok: SIGINT while the tables are staged leaves the previous output whole, no partial file")


def signal_during_plot(hapnav, world):
    scenario = long_scenario(world)
    for sig in (signal.SIGINT, signal.SIGTERM):
        out = os.path.join(world.tmp, "out_plot_%d" % sig)
        files = previous_output(out, RUN_FILES)
        proc = start(hapnav, ["run", scenario, "--out", out])
        wait_for(proc, lambda: children(proc.pid), "the plot process")
        plot = children(proc.pid)[0]
        time.sleep(0.3)  # python is importing matplotlib or drawing
        proc.send_signal(sig)
        code, _, err = finish(proc, "run")
        check(code == -sig, "run: exit %s after signal %d during the plot: %s" % (code, sig, err[-2000:]))
        check(not os.path.exists("/proc/%d" % plot), "the plot process %d outlived hapnav" % plot)
        check_whole(out, files, "signal %d during the plot" % sig)
    # The study's plot draws two figures into the staging directory.
    out = os.path.join(world.tmp, "out_study")
    files = previous_output(out, ["trials.csv", "table2.csv", "summary.json", "study_errors.png", "study_time.png"])
    proc = start(hapnav, ["study", world.study(scenario), "--out", out, "--no-practice", "--models", "max_normal",
                          "--threads", "1"])
    wait_for(proc, lambda: children(proc.pid), "the study's plot process")
    time.sleep(0.3)
    proc.send_signal(signal.SIGINT)
    code, _, err = finish(proc, "study")
    check(code == -signal.SIGINT, "study: exit %s after SIGINT during the plot: %s" % (code, err[-2000:]))
    check_whole(out, files, "SIGINT during the study's plot")
    print("ok: SIGINT and SIGTERM during the plot (run, study) kill it and leave the previous output whole")


def expect_plot_failure(hapnav, world, out, env, why):
    """Runs `run` with a plot that fails through `env`; the new tables (the same bytes as a
    --no-plot run) replace the old ones and no forces.png stays."""
    reference = os.path.join(world.tmp, "reference")
    if not os.path.isdir(reference):
        r = subprocess.run([hapnav, "run", world.write(), "--out", reference, "--no-plot"], capture_output=True,
                           timeout=TIMEOUT_S)
        check(r.returncode == 0, "reference run: %s" % r.stderr.decode()[-2000:])
    files = previous_output(out, RUN_FILES)
    proc = start(hapnav, ["run", world.write(), "--out", out], env=dict(os.environ, **env))
    return finish_plot_failure(proc, out, files, reference, why)


def finish_plot_failure(proc, out, files, reference, why):
    code, stdout, err = finish(proc, "run")
    check(code == 1, "%s: exit %d, expected 1: %s" % (why, code, err[-2000:]))
    warning = [l for l in err.splitlines() if "warning: plot forces.png failed" in l]
    check(len(warning) == 1 and warning[0].startswith("hapnav run: "), "%s: no warning naming forces.png: %s" %
          (why, err[-2000:]))
    check("forces.png" not in stdout, "%s: stdout says forces.png was written: %s" % (why, stdout))
    expected = {name: data for name, data in contents(reference).items()}
    expected[USER_FILE] = files[USER_FILE]
    check_whole(out, expected, why)
    return warning[0]


def failed_plot(hapnav, world):
    # A plot script that writes half a PNG and fails, as a plot interrupted in the middle would.
    broken = os.path.join(world.tmp, "broken_plot.py")
    with open(broken, "w") as f:
        f.write("import sys\nopen(sys.argv[2], 'wb').write(b'\\x89PNG' + b'x' * 50)\nsys.exit(1)\n")
    line = expect_plot_failure(hapnav, world, os.path.join(world.tmp, "out1"), {"HAPNAV_PLOT_SCRIPT": broken},
                               "a failing plot script")
    check("exited with status 1" in line and broken in line, "the warning lacks the script and status: " + line)
    missing = os.path.join(world.tmp, "no_such_python")
    line = expect_plot_failure(hapnav, world, os.path.join(world.tmp, "out2"), {"HAPNAV_PYTHON": missing},
                               "a python that cannot start")
    check(missing + " could not be started" in line, "the warning does not name the python: " + line)
    # The plot process killed: hapnav reports it and keeps the tables.
    out = os.path.join(world.tmp, "out3")
    files = previous_output(out, RUN_FILES)
    proc = start(hapnav, ["run", world.write(), "--out", out])
    wait_for(proc, lambda: children(proc.pid), "the plot process")
    os.kill(children(proc.pid)[0], signal.SIGKILL)
    line = finish_plot_failure(proc, out, files, os.path.join(world.tmp, "reference"), "a killed plot")
    check("was ended by signal 9" in line, "the warning does not say the plot was killed: " + line)
    print("ok: a failed plot is reported, exits 1 and leaves the new tables without a forces.png")


def no_plot_leaves_no_old_plot(hapnav, world):
    scenario = world.write()
    out = os.path.join(world.tmp, "out")
    files = previous_output(out, RUN_FILES)
    r = subprocess.run([hapnav, "run", scenario, "--out", out, "--no-plot"], capture_output=True, timeout=TIMEOUT_S)
    check(r.returncode == 0, "run --no-plot: %s" % r.stderr.decode()[-2000:])
    found = contents(out)
    check(sorted(found) == sorted(["ticks.csv", "summary.json", USER_FILE]), "run --no-plot left %s" % sorted(found))
    check(found[USER_FILE] == files[USER_FILE], "run --no-plot changed the user's file")
    check(found["ticks.csv"] != files["ticks.csv"], "run --no-plot did not write ticks.csv")
    # The same for every command that draws plots.
    out = os.path.join(world.tmp, "curve")
    previous_output(out, ["forces.csv", "metrics.csv", "forces.png"])
    r = subprocess.run([hapnav, "curve", "--out", out, "--no-plot"], capture_output=True, timeout=TIMEOUT_S)
    check(r.returncode == 0, "curve --no-plot: %s" % r.stderr.decode()[-2000:])
    check(sorted(os.listdir(out)) == sorted(["forces.csv", "metrics.csv", USER_FILE]), "curve --no-plot left %s" %
          sorted(os.listdir(out)))
    out = os.path.join(world.tmp, "study")
    previous_output(out, ["trials.csv", "table2.csv", "summary.json", "study_errors.png", "study_time.png"])
    r = subprocess.run([hapnav, "study", world.study(scenario), "--out", out, "--no-plot", "--no-practice",
                        "--models", "max_normal", "--threads", "1"], capture_output=True, timeout=TIMEOUT_S)
    check(r.returncode == 0, "study --no-plot: %s" % r.stderr.decode()[-2000:])
    check(sorted(os.listdir(out)) == sorted(["trials.csv", "table2.csv", "summary.json", USER_FILE]),
          "study --no-plot left %s" % sorted(os.listdir(out)))
    # snapshot without a label volume draws no marked.png: the old one goes too.
    no_volume = re.sub(r"    volume:\n      file: .*\n      label_table: .*\n", "", world.text)
    check(no_volume != world.text, "the scenario's volume was not removed")
    out = os.path.join(world.tmp, "snapshot")
    previous_output(out, ["colour.png", "marked.png", "regions.csv"])
    r = subprocess.run([hapnav, "snapshot", world.write(no_volume, "no_volume.yaml"), "--out", out],
                       capture_output=True, timeout=TIMEOUT_S)
    check(r.returncode == 0, "snapshot: %s" % r.stderr.decode()[-2000:])
    check("marked.png" not in os.listdir(out) and USER_FILE in os.listdir(out), "snapshot left %s" %
          sorted(os.listdir(out)))
    print("ok: --no-plot (run, curve, study) and a snapshot without marked.png leave no old file beside new ones")


def label_with_comma_and_newline(hapnav, world):
    name = "nerve, left\n#2"
    table = os.path.join(world.tmp, "labels.yaml")
    with open(os.path.join(world.anatomy, "cpa_labels.yaml")) as f:
        text = f.read()
    check("name: facial_nerve," in text, "the label table no longer names facial_nerve")
    with open(table, "w") as f:
        f.write(text.replace("name: facial_nerve,", "name: %s," % json.dumps(name)))
    with open(os.path.join(world.repo, "scenarios", "volume_only_vestibulocochlear.yaml")) as f:
        scenario = f.read().replace("../models/", os.path.join(world.repo, "models") + "/")
    scenario = scenario.replace(os.path.join(world.anatomy, "cpa_labels.yaml"), table)
    check("labels: [facial_nerve," in scenario, "the scenario no longer marks facial_nerve")
    scenario = world.write(scenario.replace("labels: [facial_nerve,", "labels: [%s," % json.dumps(name)), "label.yaml")
    out = os.path.join(world.tmp, "out")
    r = subprocess.run([hapnav, "run", scenario, "--out", out], capture_output=True, text=True, timeout=TIMEOUT_S)
    check(r.returncode == 0, "run: %s" % r.stderr[-2000:])
    with open(os.path.join(out, "ticks.csv"), "rb") as f:
        header = f.readline().decode().rstrip("\n")
        first_row = f.readline().decode()
    columns = header.split(",")
    # The header is one line of identifiers, as many as a row has fields, all distinct.
    check(all(re.fullmatch(r"[A-Za-z0-9_]+", c) for c in columns), "ticks.csv header: " + header)
    check(len(columns) == len(first_row.split(",")), "header and first row disagree in length")
    check(len(set(columns)) == len(columns), "ticks.csv has repeated columns")
    check("depth_nerve__left__2" in columns, "no depth_nerve__left__2 in: " + header)
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    mapped = {c["column"]: c["tissue"] for c in summary["tissue_columns"]}
    check(mapped.get("depth_nerve__left__2") == name, "summary.json tissue_columns: %s" % mapped)
    check(all(c in columns for c in mapped) and len(mapped) == len([c for c in columns if c.startswith("depth_")]),
          "tissue_columns do not match the depth_ columns")
    with open(os.path.join(out, "forces.png"), "rb") as f:
        check(f.read(8) == b"\x89PNG\r\n\x1a\n", "plot_forces.py drew no forces.png from the table")
    # The name as a value (regions.csv object_name) is quoted and reads back exactly.
    snap = os.path.join(world.tmp, "snap")
    r = subprocess.run([hapnav, "snapshot", scenario, "--out", snap], capture_output=True, text=True, timeout=TIMEOUT_S)
    check(r.returncode == 0, "snapshot: %s" % r.stderr[-2000:])
    with open(os.path.join(snap, "regions.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    check(any(row["object_name"] == name for row in rows), "regions.csv: no region reads back %r" % name)
    check(all(len(row) == len(rows[0]) and None not in row for row in rows), "regions.csv rows are broken")
    print("ok: a label named %r gives identifier columns, a plot, and a quoted regions.csv" % name)


def device_limit_hit(hapnav, world):
    # A force scale of 20: the support's 0.4-0.6 N on the slave side asks the hand for 8-12 N,
    # beyond the touch device's 3.3 N. The device saturates: its largest applied force is its limit.
    with open(os.path.join(world.repo, "scenarios", "studies", "cpa_tumour_study.yaml")) as f:
        text = f.read()
    studies = os.path.join(world.repo, "scenarios", "studies")
    text = text.replace("scenario: cpa_tumour_world.yaml", "scenario: " + os.path.join(studies, "cpa_tumour_world.yaml"))
    check("force_scale: 1.0" in text and "profile: touch" in text, "the bundled study changed its teleop or device")
    study = world.write(text.replace("force_scale: 1.0", "force_scale: 20.0"), "stiff_study.yaml")
    out = os.path.join(world.tmp, "out")
    r = subprocess.run([hapnav, "study", study, "--out", out, "--operators", "2", "--no-practice", "--models",
                        "max_normal", "--threads", "1", "--no-plot"], capture_output=True, text=True, timeout=TIMEOUT_S)
    check(r.returncode == 0, "study: %s" % r.stderr[-2000:])
    limit = 3.3  # the touch profile's max_force_N (haptics/device_profile.cc)
    # A saturated force is the command's direction times the limit: its norm is the limit up to
    # rounding (a few 1e-16 relative); trials.csv writes 9 significant digits, so 1e-9 relative.
    tol = limit * 1e-9
    with open(os.path.join(out, "trials.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    with_rows = [row for row in rows if row["condition"] == "with"]
    check(len(with_rows) == 2, "trials.csv: %d trials with support" % len(with_rows))
    for row in rows:
        force = float(row["max_applied_force_N"])
        check(row["device_faults"] == "0", "trials.csv: a healthy trial counts device faults: %s" % row)
        if row["condition"] == "with":
            check(abs(force - limit) <= tol, "trials.csv: max_applied_force_N %r, expected the limit %g" % (force, limit))
        else:
            check(force == 0.0, "trials.csv: a trial without support applied %r N" % force)
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    device = summary["device"]
    check(device["profile"] == "touch" and device["max_force_N"] == limit, "summary.json device: %s" % device)
    check(abs(device["max_applied_force_N"] - limit) <= tol and device["trials"] == 4, "summary.json: %s" % device)
    check(device["trials_at_force_limit"] == 2, "summary.json trials_at_force_limit: %s" % device)
    check(device["device_faults"] == 0 and device["trials_with_device_faults"] == 0, "summary.json faults: %s" % device)
    model = summary["models"][0]["device"]
    check(model["trials"] == 2 and model["trials_at_force_limit"] == 2 and abs(model["max_applied_force_N"] - limit)
          <= tol, "summary.json models[0].device: %s" % model)
    warning = ("hapnav study: warning: the master device's force limit (3.3 N, profile touch) was reached in 2 of 4 "
               "trials")
    check(warning in r.stderr, "no force-limit warning: " + r.stderr)
    print("ok: max_applied_force_N = %g N (the limit) and device_faults = 0 in trials.csv and summary.json" % limit)


CASES = {f.__name__: f for f in [sigint_during_run, sigint_while_writing, signal_during_plot, failed_plot,
                                 no_plot_leaves_no_old_plot, label_with_comma_and_newline, device_limit_hit]}


if __name__ == "__main__":
    run_case(CASES, "hapnav_nothing_lost_")
