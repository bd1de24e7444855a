#!/usr/bin/env python3
"""Bad LCM input to the running processes: malformed datagrams on PRONK_COMMAND (the controller)
and PRONK_SIM_COMMAND (the emulator), among them a command_t whose string length of 0 used to abort
both. Both keep running, the controller counts them in PRONK_STATE
(commands_undecodable) and logs them at most once a second, and the robot still stands up on a
good command afterwards. And a valid e-stop whose sequence is INT64_MAX does not lock the operator
out: a reset from pronkctl is still taken. Runs inside test/support/in-netns.

usage: test_lcm_processes.py <tools dir> <source dir> <build dir>
"""
import os
import struct
import subprocess
import sys
import time

tools, src, build = sys.argv[1:4]
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from controller_pair import ControllerPair  # noqa: E402

sys.path.insert(0, f"{build}/firmware_if/lcm_gen/python")
from pronk_lcm import sim_command_t  # noqa: E402

URL = "udpm://239.255.76.67:7684?ttl=0"
BUS = "udp:239.74.163.2:24900"


def with_string_length(data, at, n):
    return data[:at] + struct.pack(">i", n) + data[at + 4:]


def bad_commands():
    good = command(mode=1)
    at = len(good) - 5  # the gait's length field (empty gait: one NUL after it)
    return [
        with_string_length(good, at, 0),  # the one that aborted the controller
        with_string_length(good, at, -1),
        with_string_length(good, at, 2**31 - 1),
        good[:40],
        good + b"\0",
        b"",
        bytes(range(256)) * 4,
    ]


def bad_sim_commands():
    m = sim_command_t()
    m.action = "push"
    m.joint = ""
    m.force = [50.0, 0.0, 0.0]
    m.duration = 0.1
    good = m.encode()
    return [with_string_length(good, 16, 0), with_string_length(good, 16, -5), good[:20], good + b"x"]


def rejected_sim_commands():
    out = []
    for action, joint, bus in [("silence", "XX_KFE", 0), ("unplug", "", 99), ("explode", "", 0)]:
        m = sim_command_t()
        m.action, m.joint, m.bus = action, joint, bus
        out.append(m.encode())
    return out


pair = ControllerPair(tools, src, build, URL, BUS, emulator_lcm=URL)
lc, events, states, pump, wait_for = pair.lc, pair.events, pair.states, pair.pump, pair.wait_for
ctl, emu, command = pair.ctl, pair.emu, pair.command
ctl_err = emu_err = ""
out = ""
try:
    pump(0.5)
    bad = bad_commands()
    for d in bad:
        lc.publish("PRONK_COMMAND", d)
    for d in bad_sim_commands() + rejected_sim_commands():
        lc.publish("PRONK_SIM_COMMAND", d)
    pump(1.0)
    assert ctl.poll() is None, f"the controller died: rc {ctl.returncode}"
    assert emu.poll() is None, f"the emulator died: rc {emu.returncode}"
    assert states, "no PRONK_STATE"
    assert states[-1].commands_undecodable == len(bad), states[-1].commands_undecodable
    assert states[-1].commands_rejected == 0 and states[-1].commands_accepted == 0
    assert not events, [(e.to_mode, e.reason) for e in events]  # nothing moved

    # Still commandable: a good stand is taken and the robot stands up.
    lc.publish("PRONK_COMMAND", command(mode=1))
    end = time.time() + 30
    while time.time() < end and not any(e.to_mode == "STAND" for e in events):
        lc.handle_timeout(20)
    assert any(e.to_mode == "STAND" for e in events), [(e.to_mode, e.reason) for e in events]

    # An e-stop whose sequence is INT64_MAX used to make every later command "not newer": no reset
    # was ever accepted again. pronkctl's reset (a sender of its own) brings the robot back.
    lc.publish("PRONK_COMMAND", command(estop=True, sequence=2**63 - 1))
    wait_for("E_STOP")
    pair.pronkctl("reset")
    assert wait_for("PASSIVE").reason == "operator reset"
    print("ok:", [(e.to_mode, e.reason) for e in events])
finally:
    out, ctl_err, emu_err = pair.stop()
    print(out)
    print(ctl_err, emu_err, file=sys.stderr)
assert ctl.returncode == 0, ctl.returncode
assert emu.returncode == 0, emu.returncode
# Logged, but not once per datagram: the flood fits in one line a second.
undecodable_lines = [ln for ln in ctl_err.splitlines() if "PRONK_COMMAND: refused" in ln]
assert 1 <= len(undecodable_lines) <= 2, ctl_err
assert f"{len(bad)} undecodable" in out, out
summary = [ln for ln in emu_err.splitlines() if "sim commands" in ln]
assert summary and "0 accepted, 3 rejected, 4 undecodable" in summary[-1], emu_err
