#!/usr/bin/env python3
"""pronk-controller --rt-check as a person runs it: as root and as an ordinary user (setpriv to
nobody), on this machine. Its kernel line is checked against uname and /sys/kernel/realtime, its
rights against what each user has, its percentiles for order (not for size: the machine's load is
not the test's), and its verdict against its FAIL lines and exit code. Bad arguments: exit 2.

usage: test_rt_check.py <pronk-controller> <source dir>
"""
import os
import re
import shutil
import subprocess
import sys

exe, src = sys.argv[1:3]
robot = f"{src}/config/robots/a30.yaml"
failures = []


def check(ok, what):
    print(f"{'ok' if ok else 'FAIL'}: {what}")
    if not ok:
        failures.append(what)


def run(prefix, *args):
    p = subprocess.run([*prefix, exe, robot, "--rt-check", "1", *args], capture_output=True, text=True, timeout=120)
    print(p.stdout)
    return p


def rows(out):
    """The jitter and compute rows: p50, p99, p99.9, max."""
    got = {}
    for name in ("wake-up jitter", "compute"):
        m = re.search(name + r"\s+p50\s+(\d+)\s+p99\s+(\d+)\s+p99\.9\s+(\d+)\s+max\s+(\d+) µs", out)
        got[name] = [int(x) for x in m.groups()] if m else None
    return got


try:
    realtime = open("/sys/kernel/realtime").read().strip() == "1"
except OSError:
    realtime = False
realtime = realtime or "PREEMPT_RT" in os.uname().version

as_root = os.geteuid() == 0
users = [([], as_root)]
if as_root and shutil.which("setpriv"):
    # An ordinary user: no CAP_SYS_NICE, no rtprio limit (nobody's are 0 on Debian).
    users.append((["setpriv", "--reuid=65534", "--regid=65534", "--clear-groups"], False))
for prefix, privileged in users:
    who = "root" if privileged else "an ordinary user"
    p = run(prefix, "--cpu", "1")
    out = p.stdout
    check(f"{os.uname().release} {os.uname().version}" in out, f"{who}: the kernel line names this kernel")
    check(("kernel" in out and ": PREEMPT_RT" in out) == realtime, f"{who}: PREEMPT_RT said as it is ({realtime})")
    if not realtime:
        check("FAIL  kernel" in out and "linux-image-rt" in out, f"{who}: a non-RT kernel fails, with the package")
    if privileged:
        # Root may lock memory; a sanitizer build's mlockall locks nothing, and the check says so.
        check("ok    SCHED_FIFO granted" in out, f"{who}: FIFO granted")
        check("ok    memory locked" in out or "kernel reports 0 kB locked" in out, f"{who}: memory locked, or why not")
    else:
        check("FAIL  SCHED_FIFO refused (Operation not permitted" in out and "cap_sys_nice" in out,
              f"{who}: FIFO refused, and how to get it")
        check("FAIL  mlockall refused" in out and "ok    memory locked" not in out, f"{who}: mlockall refused")
        check("warning: SCHED_FIFO 80 refused" in p.stderr, f"{who}: the loop's own warning on stderr")
    r = rows(out)
    for name, v in r.items():
        check(v is not None and v == sorted(v), f"{who}: {name} percentiles present and ordered: {v}")
    check(r["compute"] is not None and r["compute"][0] > 0, f"{who}: the tick takes time")
    m = re.search(r"deadline misses (\d+) of (\d+)", out)
    check(m is not None and m.group(2) == "1000", f"{who}: 1000 periods at 1000 Hz for 1 s")
    # At SCHED_FIFO nothing stalls the held-still robot out of STAND; without it a loaded machine may
    # (a stall past the drivers' watchdog damps), and then the report must say so.
    if privileged:
        check("STAND ticks" in out and "left STAND" not in out, f"{who}: every timed tick in STAND")
    else:
        check("STAND ticks" in out, f"{who}: the STAND tick timed")
    fails = out.count("\n  FAIL  ")
    ready = "verdict: ready for a robot" in out
    check(ready == (fails == 0) and "verdict:" in out, f"{who}: the verdict follows the FAIL lines ({fails})")
    check(p.returncode == (0 if ready else 1), f"{who}: exit {p.returncode} for {'ready' if ready else 'not ready'}")

for args, expected in [(["--rt-check", "-1"], "--rt-check: must be 0..600 s"),
                       (["--rt-check", "1", "--rate", "50"], "--rate: must be 400..1000 Hz"),
                       (["--rt-check", "1", "--priority", "120"], "--priority: must be 1..99")]:
    p = subprocess.run([exe, robot, *args], capture_output=True, text=True, timeout=60)
    check(p.returncode == 2 and expected in p.stderr, f"{' '.join(args)} -> {p.returncode}: {p.stderr.strip()}")

print(f"{len(failures)} failed" if failures else "all passed")
sys.exit(1 if failures else 0)
