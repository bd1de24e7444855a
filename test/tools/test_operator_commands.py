#!/usr/bin/env python3
"""Operator commands end to end, as an operator gives them: pronkctl → LCM → pronk-controller
(over CAN to the emulator, lockstep). Every command gets an answer, and pronkctl's exit code and
words say what became of it: a walk from PASSIVE is refused with its reason, a stand waits for
STAND, a move while standing is taken with a note, a walk then separate moves walk (the robot
walks on the spot between them), clamped fields are named with their limits, an unknown gait is
rejected naming the known ones, the e-stop latches (walk and stand refused) until a reset, no
controller gives exit 3. Bad raw datagrams are answered on PRONK_COMMAND_ACK and counted.
`pronkctl status` prints the state once; `pronkctl watch` runs in a real terminal (tmux) and
follows the mode live. Runs inside test/support/in-netns.

usage: test_operator_commands.py <tools dir> <source dir> <build dir>
"""
import math
import os
import random
import shutil
import subprocess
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
from pronk_lcm import command_ack_t  # noqa: E402  (the pair put the generated types on the path)

SENDER = random.getrandbits(62)
acks = []
lc.subscribe("PRONK_COMMAND_ACK", lambda c, d: acks.append(command_ack_t.decode(d)))
TMUX = ["tmux", "-L", f"pronk-test-{os.getpid()}"]  # a server of its own


def send(**fields):
    """A raw command from this test's sender; returns its sequence."""
    fields.setdefault("sender", SENDER)
    data = pair.command(**fields)
    lc.publish("PRONK_COMMAND", data)
    return pair.command_t.decode(data).sequence


def ack_of(sequence, seconds=5):
    end = time.time() + seconds
    while time.time() < end:
        lc.handle_timeout(20)
        for a in acks:
            if a.sender == SENDER and a.sequence == sequence:
                return a
    raise AssertionError(f"no acknowledgement of {sequence}")


def screen():
    return subprocess.run(TMUX + ["capture-pane", "-p", "-t", "watch"], capture_output=True, text=True).stdout


def screen_shows(text, seconds=10):
    end = time.time() + seconds
    while time.time() < end:
        pump(0.2)
        if text in screen():
            return True
    return False


def heading_speed(s):
    x, y, z, w = s.quaternion
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return math.cos(yaw) * s.velocity[0] + math.sin(yaw) * s.velocity[1]


try:
    assert shutil.which("tmux"), "tmux is not installed (tools/pronk installs it)"
    subprocess.run(TMUX + ["new-session", "-d", "-s", "watch", "-x", "140", "-y", "30",
                           f"{tools}/pronkctl --lcm '{URL}' watch --hz 10"], check=True)
    pump(0.5)
    assert screen_shows("mode PASSIVE"), screen()

    # Walk before standing: refused, with what to do instead.
    out = pronkctl("walk", expect=1)
    assert "refused, walk starts from STAND: stand first (mode PASSIVE" in out, out
    # Stand: taken, and pronkctl waits for the stand-up to end.
    out = pronkctl("stand")
    assert "stand: accepted (mode STAND_UP" in out and "stand: STAND" in out, out
    pump(0.3)
    assert [e.to_mode for e in events[-2:]] == ["STAND_UP", "STAND"], pair.transitions()
    assert screen_shows("mode STAND "), screen()
    # A move while standing is taken, and the operator is told it does nothing yet.
    out = pronkctl("move", "--vx", "0.3")
    assert "note: not walking (STAND): the motion applies once walking" in out, out

    # Walk, then moves as separate commands: it walks, on the spot between them.
    out = pronkctl("walk")
    # Taken at once, or (the stand still settling from the stand-up, as on a slow build) taken in
    # STAND with the note that says so, pronkctl then waiting for LOCOMOTION.
    assert "walk: accepted (mode LOCOMOTION, gait trot)" in out or (
        "walk: accepted (mode STAND, gait trot)" in out and "the walk starts once the stand has settled" in out
        and "walk: LOCOMOTION" in out), out
    # Past the command timeout (0.5 s of controller time: in lockstep under a sanitizer, and
    # beside other tests, that is more than a second of the wall).
    end = time.time() + 15
    while time.time() < end and not (states and states[-1].motion_timed_out):
        pump(0.1)
    assert events[-1].to_mode == "LOCOMOTION", pair.transitions()
    assert states[-1].motion_timed_out and states[-1].mode == "LOCOMOTION", states[-1].mode
    assert screen_shows("walking on the spot"), screen()
    n_before_move = len(states)
    mover = subprocess.Popen([f"{tools}/pronkctl", "--lcm", URL, "move", "--vx", "0.4", "--for", "4"],
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    while mover.poll() is None:
        pump(0.1)
    out = mover.stdout.read()
    assert mover.returncode == 0 and "0 rejected, 0 refused; mode LOCOMOTION" in out, (mover.returncode, out)
    pump(0.2)
    # Judged on the controller's clock while the command was in force: in lockstep the simulation
    # runs at whatever pace the controller computes (slower than the wall under a sanitizer), so
    # the 4 s pronkctl sends for are fewer seconds of walking there (1.8-2.8 s under ASan, 6.3 s
    # in release), the acceleration ramp a larger part of them. Release makes 0.39 m/s over the
    # span, ASan 0.24-0.37: the bound asks for a clear walk forward (on the spot is about 0), the
    # tracking is for the HIL scenarios to judge.
    moving = [s for s in states[n_before_move:] if abs(s.command[0] - 0.4) < 1e-9]
    assert len(moving) >= 2, f"{len(moving)} states with the move in force"
    span = (moving[-1].utime - moving[0].utime) * 1e-6
    moved = moving[-1].position[0] - moving[0].position[0]
    assert span > 1.0, f"the move was in force {span:.2f} s of controller time"
    print(f"the move: {moved:.2f} m in {span:.2f} s of controller time", flush=True)
    assert moved / span > 0.15, f"moved {moved:.2f} m forward in {span:.2f} s at 0.4 m/s"
    assert max(heading_speed(s) for s in moving[-20:]) > 0.2
    assert events[-1].to_mode == "LOCOMOTION", pair.transitions()

    # Clamped and rejected moves say so.
    out = pronkctl("move", "--vx", "9", "--gait", "trot")
    assert "accepted, clamped: v_x to ±2 m/s (mode LOCOMOTION, gait trot)" in out, out
    out = pronkctl("move", "--gait", "moonwalk", expect=1)
    assert "rejected, unknown gait 'moonwalk' (known: " in out and "trot" in out, out
    out = pronkctl("stand")
    assert "stand: accepted (mode STAND" in out, out

    # The e-stop latches: walk and stand are refused until a reset.
    out = pronkctl("estop")
    assert "estop: accepted (mode E_STOP" in out, out
    pump(0.3)
    n = len(events)
    for verb in ("walk", "stand"):
        out = pronkctl(verb, expect=1)
        assert "refused, the e-stop is latched: reset first" in out, out
    pump(0.5)
    assert len(events) == n, pair.transitions()[n:]
    assert screen_shows("faults      IN E_STOP"), screen()
    out = pronkctl("reset")
    assert "reset: accepted (mode PASSIVE" in out, out
    out = pronkctl("reset", expect=1)
    assert "nothing to reset" in out, out

    # Bad datagrams: each answered (rejected, with the reason), counted, and nothing happens.
    pump(0.3)
    before = states[-1]
    a = ack_of(send(mode=1, v_x=float("nan")))
    assert a.outcome == 2 and a.reason == "non-finite field", (a.outcome, a.reason)
    a = ack_of(send(mode=1, utime=int(time.time() * 1e6) - 5_000_000))  # 5 s old
    assert a.outcome == 2 and a.reason.startswith("stale: received 5"), a.reason
    a = ack_of(send(mode=9))
    assert a.outcome == 2 and a.reason.startswith("unknown mode 9"), a.reason
    pump(0.5)
    after = states[-1]
    assert after.commands_rejected - before.commands_rejected == 3, (before.commands_rejected, after.commands_rejected)
    assert events[-1].to_mode == "PASSIVE", "no bad command moved the robot"

    out = pronkctl("status")
    for text in ("mode PASSIVE", "last event  E_STOP -> PASSIVE: operator reset", "commands    accepted",
                 "rejected 4", "refused 4"):
        assert text in out, (text, out)
    # Nobody on that URL: no answer, exit 3.
    r = subprocess.run([f"{tools}/pronkctl", "--lcm", "udpm://239.255.76.67:7684?ttl=0", "--timeout", "0.3", "walk"],
                       capture_output=True, text=True, timeout=30)
    assert r.returncode == 3 and "no answer from a controller" in r.stderr, (r.returncode, r.stderr)
    print("ok:", pair.transitions())
finally:
    subprocess.run(TMUX + ["kill-server"], capture_output=True)
    out = pair.stop()[0]
    print(out)
assert ctl.returncode == 0, ctl.returncode
# Each transition is printed on the controller's terminal as it happens, with its reason.
for line in ["PASSIVE -> STAND_UP: operator: stand", "STAND_UP -> STAND: stand-up done", "STAND -> LOCOMOTION: operator: walk",
             "no command for the command timeout: walking on the spot", "LOCOMOTION -> STAND: operator: stand",
             "STAND -> E_STOP: operator e-stop", "E_STOP -> PASSIVE: operator reset"]:
    assert line in out, (line, out)
