#!/usr/bin/python3
"""Command-line tests of `hapnav serve` with the reference device client over loopback
(scripts/device_client.py): the recording, the forces the client receives, the round-trip
latency, the watchdog's ramp, the refusal of malformed datagrams, SIGINT, and bad input.

usage: serve_cli_test.py HAPNAV SCENARIOS_DIR DEVICE_CLIENT CASE
"""
import csv
import json
import math
import os
import re
import signal
import socket
import subprocess
import sys
import tempfile
import time

BUNDLED = "facial_nerve_head_on.yaml"
PERIOD = 1e-3          # the bridge's period T
TIMEOUT = 0.05         # the watchdog's defaults (docs/device.md)
RAMP = 0.05
MAX_FORCE = 3.3        # the touch profile's max force, N


def check(cond, message):
    if not cond:
        raise SystemExit("FAIL: " + message)


def start_serve(hapnav, *args):
    """`hapnav serve` started, and the port it printed once it listens."""
    p = subprocess.Popen([hapnav, "serve", *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    line = p.stdout.readline()
    m = re.search(r"listening on udp 127\.0\.0\.1:(\d+)", line)
    if not m:
        p.kill()
        _, err = p.communicate()
        raise SystemExit(f"FAIL: no listening line: {line!r} {err!r}")
    d = re.search(r"is the handle at \[([-0-9., ]+)\] m \(D\)", line)
    end_D = [float(v) for v in d.group(1).split(",")] if d else None
    return p, int(m.group(1)), end_D, line


def loopback_round_trip(hapnav, scenarios, client, tmp):
    rec = os.path.join(tmp, "rec")
    p, port, end_D, _ = start_serve(hapnav, os.path.join(scenarios, BUNDLED), "--port", "0", "--exit-after", "4",
                                    "--record", rec)
    check(end_D is not None and abs(end_D[2] + 6.75e-3 / 0.2) < 1e-6, f"the last waypoint in D: {end_D}")
    # The hand goes to the scenario's last waypoint (33.75 mm down at 1:5, 0.5 mm into the facial
    # nerve) at 25 mm/s (1.35 s), holds, and stops sending at 2.0 s; the client listens to 2.3 s.
    # Every 50th datagram is malformed (four kinds in turn).
    log, summary_path = os.path.join(tmp, "client.csv"), os.path.join(tmp, "client.json")
    c = subprocess.run([sys.executable, client, "--port", str(port), "--line", ",".join(map(str, end_D)),
                        "--speed", "0.025", "--duration", "2.3", "--send-for", "2.0", "--bad-every", "50",
                        "--log", log, "--summary", summary_path], capture_output=True, text=True, timeout=60)
    check(c.returncode == 0, "device_client.py failed: " + c.stderr)
    out, err = p.communicate(timeout=60)
    check(p.returncode == 0, f"hapnav serve exited {p.returncode}: {err}")
    print(c.stdout + out + err)
    with open(summary_path) as f:
        cs = json.load(f)
    with open(os.path.join(rec, "summary.json")) as f:
        s = json.load(f)
    live = s["live"]

    # The recording is the run format: ticks.csv one row per tick, every field a number; the tip
    # moved down by the hand's 33.75 mm at 1:5 = 6.75 mm, less the nerve's push back on the tool
    # (it ends 0.5 mm into the nerve's collider: at least 5 mm of the 6.75 mm).
    for name in ["ticks.csv", "device.csv", "summary.json", "metrics.csv", "forces.png"]:
        check(os.path.isfile(os.path.join(rec, name)), "missing " + name)
    # compare's table: one row per model of the scenario (all eight), as `compare` writes it.
    with open(os.path.join(rec, "metrics.csv"), newline="") as f:
        metrics = list(csv.DictReader(f))
    check([m["model"] for m in metrics] == [m["model"] for m in s["models"]] and len(metrics) == 8, "metrics.csv")
    with open(os.path.join(rec, "ticks.csv"), newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    for col in ["t", "tip_z", "tool_distance", "max_normal_mag"]:
        check(col in header, "ticks.csv lacks " + col)
    check(len(rows) - 1 == s["ticks"] == live["loop"]["ticks"], f"ticks.csv rows {len(rows) - 1}, summary {s['ticks']}")
    check(live["dropped_records"] == 0, "records dropped")
    values = [[float(v) for v in r] for r in rows[1:]]
    z = header.index("tip_z")
    check(values[0][z] - min(r[z] for r in values) > 5e-3, "the tool did not move down 5 mm")
    check(any(e["tissue"] == "facial_nerve" for e in s["contacts"]), "no contact with the facial nerve")

    # The client's forces: finite, within the profile, and felt (the nerve pushes back).
    check(cs["all_finite"], "a non-finite force")
    check(0.1 < cs["max_force_N"] <= MAX_FORCE + 1e-9, f"max force {cs['max_force_N']}")
    check(live["device"]["max_sent_force_N"] <= MAX_FORCE + 1e-9, "the bridge sent beyond the profile")

    # Every malformed datagram was refused and counted; every other one accepted.
    d = live["device"]
    check(d["refused_total"] == cs["bad_sent"] > 0, f"refused {d['refused_total']} of {cs['bad_sent']} malformed")
    for reason in ["non_finite", "missing_field", "bad_quaternion", "syntax"]:
        check(d["refused"][reason] > 0, "no refusal for " + reason)
    check(d["accepted"] == cs["sent"] - cs["bad_sent"], f"accepted {d['accepted']}")

    # Round trip over loopback. A state waits for the bridge's next period to be read and answered
    # (< T), plus the bridge's own lateness in starting that period (its loop's p99 period beyond
    # T, measured in the same run), plus the client's wake-up and the two datagrams' passage.
    # Loopback passes a datagram in tens of µs; the client is woken from select() at once unless
    # descheduled, and under ctest -j2 the other core runs another test, so allow 2 ms for it (two
    # of CFS's 0.75 ms minimum slices and the client's Python work of about 0.1 ms per datagram).
    bound = PERIOD + max(0.0, live["loop"]["period_p99_s"] - PERIOD) + 2e-3
    check(cs["rtt_samples"] > 1000, "too few round trips")
    check(cs["rtt_p99_s"] < bound, f"round trip p99 {cs['rtt_p99_s']} s >= bound {bound} s")

    # The watchdog: after the client's last valid state the bridge keeps the force for the timeout,
    # then ramps it to zero over the ramp. Seen from the client, zero arrives by timeout + ramp + the
    # bridge's read of the last state (< T) + the reply's period (< T) + the round-trip allowance
    # above (2 ms) + 5 ms of margin for a late loop tick on a loaded machine.
    check(cs["ramping_after_s"] is not None and cs["ramping_after_s"] >= TIMEOUT,
          f"RAMPING after {cs['ramping_after_s']}")
    margin = 2 * PERIOD + 2e-3 + 5e-3
    check(cs["zero_after_s"] is not None and cs["zero_after_s"] <= TIMEOUT + RAMP + margin,
          f"zero force after {cs['zero_after_s']} s, more than {TIMEOUT + RAMP + margin}")
    check(live["device"]["watchdog"]["trips"] == 1, "watchdog trips")
    check(live["device"]["final_state"] == "FAULT", "final state")
    # During the ramp the gain only falls (loopback keeps the order of the datagrams).
    with open(log, newline="") as f:
        ramp = [float(r["gain"]) for r in csv.DictReader(f) if r["state"] == "RAMPING"]
    check(len(ramp) > 20 and all(b <= a for a, b in zip(ramp, ramp[1:])), "the gain did not fall monotonically")
    for k in ["period_p50_s", "period_p99_s", "period_max_s", "overruns"]:
        check(k in live["loop"], "summary.json live.loop lacks " + k)


def sigint_writes_the_recording(hapnav, scenarios, client, tmp):
    """No --exit-after: SIGINT ends the run and the recording is still written. The client plays
    timed points from a CSV: 10 mm down in D over 0.3 s, held to 0.5 s."""
    rec = os.path.join(tmp, "rec")
    p, port, _, _ = start_serve(hapnav, os.path.join(scenarios, BUNDLED), "--port", "0", "--record", rec, "--no-plot")
    points = os.path.join(tmp, "points.csv")
    with open(points, "w") as f:
        f.write("t,x,y,z\n0,0,0,0\n0.3,0,0,-0.01\n")
    c = subprocess.run([sys.executable, client, "--port", str(port), "--csv", points, "--duration", "0.5"],
                       capture_output=True, text=True, timeout=60)
    check(c.returncode == 0, "device_client.py --csv failed: " + c.stderr)
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=60)
    check(p.returncode == 0, f"exit {p.returncode} on SIGINT: {err}")
    with open(os.path.join(rec, "summary.json")) as f:
        s = json.load(f)
    check(s["ticks"] > 500 and s["live"]["events"][0]["to"] == "ENABLED", "summary after SIGINT")
    check(not os.path.exists(os.path.join(rec, "forces.png")), "--no-plot drew forces.png")
    with open(os.path.join(rec, "device.csv"), newline="") as f:
        pz = [float(r["pz"]) for r in csv.DictReader(f)]
    # The handle reached the CSV's last point (10 mm down), exactly as sent.
    check(min(pz) == -0.01, f"the handle went to {min(pz)} m, not -0.01 m")
    with open(os.path.join(rec, "ticks.csv"), newline="") as f:
        tip_z = [float(r["tip_z"]) for r in csv.DictReader(f)]
    # 10 mm at 1:5 is 2 mm at the tip; the arm's joint loops (time constant 33 ms) follow within
    # the 0.2 s hold to a tenth of that.
    check(abs((tip_z[0] - min(tip_z)) - 2e-3) < 0.2e-3, f"the tip moved {tip_z[0] - min(tip_z)} m, not 2 mm")


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def record_a_hand(hapnav, scenarios, client, rec, seconds=3.0, *serve_args):
    """A recording of `serve` (with `serve_args`) driven by the reference client from timed
    points: down onto the facial nerve (the scenario's last waypoint, 33.75 mm in D) in 1.35 s,
    held, 10 mm sideways, then the clutch from 2.2 s while the hand lifts 13.75 mm (the slave
    holds)."""
    p, port, end_D, start = start_serve(hapnav, os.path.join(scenarios, BUNDLED), "--port", "0", "--exit-after",
                                        str(seconds), "--record", rec, *serve_args)
    points = rec + ".points.csv"
    z = end_D[2]
    with open(points, "w") as f:
        f.write(f"t,x,y,z\n0,0,0,0\n1.35,0,0,{z}\n1.6,0,0,{z}\n2.0,0.01,0,{z}\n2.3,0.01,0,{z}\n2.6,0.01,0,-0.02\n")
    c = subprocess.run([sys.executable, client, "--port", str(port), "--csv", points, "--duration",
                        str(seconds - 0.2), "--clutch-from", "2.2"], capture_output=True, text=True, timeout=60)
    check(c.returncode == 0, "device_client.py failed: " + c.stderr)
    out, err = p.communicate(timeout=60)
    check(p.returncode == 0, f"hapnav serve exited {p.returncode}: {err}")
    return start + out + err


def starts_with_latency_and_passivity(hapnav, scenarios, client, tmp):
    """--latency and --passivity set the link from the first tick: said on the start line and in
    summary.json, nothing changed while running, and the slave's target follows the handle exactly
    L ticks later. The mapping is a similarity (the target's displacement is the motion scale
    times the handle's, in length), so before the clutch |g_k − g_0| = s·|h_(k−L) − h_0| holds to
    the CSVs' rounding at L = 20 ticks and at no other lag; without the flags, at lag 0."""
    def lag_of(rec):
        dev, ticks = read_csv(os.path.join(rec, "device.csv")), read_csv(os.path.join(rec, "ticks.csv"))
        with open(os.path.join(rec, "summary.json")) as f:
            live = json.load(f)["live"]
        s = live["motion_scale"]
        h = [[float(r["p" + a]) for a in "xyz"] for r in dev]
        g = [[float(r["target_" + a]) for a in "xyz"] for r in ticks]
        # Up to the clutch, or to a watchdog trip on a machine too busy for the client's 1 kHz
        # (the readings then hold, and the recovery may re-anchor the mapping).
        end = next(k for k, r in enumerate(dev) if int(r["clutch"]) or r["state"] in ("RAMPING", "FAULT"))
        check(end > 500, f"{rec}: only {end} ticks before the clutch or a watchdog trip")
        errs = {lag: max(abs(math.dist(g[k], g[0]) - s * math.dist(h[k - lag], h[0])) for k in range(lag + 1, end))
                for lag in range(0, 41)}
        return min(errs, key=errs.get), errs, live
    rec = os.path.join(tmp, "rec")
    out = record_a_hand(hapnav, scenarios, client, rec, 3.0, "--latency", "0.02", "--passivity")
    check("support model max_normal, latency 20 ms one way, passivity controller on" in out, f"start line: {out}")
    lag, errs, live = lag_of(rec)
    check(live["latency_s"] == 0.02 and live["passivity"] is True and live["link_changes"] == [],
          f"summary.json: latency {live['latency_s']}, passivity {live['passivity']}, changes {live['link_changes']}")
    # The CSVs carry 9–10 significant digits of positions below 0.1 m: 1e-9 m bounds their rounding,
    # while a lag one tick off misses by the hand's travel in a tick (tens of µm here).
    check(lag == 20 and errs[20] <= 1e-9 < min(errs[19], errs[21]), f"target lag {lag} ticks, errors {errs[lag]:.3g} m "
          f"(19: {errs[19]:.3g}, 21: {errs[21]:.3g})")
    plain = os.path.join(tmp, "plain")
    record_a_hand(hapnav, scenarios, client, plain, 3.0)
    lag, errs, live = lag_of(plain)
    check(live["latency_s"] == 0 and live["passivity"] is False and lag == 0 and errs[0] <= 1e-9,
          f"without the flags: lag {lag}, error {errs[lag]:.3g} m, summary {live['latency_s']} {live['passivity']}")


def check_replay(rec, rep, what):
    """The replay `rep` of recording `rec`: every tick, the watchdog never fired, and the tool's
    path within the timing the replay cannot control of the recorded one."""
    with open(os.path.join(rep, "summary.json")) as f:
        live = json.load(f)["live"]
    a, b = read_csv(os.path.join(rec, "ticks.csv")), read_csv(os.path.join(rep, "ticks.csv"))
    # Without --exit-after the replay runs as long as the recording: the same ticks.
    check(len(a) == len(b) > 1000, f"{what}: {len(b)} ticks replayed of {len(a)}")
    # States from the first tick to the last, all valid: the force never ramped down.
    d = live["device"]
    check(d["watchdog"]["trips"] == 0 and d["refused_total"] == 0 and d["final_state"] == "ENABLED", f"{what}: {d}")
    check([e["to"] for e in live["events"]] == ["ENABLED"], f"{what}: events {live['events']}")
    # Which recorded row tick k reads is not exact (replay_master.h): row k or k − 1 by the
    # client's phase, plus the replay loop's lateness (a late tick reads a newer state), plus a
    # period per period the loop skipped, plus the replay client's own lateness in sending, which
    # the 2-core test machine under ctest -j2 keeps within 5 ms. So W = 2T + max late + skipped·T +
    # 5 ms: n = W / T ticks, or more where a tick read a row further from its own (measured below).
    late = max(float(r["late"]) for r in read_csv(os.path.join(rep, "device.csv")))
    window = 2 * PERIOD + late + live["loop"]["skipped_periods"] * PERIOD + 5e-3
    # Every state the replay's loop read is a recorded row's: row j read at tick k (of equal rows,
    # the nearest), |j − k| + 2 the window it shows (the phase, and the arm's tick apart).
    state = lambda r: tuple(r[c] for c in ("px", "py", "pz", "qx", "qy", "qz", "qw", "vx", "vy", "vz", "clutch"))
    rows = {}
    for j, r in enumerate(read_csv(os.path.join(rec, "device.csv"))):
        rows.setdefault(state(r), []).append(j)
    shift = 0
    for k, r in enumerate(read_csv(os.path.join(rep, "device.csv"))):
        check(state(r) in rows, f"{what}: tick {k + 1} read a state that is in no recorded row")
        shift = max(shift, min(abs(j - k) for j in rows[state(r)]))
    n = max(math.ceil(window / PERIOD), shift + 2)
    window = n * PERIOD
    # The recorded clutch came back: pressed on the replay's ticks within the window of its press
    # and of its release.
    ca = sum(int(r["clutch"]) for r in read_csv(os.path.join(rec, "device.csv")))
    cb = sum(int(r["clutch"]) for r in read_csv(os.path.join(rep, "device.csv")))
    check(ca > 100 and abs(ca - cb) <= 2 * n, f"{what}: clutch ticks {cb}, recorded {ca} (window {n} ticks)")
    # The tip: a replay that reads row k + s at tick k puts the tip where the recorded one was at
    # k + s, while s holds. Where s changes (a stall, the phases), the slave's target jumps by
    # at most the recorded target's travel over the window, and the tracking controller passes
    # that difference on to the tip, decaying, without amplifying it. So the replayed tip at tick
    # k is within the recorded tip's travel over the window around k, plus the recorded target's
    # travel over it, plus the tip's largest travel in one tick (its response to a target that
    # arrived a tick apart).
    point = lambda r, name: (float(r[name + "_x"]), float(r[name + "_y"]), float(r[name + "_z"]))
    ta, tb, ga = [point(r, "tip") for r in a], [point(r, "tip") for r in b], [point(r, "target") for r in a]
    travel = lambda x, k: max(math.dist(x[j], x[k]) for j in range(max(0, k - n), min(len(x), k + n + 1)))
    step = max(math.dist(ta[k], ta[k + 1]) for k in range(len(ta) - 1))
    worst = 0.0
    for k in range(len(ta)):
        tip_travel, target_travel = travel(ta, k), travel(ga, k)
        err = math.dist(tb[k], ta[k])
        worst = max(worst, err)
        check(err <= tip_travel + target_travel + step,
              f"{what}: tick {k + 1}: the tip {err * 1e3:.4f} mm from the recorded, more than its travel over "
              f"{window * 1e3:.1f} ms ({tip_travel * 1e3:.4f} mm) + its target's ({target_travel * 1e3:.4f} mm) "
              f"+ one tick's ({step * 1e3:.4f} mm)")
    moved = max(math.dist(t, ta[0]) for t in ta)
    check(moved > 5e-3, f"{what}: the recorded tip moved only {moved} m")
    print(f"{what}: the replayed tip at most {worst * 1e3:.4f} mm from the recorded (window {window * 1e3:.1f} ms, "
          f"rows read at most {shift} ticks off, the tip moved {moved * 1e3:.2f} mm)")


def replay_reproduces_the_tool_path(hapnav, scenarios, client, tmp):
    rec, rep = os.path.join(tmp, "rec"), os.path.join(tmp, "rep")
    print(record_a_hand(hapnav, scenarios, client, rec))
    r = subprocess.run([hapnav, "serve", os.path.join(scenarios, BUNDLED), "--device", "replay:" + rec, "--record",
                        rep], capture_output=True, text=True, timeout=60)
    print(r.stdout + r.stderr)
    check(r.returncode == 0, f"serve --device replay: exit {r.returncode}: {r.stderr}")
    check("replaying the hand of " + os.path.join(rec, "device.csv") in r.stdout, "no replay line")
    check_replay(rec, rep, "serve --device replay")
    check_recording_tables(rec)


def check_recording_tables(rec):
    """compare's table, the plots and the metrics of what a person did: metrics.csv as `compare`
    writes it, each model's peak force the largest in ticks.csv, and forces.png redrawn from the
    recording's ticks.csv by the plot script."""
    metrics = read_csv(os.path.join(rec, "metrics.csv"))
    ticks = read_csv(os.path.join(rec, "ticks.csv"))
    with open(os.path.join(rec, "metrics.csv")) as f:
        header = f.readline().strip()
    check(header == "model,jump_N_per_mm,jitter_deg_per_mm,onset_mm,peak_N,contacts,contact_ticks,"
          "unfelt_contact_ticks", f"metrics.csv header {header}")
    check(len(metrics) == 8, "metrics.csv: not the eight models")
    for m in metrics:
        # Both printed with 9 significant digits: equal to a relative 1e-8 (two roundings).
        peak = max(float(r[m["model"] + "_mag"]) for r in ticks)
        check(abs(float(m["peak_N"]) - peak) <= 1e-8 * max(peak, 1e-12) + 1e-15,
              f"{m['model']}: peak_N {m['peak_N']}, ticks.csv's largest {peak}")
    check(float(next(m for m in metrics if m["model"] == "max_normal")["peak_N"]) > 0.1, "no force felt")
    png = os.path.join(rec, "again.png")
    plot = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts", "plot_forces.py")
    r = subprocess.run([sys.executable, plot, os.path.join(rec, "ticks.csv"), png], capture_output=True, text=True,
                       timeout=120)
    check(r.returncode == 0 and os.path.getsize(png) > 10000, f"plot_forces.py on the recording: {r.stderr}")


def bad_input_exits_2_and_writes_nothing(hapnav, scenarios, client, tmp):
    scenario = os.path.join(scenarios, BUNDLED)
    # A copy listing max_normal only, its files found from the temporary directory.
    with open(scenario) as f:
        text = f.read().replace("../models/", os.path.abspath(os.path.join(scenarios, "..", "models")) + "/")
    one_model = os.path.join(tmp, "one_model.yaml")
    with open(one_model, "w") as f:
        f.write(re.sub(r"models: \[.*\]", "models: [max_normal]", text))
    # A recording whose device.csv has a handle position that is not a number on its line 3.
    broken = os.path.join(tmp, "broken")
    os.makedirs(broken)
    with open(os.path.join(broken, "device.csv"), "w") as f:
        f.write("t,px,py,pz,qx,qy,qz,qw,vx,vy,vz,clutch,coag\n0.001,0,0,0,0,0,0,1,0,0,0,0,0\n"
                "0.002,0,x,0,0,0,0,1,0,0,0,0,0\n")
    no_clutch = os.path.join(tmp, "no_clutch")
    os.makedirs(no_clutch)
    with open(os.path.join(no_clutch, "device.csv"), "w") as f:
        f.write("t,px,py,pz,qx,qy,qz,qw,vx,vy,vz,coag\n0.001,0,0,0,0,0,0,1,0,0,0,0\n")
    held = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    held.bind(("127.0.0.1", 0))
    busy = held.getsockname()[1]
    cases = [
        (["--port", "70000"], "--port"),
        (["--motion-scale", "5"], "--motion-scale"),
        (["--exit-after", "-1"], "--exit-after"),
        (["--profile", "nope"], "--profile"),
        (["--support", "nope"], "--support"),
        (["--host", "localhost"], "--host"),
        (["--host", "192.0.2.1"], "--host: cannot bind UDP 192.0.2.1:47011"),  # TEST-NET-1: no local address
        (["--watchdog-timeout", "0"], "--watchdog-timeout"),
        (["--rt-priority", "100"], "--rt-priority"),
        (["--latency", "0.5"], "--latency: must be in [0, 0.2] (the one-way latency, s), got 0.5"),
        (["--latency", "-0.001"], "--latency: must be in [0, 0.2]"),
        (["--latency", "nan"], "--latency: must be in [0, 0.2]"),
        (["--port", str(busy)], f"--port: cannot bind UDP 127.0.0.1:{busy}"),
        (["--device", "mouse"], "--device: expected network or replay:DIR, got 'mouse'"),
        (["--device", "replay:"], "--device: replay: needs a recording's directory"),
        (["--device", "replay:" + os.path.join(tmp, "nowhere")], "nowhere: not a directory"),
        (["--device", "replay:" + tmp], os.path.join(tmp, "device.csv") + ": no such file"),
        (["--device", "replay:" + broken], os.path.join(broken, "device.csv") + ":3:9: py: 'x' is not a finite number"),
        (["--device", "replay:" + no_clutch], os.path.join(no_clutch, "device.csv") + ":1:1: clutch: missing column"),
    ]
    for args, expected in cases:
        rec = os.path.join(tmp, "rec")
        duration = [] if "--exit-after" in args else ["--exit-after", "1"]
        r = subprocess.run([hapnav, "serve", scenario, *duration, "--record", rec, *args],
                           capture_output=True, text=True, timeout=120)
        check(r.returncode == 2, f"{args}: exit {r.returncode}: {r.stderr}")
        lines = r.stderr.strip().splitlines()
        check(len(lines) == 1 and lines[0].startswith("hapnav: ") and expected in lines[0], f"{args}: {r.stderr!r}")
        check(not os.path.exists(rec), f"{args}: wrote {rec}")
    a_file = os.path.join(tmp, "a_file")
    with open(a_file, "w") as f:
        f.write("not a directory\n")
    for args, expected in [([one_model, "--support", "sum"], "--support: sum is not one of the models"),
                           ([scenario, "--port", "0", "--record", os.path.join(a_file, "rec")], "--record: "),
                           ([os.path.join(tmp, "missing.yaml")], "missing.yaml")]:
        r = subprocess.run([hapnav, "serve", *args, "--exit-after", "1"], capture_output=True, text=True, timeout=120)
        check(r.returncode == 2 and expected in r.stderr and len(r.stderr.strip().splitlines()) == 1,
              f"{args}: exit {r.returncode}: {r.stderr!r}")
    held.close()


def help_documents_flags(hapnav, scenarios, client, tmp):
    r = subprocess.run([hapnav, "serve", "--help"], capture_output=True, text=True, timeout=60)
    check(r.returncode == 0, "serve --help failed")
    for flag in ["--port", "--host", "--exit-after", "--record", "--profile", "--support", "--motion-scale",
                 "--watchdog-timeout", "--watchdog-ramp", "--rt-priority", "--latency", "--passivity", "--device",
                 "replay:DIR", "docs/device.md",
                 "device_client.py"]:
        check(flag in r.stdout, "serve --help lacks " + flag)
    r = subprocess.run([sys.executable, client, "--help"], capture_output=True, text=True, timeout=60)
    check(r.returncode == 0 and "--send-for" in r.stdout, "device_client.py --help")


def main():
    hapnav, scenarios, client, case = sys.argv[1:5]
    with tempfile.TemporaryDirectory() as tmp:
        globals()[case](hapnav, scenarios, client, tmp)
    print("ok", case)


if __name__ == "__main__":
    main()
