#!/usr/bin/env python3
"""pronk-plan's log read back independently, then drawn by tools/plot-plan.

Checks, from the log alone: every plan solved; the plan in force hands over without a jump
(each plan starts at the CoM the previous one predicted); the ZMP samples of the stitched plan
lie inside the support polygon of their phase; a gait switch went through a full stance. Then
plot-plan draws a PNG of the expected size, and refuses a broken log with one clear message.

usage: test_plot_plan.py <pronk-plan> <source dir> <build dir>
"""
import os
import struct
import subprocess
import sys
import tempfile

exe, src, build = sys.argv[1:4]
sys.path.insert(0, f"{build}/firmware_if/lcm_gen/python")
import lcm  # noqa: E402
from pronk_lcm import plan_t  # noqa: E402

tmp = tempfile.mkdtemp()
log = f"{tmp}/plan.lcmlog"
p = subprocess.run([exe, f"{src}/config/robots/a30.yaml", "--gaits", f"{src}/config/gaits.yaml", "--gait", "trot",
                    "--then", "walking_trot", "--switch-at", "0.5", "--vx", "0.4", "--duration", "2.0",
                    "--log", log], capture_output=True, text=True, timeout=300)
print(p.stdout, p.stderr)
assert p.returncode == 0, "pronk-plan failed"

plans = [plan_t.decode(ev.data) for ev in lcm.EventLog(log, "r") if ev.channel == "PRONK_PLAN"]
assert len(plans) == 40, len(plans)
assert all(pl.ok for pl in plans)


def inside(poly, x, y, tol):
    # Counter-clockwise vertices: left of every edge.
    n = len(poly)
    if n < 3:
        return False
    for i in range(n):
        (ax, ay), (bx, by) = poly[i], poly[(i + 1) % n]
        ex, ey = bx - ax, by - ay
        length = (ex * ex + ey * ey) ** 0.5
        if (ex * (y - ay) - ey * (x - ax)) / length < -tol:
            return False
    return True


worst_jump, checked, outside, runs = 0.0, 0, 0, []
for k, pl in enumerate(plans):
    t0 = pl.utime * 1e-6
    if k + 1 < len(plans):
        nxt = plans[k + 1]
        dt = (nxt.utime - pl.utime) * 1e-6
        i = round(dt / (pl.t[1] - pl.t[0]))
        jump = max(abs(pl.com[i][j] - nxt.com_estimate[j]) for j in range(3))
        worst_jump = max(worst_jump, jump)
    else:
        dt = pl.t[-1]
    for ph in range(pl.num_phases):
        s, e = pl.phase_start[ph], min(pl.phase_end[ph], dt)
        if pl.phase_stance[ph] == 15 and e > s:
            runs.append((t0 + s, t0 + e))
        poly = [pl.vertex[v] for v in range(pl.num_vertices) if pl.vertex_phase[v] == ph]
        if len(poly) < 3:
            continue
        for i, t in enumerate(pl.t):
            # Away from the phase edges (the ZMP jumps there) and within the plan's time in force.
            if not (pl.phase_start[ph] + 0.02 < t < pl.phase_end[ph] - 0.02) or t > dt:
                continue
            checked += 1
            outside += 0 if inside(poly, pl.zmp[i][0], pl.zmp[i][1], 0.005) else 1
# The longest stretch of all feet down on the stitched timeline.
full_stance, start, end = 0.0, None, None
for s, e in sorted(runs):
    if end is not None and s <= end + 1e-9:
        end = max(end, e)
    else:
        start, end = s, e
    full_stance = max(full_stance, end - start)
print(f"hand-over jump {worst_jump:.2e} m, {checked} ZMP samples checked, {outside} outside, "
      f"full stance seen {full_stance:.3f} s")
# The CoM is sampled every 10 ms and the next plan starts on the sample grid (τ = 50 ms).
assert worst_jump < 1e-9, worst_jump
assert checked > 100 and outside == 0
# The transition's pause is the longer full stance of the two gaits, at least 0.15 s; the
# walking trot's own is 0.12 s.
assert full_stance > 0.14, full_stance

png = f"{tmp}/plan.png"
env = dict(os.environ, PRONK_BUILD_DIR=build)
q = subprocess.run([f"{src}/tools/plot-plan", log, "-o", png], capture_output=True, text=True, timeout=300, env=env)
print(q.stdout, q.stderr)
assert q.returncode == 0
with open(png, "rb") as f:
    head = f.read(24)
assert head[:8] == b"\x89PNG\r\n\x1a\n"
width, height = struct.unpack(">II", head[16:24])
assert (width, height) == (1400, 900), (width, height)

# A log with no plan in it, and a file that is no log: one line on stderr, no traceback.
empty = f"{tmp}/empty.lcmlog"
lcm.EventLog(empty, "w").close()
junk = f"{tmp}/junk.lcmlog"
with open(junk, "wb") as f:
    f.write(b"not an lcm log at all" * 10)
for bad in (empty, junk, f"{tmp}/missing.lcmlog"):
    r = subprocess.run([f"{src}/tools/plot-plan", bad, "-o", f"{tmp}/x.png"], capture_output=True, text=True,
                       timeout=120, env=env)
    print(bad, r.returncode, r.stderr.strip())
    assert r.returncode != 0 and "plot-plan:" in r.stderr and "Traceback" not in r.stderr, r.stderr
# pronk-plan's bad arguments: one clear error, exit 2.
base = [exe, f"{src}/config/robots/a30.yaml", "--gaits", f"{src}/config/gaits.yaml", "--log", f"{tmp}/y.lcmlog"]
for extra, expected in ((["--gait", "moonwalk"], "no gait 'moonwalk'"), (["--solver", "ipopt"], "unknown solver"),
                        (["--replan", "0"], "--replan")):
    r = subprocess.run(base + extra, capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and expected in r.stderr, (extra, r.returncode, r.stderr)
print("ok")
