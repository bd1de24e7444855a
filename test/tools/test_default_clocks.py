#!/usr/bin/env python3
"""The two processes started with their default clocks work together (both real time): every
driver answers the bring-up, and the controller runs on, publishing its state. (Not a stand-up:
on the wall clock, a loaded machine can starve either process; the loop itself is tested in
lockstep.) And with the clocks mismatched (a lockstep emulator, a real-time controller) each
says what is wrong: the controller's bring-up failure names the clock, the emulator says it gets
commands but no SYNC. Runs inside test/support/in-netns.

usage: test_default_clocks.py <tools dir> <source dir> <build dir>
"""
import os
import subprocess
import sys
import time

tools, src, build = sys.argv[1:4]
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
sys.path.insert(0, f"{build}/firmware_if/lcm_gen/python")
import lcm  # noqa: E402
from controller_pair import die_with_this_test  # noqa: E402
from pronk_lcm import controller_state_t  # noqa: E402

ROBOT = f"{src}/config/robots/a30.yaml"
URL = "udpm://239.255.76.67:7696?ttl=0"
BUS = "udp:239.74.163.2:24100"


def start(argv):
    return subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=die_with_this_test)


def stop(p):
    p.terminate()
    try:
        return p.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        p.kill()
        return p.communicate()


# Defaults: only the bus and the LCM URL given, so that nothing else on this machine is touched.
emu = start([f"{tools}/pronk-emulator", ROBOT, "--bus", BUS, "--lcm", "none"])
assert "realtime" in emu.stdout.readline()
ctl = start([f"{tools}/pronk-controller", ROBOT, "--bus", BUS, "--lcm", URL, "--gaits", f"{src}/config/gaits.yaml"])
states = []
lc = lcm.LCM(URL)
lc.subscribe("PRONK_STATE", lambda c, d: states.append(controller_state_t.decode(d)))
try:
    line = ctl.stdout.readline()
    assert "running" in line, (line, stop(ctl)[1])  # bring-up: every driver answered
    end = time.time() + 2
    while time.time() < end:
        lc.handle_timeout(50)
    assert states and ctl.poll() is None, (len(states), ctl.poll())
    assert states[-1].mode == "PASSIVE" and states[-1].periods > states[0].periods, states[-1].mode
finally:
    out, err = stop(ctl)
    stop(emu)
assert ctl.returncode == 0, (ctl.returncode, err)

# Mismatched: a lockstep emulator and a real-time controller.
emu = start([f"{tools}/pronk-emulator", ROBOT, "--bus", BUS, "--lcm", "none", "--clock", "lockstep"])
assert "lockstep" in emu.stdout.readline()
ctl = start([f"{tools}/pronk-controller", ROBOT, "--bus", BUS, "--lcm", URL, "--bring-up-timeout", "3"])
_, ctl_err = ctl.communicate(timeout=60)
_, emu_err = stop(emu)
assert ctl.returncode == 1, (ctl.returncode, ctl_err)
assert "bring-up failed: no answer from" in ctl_err and "--clock" in ctl_err, ctl_err
assert "no SYNC" in emu_err and "--clock lockstep" in emu_err, emu_err
print("ok:", len(states), "states on default clocks |", ctl_err.strip().splitlines()[-1])
