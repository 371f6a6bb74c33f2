#!/usr/bin/python3
"""Command-line tests of `hapnav live`, the live window, driven by scripts (docs/live.md) under
Xvfb (ctest runs this file through xvfb-run): the screenshot checked by content — the nerve's
region tinted after a scripted click on its pixel, the force arrow drawn once the tool is brought
near the marked nerve — the window closing after --exit-after, and bad input (scripts, flags, a
display that cannot open) exiting 2 with one line; and a network device (the reference client,
scripts/device_client.py) moving the tool instead of the mouse.

usage: live_cli_test.py HAPNAV SCENARIOS_DIR DOCS_DIR DEVICE_CLIENT CASE
"""
import csv
import json
import os
import re
import subprocess
import sys
import tempfile

import matplotlib.image
import numpy as np

CLICKED = "click_marks_facial_nerve.yaml"
TINT = np.array([0, 230, 255])   # perception::TintRegions's default tint
ARROW = np.array([255, 60, 40])  # the force arrow's colour (apps/live/live_workstation.cc)
SATELLITE_GREEN = np.array([51, 230, 51])  # GreenToRed(0) (apps/live/live_display.h), 8-bit


def check(cond, message):
    if not cond:
        raise SystemExit("FAIL: " + message)


def run(hapnav, *args, env=None, timeout=240):
    return subprocess.run([hapnav, *args], capture_output=True, text=True, env=env, timeout=timeout)


def first_click(scenarios):
    """The pixel (u, v) of the bundled click scenario's first click: the facial nerve."""
    with open(os.path.join(scenarios, CLICKED)) as f:
        m = re.search(r"clicks:\n\s+- \[(\d+), (\d+)\]", f.read())
    check(m is not None, "no [u, v] click in " + CLICKED)
    return int(m.group(1)), int(m.group(2))


def unclicked_scenario(scenarios, tmp):
    """The click scenario with no clicks of its own and only the vessel untouchable: the facial
    nerve is unmarked until the window's click."""
    with open(os.path.join(scenarios, CLICKED)) as f:
        text = f.read().replace("../models", os.path.join(os.path.dirname(os.path.abspath(scenarios)), "models"))
    start, end = text.index("untouchable:"), text.index("haptics:")
    path = os.path.join(tmp, "unclicked.yaml")
    with open(path, "w") as f:
        f.write(text[:start] + "untouchable:\n  labels: [vessel]\n" + text[end:])
    return path


def write(tmp, name, text):
    path = os.path.join(tmp, name)
    with open(path, "w") as f:
        f.write(text)
    return path


def rgb8(path):
    image = matplotlib.image.imread(path)
    return np.round(image[:, :, :3] * 255).astype(np.int32)


def region_mask(labels, u, v):
    """The pixels of the labels.png region holding pixel (u, v), less a 2-pixel rim (its border,
    drawn white in the window)."""
    mask = np.all(labels == labels[v, u], axis=2)
    for _ in range(2):
        inner = mask.copy()
        inner[1:, :] &= mask[:-1, :]
        inner[:-1, :] &= mask[1:, :]
        inner[:, 1:] &= mask[:, :-1]
        inner[:, :-1] &= mask[:, 1:]
        mask = inner
    return mask


def live(hapnav, scenario, tmp, events, exit_after, *extra):
    script = write(tmp, "events.yaml", events)
    shot = os.path.join(tmp, "shot.png")
    r = run(hapnav, "live", scenario, "--script", script, "--screenshot", shot, "--exit-after", str(exit_after), *extra)
    check(r.returncode == 0, f"live: exit {r.returncode}: {r.stderr}")
    check(os.path.exists(shot), "no screenshot")
    return r, rgb8(shot)


def click_tints_the_nerve(hapnav, scenarios, docs, client, tmp):
    scenario = unclicked_scenario(scenarios, tmp)
    snap = os.path.join(tmp, "snap")
    r = run(hapnav, "snapshot", scenario, "--out", snap)
    check(r.returncode == 0, f"snapshot: {r.stderr}")
    colour = rgb8(os.path.join(snap, "colour.png"))
    labels = rgb8(os.path.join(snap, "labels.png"))
    u, v = first_click(scenarios)
    rec = os.path.join(tmp, "rec")
    r, shot = live(hapnav, scenario, tmp, f"events:\n  - {{t: 0.3, click: [{u}, {v}]}}\n  - {{t: 0.5, motion_scale: 0.5}}\n"
                   "  - {t: 0.6, aura: 0.0025}\n  - {t: 0.6, stiffness: 500}\n", 1.5, "--record", rec)
    check("motion scale 0.5, force scale 1 from the next tick" in r.stdout, f"no scales line: {r.stdout}")
    # The models rebuilt while running: said, taken by the loop, and kept in summary.json.
    check("force models rebuilt in" in r.stdout
          and "layout cube26, aura 2.5 mm, margin 0 mm, stiffness 500 N/m" in r.stdout,
          f"no rebuild line: {r.stdout}")
    with open(os.path.join(rec, "summary.json")) as f:
        changes = json.load(f)["live"]["model_changes"]
    check(len(changes) == 1 and changes[0]["aura_m"] == 0.0025 and changes[0]["stiffness_N_per_m"] == 500
          and 0 < changes[0]["t_s"] < 1.5, f"summary.json's model_changes: {changes}")
    check(re.search(r"object \d+ \(facial_nerve\): marked untouchable", r.stdout), f"no marking line: {r.stdout}")
    # The window closed by itself after --exit-after: 1.5 s of 1 kHz ticks.
    m = re.search(r"(\d+) ticks in", r.stdout)
    check(m and int(m.group(1)) == 1500, f"expected 1500 ticks: {r.stdout}")
    # --record: the run format, one row per tick, the loop's timing in summary.json.
    with open(os.path.join(rec, "ticks.csv")) as f:
        check(len(f.read().splitlines()) == 1 + 1500, "ticks.csv: not one row per tick")
    with open(os.path.join(rec, "summary.json")) as f:
        loop = json.load(f)["live"]["loop"]
    check(loop["ticks"] == 1500 and loop["period_p50_s"] > 0, f"summary.json's loop: {loop}")
    h, w = colour.shape[:2]
    view = shot[:h, :w]  # the view sits at the window's origin, 1:1
    # The nerve's region: half the view's colour and half the tint (TintRegions), to rounding —
    # on most of its pixels (the tool's shaft, drawn over the view, covers some of them).
    nerve = region_mask(labels, u, v)
    check(nerve.sum() > 200, f"the nerve's region has {nerve.sum()} inner pixels")
    expected = (colour + TINT) / 2
    tinted = np.all(np.abs(view - expected) <= 2, axis=2)[nerve].mean()
    untinted = np.all(np.abs(view - colour) <= 2, axis=2)[nerve].mean()
    check(tinted > 0.8, f"only {tinted:.2f} of the nerve's pixels are tinted")
    check(untinted < 0.05, f"{untinted:.2f} of the nerve's pixels kept their colour")
    # The brainstem (left of the view), not clicked and not untouchable: untinted.
    stem = region_mask(labels, 60, 260)
    kept = np.all(np.abs(view - colour) <= 2, axis=2)[stem].mean()
    check(stem.sum() > 1000 and kept > 0.95, f"the brainstem changed: {kept:.2f} of it kept its colour")


def force_arrow_near_the_marked_nerve(hapnav, scenarios, docs, client, tmp):
    scenario = unclicked_scenario(scenarios, tmp)
    u, v = first_click(scenarios)
    # Mark the nerve, then bring the tool 5.5 mm along the view's axis (0.5 mm a notch): its aura
    # reaches the nerve, 6.25 mm below the start.
    events = f"events:\n  - {{t: 0.2, click: [{u}, {v}]}}\n" + "".join(
        f"  - {{t: {0.4 + 0.1 * i:.1f}, scroll: 1}}\n" for i in range(11))
    r, shot = live(hapnav, scenario, tmp, events, 2.5)
    m = re.search(r"largest force sent ([0-9.]+) N", r.stdout)
    check(m and float(m.group(1)) > 0.05, f"no force sent: {r.stdout}")
    h, w = 480, 640
    arrow = np.all(np.abs(shot[:h, :w] - ARROW) <= 3, axis=2).sum()
    check(arrow >= 20, f"the force arrow has {arrow} pixels")
    # The 3D view (480x480 right of the panels) draws the support model's satellites (cube26),
    # green out of contact, along the ramp to red (GreenToRed: b = 0.2, g = 0.9 − 0.875 (r − 0.2))
    # in it. A satellite out of contact is a disc of radius 2 px (about 12 px): at least half of the
    # 17 away from the nerve show; those in the aura of the nerve (the force is sent, so there are
    # some) are discs of radius 3.5 px (about 35 px), at least one of them.
    scene = shot[:480, 1080:1560]
    green = np.all(np.abs(scene - SATELLITE_GREEN) <= 3, axis=2).sum()
    r, g, b = scene[..., 0], scene[..., 1], scene[..., 2]
    ramp = (np.abs(b - 51) <= 3) & (np.abs(g - (229.5 - 0.875 * (r - 51))) <= 4) & (r > 70)
    check(green >= 8 * 12 // 2, f"the satellites out of contact have {green} pixels")
    check(ramp.sum() >= 20, f"the satellites in contact have {ramp.sum()} pixels")


def docs_demo_plays(hapnav, scenarios, docs, client, tmp):
    """The script that draws docs/images/live.png (scripts/live_figure.sh) plays."""
    shot = os.path.join(tmp, "live.png")
    r = run(hapnav, "live", os.path.join(scenarios, "facial_nerve_head_on.yaml"), "--script",
            os.path.join(docs, "live_demo.yaml"), "--screenshot", shot, "--exit-after", "3")
    check(r.returncode == 0, f"live: exit {r.returncode}: {r.stderr}")
    image = rgb8(shot)
    check(image.shape[:2] == (730, 1560), f"the screenshot is not the 1560x730 window: {image.shape}")
    # The 3D view (480x480 right of the panels) shows the scene: most of it is not the background.
    scene = image[:480, 1080:1560]
    background = np.array([13, 13, 20])  # LightConfig's default background, 8-bit
    drawn = (np.abs(scene - background).max(axis=2) > 8).mean()
    check(drawn > 0.1, f"the 3D view is {drawn:.2f} drawn")
    check("the 3D view drew" in r.stdout and "drew 0 frames" not in r.stdout, f"3D view: {r.stdout}")


def network_device_moves_the_tool(hapnav, scenarios, docs, client, tmp):
    """`--device network`: the reference client's hand, not the mouse, brings the tool onto the
    facial nerve (33.75 mm down at 1:5, as in tests of `serve`) and feels its force."""
    shot = os.path.join(tmp, "shot.png")
    p = subprocess.Popen([hapnav, "live", os.path.join(scenarios, "facial_nerve_head_on.yaml"), "--device", "network",
                          "--port", "0", "--exit-after", "3.5", "--screenshot", shot],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    line = p.stdout.readline()
    m = re.search(r"listening for a network device on udp 127\.0\.0\.1:(\d+)", line)
    if not m:
        p.kill()
        _, err = p.communicate()
        raise SystemExit(f"FAIL: no listening line: {line!r} {err!r}")
    summary = os.path.join(tmp, "client.json")
    c = subprocess.run([sys.executable, client, "--port", m.group(1), "--line", "0,0,-0.03375", "--speed", "0.025",
                        "--duration", "2.3", "--summary", summary], capture_output=True, text=True, timeout=60)
    check(c.returncode == 0, "device_client.py failed: " + c.stderr)
    out, err = p.communicate(timeout=120)
    check(p.returncode == 0, f"hapnav live exited {p.returncode}: {err}")
    with open(summary) as f:
        cs = json.load(f)
    check(cs["all_finite"] and 0.1 < cs["max_force_N"] <= 3.3 + 1e-9, f"the client's max force {cs['max_force_N']}")
    a = re.search(r"(\d+) accepted, 0 refused", out)
    check(a and int(a.group(1)) > 1000, f"the bridge accepted too few states: {out}")
    # The tool rests on the nerve at the end: the support model's force is drawn.
    arrow = np.all(np.abs(rgb8(shot)[:480, :640] - ARROW) <= 3, axis=2).sum()
    check(arrow >= 20, f"the force arrow has {arrow} pixels")


def down_onto_the_nerve(notch_s):
    """The start of a script: the pointer to the view's centre, then down 6.5 mm onto the marked
    nerve, 13 wheel notches of 0.5 mm, one every notch_s seconds from 0.3 s."""
    return "events:\n  - {t: 0.2, move: [320, 240]}\n" + "".join(
        f"  - {{t: {0.3 + notch_s * i:.2f}, scroll: 1}}\n" for i in range(13))


def replay_plays_a_recorded_hand(hapnav, scenarios, docs, client, tmp):
    """A scripted mouse run recorded, then replayed as the master in the window (--device
    replay:DIR): the tool's path comes back (the check and its tolerance are serve's,
    serve_cli_test.check_replay) and the recording's tables are compare's."""
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import serve_cli_test
    scenario = os.path.join(scenarios, "facial_nerve_head_on.yaml")
    # Down onto the marked nerve, a drag of 30 px sideways, then the clutch held while the wheel
    # lifts the hand 2 mm (the slave holds).
    events = down_onto_the_nerve(0.08) + (
        "  - {t: 1.6, press: right}\n  - {t: 1.7, move: [335, 240]}\n  - {t: 1.8, move: [350, 240]}\n"
        "  - {t: 1.9, release: right}\n  - {t: 2.1, key_down: space}\n  - {t: 2.2, scroll: -4}\n"
        "  - {t: 2.5, key_up: space}\n")
    rec, rep = os.path.join(tmp, "rec"), os.path.join(tmp, "rep")
    r, _ = live(hapnav, scenario, tmp, events, 2.8, "--record", rec, "--no-3d")
    r = run(hapnav, "live", scenario, "--device", "replay:" + rec, "--record", rep, "--no-3d")
    print(r.stdout + r.stderr)
    check(r.returncode == 0, f"live --device replay: exit {r.returncode}: {r.stderr}")
    check("replaying the hand of " + os.path.join(rec, "device.csv") in r.stdout, "no replay line")
    serve_cli_test.check = check
    serve_cli_test.check_replay(rec, rep, "live --device replay")
    serve_cli_test.check_recording_tables(rec)


def parameters_change_while_running(hapnav, scenarios, docs, client, tmp):
    """A script changes the satellite layout, the margin, the device profile, the latency and the
    passivity controller while the tool rests on the marked nerve: each is said, taken by the loop
    and kept in summary.json, and every force sent is finite and within its tick's profile."""
    scenario = os.path.join(scenarios, "facial_nerve_head_on.yaml")
    # Down onto the marked nerve, then the changes.
    events = down_onto_the_nerve(0.05) + (
        "  - {t: 1.2, layout: tip}\n  - {t: 1.2, margin: 0.0002}\n  - {t: 1.4, profile: desktop}\n"
        "  - {t: 1.6, latency: 0.02}\n  - {t: 1.8, passivity: on}\n  - {t: 2.1, latency: 0}\n"
        "  - {t: 2.3, layout: cube26}\n")
    rec = os.path.join(tmp, "rec")
    r, _ = live(hapnav, scenario, tmp, events, 2.8, "--record", rec, "--no-3d")
    for line in ["layout tip, aura 2 mm, margin 0.2 mm", "layout cube26, aura 2 mm, margin 0.2 mm",
                 "device profile desktop (max 7.9 N) from the next tick", "latency 20 ms (one way) from the next tick",
                 "latency 0 ms (one way)", "passivity controller on from the next tick"]:
        check(line in r.stdout, f"no {line!r} in {r.stdout}")
    check("link changed at" in r.stderr, f"the loop's change not said: {r.stderr}")
    with open(os.path.join(rec, "summary.json")) as f:
        live_summary = json.load(f)["live"]
    models = live_summary["model_changes"]
    check(len(models) == 2 and models[0]["layout"] == "tip" and models[0]["margin_m"] == 0.0002
          and models[1]["layout"] == "cube26" and models[1]["margin_m"] == 0.0002
          and 0 < models[0]["t_s"] < models[1]["t_s"] < 2.8, f"summary.json's model_changes: {models}")
    links = live_summary["link_changes"]
    times = [c["t_s"] for c in links]
    check(len(links) >= 4 and times == sorted(times) and 0 < times[0] and times[-1] < 2.8, f"link_changes: {links}")
    check(any(c["latency_s"] == 0.02 for c in links), f"no 20 ms latency in {links}")
    last = links[-1]
    check(last["profile"] == "desktop" and last["max_force_N"] == 7.9 and last["latency_s"] == 0
          and last["passivity"], f"the last link change: {last}")
    check(live_summary["profile_refusals"] == 0, f"refusals: {live_summary['profile_refusals']}")
    # device.csv: every force sent finite and within the bound of its tick's profile — touch's
    # 3.3 N until the first change to desktop's 7.9 N (its t is the first tick with it), the CSV's
    # rounding aside (1e-9 N).
    desktop_from = min(c["t_s"] for c in links if c["profile"] == "desktop")
    with open(os.path.join(rec, "device.csv")) as f:
        rows = list(csv.DictReader(f))
    check(len(rows) == 2800, f"device.csv has {len(rows)} rows")
    largest = 0.0
    for row in rows:
        force = np.array([float(row[k]) for k in ("fx", "fy", "fz")])
        bound = 7.9 if float(row["t"]) >= desktop_from - 1e-9 else 3.3
        check(np.all(np.isfinite(force)) and np.linalg.norm(force) <= bound + 1e-9, f"force {force} at t {row['t']}")
        largest = max(largest, np.linalg.norm(force))
    check(largest > 0.05, f"no force sent: {largest}")
    # With a network device a profile allowing more force than it started with is refused, in the
    # panel and on stdout; one as strong is taken.
    script = write(tmp, "network.yaml", "events:\n  - {t: 0.2, profile: desktop}\n  - {t: 0.4, profile: omni}\n")
    r = run(hapnav, "live", scenario, "--device", "network", "--port", "0", "--script", script, "--exit-after", "1",
            "--no-3d")
    check(r.returncode == 0, f"live --device network: exit {r.returncode}: {r.stderr}")
    check("profile desktop refused: a network device is connected, started as touch (max 3.3 N)" in r.stdout,
          f"no refusal: {r.stdout}")
    check("device profile omni (max 3.3 N) from the next tick" in r.stdout, f"omni not taken: {r.stdout}")
    # Started with a latency and the controller on (--latency, --passivity): said, kept in
    # summary.json, nothing changed while running; the panel starts from them.
    rec = os.path.join(tmp, "started")
    r = run(hapnav, "live", scenario, "--latency", "0.05", "--passivity", "--exit-after", "1", "--no-3d", "--record", rec)
    check(r.returncode == 0 and "latency 50 ms one way, passivity controller on" in r.stdout,
          f"live --latency --passivity: exit {r.returncode}: {r.stdout} {r.stderr}")
    with open(os.path.join(rec, "summary.json")) as f:
        started = json.load(f)["live"]
    check(started["latency_s"] == 0.05 and started["passivity"] is True and started["link_changes"] == [],
          f"summary.json: {started['latency_s']} {started['passivity']} {started['link_changes']}")


def one_line_exit_2(r, what, needle):
    check(r.returncode == 2, f"{what}: exit {r.returncode}, expected 2: {r.stderr}")
    lines = r.stderr.strip().splitlines()
    check(len(lines) == 1, f"{what}: expected one line, got {r.stderr!r}")
    check(needle in lines[0], f"{what}: {needle!r} not in {lines[0]!r}")


def bad_input_exits_2(hapnav, scenarios, docs, client, tmp):
    scenario = os.path.join(scenarios, "facial_nerve_head_on.yaml")
    bad_scripts = [
        ("events:\n  - {click: [1, 2]}\n", 2, "t"),
        ("events:\n  - {t: 1, click: [1, 2], move: [3, 4]}\n", 2, "one action per event"),
        ("events:\n  - {t: 0.5, key: hyper}\n", 2, "unknown key 'hyper'"),
        ("events:\n  - {t: 0.5, press: middle}\n", 2, "expected left or right"),
        ("events:\n  - {t: -1, move: [1, 2]}\n", 2, "must be >= 0"),
        ("events:\n  - {t: 1, move: [1.5, 2]}\n", 2, "expected an integer"),
        ("events:\n  - {t: 1, motion_scale: 2}\n", 2, "must be in (0, 1]"),
        ("events:\n  - {t: 1, jump: 3}\n", 2, "expected one action"),
        ("events:\n  - {t: 1, move: [1, 2], speed: 3}\n", 2, "unknown key"),
        ("events: 3\n", 1, "expected a list"),
        ("event: []\n", 1, "events"),
        ("events:\n  - {t: 1, support: sum}\n  - {t: 2, support: nonsense}\n", 3, "nonsense"),
        ("events:\n  - {t: 1, layout: hexagon}\n", 2, "unknown layout 'hexagon'"),
        ("events:\n  - {t: 1, margin: -0.1}\n", 2, "margin: must be in [0, 0.005]"),
        ("events:\n  - {t: 1, margin: .inf}\n", 2, "margin: must be a finite number"),
        ("events:\n  - {t: 1, profile: phantom}\n", 2, "unknown device profile 'phantom'"),
        ("events:\n  - {t: 1, latency: 1}\n", 2, "latency: must be in [0, 0.2]"),
        ("events:\n  - {t: 1, latency: -0.02}\n", 2, "latency: must be in [0, 0.2]"),
        ("events:\n  - {t: 1, passivity: yes}\n", 2, "passivity: expected on or off"),
    ]
    for text, line, needle in bad_scripts:
        path = write(tmp, "bad.yaml", text)
        r = run(hapnav, "live", scenario, "--script", path, "--exit-after", "1")
        one_line_exit_2(r, repr(text), needle)
        check(f"bad.yaml:{line}:" in r.stderr, f"{text!r}: no bad.yaml:{line}: in {r.stderr!r}")
    for args, needle in [(["--device", "joystick"], "--device"),
                         (["--screenshot", os.path.join(tmp, "no", "such", "shot.png")], "--screenshot"),
                         (["--fps", "0"], "--fps"),
                         (["--script", os.path.join(tmp, "missing.yaml")], "missing.yaml"),
                         (["--camera", "endoscope"], "--camera"),
                         (["--latency", "0.3"], "--latency: must be in [0, 0.2]")]:
        r = run(hapnav, "live", scenario, *args, "--exit-after", "1")
        one_line_exit_2(r, " ".join(args), needle)
    # A display that cannot open (none at :999, whatever xvfb-run started).
    env = dict(os.environ, DISPLAY=":999")
    env.pop("WAYLAND_DISPLAY", None)
    r = run(hapnav, "live", scenario, "--exit-after", "1", env=env)
    one_line_exit_2(r, "DISPLAY=:999", "cannot open a window on display ':999'")


def help_documents_flags(hapnav, scenarios, docs, client, tmp):
    r = run(hapnav, "live", "--help")
    check(r.returncode == 0, r.stderr)
    for flag in ["--script", "--screenshot", "--exit-after", "--device", "--camera", "--fps", "--hand-stiffness", "--no-3d",
                 "--support", "--motion-scale", "--port", "--latency", "--passivity"]:
        check(flag in r.stdout, f"--help does not document {flag}")


CASES = {f.__name__: f for f in [click_tints_the_nerve, force_arrow_near_the_marked_nerve, docs_demo_plays,
                                  network_device_moves_the_tool, replay_plays_a_recorded_hand,
                                  parameters_change_while_running, bad_input_exits_2, help_documents_flags]}


def main():
    hapnav, scenarios, docs, client, case = sys.argv[1:6]
    with tempfile.TemporaryDirectory() as tmp:
        CASES[case](hapnav, scenarios, docs, client, tmp)
    print("ok", case)
    return 0


if __name__ == "__main__":
    sys.exit(main())
