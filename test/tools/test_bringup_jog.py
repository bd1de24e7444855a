"""pronk-bringup jog as the person at the robot uses it: in a real terminal (tmux), keys typed
into it, against the emulator in real time. + held moves the joint up at the jog's speed, the
status line follows, x ends the jog, and the joint stays where it was jogged. Runs inside
test/support/in-netns.

usage: test_bringup_jog.py <tools dir> <source dir> <build dir>
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

tools, src, build = sys.argv[1:4]
ROBOT = os.path.join(src, "config/robots/m9.yaml")
BUS = "udp:239.74.163.2:24700"
TMUX = ["tmux", "-L", f"pronk-jog-{os.getpid()}"]  # a server of its own
# Floating without gravity: the joint stays where the jog leaves it, and nothing else moves it.
WORLD = """physics: {gravity: [0, 0, 0]}
terrain:
  - {plane: {slope_deg: 0}, friction: 0.8}
start: {position: [0, 0, 1.0]}
"""


def screen():
    return subprocess.run(TMUX + ["capture-pane", "-p", "-t", "jog"], capture_output=True, text=True).stdout


def wait_screen(pattern, seconds=15):
    end = time.time() + seconds
    while time.time() < end:
        m = re.search(pattern, screen())
        if m:
            return m
        time.sleep(0.1)
    raise AssertionError(f"never on the screen: {pattern!r}\n{screen()}")


assert shutil.which("tmux"), "tmux is not installed (tools/pronk installs it)"
tmp = tempfile.mkdtemp()
world = os.path.join(tmp, "floating.yaml")
with open(world, "w") as f:
    f.write(WORLD)
emulator = subprocess.Popen([f"{tools}/pronk-emulator", ROBOT, "--world", world, "--bus", BUS, "--lcm", "none"],
                            stdout=subprocess.PIPE, text=True)
try:
    assert emulator.stdout.readline().startswith("pronk-emulator: ready"), "the emulator did not start"
    subprocess.run(TMUX + ["new-session", "-d", "-s", "jog", "-x", "120", "-y", "20",
                           f"{tools}/pronk-bringup {ROBOT} --bus {BUS} jog LF_KFE --dead-man 0.5"], check=True)
    subprocess.run(TMUX + ["set-option", "-t", "jog", "remain-on-exit", "on"], check=True)
    wait_screen(r"hold \+ \(or k\) to move up")
    start = float(wait_screen(r"LF_KFE  reads\s+([-+0-9.]+) rad").group(1))
    # Hold + for 1 s, as a key repeats.
    end = time.time() + 1.0
    while time.time() < end:
        subprocess.run(TMUX + ["send-keys", "-t", "jog", "+"], check=True)
        time.sleep(0.03)
    # Let go: the dead-man holds 0.5 s after the last key, then the joint holds where it is.
    time.sleep(1.0)
    target = float(wait_screen(r"target\s+([-+0-9.]+) rad").group(1))
    assert 0.2 < target - start < 0.5, f"jogged {target - start:+.3f} rad in 1.0-1.5 s at 0.3 rad/s\n{screen()}"
    subprocess.run(TMUX + ["send-keys", "-t", "jog", "x"], check=True)
    m = wait_screen(r"LF_KFE from ([-+0-9.]+) to ([-+0-9.]+) rad; out of motor mode")
    moved = float(m.group(2)) - float(m.group(1))
    assert abs(moved - (target - start)) < 0.05, f"moved {moved:+.3f} rad, jogged {target - start:+.3f}\n{screen()}"
    print(screen())
    print(f"jogged {target - start:+.3f} rad, moved {moved:+.3f} rad")
finally:
    subprocess.run(TMUX + ["kill-server"], capture_output=True)
    emulator.terminate()
    emulator.wait(timeout=10)
    shutil.rmtree(tmp, ignore_errors=True)
