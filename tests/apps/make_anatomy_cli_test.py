#!/usr/bin/python3
"""`hapnav make-anatomy` writes the same bytes every time, and they are the files committed in
models/anatomy; a bad voxel size exits 2 and writes nothing.

usage: make_anatomy_cli_test.py HAPNAV COMMITTED_DIR
"""
import filecmp
import os
import subprocess
import sys
import tempfile


def main():
    hapnav, committed = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory() as tmp:
        outs = []
        for name in ["a", "b"]:
            out = os.path.join(tmp, name)
            r = subprocess.run([hapnav, "make-anatomy", "--out", out], capture_output=True, text=True)
            if r.returncode != 0:
                raise SystemExit("FAIL: make-anatomy exit %d: %s" % (r.returncode, r.stderr))
            outs.append(out)
        names = sorted(os.listdir(outs[0]))
        expected = sorted(["brainstem.obj", "facial_nerve.obj", "vestibulocochlear_nerve.obj", "trigeminal_nerve.obj",
                           "vessel.obj", "tumour.obj", "cpa_labels.nrrd", "cpa_labels.yaml"])
        if names != expected:
            raise SystemExit("FAIL: wrote %s" % names)
        total = 0
        for n in names:
            total += os.path.getsize(os.path.join(outs[0], n))
            if not filecmp.cmp(os.path.join(outs[0], n), os.path.join(outs[1], n), shallow=False):
                raise SystemExit("FAIL: %s differs between two runs" % n)
            if not filecmp.cmp(os.path.join(outs[0], n), os.path.join(committed, n), shallow=False):
                raise SystemExit("FAIL: committed %s is stale: run hapnav make-anatomy --out models/anatomy" % n)
        if total > 10 * 1024 * 1024:
            raise SystemExit("FAIL: %d bytes, over the 10 MB budget" % total)
        bad = os.path.join(tmp, "bad")
        r = subprocess.run([hapnav, "make-anatomy", "--out", bad, "--voxel-size", "-1"], capture_output=True, text=True)
        if r.returncode != 2 or "--voxel-size" not in r.stderr:
            raise SystemExit("FAIL: bad voxel size: exit %d, %s" % (r.returncode, r.stderr))
        if os.path.isdir(bad) and os.listdir(bad):
            raise SystemExit("FAIL: a failed run left files")
    print("ok")


if __name__ == "__main__":
    main()
