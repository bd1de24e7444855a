#!/usr/bin/env python3
"""Operator commands end to end: pronkctl → LCM → pronk-controller (over CAN to the emulator,
lockstep), checked on the controller's PRONK_SAFETY and PRONK_STATE: stand goes to STAND_UP and
STAND; an e-stop latches (walk and stand are ignored) until a reset; NaN, stale and unknown-gait
commands are rejected and counted, out-of-range ones clamped. Runs inside test/support/in-netns.

usage: test_operator_commands.py <tools dir> <source dir> <build dir>
"""
import os
import sys
import time

tools, src, build = sys.argv[1:4]
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from controller_pair import ControllerPair  # noqa: E402

URL = "udpm://239.255.76.67:7683?ttl=0"
BUS = "udp:239.74.163.2:23900"
pair = ControllerPair(tools, src, build, URL, BUS)
lc, events, states, pump, wait_for, pronkctl = pair.lc, pair.events, pair.states, pair.pump, pair.wait_for, pair.pronkctl
ctl = pair.ctl


def send(**fields):
    lc.publish("PRONK_COMMAND", pair.command(**fields))

try:
    pump(0.5)
    pronkctl("stand")
    assert wait_for("STAND_UP").reason == "operator: stand"
    assert wait_for("STAND").reason == "stand-up done"
    pronkctl("estop")
    assert wait_for("E_STOP").reason == "operator e-stop"
    n = len(events)
    pronkctl("walk")
    pronkctl("stand")
    pump(1.0)
    assert len(events) == n, [(e.to_mode, e.reason) for e in events[n:]]  # latched
    pronkctl("reset")
    assert wait_for("PASSIVE").reason == "operator reset"

    # Bad commands: counted, and nothing happens.
    pump(0.3)
    before = states[-1]
    send(mode=1, v_x=float("nan"))
    send(mode=1, utime=int(time.time() * 1e6) - 5_000_000)  # 5 s old
    send(mode=1, gait="moonwalk")
    pump(1.0)
    after = states[-1]
    assert after.commands_rejected - before.commands_rejected == 3, (before.commands_rejected, after.commands_rejected)
    assert events[-1].to_mode == "PASSIVE", "no bad command moved the robot"
    pronkctl("move", "--vx", "9.0")  # beyond the 1 m/s limit: clamped
    pump(1.0)
    assert states[-1].commands_clamped - after.commands_clamped == 1
    print("ok:", [(e.to_mode, e.reason) for e in events])
finally:
    out = pair.stop()[0]
    print(out)
assert ctl.returncode == 0, ctl.returncode
# Each transition is printed on the controller's terminal as it happens, with its reason.
for line in ["PASSIVE -> STAND_UP: operator: stand", "STAND_UP -> STAND: stand-up done", "STAND -> E_STOP: operator e-stop",
             "E_STOP -> PASSIVE: operator reset"]:
    assert line in out, (line, out)
