#!/usr/bin/env python3
"""Sim commands from the command line, end to end: pronkctl sim → PRONK_SIM_COMMAND → the
emulator's validator → its answer (PRONK_SIM_ANSWER) → pronkctl's exit code. A push moves the
standing robot (ground truth), a silenced driver makes the controller stop (DAMPING, motor lost),
bad commands are rejected with the validator's reason, and with no emulator there is no answer.
Runs inside test/support/in-netns.

usage: test_pronkctl_sim.py <tools dir> <source dir> <build dir>
"""
import os
import subprocess
import sys

tools, src, build = sys.argv[1:4]
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from controller_pair import ControllerPair  # noqa: E402

URL = "udpm://239.255.76.67:7694?ttl=0"
BUS = "udp:239.74.163.2:23965"
pair = ControllerPair(tools, src, build, URL, BUS, emulator_lcm=URL)
from pronk_lcm import ground_truth_t  # noqa: E402

truth = []
pair.lc.subscribe("PRONK_GROUND_TRUTH", lambda c, d: truth.append(ground_truth_t.decode(d)))


def sim(*args, url=URL):
    r = subprocess.run([f"{tools}/pronkctl", "--lcm", url, "sim", *args], capture_output=True, text=True, timeout=30)
    return r.returncode, r.stdout + r.stderr


def lateral_speed(seconds):
    """The largest |v_y| of the base in the next `seconds` (wall)."""
    n = len(truth)
    pair.pump(seconds)
    return max((abs(t.linear_velocity[1]) for t in truth[n:]), default=0.0)


try:
    pair.pump(1.0)
    pair.pronkctl("stand")
    pair.wait_for("STAND")
    pair.pump(1.0)
    still = lateral_speed(0.5)
    assert still < 0.05, still

    rc, out = sim("push", "--force", "0", "100", "0", "--duration", "0.1")
    assert rc == 0 and "accepted" in out, (rc, out)
    pushed = lateral_speed(1.0)
    assert pushed > 0.1, f"pushed sideways at 100 N for 0.1 s, the base moved at most {pushed:.3f} m/s"

    for args, reason in [(("frame_loss", "--value", "2"), "value out of range"),
                         (("silence", "--joint", "NO_SUCH_JOINT"), "unknown joint"),
                         (("unplug", "--bus", "9"), "bus not in use"),
                         (("dance",), "unknown action"),
                         (("push", "--force", "0", "1e9", "0", "--duration", "0.1"), "value out of range")]:
        rc, out = sim(*args)
        assert rc == 1 and reason in out, (args, rc, out)
    assert pair.events[-1].to_mode == "STAND", pair.transitions()  # nothing happened

    # Nobody on this URL: no answer, said so.
    rc, out = sim("imu_dropout", "--timeout", "0.3", url="udpm://239.255.76.67:7698?ttl=0")
    assert rc == 3 and "no answer" in out, (rc, out)
    # A malformed command line never reaches the bus.
    rc, out = sim("push", "--force", "1", "2")
    assert rc not in (0, 1, 3), (rc, out)

    rc, out = sim("silence", "--joint", "LF_KFE")
    assert rc == 0, (rc, out)
    e = pair.wait_for("DAMPING")
    assert e.reason == "motor lost: no reply", e.reason
    print("ok:", pair.transitions())
finally:
    print(pair.stop()[2])
