#!/usr/bin/env python3
"""Bad scenario files: pronk-hil validates the whole file before it starts anything. Each case,
an edit of a good scenario that used to give a Python traceback or run anyway, must exit 2 with
one line naming the file and the key, and no traceback; every bundled scenario must validate. Bad
arguments (--jobs) are refused before anything runs.

usage: test_scenario_files.py <source dir>
"""
import os
import subprocess
import sys
import tempfile

src = sys.argv[1]
hil = os.path.join(src, "tools", "pronk-hil")
GOOD = """description: a trot
robots: [a30]
world: flat
duration: 10
commands:
  - {at: 0.0, mode: stand}
  - {at: 2.3, mode: walk, gait: trot}
  - {at: 3.0, vx: 0.4}
criteria:
  no_fall: true
  min_distance: 1.0
"""
CASES = [  # (edit: (old, new) or raw bytes, fragment the message must hold)
    (b"\x00\xff\xfe garbage \x81", "character"),
    (("world: flat", "world: atlantis"), "world"),
    (("commands:\n  - {at: 0.0, mode: stand}\n  - {at: 2.3, mode: walk, gait: trot}\n  - {at: 3.0, vx: 0.4}",
      "commands: 5"), "commands"),
    (("robots: [a30]", "robots: 5"), "robots"),
    (("robots: [a30]", "robots: [atlas]"), "robots"),
    (("{at: 3.0, vx: 0.4}", "{at: soon, vx: 0.4}"), "commands.2.at"),
    (("mode: stand}", "mode: [stand]}"), "commands.0.mode"),
    (("criteria:\n  no_fall: true\n  min_distance: 1.0", "criteria: 5"), "criteria"),
    (("min_distance: 1.0", "min_distance: far"), "criteria.min_distance"),
    (("vx: 0.4", "vx: fast"), "commands.2.vx"),
    (("{at: 3.0, vx: 0.4}", "{at: .nan, vx: 0.4}"), "commands.2.at"),
    (("vx: 0.4", "vx: .nan"), "commands.2.vx"),
    (("gait: trot", "gait: moonwalk"), "moonwalk"),
    (("duration: 10", "duration: true"), "duration"),
    (("criteria:", "random_commands: {start: 4.0}\ncriteria:"), "random_commands.end"),
    (("criteria:", "random_commands: {start: 4.0, end: 2.0}\ncriteria:"), "random_commands"),
    (("no_fall: true", "no_fall: true\n  warp_speed: 9"), "criteria.warp_speed"),
    (("{at: 3.0, vx: 0.4}", "{at: 30.0, vx: 0.4}"), "after the scenario's duration"),
]
failures = []
with tempfile.TemporaryDirectory() as d:
    for edit, fragment in CASES:
        path = os.path.join(d, "bad.yaml")
        if isinstance(edit, bytes):
            data = edit
        else:
            assert edit[0] in GOOD, edit[0]
            data = GOOD.replace(edit[0], edit[1]).encode()
        with open(path, "wb") as f:
            f.write(data)
        r = subprocess.run([hil, path, "--list"], capture_output=True, text=True, timeout=60)
        err = r.stderr.strip()
        if r.returncode != 2 or "Traceback" in err or path not in err or fragment not in err or len(err.splitlines()) != 1:
            failures.append(f"{edit!r}: rc {r.returncode}, stderr {err[:300]!r}")
    file_failures = len(failures)
    path = os.path.join(d, "good.yaml")
    with open(path, "w") as f:
        f.write(GOOD)
    r = subprocess.run([hil, path, "--list"], capture_output=True, text=True, timeout=60)
    if r.returncode != 0:
        failures.append(f"the good scenario: rc {r.returncode}: {r.stderr}")
    before_args = len(failures)
    # Bad arguments: refused before any run starts (no report folder made), the option named on
    # the last line.
    BAD_ARGS = [["--jobs", "0"], ["--jobs", "two"], ["--jobs", "2", "--clock", "realtime"],
                ["--jobs", "2", "--lcm-url", "udpm://239.255.76.67:7667?ttl=0"]]
    never = os.path.join(d, "never")
    for args in BAD_ARGS:
        r = subprocess.run([hil, "trot_short", "--out", never, *args], capture_output=True, text=True, timeout=60)
        err = r.stderr.strip()
        last = err.splitlines()[-1] if err else ""
        if r.returncode != 2 or "Traceback" in err or "--jobs" not in last or os.path.exists(never):
            failures.append(f"arguments {args}: rc {r.returncode}, stderr {err[-300:]!r}")
    arg_failures = len(failures) - before_args
r = subprocess.run([hil, "--all", "--list"], capture_output=True, text=True, timeout=60)
if r.returncode != 0:
    failures.append(f"bundled scenarios: {r.stderr}")
for f in failures:
    print("FAIL", f)
print(f"{len(CASES) - file_failures} of {len(CASES)} bad files refused; "
      f"{len(BAD_ARGS) - arg_failures} of {len(BAD_ARGS)} bad arguments refused")
sys.exit(1 if failures else 0)
