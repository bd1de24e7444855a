#!/usr/bin/env python3
"""pronk-robot init as a user runs it: on the a30's URDF and on published quadruped URDFs as their
makers ship them (example-robot-data: ANYbotics, Unitree, ODRI, IIT), each written config loads
(pronk-model), names its legs and roles as the robot does, stands its soles on the ground, and
says what it guessed. Two of them, the a30 and the Go1, stand up from lying in the emulator in
lockstep on the config as written. Runs inside test/support/in-netns.

usage: test_pronk_robot.py <tools dir> <source dir> <build dir> <example-robot-data dir>
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading

tools, src, build, erd = sys.argv[1:5]
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
sys.path.insert(0, f"{build}/firmware_if/lcm_gen/python")
import lcm  # noqa: E402
from controller_pair import die_with_this_test  # noqa: E402
from pronk_lcm import controller_state_t, ground_truth_t  # noqa: E402

tmp = tempfile.mkdtemp(prefix="pronk_robot_")
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def run(*args):
    return subprocess.run(list(args), capture_output=True, text=True)


def init(urdf, out, *extra):
    p = run(f"{tools}/pronk-robot", "init", urdf, "-o", out, *extra)
    check(p.returncode == 0, f"init {urdf}: exit {p.returncode}: {p.stderr}")
    return p.stdout


def summary(cfg):
    p = run(f"{tools}/pronk-model", cfg, "--summary")
    check(p.returncode == 0, f"pronk-model {cfg}: {p.stderr}")
    return p.stdout


def legs_of(cfg):
    """(name, role, joints, foot) of each leg line of a written config."""
    return re.findall(r"\{name: (\S+), role: (\S+), joints: \[([^\]]+)\], foot: ([^,}]+)", open(cfg).read())


def stance(cfg):
    return {m[0]: [float(x) for x in m[1].split(",")] for m in re.findall(r"^    (\S+): \[([^\]]+)\]$", open(cfg).read(), re.M)}


def soles(text):
    return [float(x) for x in re.findall(r"sole ([+-][0-9.]+) m above ground", text)]


# The a30: the legs, roles, joint order and knee limits of the bundled config, a stance on the ground.
shutil.copy(f"{src}/config/robots/a30.urdf", tmp)
out = init(f"{tmp}/a30.urdf", f"{tmp}/a30.yaml")
a30 = f"{tmp}/a30.yaml"
check(legs_of(a30) == legs_of(f"{src}/config/robots/a30.yaml"), f"a30 legs: {legs_of(a30)}")
text = open(a30).read()
check("LF_KFE: {position: [-2.7, -0.05], velocity: 12, effort: 40}" in text, "a30 knee limits")
check("LF_HAA: {bus: 0, id: 1, model: pronk-d40" in text and "RH_KFE: {bus: 3, id: 3, model: pronk-d40" in text,
      "a30 motor map")
s = summary(a30)
check(len(soles(s)) == 4 and all(abs(z) < 0.002 for z in soles(s)), f"a30 soles: {soles(s)}")
check("CHECK motors" in out and "CHECK the nominal stance" in out, "a30: the placeholders are named")
check("swing height 0.080 m" in s, "a30: its own gains")

# Published robots as shipped.
robots = {
    "anymal_b": ("anymal_b_simple_description/robots/anymal.urdf", ["LF", "RF", "LH", "RH"]),
    "go1": ("go1_description/urdf/go1.urdf", ["FL", "FR", "RL", "RR"]),
    "solo12": ("solo_description/robots/solo12.urdf", ["FL", "FR", "HL", "HR"]),
    "hyq": ("hyq_description/robots/hyq_no_sensors.urdf", ["lf", "rf", "lh", "rh"]),
}
written = {}
for name, (path, legs) in robots.items():
    cfg = f"{tmp}/{name}.yaml"
    out = init(f"{erd}/robots/{path}", cfg)
    written[name] = (cfg, out)
    got = legs_of(cfg)
    check([g[0] for g in got] == legs, f"{name}: legs {[g[0] for g in got]}")
    check([g[1] for g in got] == ["front_left", "front_right", "hind_left", "hind_right"], f"{name}: roles")
    s = summary(cfg)
    check(len(soles(s)) == 4 and all(abs(z) < 0.002 for z in soles(s)), f"{name}: soles {soles(s)}")

cfg, out = written["anymal_b"]
check("the foot frame is LF_FOOT/contact_centre" in out, "anymal_b: the sphere's offset is reported")
check("CHECK LF: the knee may bend either way" in out, "anymal_b: the knee guess is a CHECK")
st = stance(cfg)
check(st["LF"][2] < 0.323 and st["LH"][2] > -0.323, f"anymal_b: knees in by default {st}")
cfg_back = f"{tmp}/anymal_b_back.yaml"
init(f"{erd}/robots/{robots['anymal_b'][0]}", cfg_back, "--knees", "back")
check(stance(cfg_back)["LH"][2] < -0.323, f"anymal_b --knees back: {stance(cfg_back)}")
cfg, out = written["go1"]
check("knee may bend either way" not in out and "points back (its URDF limits)" in out, "go1: knees from limits")
cfg, out = written["solo12"]
check("CHECK FL: the foot link FL_FOOT has no sphere collision" in out, "solo12: the guessed foot is a CHECK")
check("contact: {radius:" in open(cfg).read(), "solo12: contact written")
cfg, out = written["hyq"]
st = stance(cfg)
check(st["lf"][2] < 0 < st["lh"][2], f"hyq: front knees back, hind forward, from its limits {st}")

# The published robots of config/robots are what init writes today, with the options README
# "Adding your robot" lists for each.
committed = {
    "anymal_b": ("anymal_b_simple_description/robots/anymal.urdf", []),
    "go1": ("go1_description/urdf/go1.urdf", []),
    "solo12": ("solo_description/robots/solo12.urdf", ["--effort", "2.7", "--velocity", "25"]),
}
for name, (path, options) in committed.items():
    cfg = f"{tmp}/committed_{name}.yaml"
    init(f"{erd}/robots/{path}", cfg, "--name", name, *options)

    def body(f):
        return [ln for ln in open(f).read().splitlines() if not ln.startswith(("# Written", "urdf:"))]

    check(body(cfg) == body(f"{src}/config/robots/{name}.yaml"),
          f"config/robots/{name}.yaml is not what pronk-robot init writes: regenerate it (README, Adding your robot)")

# Faults: one clear error each, exit 2.
p = run(f"{tools}/pronk-robot", "init", f"{tmp}/a30.urdf", "-o", a30)
check(p.returncode == 2 and "exists; --force" in p.stderr, f"overwrite: {p.returncode} {p.stderr}")
three = re.sub(r'<joint name="RH_HAA".*?</joint>', "", open(f"{tmp}/a30.urdf").read(), flags=re.S)
three = re.sub(r'<link name="RH_HIP">.*', "</robot>", three, flags=re.S)
open(f"{tmp}/three.urdf", "w").write(three)
p = run(f"{tools}/pronk-robot", "init", f"{tmp}/three.urdf", "-o", f"{tmp}/three.yaml")
check(p.returncode == 2 and "pronk-robot:" in p.stderr, f"three legs: {p.returncode} {p.stderr}")
p = run(f"{tools}/pronk-robot", "init", f"{tmp}/none.urdf")
check(p.returncode == 2, f"no file: {p.returncode}")


# A stand-up from lying in the emulator, lockstep, on the config as written.
def stand_up(cfg, port):
    url = f"udpm://239.255.76.67:{port}?ttl=0"
    bus = f"udp:239.74.163.2:{port}"
    states, truth = [], []
    lc = lcm.LCM(url)
    lc.subscribe("PRONK_STATE", lambda c, d: states.append(controller_state_t.decode(d)))
    lc.subscribe("PRONK_GROUND_TRUTH", lambda c, d: truth.append(ground_truth_t.decode(d)))
    done = threading.Event()

    def listen():
        while not done.is_set():
            lc.handle_timeout(20)

    t = threading.Thread(target=listen)
    t.start()
    emu = subprocess.Popen([f"{tools}/pronk-emulator", cfg, "--world", f"{src}/config/worlds/flat_lying.yaml",
                            "--bus", bus, "--clock", "lockstep", "--lcm", url], stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True, preexec_fn=die_with_this_test)
    emu.stdout.readline()
    ctl = subprocess.run([f"{tools}/pronk-controller", cfg, "--bus", bus, "--clock", "lockstep", "--stand",
                          "--duration", "4", "--lcm", url, "--gaits", f"{src}/config/gaits.yaml"],
                         capture_output=True, text=True, timeout=240)
    emu.terminate()
    emu.communicate(timeout=30)
    done.set()
    t.join()
    check(ctl.returncode == 0, f"{cfg}: controller exit {ctl.returncode}: {ctl.stderr}")
    # At 3.5 s: the stand-up done, the controller not yet stopping (it damps the joints as it exits).
    stood = [s for s in states if s.mode == "STAND" and s.utime <= 3.5e6]
    check(stood and stood[-1].utime > 3.4e6, f"{cfg}: not in STAND at 3.5 s: {[s.last_transition for s in states[-1:]]}")
    at = [g for g in truth if g.utime <= 3.5e6]
    if stood and at:
        return stood[-1], at[-1]
    return None, None


for cfg, port in ((a30, 7711), (written["go1"][0], 7712)):
    state, gt = stand_up(cfg, port)
    if state is None:
        continue
    height = float(re.search(r"base_height: ([0-9.]+)", open(cfg).read()).group(1))
    check(abs(gt.position[2] - height) < 0.02, f"{cfg}: stood at {gt.position[2]:.3f} m, nominal {height}")
    x, y, z, w = gt.quaternion
    tilt = 2 * (x * x + y * y)  # 1 − cos(tilt)
    check(tilt < 0.01, f"{cfg}: tilted, 1 - cos = {tilt:.4f}")
    print(f"{os.path.basename(cfg)}: stood at {gt.position[2]:.3f} m (nominal {height}), estimate "
          f"{state.position[2]:.3f} m")

shutil.rmtree(tmp)
if failures:
    sys.exit(f"{len(failures)} failures")
print("ok: pronk-robot init on the a30 and", len(robots), "published robots")
