#!/usr/bin/env python3
"""pronk-view as a person sees it, in Debian's Chromium (headless, driven by Playwright): from a
log whose pose is known (the base walking from x = 0 to 1.5 m in 3 s) the page loads with no
console error, the robot is drawn where its pose says (the orange pixels against the base
projected through the page's fixed camera), and it moves by the projected distance when Play is
pressed; live, the robot stands where the PRONK_STATE messages put it. The same log exported to
MCAP is read back with the mcap library: Foxglove's schemas, one /tf per state, the time span,
the joints. Runs inside test/support/in-netns.

usage: test_pronk_view.py <tools dir> <source dir> <build dir> <out dir>
"""
import json
import math
import os
import subprocess
import sys
import threading
import time

import numpy as np

tools, src, build, out = sys.argv[1:5]
sys.path.insert(0, f"{build}/firmware_if/lcm_gen/python")
import lcm  # noqa: E402
from pronk_lcm import controller_state_t  # noqa: E402

os.makedirs(out, exist_ok=True)
W, H = 1000, 700
CAMERA = (0.75, -3.2, 1.0), (0.75, 0.0, 0.35)
FOV = 0.9  # the page's vertical field of view with a fixed camera (tools/pronk_view.py)
Q_NOMINAL = [0.0, 0.6, -1.2] * 4
BASE_Z = 0.48
URL = "udpm://239.255.76.71:7693?ttl=0"


def state(t, x):
    s = controller_state_t()
    s.utime = int(t * 1e6)
    s.mode = "LOCOMOTION"
    s.last_transition, s.gait = "", "trot"
    s.position = [x, 0.0, BASE_Z]
    s.quaternion = [0.0, 0.0, 0.0, 1.0]
    s.q = list(Q_NOMINAL)
    s.contact = [True] * 4
    s.normal_force = [70.0] * 4  # drawn as arrows at the feet
    return s.encode()


def project(p):
    """Pixel of world point p through the page's camera (pinhole, vertical FOV)."""
    c, at = np.array(CAMERA[0]), np.array(CAMERA[1])
    f = (at - c) / np.linalg.norm(at - c)
    r = np.cross(f, [0, 0, 1.0])
    r /= np.linalg.norm(r)
    u = np.cross(r, f)
    d = np.array(p) - c
    k = (H / 2) / math.tan(FOV / 2)
    return W / 2 + k * d.dot(r) / d.dot(f), H / 2 - k * d.dot(u) / d.dot(f)


def orange(png):
    """The robot's orange (ESTIMATE_COLOUR, lit) below the page's panels, as pixel coordinates."""
    import matplotlib.image as mpimg
    img = (mpimg.imread(png)[..., :3] * 255).astype(float)
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    mask = (r > 110) & (g > 0.2 * r) & (g < 0.7 * r) & (b < 0.35 * r)
    mask[:230, :] = False  # the status panel and the notice at the top
    return np.nonzero(mask)


def robot_pixels(png):
    ys, xs = orange(png)
    assert len(xs) > 300, f"{png}: no robot drawn ({len(xs)} orange pixels)"
    return (xs.mean(), ys.mean()), (xs.min(), xs.max(), ys.min(), ys.max())


def screenshot_with_robot(pg, png, seconds=30):
    """A screenshot once the robot shows in full: the page fades a newly shown object in, which a
    software renderer on a busy machine takes a while to do."""
    end = time.time() + seconds
    last = -1
    while True:
        # A software renderer beside a loaded CI run took over the default 30 s for one.
        pg.screenshot(path=png, timeout=120000)
        n = len(orange(png)[0])
        if (n > 300 and n == last) or time.time() > end:
            return
        last = n
        pg.wait_for_timeout(500)


def check_pose(png, x):
    (cx, cy), (x0, x1, y0, y1) = robot_pixels(png)
    px, py = project([x, 0.0, BASE_Z])
    assert abs(cx - px) < 30 and y0 <= py <= y1, f"{png}: robot at ({cx:.0f}, {cy:.0f}), box y {y0}..{y1}; " \
                                                 f"its pose projects to ({px:.0f}, {py:.0f})"
    return cx


def start_view(*args, port):
    p = subprocess.Popen([f"{src}/tools/pronk-view", "--port", str(port), "--camera", *map(str, CAMERA[0] + CAMERA[1]),
                          *args], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                         env=dict(os.environ, PRONK_BUILD_DIR=build))
    line = ""
    end = time.time() + 60
    while "http://" not in line and time.time() < end:
        line = p.stdout.readline()
        assert line or p.poll() is None, f"pronk-view exited {p.returncode}"
    return p


# A log with a known walk.
log_path = os.path.join(out, "walk.lcm")
log = lcm.EventLog(log_path, "w", overwrite=True)
for i in range(301):
    t = i * 0.01
    log.write_event(int(t * 1e6), "PRONK_STATE", state(t, 0.5 * t))
log.close()

# MCAP, read back by an independent reader.
mcap_path = os.path.join(out, "walk.mcap")
r = subprocess.run([f"{src}/tools/pronk-view", "--log", log_path, "--mcap", mcap_path], capture_output=True, text=True,
                   env=dict(os.environ, PRONK_BUILD_DIR=build), timeout=120)
assert r.returncode == 0, r.stdout + r.stderr
from mcap.reader import make_reader  # noqa: E402
with open(mcap_path, "rb") as f:
    reader = make_reader(f)
    summary = reader.get_summary()
    topics = {c.topic: summary.schemas[c.schema_id].name for c in summary.channels.values()}
    assert topics == {"/tf": "foxglove.FrameTransforms", "/robot": "foxglove.SceneUpdate",
                      "/state": "pronk.ControllerState"}, topics
    counts = {summary.channels[k].topic: v for k, v in summary.statistics.channel_message_counts.items()}
    assert counts["/tf"] == 301 and counts["/robot"] == 1, counts
    assert summary.statistics.message_start_time == 0 and summary.statistics.message_end_time == 3_000_000_000
    last = [json.loads(m.data) for _, ch, m in reader.iter_messages(topics=["/state"])][-1]
    assert last["q"] == Q_NOMINAL and abs(last["position"][0] - 1.5) < 1e-9, last

from playwright.sync_api import sync_playwright  # noqa: E402
FLAGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--enable-unsafe-swiftshader"]
views = []
try:
    views.append(start_view("--log", log_path, port=8731))
    lc = lcm.LCM(URL)
    views.append(start_view("--lcm", URL, port=8732))
    stop = threading.Event()

    def publish():
        t = 0.0
        while not stop.is_set():
            lc.publish("PRONK_STATE", state(t, 0.8))
            t += 0.02
            time.sleep(0.02)
    threading.Thread(target=publish, daemon=True).start()

    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path="/usr/bin/chromium", headless=True, args=FLAGS)
        problems = []

        def page(port):
            pg = browser.new_page(viewport={"width": W, "height": H})
            pg.on("console", lambda m: problems.append(f"{port}: {m.type}: {m.text}") if m.type == "error" else None)
            pg.on("pageerror", lambda e: problems.append(f"{port}: page error: {e}"))
            pg.goto(f"http://127.0.0.1:{port}/")
            return pg

        # From the log: drawn at the start, moved by the log's distance once played.
        pg = page(8731)
        pg.get_by_text("mode LOCOMOTION").wait_for(timeout=60000)
        screenshot_with_robot(pg, os.path.join(out, "view_start.png"))
        cx0 = check_pose(os.path.join(out, "view_start.png"), 0.0)
        pg.get_by_role("button", name="Play").click()
        pg.get_by_text("t 3.00 s").wait_for(timeout=60000)
        screenshot_with_robot(pg, os.path.join(out, "view_end.png"))
        cx1 = check_pose(os.path.join(out, "view_end.png"), 1.5)
        want = project([1.5, 0, BASE_Z])[0] - project([0, 0, BASE_Z])[0]
        assert abs((cx1 - cx0) - want) < 0.2 * want, f"moved {cx1 - cx0:.0f} px, the log says {want:.0f}"
        pg.close()  # one page drawing at a time: the renderer has the machine's cores to itself

        # Live.
        live = page(8732)
        live.get_by_text("mode LOCOMOTION").wait_for(timeout=60000)
        screenshot_with_robot(live, os.path.join(out, "view_live.png"))
        check_pose(os.path.join(out, "view_live.png"), 0.8)
        browser.close()
    stop.set()
    assert not problems, "\n".join(problems)
    print(f"ok: drawn where the pose says, moved {cx1 - cx0:.0f} px of {want:.0f}; live; MCAP {counts}")
finally:
    for v in views:
        v.terminate()
        try:
            v.wait(10)
        except subprocess.TimeoutExpired:
            v.kill()
