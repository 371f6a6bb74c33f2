#!/usr/bin/python3
"""`hapnav check`: every bundled scenario validates; broken copies exit 2 with a message naming
the file, the line and the key.

usage: check_cli_test.py HAPNAV SCENARIO_DIR
"""
import glob
import os
import subprocess
import sys


def run(hapnav, path):
    return subprocess.run([hapnav, "check", path], capture_output=True, text=True, timeout=120)


def main():
    hapnav, folder = sys.argv[1], sys.argv[2]
    scenarios = sorted(glob.glob(os.path.join(folder, "*.yaml")))
    if not scenarios:
        raise SystemExit("FAIL: no bundled scenarios")
    for path in scenarios:
        r = run(hapnav, path)
        if r.returncode != 0:
            raise SystemExit("FAIL: %s: exit %d: %s" % (path, r.returncode, r.stderr))
    # Broken copies live beside the originals so that relative paths still resolve.
    base = os.path.join(folder, "facial_nerve_head_on.yaml")
    original = open(base).read()
    broken = [
        ("  aura: 0.002", "  aura: 0.002\n  auro: 1", "haptics.auro: unknown key"),
        ("  aura: 0.002", "  aura: fast", "haptics.aura: expected a number"),
        ("tool_link: tool_link", "tool_link: no_such_link", "the robot has no link 'no_such_link'"),
        ("labels: [facial_nerve,", "labels: [facial_nerv,", "no anatomy mesh or volume label is named 'facial_nerv'"),
        ("brainstem.obj", "brainstem_missing.obj", "file not found"),
    ]
    for old, new, expect in broken:
        if old not in original:
            raise SystemExit("FAIL: test text '%s' not in %s" % (old, base))
        text = original.replace(old, new, 1)
        path = os.path.join(folder, ".broken_%d.yaml" % os.getpid())
        try:
            with open(path, "w") as f:
                f.write(text)
            r = run(hapnav, path)
        finally:
            os.remove(path)
        if r.returncode != 2:
            raise SystemExit("FAIL: '%s': exit %d, expected 2" % (new, r.returncode))
        if expect not in r.stderr or path not in r.stderr:
            raise SystemExit("FAIL: '%s': message lacks '%s' or the file: %s" % (new, expect, r.stderr))
        line = 1 + text[: text.find(new)].count("\n")
        if "unknown key" in expect or "expected a number" in expect:
            if "%s:%d:" % (path, line + (1 if new.startswith("  aura: 0.002\n") else 0)) not in r.stderr:
                raise SystemExit("FAIL: '%s': message does not give line %d: %s" % (new, line, r.stderr))
    print("ok")


if __name__ == "__main__":
    main()
