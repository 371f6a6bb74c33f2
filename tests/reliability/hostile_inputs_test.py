#!/usr/bin/python3
"""Hostile inputs (issue 13). Each case generates one bad input in a temporary folder (a corrupt
mesh or volume, a symbolic-link loop, a directory or a FIFO where a file belongs, a section given
twice, a number outside its physical range) and runs every command that reads it: check, run,
compare, snapshot, click and study. Each must exit with status 2, print exactly one line naming
the scenario file with its line and column, the key and the reason, print the same line for every
command, and leave a previous output directory as it was. A FIFO must not block.

usage: hostile_inputs_test.py HAPNAV REPO_DIR CASE
"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

TIMEOUT_S = 240


def check(cond, message):
    if not cond:
        raise SystemExit("FAIL: " + message)


class World:
    """A copy of the bundled facial-nerve scenario whose files are absolute paths, so that any of
    them can be swapped for a hostile one in the temporary folder."""

    def __init__(self, repo, tmp):
        self.repo, self.tmp = repo, tmp
        with open(os.path.join(repo, "scenarios", "facial_nerve_head_on.yaml")) as f:
            text = f.read()
        self.text = text.replace("../models/", os.path.join(repo, "models") + "/")
        self.anatomy = os.path.join(repo, "models", "anatomy")

    def write(self, text=None, name="scenario.yaml"):
        path = os.path.join(self.tmp, name)
        with open(path, "w") as f:
            f.write(self.text if text is None else text)
        return path

    def swap(self, original, replacement):
        check(original in self.text, "test text '%s' not in the scenario" % original)
        self.text = self.text.replace(original, replacement, 1)

    def study(self, scenario):
        with open(os.path.join(self.repo, "scenarios", "studies", "cpa_tumour_study.yaml")) as f:
            text = f.read()
        text = text.replace("scenario: cpa_tumour_world.yaml", "scenario: " + scenario)
        text = text.replace("operators: 16", "operators: 2")
        return self.write(text, "study.yaml")


def commands(world, scenario, out):
    """Every command that reads the scenario, each writing (if at all) into `out`."""
    return {
        "check": ["check", scenario],
        "run": ["run", scenario, "--out", out, "--no-plot"],
        "compare": ["compare", scenario, "--out", out, "--no-plot"],
        "snapshot": ["snapshot", scenario, "--out", out],
        "click": ["click", scenario, "--at", "320,240"],
        "study": ["study", world.study(scenario), "--out", out, "--no-plot", "--threads", "1"],
    }


def check_output_unchanged(name, out, files):
    """The output folder `out` holds exactly `files` (name → bytes), byte for byte."""
    present = sorted(os.listdir(out))
    check(present == sorted(files), "%s: the output folder now holds %s" % (name, present))
    for f, data in files.items():
        with open(os.path.join(out, f), "rb") as h:
            check(h.read() == data, "%s: %s changed" % (name, f))


def previous_output(tmp):
    """An output directory holding a previous run's files, and their bytes."""
    out = os.path.join(tmp, "out")
    os.makedirs(out, exist_ok=True)
    files = {"summary.json": b'{"previous": true}\n', "ticks.csv": b"t\n0.001\n"}
    for name, data in files.items():
        with open(os.path.join(out, name), "wb") as f:
            f.write(data)
    return out, files


def expect_refusal(hapnav, world, scenario, key, reason, names_file=None, only=None):
    """Runs every command on `scenario`; each must refuse it the same way."""
    out, files = previous_output(world.tmp)
    lines = {}
    for name, args in commands(world, scenario, out).items():
        if only and name not in only:
            continue
        try:
            r = subprocess.run([hapnav, *args], capture_output=True, text=True, timeout=TIMEOUT_S)
        except subprocess.TimeoutExpired:
            raise SystemExit("FAIL: %s did not return within %d s (blocked?)" % (name, TIMEOUT_S))
        check(r.returncode == 2, "%s: exit %d, expected 2: %s" % (name, r.returncode, r.stderr))
        err = [l for l in r.stderr.splitlines() if l.strip()]
        check(len(err) == 1, "%s: %d lines on stderr, expected one: %s" % (name, len(err), r.stderr))
        line = err[0]
        place = re.escape(scenario) + r":\d+:\d+: " + re.escape(key) + ": "
        check(re.search(place, line), "%s: no '%s:LINE:COL: %s: ' in: %s" % (name, scenario, key, line))
        check(reason in line, "%s: no '%s' in: %s" % (name, reason, line))
        if names_file:
            check(names_file in line, "%s: the bad file %s is not named: %s" % (name, names_file, line))
        check(r.stdout == "", "%s: printed on stdout: %s" % (name, r.stdout))
        check_output_unchanged(name, out, files)
        lines[name] = line
    check(len(set(lines.values())) == 1, "the commands disagree:\n" + "\n".join("%s: %s" % kv for kv in lines.items()))
    print("%s → %s" % (", ".join(lines), next(iter(lines.values()))))


def corrupt_mesh(hapnav, world):
    # A binary STL whose header promises 1000 triangles and holds none.
    bad = os.path.join(world.tmp, "brainstem.stl")
    with open(bad, "wb") as f:
        f.write(b"\0" * 80 + (1000).to_bytes(4, "little"))
    world.swap(os.path.join(world.anatomy, "brainstem.obj"), bad)
    expect_refusal(hapnav, world, world.write(), "world.anatomy.meshes[0].file", "LoadMesh: ", names_file=bad)


def corrupt_volume(hapnav, world):
    # The label volume cut in half: a valid header, truncated gzip data.
    bad = os.path.join(world.tmp, "labels.nrrd")
    with open(os.path.join(world.anatomy, "cpa_labels.nrrd"), "rb") as f:
        data = f.read()
    with open(bad, "wb") as f:
        f.write(data[: len(data) // 2])
    world.swap(os.path.join(world.anatomy, "cpa_labels.nrrd"), bad)
    expect_refusal(hapnav, world, world.write(), "world.anatomy.volume.file", "LoadLabelVolume: ", names_file=bad)


def mesh_link_loop(hapnav, world):
    a, b = os.path.join(world.tmp, "loop_a.obj"), os.path.join(world.tmp, "loop_b.obj")
    os.symlink(b, a)
    os.symlink(a, b)
    world.swap(os.path.join(world.anatomy, "facial_nerve.obj"), a)
    expect_refusal(hapnav, world, world.write(), "world.anatomy.meshes[1].file", "is a symbolic link loop",
                   names_file=a)


def mesh_is_a_directory(hapnav, world):
    folder = os.path.join(world.tmp, "vessel.obj")
    os.mkdir(folder)
    world.swap(os.path.join(world.anatomy, "vessel.obj"), folder)
    expect_refusal(hapnav, world, world.write(), "world.anatomy.meshes[4].file", "is a directory, not a file",
                   names_file=folder)


def volume_is_a_fifo(hapnav, world):
    fifo = os.path.join(world.tmp, "labels.nrrd")
    os.mkfifo(fifo)
    world.swap(os.path.join(world.anatomy, "cpa_labels.nrrd"), fifo)
    expect_refusal(hapnav, world, world.write(), "world.anatomy.volume.file", "is a FIFO (named pipe)",
                   names_file=fifo)


def label_table_is_a_fifo(hapnav, world):
    fifo = os.path.join(world.tmp, "labels.yaml")
    os.mkfifo(fifo)
    world.swap(os.path.join(world.anatomy, "cpa_labels.yaml"), fifo)
    expect_refusal(hapnav, world, world.write(), "world.anatomy.volume.label_table", "is a FIFO (named pipe)",
                   names_file=fifo)


def scenario_is_a_fifo(hapnav, world):
    fifo = os.path.join(world.tmp, "scenario.yaml")
    os.mkfifo(fifo)
    out, files = previous_output(world.tmp)
    for name, args in commands(world, fifo, out).items():
        try:
            r = subprocess.run([hapnav, *args], capture_output=True, text=True, timeout=60)
        except subprocess.TimeoutExpired:
            raise SystemExit("FAIL: %s blocked on a FIFO scenario" % name)
        check(r.returncode == 2, "%s: exit %d, expected 2: %s" % (name, r.returncode, r.stderr))
        # The study names its own key for the scenario it was given.
        expect = ("hapnav: %s: is a FIFO (named pipe), not a regular file" % fifo if name != "study" else
                  "scenario: is a FIFO (named pipe), not a regular file: %s" % fifo)
        check(expect in r.stderr and len(r.stderr.strip().splitlines()) == 1, "%s: message: %s" % (name, r.stderr))
        check(sorted(os.listdir(out)) == sorted(files), "%s: the output folder changed" % name)
    print("ok: a FIFO scenario is refused by every command without blocking")


def label_image_is_a_fifo(hapnav, world):
    # `hapnav label` reads images through OpenCV, which would block on a FIFO.
    fifo = os.path.join(world.tmp, "view.png")
    os.mkfifo(fifo)
    out, files = previous_output(world.tmp)
    png = os.path.join(world.tmp, "view_ok.png")
    with open(png, "wb") as f:  # any regular file: the FIFO depth is refused before the image is read
        f.write(b"not read")
    for args, name in [([fifo], "IMAGE"), ([png, "--depth", fifo], "--depth")]:
        try:
            r = subprocess.run([hapnav, "label", *args, "--out", out], capture_output=True, text=True, timeout=60)
        except subprocess.TimeoutExpired:
            raise SystemExit("FAIL: label blocked on a FIFO given as %s" % name)
        check(r.returncode == 2, "label %s: exit %d: %s" % (name, r.returncode, r.stderr))
        check(r.stderr.strip() == "hapnav: %s: %s: is a FIFO (named pipe), not a regular file" % (name, fifo),
              "label %s: message: %s" % (name, r.stderr))
        check(sorted(os.listdir(out)) == sorted(files), "label %s: the output folder changed" % name)
    print("ok: label refuses a FIFO image or depth without blocking")


def duplicate_section(hapnav, world):
    world.text += "haptics:\n  aura: 0.005\n"
    expect_refusal(hapnav, world, world.write(), "haptics", "duplicate key (first given at line ")


def rate_999(hapnav, world):
    world.swap("run: {seed: 1, rate: 1000}", "run: {seed: 1, rate: 999}")
    expect_refusal(hapnav, world, world.write(), "run.rate", "must be 1000 Hz, got 999")


def two_meshes_one_label(hapnav, world):
    # The vessel's mesh labelled as the tumour: two tissues with one name.
    world.swap("label: vessel}", "label: tumour}")
    expect_refusal(hapnav, world, world.write(), "world.anatomy.meshes[5].label",
                   "'tumour' is already the label of meshes[4]")


def output_dir_is_a_file(hapnav, world):
    # output.dir names a file that exists (and, second, a folder below such a file).
    blocker = os.path.join(world.tmp, "not_a_folder")
    with open(blocker, "w") as f:
        f.write("a file\n")
    for target in [blocker, os.path.join(blocker, "run")]:
        text = re.sub(r"output: \{dir: [^}]*\}", "output: {dir: %s}" % target, world.text)
        check(text != world.text, "the scenario has no output.dir to replace")
        expect_refusal(hapnav, world, world.write(text), "output.dir", "'%s' exists and is not a directory" % blocker)


def stiffness_1e12(hapnav, world):
    world.swap("stiffness: 350", "stiffness: 1e12")
    expect_refusal(hapnav, world, world.write(), "haptics.mapping.stiffness", "must lie in (0, 1000] N/m")


def duration_1e300(hapnav, world):
    world.swap("run: {seed: 1, rate: 1000}", "run: {seed: 1, rate: 1000, duration: 1e300}")
    expect_refusal(hapnav, world, world.write(), "run.duration", "lie in [0.001, 3600] s")


def tool_radius_1e300(hapnav, world):
    world.swap("radius: 0.001", "radius: 1e300")
    expect_refusal(hapnav, world, world.write(), "world.tool.radius", "must lie in [5e-05, 0.01] m")


def unknown_tool_link(hapnav, world):
    # snapshot and click draw the tissue only: they never load the robot.
    world.swap("tool_link: tool_link", "tool_link: tool_tip")
    expect_refusal(hapnav, world, world.write(), "world.robot.tool_link",
                   "the robot has no link 'tool_tip'; did you mean 'tool_link'? (the ", only=["check", "run", "compare", "study"])


def run_outputs(hapnav, world, text, out, command="run"):
    """`command` of the scenario `text` (written as scenario.yaml) into `out`: {name: bytes}."""
    r = subprocess.run([hapnav, command, world.write(text), "--out", out, *(["--no-plot"] if command == "run" else [])],
                       capture_output=True, text=True, timeout=TIMEOUT_S)
    check(r.returncode == 0, "%s into %s: exit %d: %s" % (command, out, r.returncode, r.stderr))
    found = {}
    for name in sorted(os.listdir(out)):
        with open(os.path.join(out, name), "rb") as f:
            found[name] = f.read()
    return found


def untouchable_label_in_the_wrong_case(hapnav, world):
    # 'Facial_Nerve' equals one name, 'facial_nerve', when letter case is ignored and none exactly:
    # it matches that one (docs/scenarios.md "Names"). check reports the name as the files give it,
    # and run and snapshot give the bytes of the scenario spelt exactly.
    exact = world.text
    world.swap("labels: [facial_nerve,", "labels: [Facial_Nerve,")
    r = subprocess.run([hapnav, "check", "--json", world.write()], capture_output=True, text=True, timeout=TIMEOUT_S)
    check(r.returncode == 0, "check: exit %d: %s" % (r.returncode, r.stderr))
    check(r.stderr == "", "check warned: " + r.stderr)
    labels = json.loads(r.stdout)["untouchable"]["labels"]
    check(labels[0] == "facial_nerve", "check --json reports %s" % labels)
    for command in ("run", "snapshot"):
        wrong = run_outputs(hapnav, world, world.text, os.path.join(world.tmp, command + "_case"), command)
        right = run_outputs(hapnav, world, exact, os.path.join(world.tmp, command + "_exact"), command)
        check(sorted(wrong) == sorted(right), "%s: files %s and %s" % (command, sorted(wrong), sorted(right)))
        for name in right:
            check(wrong[name] == right[name], "%s: %s differs from the run spelt exactly" % (command, name))
    print("check, run and snapshot take 'Facial_Nerve' as 'facial_nerve', the same bytes")


def untouchable_label_ambiguous_by_case(hapnav, world):
    # The vessel mesh relabelled 'Vessel' beside the label table's 'vessel': 'VESSEL' equals both
    # ignoring case and neither exactly, so every command that matches names refuses it, naming both.
    world.swap("label: vessel}", "label: Vessel}")
    world.swap("trigeminal_nerve, vessel]", "trigeminal_nerve, VESSEL]")
    expect_refusal(hapnav, world, world.write(), "untouchable.labels[3]",
                   "'VESSEL' matches 2 names when letter case is ignored and none exactly: 'Vessel', 'vessel'; "
                   "write one of them as it is", only=["check", "run", "compare", "study"])
    # Spelt exactly, either is accepted (an exact name wins).
    for name in ("Vessel", "vessel"):
        text = world.text.replace("trigeminal_nerve, VESSEL]", "trigeminal_nerve, %s]" % name)
        r = subprocess.run([hapnav, "check", world.write(text)], capture_output=True, text=True, timeout=TIMEOUT_S)
        check(r.returncode == 0, "check with '%s': exit %d: %s" % (name, r.returncode, r.stderr))


def label_without_voxels(hapnav, world):
    # The label table names a label no voxel carries: marking it would mark nothing. check used to
    # accept it while run refused it; both refuse it now, listing the names that mark something.
    table = os.path.join(world.tmp, "labels.yaml")
    with open(os.path.join(world.anatomy, "cpa_labels.yaml")) as f:
        text = f.read()
    with open(table, "w") as f:
        f.write(text + "  - {id: 99, name: ghost, color: [1, 2, 3]}\n")
    world.swap(os.path.join(world.anatomy, "cpa_labels.yaml"), table)
    world.swap("labels: [facial_nerve,", "labels: [ghost, facial_nerve,")
    expect_refusal(hapnav, world, world.write(), "untouchable.labels[0]",
                   "no anatomy mesh or volume label is named 'ghost' (the 6 names: brainstem, facial_nerve, ",
                   only=["check", "run", "compare", "study"])


def mesh_in_the_wrong_unit(hapnav, world):
    # A mesh read at 1000 times its size (a scale for mm given to a file in m): its distance field
    # would need more samples than hapnav builds. check counts the field's voxels as run does
    # (sim/scenario/scenario_files.h CheckMeshFieldSize), so every command that builds fields refuses it at
    # the mesh's key with the hint; snapshot and click build none.
    world.swap("{file: %s, label: brainstem}" % os.path.join(world.anatomy, "brainstem.obj"),
               "{file: %s, label: brainstem, scale: 1000}" % os.path.join(world.anatomy, "brainstem.obj"))
    expect_refusal(hapnav, world, world.write(), "world.anatomy.meshes[0].file",
                   "is `scale` the file's unit in metres", only=["check", "run", "compare", "study"])


def deep_urdf_chain(hapnav, world):
    # 30 000 links in one chain: the robot loader must not recurse once per link.
    n = 30000
    parts = ['<robot name="chain">']
    inertial = ('<inertial><mass value="0.01"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" '
                'izz="1e-6"/></inertial>')
    for i in range(n + 1):
        parts.append('<link name="l%d">%s</link>' % (i, inertial))
    for i in range(n):
        parts.append('<joint name="j%d" type="revolute"><parent link="l%d"/><child link="l%d"/>'
                     '<origin xyz="0 0 0.00001"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>'
                     % (i, i, i + 1))
    parts.append("</robot>")
    urdf = os.path.join(world.tmp, "chain.urdf")
    with open(urdf, "w") as f:
        f.write("\n".join(parts))
    world.swap(os.path.join(world.repo, "models", "robot", "microsurgery_arm.urdf"), urdf)
    world.swap("tool_link: tool_link", "tool_link: l%d" % n)
    # `check` solves the arm for every waypoint: the chain's yaw joints cannot move its tip, so the
    # base puts the tip (n × 0.01 mm up, the tool frame at the last link) on the trajectory, which
    # holds that one point.
    world.swap("base: {xyz: [-0.227, 0.0035, -0.0429]}", "base: {xyz: [0.023, 0.0035, %.6f]}" % (0.0105 - n * 1e-5))
    world.swap("tool_frame: {xyz: [0, 0, 0.045], rpy: [3.141592653589793, 0, 0]}", "tool_frame: {xyz: [0, 0, 0]}")
    world.swap("  kind: approach\n", "  kind: waypoints\n  points: [{t: 0, tip: [0.023, 0.0035, 0.0105]}, "
               "{t: 0.1, tip: [0.023, 0.0035, 0.0105]}]\n")
    for key in ["from: [0.023, 0.0035, 0.0105]", "to: [0.023, 0.0035, 0.00375]", "speed: 0.005"]:
        world.swap("  %s\n" % key, "")
    r = subprocess.run([hapnav, "check", world.write()], capture_output=True, text=True, timeout=TIMEOUT_S)
    check(r.returncode == 0, "check: exit %d: %s" % (r.returncode, r.stderr[-2000:]))
    check("robot chain: %d links, %d joints" % (n + 1, n) in r.stdout, "check: %s" % r.stdout)
    print("ok: check loads a %d-link chain" % (n + 1))


CASES = {f.__name__: f for f in [corrupt_mesh, corrupt_volume, mesh_link_loop, mesh_is_a_directory, volume_is_a_fifo,
                                 label_table_is_a_fifo, scenario_is_a_fifo, label_image_is_a_fifo, duplicate_section, rate_999,
                                 stiffness_1e12, duration_1e300, tool_radius_1e300, unknown_tool_link,
                                 untouchable_label_in_the_wrong_case, untouchable_label_ambiguous_by_case, label_without_voxels,
                                 mesh_in_the_wrong_unit,
                                 deep_urdf_chain, two_meshes_one_label, output_dir_is_a_file]}


def run_case(cases, prefix):
    """The reliability scripts' entry point: `SCRIPT HAPNAV REPO_DIR CASE`, CASE one of `cases`,
    run in a fresh temporary folder that is removed afterwards."""
    hapnav, repo, case = sys.argv[1], sys.argv[2], sys.argv[3]
    tmp = tempfile.mkdtemp(prefix=prefix)
    try:
        cases[case](hapnav, World(repo, tmp))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    run_case(CASES, "hapnav_hostile_")
