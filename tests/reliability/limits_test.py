#!/usr/bin/python3
"""Limits that hold (issue 13). Each case generates one small input that asks for far more memory
than it is worth, or an image that is not a label map — a 1 KB NRRD header claiming 17 GB, a
small gzip NRRD claiming gigabytes, a CT or an MRI given as the label volume, 300 000 labels, a
run table past the budget, 2e9 satellites, a camera view of 16384² pixels, a mesh in millimetres
read as metres, a PNG header of 30000 x 30000 pixels, a curve of 1e12 samples — and runs every
command that reads it. Each must exit with status 2, print exactly one line that says what was
found (with the estimate and the memory budget where the budget refused it), leave a previous
output as it was, and do so under an address-space limit (RLIMIT_AS) of 2 GiB: a command that
tried the allocation first would fail under it with another status or message, instead of
passing. And a long run streams its per-tick table to disk: its peak resident memory does not
grow with run.duration (long_run_streams_its_table).

usage: limits_test.py HAPNAV REPO_DIR CASE [--sanitized]
"""
import gzip
import os
import re
import resource
import struct
import subprocess
import sys
import tempfile
import zlib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from hostile_inputs_test import World, check, check_output_unchanged, commands, previous_output  # noqa: E402

TIMEOUT_S = 240
# The address-space limit of every command run here. hapnav's bundled scenarios run within it
# (its own libraries, Bullet, ITK and OpenCV map ~0.5 GiB; the facial-nerve run peaks at 160 MB
# resident), and every input below claims at least 3 GiB, so an allocation attempted before the
# refusal fails under it (std::bad_alloc: status 1; OpenCV: an empty image) instead of passing.
ADDRESS_SPACE_LIMIT = 2 << 30


# An AddressSanitizer build (HAPNAV_SANITIZE, passed as --sanitized) maps terabytes of shadow
# memory and cannot start under RLIMIT_AS; there the same bound holds per allocation through
# ASan's max_allocation_size_mb (an allocation past it aborts: another status than 2).
SANITIZED = "--sanitized" in sys.argv


def limit_address_space():
    resource.setrlimit(resource.RLIMIT_AS, (ADDRESS_SPACE_LIMIT, ADDRESS_SPACE_LIMIT))


def limited_environment():
    env = dict(os.environ)
    if SANITIZED:
        options = env.get("ASAN_OPTIONS", "")
        bound = "max_allocation_size_mb=%d:allocator_may_return_null=0" % (ADDRESS_SPACE_LIMIT >> 20)
        env["ASAN_OPTIONS"] = (options + ":" if options else "") + bound
    return env


def run_limited(hapnav, args):
    try:
        return subprocess.run([hapnav, *args], capture_output=True, text=True, timeout=TIMEOUT_S,
                              preexec_fn=None if SANITIZED else limit_address_space, env=limited_environment())
    except subprocess.TimeoutExpired:
        raise SystemExit("FAIL: %s did not return within %d s" % (" ".join(args), TIMEOUT_S))


def one_line_refusal(name, r, reasons):
    check(r.returncode == 2, "%s: exit %d, expected 2: %s" % (name, r.returncode, r.stderr))
    err = [l for l in r.stderr.splitlines() if l.strip()]
    check(len(err) == 1, "%s: %d lines on stderr, expected one: %s" % (name, len(err), r.stderr))
    for reason in reasons:
        check(reason in err[0], "%s: no '%s' in: %s" % (name, reason, err[0]))
    check(r.stdout == "", "%s: printed on stdout: %s" % (name, r.stdout))
    return err[0]


def expect_refusal(hapnav, world, scenario, key, reasons, only=None):
    """Every command on `scenario`, under the address-space limit: the same one line at `key`."""
    out, files = previous_output(world.tmp)
    lines = {}
    for name, args in commands(world, scenario, out).items():
        if only and name not in only:
            continue
        line = one_line_refusal(name, run_limited(hapnav, args), reasons)
        place = re.escape(scenario) + r":\d+:\d+: " + re.escape(key) + ": "
        check(re.search(place, line), "%s: no '%s:LINE:COL: %s: ' in: %s" % (name, scenario, key, line))
        check_output_unchanged(name, out, files)
        lines[name] = line
    check(len(set(lines.values())) == 1, "the commands disagree:\n" + "\n".join("%s: %s" % kv for kv in lines.items()))
    print("%s → %s" % (", ".join(lines), next(iter(lines.values()))))


BUDGET = ["more than the memory budget of 4 GiB", "--memory-budget"]
INTENSITY = "this looks like an intensity image (CT/MRI), not a label map"
VOLUME_KEY = "world.anatomy.volume.file"


def swap_volume(world, path):
    world.swap(os.path.join(world.anatomy, "cpa_labels.nrrd"), path)


def nrrd_header(kind, sizes, encoding):
    return ("NRRD0004\ntype: %s\ndimension: 3\nsizes: %d %d %d\nencoding: %s\nendian: little\n"
            "space: left-posterior-superior\nspace directions: (0.2,0,0) (0,0.2,0) (0,0,0.2)\n"
            "space origin: (0,0,0)\n\n" % ((kind,) + tuple(sizes) + (encoding,))).encode()


def nrrd_claims_17_gb(hapnav, world):
    # 1 KB: a header claiming 1290³ int64 voxels (17 GB; with the int32 labels 34 GB) and no data.
    bad = os.path.join(world.tmp, "huge.nrrd")
    data = nrrd_header("int64", (1290, 1290, 1290), "raw")
    with open(bad, "wb") as f:
        f.write(data + b"\0" * (1024 - len(data)))
    check(os.path.getsize(bad) == 1024, "the hostile file is not 1 KB")
    swap_volume(world, bad)
    expect_refusal(hapnav, world, world.write(), VOLUME_KEY, BUDGET + ["1290 x 1290 x 1290 voxels of long", bad])


def gzip_nrrd_claims_gigabytes(hapnav, world):
    # A 10 KB gzip NRRD whose header claims 1200³ uint16 voxels (3.5 GB decompressed).
    bad = os.path.join(world.tmp, "huge_gzip.nrrd")
    with open(bad, "wb") as f:
        f.write(nrrd_header("uint16", (1200, 1200, 1200), "gzip") + gzip.compress(b"\0" * (10 << 20)))
    check(os.path.getsize(bad) < 100_000, "the hostile file is not small")
    swap_volume(world, bad)
    expect_refusal(hapnav, world, world.write(), VOLUME_KEY, BUDGET + ["1200 x 1200 x 1200 voxels of unsigned_short"])


def volume_like(world, name, kind, fmt, values):
    """A NRRD of the bundled volume's size with `values` (one per voxel, x fastest)."""
    n = 183 * 99 * 162
    check(len(values) == n, "test volume of the wrong size")
    path = os.path.join(world.tmp, name)
    with open(path, "wb") as f:
        f.write(nrrd_header(kind, (183, 99, 162), "gzip") + gzip.compress(struct.pack("<%d%s" % (n, fmt), *values), 1))
    return path


def float_ct_volume(hapnav, world):
    # A float image of intensities (an MRI's or a resampled CT's): fractional values.
    n = 183 * 99 * 162
    bad = volume_like(world, "mri.nrrd", "float", "f", [(v % 1000) * 0.37 for v in range(n)])
    swap_volume(world, bad)
    expect_refusal(hapnav, world, world.write(), VOLUME_KEY,
                   ["float voxels with non-integer values (0.37 at voxel (1, 0, 0))", INTENSITY])


def int16_ct_volume(hapnav, world):
    # A CT in Hounsfield units: air at -1000 around soft tissue at 40.
    n = 183 * 99 * 162
    bad = volume_like(world, "ct.nrrd", "int16", "h", [-1000 if v % 183 < 20 else 40 for v in range(n)])
    swap_volume(world, bad)
    expect_refusal(hapnav, world, world.write(), VOLUME_KEY, ["voxel (0, 0, 0) holds -1000", INTENSITY])


def labels_300000(hapnav, world):
    # 300 000 distinct values that the label table (6 names) does not name.
    n = 183 * 99 * 162
    bad = volume_like(world, "many_labels.nrrd", "int32", "i", [1 + v % 300000 for v in range(n)])
    swap_volume(world, bad)
    expect_refusal(hapnav, world, world.write(), VOLUME_KEY, ["more than 255 distinct label values", INTENSITY])


def measured_run(hapnav, args):
    """Runs hapnav under the address-space limit; returns (status, stderr, peak resident kB) of that
    child alone (os.wait4: the child's own rusage, its ru_maxrss)."""
    with tempfile.TemporaryFile() as err:
        proc = subprocess.Popen([hapnav, *args], stdout=subprocess.DEVNULL, stderr=err,
                                preexec_fn=None if SANITIZED else limit_address_space, env=limited_environment())
        _, status, usage = os.wait4(proc.pid, 0)
        proc.returncode = os.waitstatus_to_exitcode(status)
        err.seek(0)
        return proc.returncode, err.read().decode(), usage.ru_maxrss


def long_run_streams_its_table(hapnav, world):
    # `compare` (all eight models) of a 1 s and a 9 s run: the long one writes 8000 rows more, and
    # would hold at least 8 bytes per number of each (one double per ticks.csv field) if it kept
    # its table; streamed, its peak resident memory is that of its world, the same for both.
    # (Before streaming: 163 MB and 175.5 MB, 1.56 kB per extra tick.)
    world.swap("run: {seed: 1, rate: 1000}", "run: {seed: 1, rate: 1000, duration: DURATION}")
    template = world.text
    # The longest run check accepts: no table is estimated, none is held.
    r = run_limited(hapnav, ["check", world.write(template.replace("DURATION", "3600"))])
    check(r.returncode == 0 and r.stdout.endswith(": ok\n"), "check of a 3600 s run: %s" % r.stderr)
    peaks, rows = {}, {}
    for seconds in (1, 9):
        scenario = world.write(template.replace("DURATION", str(seconds)))
        out = os.path.join(world.tmp, "out_%d" % seconds)
        status, err, peaks[seconds] = measured_run(hapnav, ["compare", scenario, "--out", out, "--no-plot"])
        check(status == 0, "compare of a %d s run: exit %d: %s" % (seconds, status, err))
        with open(os.path.join(out, "ticks.csv")) as f:
            header = f.readline().split(",")
            rows[seconds] = sum(1 for _ in f)
        check(rows[seconds] == 1000 * seconds, "%d s: %d rows in ticks.csv" % (seconds, rows[seconds]))
        check(not [n for n in os.listdir(out) if n.startswith(".hapnav-staging-")], "a staging directory stayed")
    held_kb = (rows[9] - rows[1]) * 8 * len(header) / 1024.0
    growth_kb = peaks[9] - peaks[1]
    print("peak resident: %d kB (1 s), %d kB (9 s): %+d kB; a held table would add >= %.0f kB"
          % (peaks[1], peaks[9], growth_kb, held_kb))
    # An eighth of the smallest held table: far above the allocator's noise between two runs of
    # the same world (measured: ~0.1 MB), far below what holding the rows would take.
    check(growth_kb < held_kb / 8, "peak resident memory grew by %d kB for %d more ticks (a held table: >= %.0f kB)"
          % (growth_kb, rows[9] - rows[1], held_kb))


def satellites_2e9(hapnav, world):
    world.swap("layout: cube26", "layout: fibonacci\n  satellites: 2000000000")
    expect_refusal(hapnav, world, world.write(), "haptics.satellites",
                   BUDGET + ["2000000000 satellites for 8 force models"])


def rings_1e5_by_1e5(hapnav, world):
    world.swap("layout: cube26", "layout: rings\n  rings: 100000\n  per_ring: 100000")
    expect_refusal(hapnav, world, world.write(), "haptics.per_ring",
                   BUDGET + ["10000000002 satellites for 8 force models"])


def camera_view_16384_squared(hapnav, world):
    # The largest view a camera may have (16384 px a side) holds 8 GiB of images and maps.
    world.swap("width: 640\n    height: 480", "width: 16384\n    height: 16384")
    expect_refusal(hapnav, world, world.write(), "cameras[0].width", BUDGET + ["a view of 16384 x 16384 pixels"])


def mesh_in_mm_without_scale(hapnav, world):
    # The brainstem written in millimetres and read as metres (no `scale`): check refuses it as run
    # does, with the mesh's extent and the scale to give.
    mm = os.path.join(world.tmp, "brainstem_mm.obj")
    with open(os.path.join(world.anatomy, "brainstem.obj")) as src, open(mm, "w") as out:
        for line in src:
            if line.startswith("v "):
                line = "v " + " ".join(repr(float(x) * 1000.0) for x in line.split()[1:4]) + "\n"
            out.write(line)
    world.swap(os.path.join(world.anatomy, "brainstem.obj"), mm)
    expect_refusal(hapnav, world, world.write(), "world.anatomy.meshes[0].file",
                   ["the distance field of mesh 'brainstem' (brainstem_mm.obj) would be", "more than 512^3",
                    "the mesh spans 20 x 18 x 36 m at `scale: 1`", "`scale: 0.001` for a file in millimetres",
                    "a coarser `voxel`"],
                   only=["check", "run", "compare", "study"])


def png_chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def png_30000_squared(hapnav, world):
    # A valid PNG header of 30000 x 30000 RGB pixels (2.7 GB decoded) with a few rows of data.
    bad = os.path.join(world.tmp, "huge.png")
    rows = zlib.compress(b"\0" * (4 * (1 + 3 * 30000)))
    with open(bad, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", struct.pack(">IIBBBBB", 30000, 30000, 8, 2, 0, 0, 0)) +
                png_chunk(b"IDAT", rows) + png_chunk(b"IEND", b""))
    out, files = previous_output(world.tmp)
    line = one_line_refusal("label", run_limited(hapnav, ["label", bad, "--out", out]),
                            BUDGET + ["IMAGE: " + bad, "its 30000 x 30000 pixels (the header)"])
    # As the depth image of a small image.
    small = os.path.join(world.tmp, "small.png")
    with open(small, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", struct.pack(">IIBBBBB", 2, 1, 8, 2, 0, 0, 0)) +
                png_chunk(b"IDAT", zlib.compress(b"\0" * 7 * 1)) + png_chunk(b"IEND", b""))
    one_line_refusal("label --depth", run_limited(hapnav, ["label", small, "--depth", bad, "--out", out]),
                     BUDGET + ["--depth: " + bad])
    for f, data in files.items():
        with open(os.path.join(out, f), "rb") as h:
            check(h.read() == data, "label: %s changed" % f)
    print("label → " + line)


def curve_1e12_samples(hapnav, world):
    # 6.5 mm at 1e-12 m/s sampled at 1 kHz, or at 5 mm/s and 1e12 Hz: ~1e12 samples.
    out = os.path.join(world.tmp, "curve")
    for flags in (["--speed", "1e-12"], ["--rate", "1e12"]):
        line = one_line_refusal("curve " + " ".join(flags),
                                run_limited(hapnav, ["curve", *flags, "--out", out, "--no-plot"]),
                                BUDGET + ["--speed/--rate: ", "samples"])
        print("curve %s → %s" % (" ".join(flags), line))
    line = one_line_refusal("curve --satellites 2e9",
                            run_limited(hapnav, ["curve", "--layout", "fibonacci", "--satellites", "2000000000",
                                                 "--out", out, "--no-plot"]),
                            BUDGET + ["--satellites: 2000000000 satellites"])
    print("curve --satellites → " + line)


def read_terminal(hapnav, args):
    """Runs hapnav with stderr on a pseudo-terminal; returns (status, stdout, the terminal's bytes)."""
    import pty
    master, slave = pty.openpty()
    p = subprocess.Popen([hapnav, *args], stdout=subprocess.PIPE, stderr=slave)
    os.close(slave)
    seen = b""
    while True:
        try:
            chunk = os.read(master, 65536)
        except OSError:  # the terminal closed: every writer has exited
            break
        if not chunk:
            break
        seen += chunk
    os.close(master)
    out = p.stdout.read().decode()
    return p.wait(timeout=TIMEOUT_S), out, seen


def setup_progress_on_a_terminal(hapnav, world):
    # The setup steps (loading, voxelising, fields) are shown on stderr when it is a terminal, each
    # replacing the last, and cleared before the result; piped (every case above) stderr stays quiet.
    scenario = world.write()
    status, out, seen = read_terminal(hapnav, ["check", scenario])
    check(status == 0 and out.endswith(": ok\n"), "check: exit %d: %s %r" % (status, out, seen))
    for step in (b"setup 1/1: robot microsurgery_arm.urdf: loading", b"setup 1/6: mesh brainstem: loading",
                 b"setup 6/6: mesh tumour: loading", b"volume cpa_labels.nrrd: finding its objects"):
        check(step in seen, "check: no '%s' on the terminal: %r" % (step.decode(), seen[-400:]))
    check(seen.endswith(b"\r\033[K"), "check: the setup line is not cleared at the end: %r" % seen[-80:])
    out_dir = os.path.join(world.tmp, "run")
    status, out, seen = read_terminal(hapnav, ["run", scenario, "--out", out_dir, "--no-plot"])
    check(status == 0, "run: exit %d: %r" % (status, seen[-400:]))
    for step in (b"mesh facial_nerve: voxelising at 0.25 mm and its distance field",
                 b"setup 4/4: untouchable field of vessel"):
        check(step in seen, "run: no '%s' on the terminal: %r" % (step.decode(), seen[-400:]))
    check(seen.index(b"untouchable field of vessel") < seen.index(b"ETA"),
          "run: the setup steps do not come before the run's progress bar")
    print("setup steps shown on a terminal: check and run")


CASES = {f.__name__: f for f in (
    nrrd_claims_17_gb, gzip_nrrd_claims_gigabytes, float_ct_volume, int16_ct_volume, labels_300000,
    long_run_streams_its_table, satellites_2e9, rings_1e5_by_1e5, camera_view_16384_squared, mesh_in_mm_without_scale,
    png_30000_squared, curve_1e12_samples, setup_progress_on_a_terminal)}


def main():
    hapnav, repo, case = sys.argv[1:4]
    with tempfile.TemporaryDirectory(prefix="hapnav_limits_") as tmp:
        CASES[case](os.path.abspath(hapnav), World(repo, tmp))
    print("PASS " + case)


if __name__ == "__main__":
    main()
