#!/usr/bin/env python3
"""lcm-spy as a person sees it: tools/lcm-spy in a real X server (Xvfb) on a live run
(pronk-emulator and pronk-controller in lockstep, pronkctl's commands, a sim command), its window
captured (xwd) and read back (tesseract): every channel is listed, each with its decoded type.
The same reading of lcm-spy started without Pronk's types must miss the types, so the check can
tell a decoded channel from one that is not. Runs inside test/support/in-netns.

usage: test_lcm_spy.py <tools dir> <source dir> <build dir> [screenshot.png]
"""
import os
import re
import subprocess
import sys
import tempfile
import time

tools, src, build = sys.argv[1:4]
shot = sys.argv[4] if len(sys.argv) > 4 else os.path.join(build, "test", "lcm_spy.png")
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from controller_pair import ControllerPair, die_with_this_test  # noqa: E402

URL = "udpm://239.255.76.67:7693?ttl=0"
BUS = "udp:239.74.163.2:23960"
CHANNELS = {  # channel: the type lcm-spy shows for it
    "PRONK_COMMAND": "command_t",
    "PRONK_COMMAND_ACK": "command_ack_t",
    "PRONK_GROUND_TRUTH": "ground_truth_t",
    "PRONK_PLAN": "plan_t",
    "PRONK_SAFETY": "safety_event_t",
    "PRONK_SIM_ANSWER": "sim_answer_t",
    "PRONK_SIM_COMMAND": "sim_command_t",
    "PRONK_STATE": "controller_state_t",
}


def letters(s):
    """OCR keeps letters reliably and loses underscores and grid lines: compare letters only."""
    return re.sub(r"[^A-Za-z]", "", s).upper()


def start_xvfb():
    """Xvfb on the first free display; returns (process, display)."""
    r, w = os.pipe()
    x = subprocess.Popen(["Xvfb", "-displayfd", str(w), "-screen", "0", "1400x900x24", "-nolisten", "tcp"],
                         pass_fds=(w,), stderr=subprocess.DEVNULL, preexec_fn=die_with_this_test)
    os.close(w)
    with os.fdopen(r) as f:
        display = f.readline().strip()
    assert display, "Xvfb did not start"
    return x, f":{display}"


def read_screen(display, png):
    """The screen as text, row by row (captured, trimmed to the window, enlarged for the OCR)."""
    subprocess.run(f"xwd -root -silent -display {display} | convert xwd:- -trim +repage {png}", shell=True,
                   check=True)
    with tempfile.TemporaryDirectory() as d:
        big = os.path.join(d, "big.png")
        # The threshold keeps the black text and drops the table's light grid lines.
        subprocess.run(["convert", png, "-colorspace", "Gray", "-threshold", "35%", "-resize", "300%", big], check=True)
        out = subprocess.run(["tesseract", big, "-", "--psm", "6"], capture_output=True, text=True, check=True)
    return out.stdout


def wait_listening(display, png, timeout=30.0):
    """Until the spy's window lists PRONK_STATE (published every period): its JVM is up and
    subscribed, so what drive() sends next reaches it. A fixed sleep was too short for the JVM
    beside a browser test, and the one safety event of the walk went by unseen."""
    end = time.time() + timeout
    while time.time() < end:
        if letters("PRONK_STATE") in letters(read_screen(display, png)):
            return
        time.sleep(0.5)
    raise AssertionError(f"lcm-spy listed nothing within {timeout} s")


def decoded(text):
    """The channels whose row shows their type, and no undecodable message (the last column)."""
    found = set()
    for line in text.splitlines():
        r = letters(line)
        for c, t in CHANNELS.items():
            if letters(c) in r and letters(t) in r and line.split()[-1] in ("0", "O", "o"):
                found.add(c)
    return found


def listed(text):
    rows = [letters(line) for line in text.splitlines()]
    return {c for c in CHANNELS if any(letters(c) in r for r in rows)}


def spy(display, classpath):
    env = dict(os.environ, DISPLAY=display)
    if classpath is None:
        cmd = [f"{src}/tools/lcm-spy", "--lcm-url", URL]
    else:
        cmd = ["java", "-Djava.net.preferIPv4Stack=true", "-cp", classpath, "lcm.spy.Spy", "--lcm-url", URL]
    return subprocess.Popen(cmd, env=dict(env, PRONK_BUILD_DIR=build), stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, preexec_fn=die_with_this_test)


def drive(pair, seconds):
    """Traffic on every channel: the pair publishes state, safety, plans and ground truth; pronkctl
    asks for a walk, streams moves (each acknowledged) and asks to stand at the end; a sim command
    (no frame loss) every half second."""
    from pronk_lcm import sim_command_t
    mover = subprocess.Popen([f"{tools}/pronkctl", "--lcm", URL, "move", "--vx", "0.2", "--for", str(seconds)],
                             stdout=subprocess.DEVNULL, preexec_fn=die_with_this_test)
    pair.pronkctl("walk")
    end = time.time() + seconds
    while time.time() < end:
        m = sim_command_t()
        m.utime = int(time.time() * 1e6)
        m.action = "frame_loss"
        m.joint = ""
        m.value = 0.0
        pair.lc.publish("PRONK_SIM_COMMAND", m.encode())
        pair.pump(0.5)
    mover.wait(timeout=30)
    pair.pronkctl("stand")


def stop(p):
    p.terminate()
    try:
        return p.communicate(timeout=15)[0]
    except subprocess.TimeoutExpired:
        p.kill()
        return p.communicate()[0]


pair = ControllerPair(tools, src, build, URL, BUS, emulator_lcm=URL)
xvfb, display = start_xvfb()
try:
    pair.pump(1.5)  # the robot settles on the ground from its start pose
    pair.pronkctl("stand")
    pair.wait_for("STAND")

    # Without Pronk's types: every channel listed, none decoded.
    classpath = subprocess.run([f"{src}/tools/lcm-spy", "--classpath"], capture_output=True, text=True, check=True,
                               env=dict(os.environ, PRONK_BUILD_DIR=build)).stdout.strip()
    bare = spy(display, ":".join(p for p in classpath.split(":") if not p.endswith("pronk_lcm.jar")))
    wait_listening(display, shot.replace(".png", "_without_types.png"))
    drive(pair, 4)
    text = read_screen(display, shot.replace(".png", "_without_types.png"))
    assert bare.poll() is None, stop(bare)
    stop(bare)
    assert listed(text) == set(CHANNELS), f"without types, listed {sorted(listed(text))}:\n{text}"
    assert not decoded(text), f"decoded without Pronk's types? {decoded(text)}:\n{text}"

    # tools/lcm-spy: every channel listed and decoded.
    s = spy(display, None)
    wait_listening(display, shot)
    drive(pair, 4)
    text = read_screen(display, shot)
    assert s.poll() is None, f"lcm-spy exited: {stop(s)}"
    missing = set(CHANNELS) - decoded(text)
    assert not missing, f"not listed with their types: {sorted(missing)}; the screen read:\n{text}"
    # A double click on PRONK_STATE (the last row: lcm-spy sorts the channels by name, and lists
    # its own LCM_SELF_TEST when it saw it) opens its decoded view, which draws with jchart2d: the
    # fields, with their values, live.
    names = sorted(list(CHANNELS) + (["LCM_SELF_TEST"] if "LCMSELFTEST" in letters(text) else []))
    y = 10 + 16 * (names.index("PRONK_STATE") + 1) + 8  # header, then 16-pixel rows
    env = dict(os.environ, DISPLAY=display)
    subprocess.run(["xdotool", "mousemove", "60", str(y), "click", "--repeat", "2", "--delay", "80", "1"], env=env,
                   check=True)
    drive(pair, 2)
    view = read_screen(display, shot.replace(".png", "_state.png"))
    assert s.poll() is None, f"lcm-spy exited on the decoded view: {stop(s)}"
    out = stop(s)
    assert "Exception" not in out and "Error" not in out, out
    fields = {"mode", "last_transition", "gait", "command", "motion_timed_out", "position", "velocity"}
    seen = {f for f in fields if letters(f) in letters(view)}
    assert seen == fields, f"decoded view shows {sorted(seen)} of {sorted(fields)}:\n{view}"
    assert any(m in view for m in ("STAND", "LOCOMOTION")), f"no live mode in the decoded view:\n{view}"
    print(f"ok: {sorted(CHANNELS)} listed and decoded, PRONK_STATE's fields shown; screenshots {shot}")
finally:
    xvfb.terminate()
    print(pair.stop()[0])
