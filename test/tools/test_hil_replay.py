#!/usr/bin/env python3
"""A lockstep run replays: the same scenario on the same robot, run twice, gives the same ground
truth, message for message and bit for bit, the same plans (but for their wall-clock solve time)
and the same safety events. Each of its commands names the period it is for and is taken in that
period, so nothing depends on when this machine's wall clock delivered it.
Messages are matched by their own time: a loaded machine's lcm-logger may miss one. The last
ground-truth sample, after the controller's loop has ended, is left out. Runs inside
test/support/in-netns. Taking the commands on receipt instead made the runs part at 6.8 s.

usage: test_hil_replay.py <tools dir> <source dir> <build dir> [scenario] [robot]
"""
import json
import os
import subprocess
import sys
import tempfile

tools, src, build = sys.argv[1:4]
scenario = sys.argv[4] if len(sys.argv) > 4 else "trot_short"
robot = sys.argv[5] if len(sys.argv) > 5 else "a30"
sys.path.insert(0, os.path.join(build, "firmware_if", "lcm_gen", "python"))
import lcm  # noqa: E402

CHANNELS = ("PRONK_GROUND_TRUTH", "PRONK_PLAN", "PRONK_SAFETY")
# plan_t.solve_ms is the re-plan's wall time: after the 8-byte fingerprint and utime.
SOLVE_MS = slice(16, 24)


def comparable(channel, data):
    data = bytes(data)
    if channel == "PRONK_PLAN":
        data = data[:SOLVE_MS.start] + bytes(8) + data[SOLVE_MS.stop:]
    return data


def run(out):
    r = subprocess.run([os.path.join(src, "tools", "pronk-hil"), scenario, "--robot", robot, "--build", build,
                        "--out", out], capture_output=True, text=True, timeout=600)
    print(r.stdout.strip().splitlines()[-1] if r.stdout.strip() else r.stderr[-2000:], flush=True)
    with open(os.path.join(out, f"{scenario}.{robot}", "report.json")) as f:
        report = json.load(f)
    log = lcm.EventLog(os.path.join(out, f"{scenario}.{robot}", "log.lcm"), "r")
    messages = {c: [] for c in CHANNELS}
    for ev in log:
        if ev.channel in messages:
            messages[ev.channel].append(comparable(ev.channel, ev.data))
    return report, messages


# Keyed by the message's own time (every channel here starts with its utime, after the
# fingerprint): on a loaded machine lcm-logger can miss a datagram, which says nothing of the run.
def keyed(messages):
    out, seen = {}, {}
    for m in messages:
        n = seen.get(m[8:16], 0)
        seen[m[8:16]] = n + 1
        out[(m[8:16], n)] = m
    return out


failures = []
with tempfile.TemporaryDirectory() as d:
    a, ma = run(os.path.join(d, "a"))
    b, mb = run(os.path.join(d, "b"))
# off_period_commands is printed, not judged: a heartbeat taken late changes nothing, and a late
# command that does shows below as runs that part.
for name, r in (("first", a), ("second", b)):
    if "off_period_commands" not in r["metrics"]:
        failures.append(f"{name} run: no off_period_commands in its report (were its commands scheduled?)")
for c in CHANNELS:
    ka, kb = keyed(ma[c]), keyed(mb[c])
    if c == "PRONK_GROUND_TRUTH":
        # The last sample comes after the controller's last period, when its exit takes the drivers
        # out of motor mode on the wall clock: outside what lockstep replays.
        for k in (ka, kb):
            if k:
                del k[max(k)]
    common = sorted(ka.keys() & kb.keys())
    if not ka and not kb and c != "PRONK_GROUND_TRUTH":
        continue  # nothing of it in this scenario (a plan needs a walk)
    # Beside a browser test in CI the logger missed 5 % of one run's samples: what both runs
    # logged must agree, and most of it must be there.
    if not common or len(common) < 0.8 * max(len(ka), len(kb)):
        failures.append(f"{c}: {len(ka)} and {len(kb)} messages recorded, {len(common)} at the same times")
    differ = [k for k in common if ka[k] != kb[k]]
    if differ:
        t = int.from_bytes(differ[0][0], "big", signed=True) * 1e-6
        failures.append(f"{c}: {len(differ)} of {len(common)} messages differ between the runs, the first at {t:.3f} s")
print(f"{scenario} on {robot}: ground truth {len(ma['PRONK_GROUND_TRUTH'])} and {len(mb['PRONK_GROUND_TRUTH'])} "
      f"messages, plans {len(ma['PRONK_PLAN'])} and {len(mb['PRONK_PLAN'])}, "
      f"commands off their period {a['metrics'].get('off_period_commands')} and "
      f"{b['metrics'].get('off_period_commands')}")
for f in failures:
    print("FAIL:", f)
sys.exit(1 if failures else 0)
