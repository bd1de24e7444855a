#!/usr/bin/env python3
"""Operator commands end to end: pronkctl → LCM → pronk-controller (over CAN to the emulator,
lockstep), checked on the controller's PRONK_SAFETY and PRONK_STATE: stand goes to STAND_UP and
STAND; an e-stop latches (walk and stand are ignored) until a reset; NaN, stale and unknown-gait
commands are rejected and counted, out-of-range ones clamped. Runs inside test/support/in-netns.

usage: test_operator_commands.py <tools dir> <source dir> <build dir>
"""
import ctypes
import signal
import subprocess
import sys
import time

tools, src, build = sys.argv[1:4]
sys.path.insert(0, f"{build}/firmware_if/lcm_gen/python")
import lcm  # noqa: E402
from pronk_lcm import command_t, controller_state_t, safety_event_t  # noqa: E402

URL = "udpm://239.255.76.67:7683?ttl=0"
BUS = "udp:239.74.163.2:23900"
robot = f"{src}/config/robots/a30.yaml"
events, states = [], []
lc = lcm.LCM(URL)
lc.subscribe("PRONK_SAFETY", lambda c, d: events.append(safety_event_t.decode(d)))
lc.subscribe("PRONK_STATE", lambda c, d: states.append(controller_state_t.decode(d)))


def die_with_this_test():
    """In the child: SIGKILL when this script dies (a ctest timeout), so nothing is left running."""
    ctypes.CDLL("libc.so.6").prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG


emu = subprocess.Popen([f"{tools}/pronk-emulator", robot, "--bus", BUS, "--clock", "lockstep", "--lcm", "none",
                        "--idle-timeout", "30"], stdout=subprocess.PIPE, text=True,
                       preexec_fn=die_with_this_test)
assert "ready" in emu.stdout.readline()
ctl = subprocess.Popen([f"{tools}/pronk-controller", robot, "--bus", BUS, "--clock", "lockstep", "--lcm", URL,
                        "--gaits", f"{src}/config/gaits.yaml", "--decimation", "50"], stdout=subprocess.PIPE, text=True,
                       preexec_fn=die_with_this_test)
assert "running" in ctl.stdout.readline()


def pump(seconds):
    end = time.time() + seconds
    while time.time() < end:
        lc.handle_timeout(20)


def wait_for(mode, seconds=30):
    end = time.time() + seconds
    while time.time() < end:
        lc.handle_timeout(20)
        if events and events[-1].to_mode == mode:
            return events[-1]
    raise AssertionError(f"no transition to {mode}; events: {[(e.to_mode, e.reason) for e in events]}")


def pronkctl(*args):
    subprocess.run([f"{tools}/pronkctl", "--lcm", URL, *args], check=True, capture_output=True, timeout=30)


def send(**fields):
    m = command_t()
    m.utime = int(time.time() * 1e6)
    m.sequence = m.utime
    m.gait = ""
    for k, v in fields.items():
        setattr(m, k, v)
    lc.publish("PRONK_COMMAND", m.encode())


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
    ctl.terminate()
    out = ctl.communicate(timeout=60)[0]
    print(out)
    emu.terminate()
    emu.communicate(timeout=60)
assert ctl.returncode == 0, ctl.returncode
