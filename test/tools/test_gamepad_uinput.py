#!/usr/bin/env python3
"""pronkctl joy against a real evdev gamepad: a virtual one made through uinput (python-evdev),
once with an Xbox 360 pad's identity and ranges (xpad: ±32767), once with a DualSense's
(hid-playstation: 0..255). What pronkctl publishes on PRONK_COMMAND is read back and checked
against the layout (tools/gamepad.hpp): no motion, stand or walk without the dead man (LB/L1);
with it the sticks stream velocity and yaw rate at full scale with the right signs; X cycles the
gait; letting go sends zero motion and ends the stream; B is an e-stop whatever else is held;
Back is a reset; a gamepad that disappears stops the motion and ends pronkctl with exit 1. The
first run finds the pad by itself, the second is given its device. Needs /dev/uinput: run by
test/support/run-with uinput (in the VM where this kernel lacks it), inside in-netns.

usage: test_gamepad_uinput.py <tools dir> <build dir>
"""
import os
import subprocess
import sys
import threading
import time

tools, build = sys.argv[1:3]
sys.path.insert(0, f"{build}/firmware_if/lcm_gen/python")
import lcm  # noqa: E402
from evdev import AbsInfo, UInput, ecodes as e  # noqa: E402
from pronk_lcm import command_t  # noqa: E402

URL = "udpm://239.255.76.69:7689?ttl=0"
BUTTONS = [e.BTN_SOUTH, e.BTN_EAST, e.BTN_NORTH, e.BTN_WEST, e.BTN_TL, e.BTN_TR, e.BTN_SELECT, e.BTN_START,
           e.BTN_MODE, e.BTN_THUMBL, e.BTN_THUMBR]
LAYOUTS = {
    # name, vendor, product, stick range, trigger range
    "xbox": ("Microsoft X-Box 360 pad", 0x045E, 0x028E, (-32768, 32767, 16, 128), (0, 255)),
    "playstation": ("Sony Interactive Entertainment DualSense Wireless Controller", 0x054C, 0x0CE6,
                    (0, 255, 0, 0), (0, 255)),
}

commands = []
lc = lcm.LCM(URL)
lc.subscribe("PRONK_COMMAND", lambda c, d: commands.append(command_t.decode(d)))


def pump(seconds):
    end = time.time() + seconds
    while time.time() < end:
        lc.handle_timeout(20)


def make_pad(layout):
    name, vendor, product, (lo, hi, fuzz, flat), (tlo, thi) = LAYOUTS[layout]
    centre = (lo + hi + 1) // 2
    sticks = [(c, AbsInfo(value=centre, min=lo, max=hi, fuzz=fuzz, flat=flat, resolution=0))
              for c in (e.ABS_X, e.ABS_Y, e.ABS_RX, e.ABS_RY)]
    triggers = [(c, AbsInfo(value=tlo, min=tlo, max=thi, fuzz=0, flat=0, resolution=0)) for c in (e.ABS_Z, e.ABS_RZ)]
    hats = [(c, AbsInfo(value=0, min=-1, max=1, fuzz=0, flat=0, resolution=0)) for c in (e.ABS_HAT0X, e.ABS_HAT0Y)]
    pad = UInput({e.EV_KEY: BUTTONS, e.EV_ABS: sticks + triggers + hats}, name=name, vendor=vendor, product=product,
                 version=0x111)
    return pad, lo, hi, centre


class Joy:
    """pronkctl joy, its output collected as it comes."""

    def __init__(self, *args):
        self.p = subprocess.Popen([f"{tools}/pronkctl", "--lcm", URL, "joy", *args], stdout=subprocess.PIPE,
                                  stderr=subprocess.STDOUT, text=True)
        self.out = ""
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self):
        for line in self.p.stdout:
            self.out += line

    def wait_for(self, text, seconds=15):
        end = time.time() + seconds
        while time.time() < end:
            pump(0.05)
            if text in self.out:
                return
            assert self.p.poll() is None, f"pronkctl joy exited {self.p.returncode}:\n{self.out}"
        raise AssertionError(f"pronkctl joy never said {text!r}:\n{self.out}")


def press(pad, code, value=1):
    pad.write(e.EV_KEY, code, value)
    pad.syn()


def stick(pad, code, value):
    pad.write(e.EV_ABS, code, value)
    pad.syn()


def since(n):
    pump(0.4)
    return commands[n:]


def run(layout, find_by_itself):
    pad, lo, hi, centre = make_pad(layout)
    time.sleep(0.3)  # the event node appears
    joy = Joy() if find_by_itself else Joy("--device", pad.device.path)
    joy.wait_for(f"joy: {LAYOUTS[layout][0]}")
    pump(0.3)

    # Without the dead man: a stick, A and Y do nothing but say what is needed.
    n = len(commands)
    stick(pad, e.ABS_Y, lo)  # left stick up
    press(pad, e.BTN_SOUTH)
    press(pad, e.BTN_SOUTH, 0)
    joy.wait_for("hold LB/L1 (the dead man) to stand or walk")
    assert since(n) == [], f"{layout}: sent without the dead man: {[(c.mode, c.v_x) for c in commands[n:]]}"

    # With it: full forward, then full left turn; streamed at about 20 Hz.
    press(pad, e.BTN_TL)
    stick(pad, e.ABS_RX, lo)  # right stick left: counter-clockwise
    got = since(len(commands))
    assert len(got) >= 5, f"{layout}: {len(got)} commands in 0.4 s"
    last = got[-1]
    assert abs(last.v_x - 1.0) < 1e-6 and abs(last.v_y) < 1e-6 and abs(last.yaw_rate - 1.0) < 1e-6, \
        (layout, last.v_x, last.v_y, last.yaw_rate)
    assert all(c.mode == 0 and not c.estop for c in got), layout

    # X: the next gait, named in the next command; A: stand (dead man held).
    press(pad, e.BTN_WEST)
    press(pad, e.BTN_WEST, 0)
    joy.wait_for("gait walking_trot")
    assert any(c.gait == "walking_trot" for c in since(len(commands) - 3)), layout
    n = len(commands)
    press(pad, e.BTN_SOUTH)
    press(pad, e.BTN_SOUTH, 0)
    assert [c.mode for c in since(n) if c.mode != 0] == [1], layout

    # Letting go: one zero-motion command, then the stream ends.
    stick(pad, e.ABS_Y, centre)
    stick(pad, e.ABS_RX, centre)
    n = len(commands)
    press(pad, e.BTN_TL, 0)
    joy.wait_for("dead man released: motion stopped")
    got = since(n)
    assert got and got[-1].v_x == 0 and got[-1].yaw_rate == 0, layout
    n = len(commands)
    pump(0.4)
    assert len(commands) == n, f"{layout}: still streaming without the dead man"

    # B: an e-stop, dead man or not; Back: a reset.
    press(pad, e.BTN_EAST)
    press(pad, e.BTN_EAST, 0)
    press(pad, e.BTN_SELECT)
    press(pad, e.BTN_SELECT, 0)
    got = since(n)
    assert [(c.estop, c.mode) for c in got] == [(True, 0), (False, 3)], (layout, [(c.estop, c.mode) for c in got])

    # Unplugged while moving: zero motion, and pronkctl says so and exits 1.
    press(pad, e.BTN_TL)
    stick(pad, e.ABS_Y, hi)  # backwards
    pump(0.3)
    assert commands[-1].v_x < -0.9, (layout, commands[-1].v_x)
    pad.close()
    joy.p.wait(timeout=10)
    pump(0.3)
    assert joy.p.returncode == 1 and "the gamepad is gone" in joy.out, (joy.p.returncode, joy.out)
    assert commands[-1].v_x == 0.0, (layout, commands[-1].v_x)
    print(f"ok: {layout}: {LAYOUTS[layout][0]}")


# No gamepad at all: one clear error.
r = subprocess.run([f"{tools}/pronkctl", "--lcm", URL, "joy", "--device", "/dev/null"], capture_output=True,
                   text=True, timeout=30)
assert r.returncode == 1 and "not an evdev device" in r.stderr, (r.returncode, r.stderr)
run("xbox", find_by_itself=True)
run("playstation", find_by_itself=False)
