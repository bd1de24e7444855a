#!/usr/bin/env python3
"""Bad command lines: every tool exits 2 with one error message for an unknown option, a value of
the wrong type, or a value out of range (CLI11's own codes, 104–109, used to leak out), and 0 for
--help.

usage: test_command_lines.py <tools dir> <source dir>
"""
import subprocess
import sys

tools, src = sys.argv[1:3]
robot = f"{src}/config/robots/a30.yaml"
cases = {
    "pronk-controller": [["--bogus"], [robot, "--rate", "fast"], [robot, "--rate", "5000"]],
    "pronk-emulator": [["--bogus"], [robot, "--rate", "fast"], [robot, "--clock", "sundial"]],
    "pronk-model": [["--bogus"], [robot, "--u", "1 2 three"]],
    "pronk-plan": [["--bogus"], [robot, "--vx", "fast"]],
    "pronk-dbc": [["--bogus"]],
    "pronkctl": [["--bogus"], ["move", "--vx", "fast"], ["fly"]],
}
failures = []
for tool, bad in cases.items():
    for args in bad:
        r = subprocess.run([f"{tools}/{tool}", *args], capture_output=True, text=True, timeout=30)
        if r.returncode != 2 or not (r.stderr.strip() or r.stdout.strip()):
            failures.append(f"{tool} {' '.join(args)}: rc {r.returncode}, stderr {r.stderr.strip()[:200]!r}")
    r = subprocess.run([f"{tools}/{tool}", "--help"], capture_output=True, text=True, timeout=30)
    if r.returncode != 0 or "Usage" not in r.stdout:
        failures.append(f"{tool} --help: rc {r.returncode}")
for f in failures:
    print("FAIL", f)
sys.exit(1 if failures else 0)
