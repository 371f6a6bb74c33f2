#!/usr/bin/python3
"""hapnav as an installed package: `cmake --install`, a program outside the tree built against it
(examples/embed), and the installed command line with and without its plot scripts.

usage: install_test.py BUILD_DIR SOURCE_DIR CASE
"""
import csv
import io
import math
import os
import shutil
import subprocess
import sys
import tempfile


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


def must(cmd, **kw):
    r = run(cmd, **kw)
    if r.returncode != 0:
        sys.exit(f"FAIL: {' '.join(map(str, cmd))} exited {r.returncode}\n{r.stdout}\n{r.stderr}")
    return r


def install(build, prefix):
    must(["cmake", "--install", build, "--prefix", prefix])
    for path in ["bin/hapnav", "share/hapnav/scripts/plot_forces.py", "include/hapnav/haptics/force_model.h",
                 "include/hapnav/sim/io/volume_loader.h", "lib/cmake/hapnav/hapnavConfig.cmake"]:
        if not os.path.exists(os.path.join(prefix, path)):
            sys.exit(f"FAIL: {path} not installed")


def embed_program_builds_and_feels_the_label(build, source, tmp):
    prefix = os.path.join(tmp, "prefix")
    install(build, prefix)
    # No hapnav header may need yaml-cpp, ITK or assimp: the installed tree must not include them.
    for root, _, files in os.walk(os.path.join(prefix, "include", "hapnav")):
        for name in files:
            text = open(os.path.join(root, name)).read()
            for private in ["yaml-cpp/", "itk", "assimp/"]:
                if f"#include <{private}" in text or f'#include "{private}' in text:
                    sys.exit(f"FAIL: installed {name} includes {private}")
    embed_build = os.path.join(tmp, "embed")
    configure = ["cmake", "-S", os.path.join(source, "examples", "embed"), "-B", embed_build, "-G", "Ninja",
                 "-DCMAKE_BUILD_TYPE=Release", f"-DCMAKE_PREFIX_PATH={prefix}"]
    if shutil.which("ccache"):
        configure.append("-DCMAKE_CXX_COMPILER_LAUNCHER=ccache")
    must(configure)
    must(["cmake", "--build", embed_build])
    program = os.path.join(embed_build, "hapnav_embed")
    volume = os.path.join(source, "models", "anatomy", "cpa_labels.nrrd")
    out = must([program, volume, "6"]).stdout  # label 6: the tumour, a convex blob
    rows = list(csv.DictReader(io.StringIO(out)))
    if len(rows) != 201:
        sys.exit(f"FAIL: {len(rows)} rows, expected 201")
    travel = [float(r["travel_mm"]) for r in rows]
    force = [float(r["force_N"]) for r in rows]
    if not all(math.isfinite(f) and f >= 0 for f in force):
        sys.exit("FAIL: a force is not finite")
    # The tip starts 20 mm before the object's box; the satellites reach at most δ = 2 mm ahead of
    # the tool, and the labelled voxels' faces lie at most half a voxel (≤ 0.5 mm here) before the
    # box's first centre: nothing is felt before 20 − 2.5 mm of travel.
    felt = [t for t, f in zip(travel, force) if f > 0]
    if not felt:
        sys.exit("FAIL: the tumour was never felt, not even with the tip at its centre")
    if felt[0] < 17.5:
        sys.exit(f"FAIL: force at {felt[0]} mm of travel, before the aura can reach the tumour")
    if force[-1] <= 0:
        sys.exit("FAIL: no force with the tool at the tumour's centre")
    # Bad input: exit 2 with the file named, or the label named.
    r = run([program, os.path.join(tmp, "missing.nrrd"), "6"])
    if r.returncode != 2 or "missing.nrrd" not in r.stderr:
        sys.exit(f"FAIL: missing volume gave {r.returncode}: {r.stderr}")
    r = run([program, volume, "99"])
    if r.returncode != 2 or "99" not in r.stderr:
        sys.exit(f"FAIL: absent label gave {r.returncode}: {r.stderr}")
    # A real label map written elsewhere, and the intensity image beside it (skipped without them).
    real = os.path.join(source, "..", "shared", "data", "real", "brain1")
    if not os.path.isdir(real):
        print(f"skip: {real} is absent, the real-file checks of the example are not run")
        return
    r = must([program, os.path.join(real, "brain1_label.nrrd"), "1"])
    force = [float(row["force_N"]) for row in csv.DictReader(io.StringIO(r.stdout))]
    if not all(math.isfinite(f) for f in force) or force[0] != 0.0 or force[-1] <= 0.0:
        sys.exit("FAIL: on brain1's label 1 the force is not 0 far away and felt at its box centre")
    r = run([program, os.path.join(real, "brain1_image.nrrd"), "1"])
    if r.returncode != 2 or "intensity image" not in r.stderr:
        sys.exit(f"FAIL: an intensity image gave {r.returncode}: {r.stderr}")


def installed_hapnav_draws_with_its_own_script(build, source, tmp):
    prefix = os.path.join(tmp, "prefix")
    install(build, prefix)
    out = os.path.join(tmp, "curve")
    r = must([os.path.join(prefix, "bin", "hapnav"), "curve", "--out", out], cwd=tmp)
    png = os.path.join(out, "forces.png")
    if not os.path.isfile(png) or os.path.getsize(png) == 0:
        sys.exit(f"FAIL: the installed hapnav drew no forces.png\n{r.stderr}")


def moved_hapnav_implies_no_plot(build, source, tmp):
    prefix = os.path.join(tmp, "prefix")
    install(build, prefix)
    lonely = os.path.join(tmp, "elsewhere", "bin")
    os.makedirs(lonely)
    shutil.copy2(os.path.join(prefix, "bin", "hapnav"), lonely)
    out = os.path.join(tmp, "curve")
    r = run([os.path.join(lonely, "hapnav"), "curve", "--out", out], cwd=tmp)
    if r.returncode != 0:
        sys.exit(f"FAIL: exit {r.returncode} without plot scripts\n{r.stderr}")
    if "not drawn" not in r.stderr or "share/hapnav/scripts/plot_forces.py" not in r.stderr:
        sys.exit(f"FAIL: no note naming where the script was looked for\n{r.stderr}")
    if os.path.exists(os.path.join(out, "forces.png")) or not os.path.isfile(os.path.join(out, "forces.csv")):
        sys.exit("FAIL: expected the tables and no plot")
    if "forces.png" in r.stdout:
        sys.exit("FAIL: forces.png reported as written")


if __name__ == "__main__":
    build_dir, source_dir, case = sys.argv[1:4]
    with tempfile.TemporaryDirectory(prefix="hapnav-install-") as tmp:
        globals()[case](build_dir, source_dir, tmp)
    print(f"PASS: {case}")
