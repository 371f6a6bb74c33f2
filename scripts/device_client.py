#!/usr/bin/python3
"""A reference master-device client for `hapnav serve` (docs/device.md, "The network device
bridge"), standard library only. It plays a scripted hand trajectory at a fixed rate (1 kHz by
default), sends measured_cp / measured_cv / buttons as the bridge's JSON datagrams, logs every
servo_cf and operating_state it receives, and prints the round-trip latency.

The hand moves in the device frame D (m): from --start along --line DX,DY,DZ at --speed m/s, then
holds; or through the timed points of --csv FILE (rows t,x,y,z, s and m, linearly interpolated,
held after the last). It sends for --send-for seconds (default: --duration) and keeps listening
until --duration: stopping early exercises the bridge's watchdog, whose ramp the summary reports.
--bad-every N replaces every N-th datagram by a malformed one (NaN, a missing field, a
non-unit quaternion, garbage, in turn), which the bridge must refuse without a force.

Round trip: every command echoes, as answers_t, the send time of the newest state the bridge had
taken; the first command answering a state gives one sample, now - answers_t, on this clock.

usage: device_client.py [--host H] [--port P] [--rate HZ] [--start X,Y,Z] [--line DX,DY,DZ]
                        [--speed V] [--csv FILE] [--duration S] [--send-for S] [--clutch-from S]
                        [--bad-every N] [--log FILE] [--summary FILE]
Exit status: 0 done, 2 bad arguments or an unreadable --csv.
"""
import argparse
import csv
import json
import math
import select
import socket
import sys
import time


def vec3(text):
    parts = text.split(",")
    if len(parts) != 3:
        raise argparse.ArgumentTypeError(f"expected x,y,z, got {text!r}")
    try:
        v = [float(p) for p in parts]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected three numbers, got {text!r}") from None
    if not all(math.isfinite(x) for x in v):
        raise argparse.ArgumentTypeError(f"expected finite numbers, got {text!r}")
    return v


class LineTrajectory:
    """From start along a displacement at a constant speed, then held."""

    def __init__(self, start, line, speed):
        self.start, self.line = start, line
        length = math.sqrt(sum(d * d for d in line))
        self.duration = length / speed if length > 0 else 0.0
        self.velocity = [d / self.duration for d in line] if self.duration > 0 else [0.0, 0.0, 0.0]

    def __call__(self, t):
        if t >= self.duration:
            return [s + d for s, d in zip(self.start, self.line)], [0.0, 0.0, 0.0]
        return [s + v * t for s, v in zip(self.start, self.velocity)], list(self.velocity)


class CsvTrajectory:
    """Timed points t,x,y,z, linear in between, the first before it and the last after it."""

    def __init__(self, path):
        self.points = []
        with open(path, newline="") as f:
            for line_no, row in enumerate(csv.reader(f), start=1):
                if not row or row[0].strip().startswith("#"):
                    continue
                try:
                    values = [float(v) for v in row]
                except ValueError:
                    if line_no == 1:
                        continue  # a header
                    raise SystemExit(f"device_client.py: {path}:{line_no}: not four numbers") from None
                if len(values) != 4 or not all(math.isfinite(v) for v in values):
                    raise SystemExit(f"device_client.py: {path}:{line_no}: expected t,x,y,z finite numbers")
                if self.points and values[0] <= self.points[-1][0]:
                    raise SystemExit(f"device_client.py: {path}:{line_no}: times must increase")
                self.points.append(values)
        if not self.points:
            raise SystemExit(f"device_client.py: {path}: no points")

    def __call__(self, t):
        pts = self.points
        if t <= pts[0][0]:
            return pts[0][1:], [0.0, 0.0, 0.0]
        for a, b in zip(pts, pts[1:]):
            if t <= b[0]:
                f = (t - a[0]) / (b[0] - a[0])
                v = [(q - p) / (b[0] - a[0]) for p, q in zip(a[1:], b[1:])]
                return [p + f * (q - p) for p, q in zip(a[1:], b[1:])], v
        return pts[-1][1:], [0.0, 0.0, 0.0]


def state_datagram(seq, t, p, v, clutch):
    return json.dumps({"seq": seq, "t": t,
                       "measured_cp": {"position": p, "orientation": [0.0, 0.0, 0.0, 1.0]},
                       "measured_cv": v, "buttons": {"clutch": clutch, "coag": False}},
                      separators=(",", ":"), allow_nan=False).encode()


def bad_datagram(kind, seq, t):
    """Malformed states the bridge must refuse, each for a different reason."""
    good = {"seq": seq, "t": t, "measured_cp": {"position": [0, 0, 0], "orientation": [0, 0, 0, 1]},
            "measured_cv": [0, 0, 0], "buttons": {"clutch": False, "coag": False}}
    if kind == 0:
        good["measured_cp"]["position"] = [float("nan"), 0, 0]
        return json.dumps(good).encode()  # Python writes NaN: refused as non-finite
    if kind == 1:
        del good["measured_cv"]
        return json.dumps(good).encode()
    if kind == 2:
        good["measured_cp"]["orientation"] = [0, 0, 0, 0.5]
        return json.dumps(good).encode()
    return b"\x00\xffnot json at all"


def percentile(values, q):
    """The q-quantile by the nearest rank (the smallest value with at least q of the samples at
    or below it)."""
    if not values:
        return None
    s = sorted(values)
    return s[max(0, math.ceil(q * len(s)) - 1)]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--host", default="127.0.0.1")
    ap.add_argument("--port", type=int, default=47011)
    ap.add_argument("--rate", type=float, default=1000.0, help="datagrams per second (default 1000)")
    ap.add_argument("--start", type=vec3, default=[0.0, 0.0, 0.0], help="start point in D, m")
    ap.add_argument("--line", type=vec3, default=[0.0, 0.0, 0.0], help="displacement in D, m")
    ap.add_argument("--speed", type=float, default=0.025, help="hand speed along --line, m/s")
    ap.add_argument("--csv", help="timed points t,x,y,z instead of --line")
    ap.add_argument("--duration", type=float, default=2.0, help="seconds to run (listen)")
    ap.add_argument("--send-for", type=float, help="seconds to send (default: --duration)")
    ap.add_argument("--clutch-from", type=float, help="press the clutch from this time on, s")
    ap.add_argument("--bad-every", type=int, default=0, help="every N-th datagram malformed (0: none)")
    ap.add_argument("--log", help="CSV of every command received")
    ap.add_argument("--summary", help="write the summary as JSON to this file")
    a = ap.parse_args()
    if not (a.rate > 0 and math.isfinite(a.rate)) or not (a.speed > 0) or not (a.duration > 0):
        ap.error("--rate, --speed and --duration must be > 0")
    if a.bad_every < 0:
        ap.error("--bad-every must be >= 0")
    send_for = a.duration if a.send_for is None else a.send_for
    trajectory = CsvTrajectory(a.csv) if a.csv else LineTrajectory(a.start, a.line, a.speed)

    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.setblocking(False)
    bridge = (a.host, a.port)
    period = 1.0 / a.rate
    t0 = time.monotonic()
    next_send, seq, sent, bad_sent = 0.0, 0, 0, 0
    rows, rtts, answered = [], [], set()
    last_send_t = None
    while True:
        now = time.monotonic() - t0
        if now >= a.duration:
            break
        sending = now < send_for
        wait = (next_send - now) if sending else (a.duration - now)
        readable, _, _ = select.select([sock], [], [], max(0.0, min(wait, 0.01)))
        if readable:
            while True:
                try:
                    data = sock.recv(2048)
                except BlockingIOError:
                    break
                t_recv = time.monotonic() - t0
                m = json.loads(data)
                force = m["servo_cf"]["force"]
                rtt = None
                if m["answers"] not in answered:
                    answered.add(m["answers"])
                    rtt = t_recv - m["answers_t"]
                    rtts.append(rtt)
                rows.append([t_recv, m["seq"], m["answers"], rtt, force[0], force[1], force[2],
                             math.sqrt(sum(f * f for f in force)), m["operating_state"], m["gain"]])
        now = time.monotonic() - t0
        if sending and now >= next_send:
            seq += 1
            p, v = trajectory(now)
            clutch = a.clutch_from is not None and now >= a.clutch_from
            if a.bad_every and seq % a.bad_every == 0:
                data = bad_datagram(bad_sent % 4, seq, now)
                bad_sent += 1
            else:
                data = state_datagram(seq, now, p, v, clutch)
                last_send_t = now
            sock.sendto(data, bridge)
            sent += 1
            next_send += period
            if now - next_send > 5 * period:  # fell behind: restart the schedule from now
                next_send = now + period

    if a.log:
        with open(a.log, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["t_recv", "seq", "answers", "rtt", "fx", "fy", "fz", "f_mag", "state", "gain"])
            for r in rows:
                w.writerow(["" if x is None else (repr(x) if isinstance(x, float) else x) for x in r])

    # The watchdog as seen from here: after the last valid state sent, when RAMPING first came back
    # and when the force first came back zero with the ramp done (FAULT).
    ramp_at = zero_at = None
    stopped = last_send_t is not None and send_for < a.duration
    if stopped:
        for r in rows:
            if r[0] <= last_send_t:
                continue
            if ramp_at is None and r[8] == "RAMPING":
                ramp_at = r[0] - last_send_t
            if zero_at is None and r[8] == "FAULT" and r[7] == 0.0:
                zero_at = r[0] - last_send_t
                break
    mags = [r[7] for r in rows]
    summary = {
        "sent": sent, "bad_sent": bad_sent, "received": len(rows),
        "rtt_samples": len(rtts),
        "rtt_p50_s": percentile(rtts, 0.5), "rtt_p99_s": percentile(rtts, 0.99),
        "rtt_max_s": max(rtts) if rtts else None,
        "max_force_N": max(mags) if mags else None,
        "all_finite": all(math.isfinite(x) for r in rows for x in r[4:8]),
        "states": sorted({r[8] for r in rows}),
        "last_state_sent_s": last_send_t,
        "ramping_after_s": ramp_at, "zero_after_s": zero_at,
    }
    ms = lambda x: "n/a" if x is None else f"{x * 1e3:.3f} ms"  # noqa: E731
    print(f"device_client.py: sent {sent} ({bad_sent} malformed), received {len(rows)}; round trip "
          f"p50 {ms(summary['rtt_p50_s'])}, p99 {ms(summary['rtt_p99_s'])}, max {ms(summary['rtt_max_s'])} "
          f"over {len(rtts)} samples; largest force {summary['max_force_N']} N")
    if stopped:
        print(f"device_client.py: stopped sending at {last_send_t:.3f} s; RAMPING after {ms(ramp_at)}, "
              f"zero force (FAULT) after {ms(zero_at)}")
    if a.summary:
        with open(a.summary, "w") as f:
            json.dump(summary, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
