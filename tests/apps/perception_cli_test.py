#!/usr/bin/python3
"""Command-line tests of `hapnav snapshot`, `hapnav click`, `hapnav label` and of the clicks of a
scenario in `hapnav run`: outputs, determinism and bad input.

usage: perception_cli_test.py HAPNAV SCENARIOS_DIR CASE
"""
import csv
import json
import os
import re
import struct
import subprocess
import sys
import tempfile

CLICKED = "click_marks_facial_nerve.yaml"
LABELLED = "facial_nerve_head_on.yaml"  # names the facial nerve untouchable
SNAPSHOT_FILES = ["colour.png", "depth_um.png", "depth.tiff", "labels.png", "overlay.png", "marked.png", "regions.csv"]
REGION_COLUMNS = ["id", "pixels", "x", "y", "width", "height", "mean_r", "mean_g", "mean_b", "mean_depth_m", "object",
                  "object_name", "support_pixels", "object_pixels", "empty_space_pixels"]


def run(hapnav, *args, cwd=None):
    return subprocess.run([hapnav, *args], capture_output=True, text=True, timeout=240, cwd=cwd)


def check(cond, message):
    if not cond:
        raise SystemExit("FAIL: " + message)


def png_header(path):
    """(width, height, bit depth, colour type) of a PNG."""
    with open(path, "rb") as f:
        data = f.read(33)
    check(data[:8] == b"\x89PNG\r\n\x1a\n", path + " is not a PNG")
    width, height, depth, colour = struct.unpack(">IIBB", data[16:26])
    return width, height, depth, colour


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.reader(f))


def first_click(scenarios):
    """The pixel of the scenario's first click, as 'U,V'."""
    with open(os.path.join(scenarios, CLICKED)) as f:
        m = re.search(r"clicks:\n\s+- \[(\d+), (\d+)\]", f.read())
    check(m is not None, "no [u, v] click in " + CLICKED)
    return m.group(1) + "," + m.group(2)


def snapshot(hapnav, scenarios, out, name=CLICKED):
    r = run(hapnav, "snapshot", os.path.join(scenarios, name), "--out", out)
    check(r.returncode == 0, f"snapshot: exit {r.returncode}: {r.stderr}")
    return r


def snapshot_writes_its_files(hapnav, scenarios, tmp):
    out = os.path.join(tmp, "snap")
    r = snapshot(hapnav, scenarios, out)
    for name in SNAPSHOT_FILES:
        path = os.path.join(out, name)
        check(os.path.getsize(path) > 0, name + " missing or empty")
        check(path in r.stdout, "stdout does not say where " + name + " is")
    check(png_header(os.path.join(out, "colour.png")) == (640, 480, 8, 2), "colour.png is not 640x480 RGB8")
    check(png_header(os.path.join(out, "depth_um.png")) == (640, 480, 16, 0), "depth_um.png is not 640x480 gray16")
    for name in ["labels.png", "overlay.png", "marked.png"]:
        check(png_header(os.path.join(out, name))[:2] == (640, 480), name + " is not 640x480")
    with open(os.path.join(out, "depth.tiff"), "rb") as f:
        check(f.read(4) in (b"II*\x00", b"MM\x00*"), "depth.tiff is not a TIFF")
    rows = read_csv(os.path.join(out, "regions.csv"))
    check(rows[0] == REGION_COLUMNS, "regions.csv header " + ",".join(rows[0]))
    check(len(rows) > 5, "regions.csv: fewer regions than tissues in view")
    names = {row[11] for row in rows[1:]}
    for tissue in ["facial_nerve", "vestibulocochlear_nerve", "tumour"]:
        check(tissue in names, "regions.csv: no region wins " + tissue)
    for row in rows[1:]:
        check(len(row) == len(REGION_COLUMNS), "regions.csv: ragged row")
        check(int(row[12]) <= int(row[13]) <= int(row[1]), "regions.csv: support > object pixels > pixels")
    check(r.stderr == "", "snapshot printed on stderr: " + r.stderr)


def snapshot_same_bytes_twice(hapnav, scenarios, tmp):
    a, b = os.path.join(tmp, "a"), os.path.join(tmp, "b")
    snapshot(hapnav, scenarios, a)
    snapshot(hapnav, scenarios, b)
    for name in SNAPSHOT_FILES:
        with open(os.path.join(a, name), "rb") as fa, open(os.path.join(b, name), "rb") as fb:
            check(fa.read() == fb.read(), name + " differs between two identical snapshots")


def snapshot_marked_preview_follows_the_scenario(hapnav, scenarios, tmp):
    # The clicked scenario marks only the facial nerve before its run; the labelled one the four
    # nerves and the vessel: its preview tints more pixels, the colour image is the same.
    outs = {}
    for name in [CLICKED, LABELLED]:
        outs[name] = os.path.join(tmp, name)
        r = snapshot(hapnav, scenarios, outs[name], name)
        outs[name + "stdout"] = r.stdout
    with open(os.path.join(outs[CLICKED], "colour.png"), "rb") as a, open(os.path.join(outs[LABELLED], "colour.png"), "rb") as b:
        check(a.read() == b.read(), "the same camera and tissue gave different colour images")
    count = lambda text: int(re.search(r"(\d+) of them on untouchable objects", text).group(1))
    check(count(outs[CLICKED + "stdout"]) >= 1, "the clicked nerve's region is not tinted")
    check(count(outs[LABELLED + "stdout"]) > count(outs[CLICKED + "stdout"]), "labels tint no more regions than one click")


def click_names_the_nerve(hapnav, scenarios, tmp):
    at = first_click(scenarios)
    r = run(hapnav, "click", os.path.join(scenarios, CLICKED), "--at", at)
    check(r.returncode == 0, f"click: exit {r.returncode}: {r.stderr}")
    check("facial_nerve" in r.stdout and "marks it untouchable" in r.stdout, "click does not mark the facial nerve: " + r.stdout)
    check(re.search(r"region \d+: \d+ px", r.stdout) is not None, "click does not describe the region: " + r.stdout)
    # The labelled scenario has the nerve untouchable already: the same click releases it.
    r = run(hapnav, "click", os.path.join(scenarios, LABELLED), "--at", at, "--camera", "microscope")
    check(r.returncode == 0 and "releases it" in r.stdout, "click on a marked nerve does not release it: " + r.stdout)
    # The top-left corner sees no tissue.
    r = run(hapnav, "click", os.path.join(scenarios, CLICKED), "--at", "0,0")
    check(r.returncode == 0 and "background" in r.stdout, "a click on background is not reported as such: " + r.stdout)


def click_bad_input_exits_2(hapnav, scenarios, tmp):
    path = os.path.join(scenarios, CLICKED)
    for args, expect in [(["--at", "640,10"], "outside the 640x480 image"), (["--at", "12"], "--at"),
                         (["--at", "a,b"], "--at"), (["--at", "5,5", "--camera", "endoscope"], "no camera named 'endoscope'"),
                         ([], "--at")]:
        r = run(hapnav, "click", path, *args)
        check(r.returncode == 2, f"click {args}: exit {r.returncode}, expected 2")
        check(expect in r.stderr, f"click {args}: stderr lacks '{expect}': {r.stderr}")


def label_any_image(hapnav, scenarios, tmp):
    snap = os.path.join(tmp, "snap")
    snapshot(hapnav, scenarios, snap)
    for depth in ["depth_um.png", "depth.tiff", None]:
        out = os.path.join(tmp, "label_" + str(depth))
        args = ["label", os.path.join(snap, "colour.png"), "--out", out]
        if depth:
            args += ["--depth", os.path.join(snap, depth)]
        r = run(hapnav, *args)
        check(r.returncode == 0, f"label {depth}: exit {r.returncode}: {r.stderr}")
        for name in ["labels.png", "overlay.png", "regions.csv"]:
            check(os.path.getsize(os.path.join(out, name)) > 0, f"label {depth}: {name} missing")
        rows = read_csv(os.path.join(out, "regions.csv"))
        check(rows[0] == REGION_COLUMNS[:10], "label: regions.csv header " + ",".join(rows[0]))
        check(len(rows) > 3, f"label {depth}: too few regions")
    # With the snapshot's own depth the regions are the snapshot's.
    with open(os.path.join(snap, "labels.png"), "rb") as a, open(os.path.join(tmp, "label_depth.tiff", "labels.png"), "rb") as b:
        check(a.read() == b.read(), "label with depth.tiff differs from the snapshot's label map")


def label_bad_input_exits_2(hapnav, scenarios, tmp):
    snap = os.path.join(tmp, "snap")
    snapshot(hapnav, scenarios, snap)
    junk = os.path.join(tmp, "junk.png")
    with open(junk, "w") as f:
        f.write("not an image")
    colour = os.path.join(snap, "colour.png")
    for args, expect in [([junk], "cannot read the image"),
                         ([colour, "--depth", junk], "--depth"),
                         ([colour, "--depth", os.path.join(snap, "labels.png")], "--depth"),
                         ([colour, "--min-region", "0"], "--min-region")]:
        out = os.path.join(tmp, "bad_out")
        r = run(hapnav, "label", *args, "--out", out)
        check(r.returncode == 2, f"label {args}: exit {r.returncode}, expected 2: {r.stderr}")
        check(expect in r.stderr, f"label {args}: stderr lacks '{expect}': {r.stderr}")
        check(not os.path.exists(out), f"label {args}: wrote {out}")


def run_reports_its_clicks(hapnav, scenarios, tmp):
    out = os.path.join(tmp, "run")
    r = run(hapnav, "run", os.path.join(scenarios, CLICKED), "--no-plot", "--out", out)
    check(r.returncode == 0, f"run: exit {r.returncode}: {r.stderr}")
    lines = [l for l in r.stderr.splitlines() if "click (" in l]
    check(len(lines) == 3, "run: expected 3 click lines on stderr: " + r.stderr)
    with open(os.path.join(out, "summary.json")) as f:
        clicks = json.load(f)["clicks"]
    check([c["outcome"] for c in clicks] == ["marked", "released", "marked"], "summary.json clicks: " + str(clicks))
    check([c["tick"] for c in clicks] == [0, 950, 1050], "summary.json click ticks: " + str(clicks))
    check(all(c["object_name"] == "facial_nerve" and c["changed"] for c in clicks), "summary.json clicks: " + str(clicks))


def bad_clicks_exit_2(hapnav, scenarios, tmp):
    with open(os.path.join(scenarios, CLICKED)) as f:
        original = f.read()
    models = os.path.abspath(os.path.join(scenarios, "..", "models"))
    original = original.replace("../models", models)
    first = first_click(scenarios).replace(",", ", ")
    cases = [
        (f"    - [{first}]", "    - [640, 12]", "untouchable.clicks[0].at", "outside the 640x480 image"),
        ("  camera: microscope\n", "  camera: endoscope\n", "untouchable.camera", "no camera named 'endoscope'"),
        # The soonest the run may end: the approach's end (10.5 − 5 mm at 5 mm/s), longer than the
        # 0.05 s settle window (the arm may have settled by then).
        ("t: 0.95}", "t: 9.5}", "untouchable.clicks[1].t", f"the run may end at {(10.5 - 5) / 5:g} s"),
        ("t: 0.95}", "t: 0.95, when: 1}", "untouchable.clicks[1].when", "unknown key"),
        ("    fx: 600\n", "    fx: 600\n    fov_y: 0.7\n", "cameras[0]", "either fov_y or fx"),
        ("    near: 0.01\n", "    near: 0.3\n", "cameras[0].far", "greater than near"),
    ]
    for old, new, key, expect in cases:
        check(old in original, f"test text {old!r} not in {CLICKED}")
        text = original.replace(old, new, 1)
        bad = os.path.join(tmp, "bad.yaml")
        with open(bad, "w") as f:
            f.write(text)
        line = 1 + text[: text.find(new)].count("\n")
        out = os.path.join(tmp, "out_bad")
        for command in [["run", bad, "--out", out], ["check", bad], ["snapshot", bad, "--out", out]]:
            r = run(hapnav, *command)
            check(r.returncode == 2, f"{command[0]} {new!r}: exit {r.returncode}, expected 2: {r.stderr}")
            check(key in r.stderr and expect in r.stderr, f"{command[0]} {new!r}: stderr lacks {key} / {expect}: {r.stderr}")
            check(re.search(r"bad\.yaml:(\d+):", r.stderr) is not None, f"{new!r}: no file:line: {r.stderr}")
            check(not os.path.exists(out), f"{command[0]} {new!r}: wrote {out}")
        got = int(re.search(r"bad\.yaml:(\d+):", r.stderr).group(1))
        check(line <= got <= line + 1, f"{new!r}: line {got}, expected {line}: {r.stderr}")


def help_documents_flags(hapnav, scenarios, tmp):
    for command, flags in [("snapshot", ["--camera", "--out"]), ("click", ["--at", "--camera"]),
                           ("label", ["--depth", "--out", "--min-region"])]:
        r = run(hapnav, command, "--help")
        check(r.returncode == 0, f"{command} --help: exit {r.returncode}")
        for flag in flags:
            check(flag in r.stdout, f"{command} --help lacks {flag}")


CASES = {f.__name__: f for f in [snapshot_writes_its_files, snapshot_same_bytes_twice,
                                  snapshot_marked_preview_follows_the_scenario, click_names_the_nerve,
                                  click_bad_input_exits_2, label_any_image, label_bad_input_exits_2,
                                  run_reports_its_clicks, bad_clicks_exit_2, help_documents_flags]}


def main():
    hapnav, scenarios, case = sys.argv[1], sys.argv[2], sys.argv[3]
    with tempfile.TemporaryDirectory() as tmp:
        CASES[case](hapnav, scenarios, tmp)
    print("ok", case)
    return 0


if __name__ == "__main__":
    sys.exit(main())
