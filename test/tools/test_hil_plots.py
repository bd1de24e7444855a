#!/usr/bin/env python3
"""The HIL report and plots: the ZMP margin to a polygon against independent computations
(matplotlib's point-in-polygon and a densely sampled boundary), then one short scenario with
--plots: every check carries its limit and unit, every metric has a unit, the final mode is the
one before the controller's own stop, tracking comes per command segment, the ZMP metrics are
there, and each plot is drawn (not blank) and ends at the controller's stop. Runs inside
test/support/in-netns.

usage: test_hil_plots.py <tools dir> <source dir> <build dir> <out dir>
"""
import json
import os
import subprocess
import sys

import numpy as np
from matplotlib.path import Path

tools, src, build, out = sys.argv[1:5]
sys.path.insert(0, os.path.join(src, "tools"))
sys.path.insert(0, f"{build}/firmware_if/lcm_gen/python")
from hil.metrics import UNITS, polygon_margin  # noqa: E402
from hil.plots import command_series, mode_spans  # noqa: E402

# The margin: its sign against matplotlib's containment, its size against the nearest of many
# points on the boundary, on random convex polygons (either way round) and random points.
rng = np.random.default_rng(7)
for trial in range(200):
    n = int(rng.integers(3, 7))
    angles = np.sort(rng.uniform(0, 2 * np.pi, n))
    poly = np.stack([np.cos(angles), 0.5 * np.sin(angles)], axis=1) * rng.uniform(0.1, 0.5) + rng.normal(0, 1, 2)
    if trial % 2:
        poly = poly[::-1]
    p = poly.mean(axis=0) + rng.normal(0, 0.3, 2)
    m = polygon_margin(p, poly.tolist())
    inside = Path(poly).contains_point(p)
    boundary = np.concatenate([a + np.linspace(0, 1, 2000)[:, None] * (b - a)
                               for a, b in zip(poly, np.roll(poly, -1, axis=0))])
    d = np.min(np.linalg.norm(boundary - p, axis=1))
    assert (m > 0) == inside, (trial, m, inside)
    assert abs(abs(m) - d) < 1e-3, (trial, m, d)
assert polygon_margin([0.5, 0.0], [[0, 0], [1, 0]]) == 0.0  # on a two-foot support line
assert polygon_margin([0.5, 0.2], [[0, 0], [1, 0]]) < 0     # beside it: outside
assert polygon_margin([0, 0], []) is None                   # flight

# The command as the controller takes it: zero until the walk, then the timeline's.
spans = mode_spans({"transitions": [{"t": 1.0, "to": "STAND", "reason": "x"},
                                    {"t": 2.0, "to": "LOCOMOTION", "reason": "y"}]}, 5.0)
assert [s[2] for s in spans] == ["PASSIVE", "STAND", "LOCOMOTION"], spans
ct, cv = command_series([(0.0, "stand", {"vx": 0, "vy": 0, "yaw_rate": 0}),
                         (1.5, "keep", {"vx": 0.4, "vy": 0, "yaw_rate": 0.1})], spans, 5.0)
assert cv[list(ct).index(1.5), 0] == 0.0 and cv[list(ct).index(2.0), 0] == 0.4, (ct, cv)

# One scenario with its plots.
r = subprocess.run([f"{src}/tools/pronk-hil", "trot_short", "--plots", "--out", out, "--build", build],
                   capture_output=True, text=True, timeout=900)
assert r.returncode == 0, r.stdout + r.stderr
report = json.load(open(os.path.join(out, "trot_short.a30", "report.json")))
for name, check in report["checks"].items():
    assert "limit" in check and "unit" in check and check["passed"], (name, check)
assert report["checks"]["min_distance"]["limit"] == 0.8 and report["checks"]["min_distance"]["unit"] == "m"
missing = set(report["metrics"]) - set(report["units"])
assert not missing, f"metrics without a unit: {missing}"
assert report["final_mode"] == "LOCOMOTION" and "mode_at_end" not in report, report["final_mode"]
segments = report["metrics"]["segments"]
assert segments and segments[-1]["command"][0] == 0.4, segments
assert abs(segments[-1]["mean_velocity"][0] - 0.4) < 0.15, segments[-1]
m = report["metrics"]
assert m["plans"] > 50 and m["zmp_margin_min"] is not None and 0 <= m["zmp_outside_fraction"] < 0.2, m
assert m["rate_hz"] == 1000 and m["compute_us_p99"] >= m["compute_us_p50"] > 0, m

import matplotlib.image as mpimg  # noqa: E402
stop = min(tr["t"] for tr in report["transitions"] if tr["reason"] == "controller stopping")
assert report["plots_until"] == round(stop, 4), (report["plots_until"], stop)
for name in ("velocity.png", "footholds_zmp.png", "torques.png", "loop_timing.png"):
    path = os.path.join(out, "trot_short.a30", name)
    assert path in report["plots"], (path, report["plots"])
    img = mpimg.imread(path)
    # Drawn: many colours, not a blank canvas.
    colours = len(np.unique((img[..., :3] * 255).astype(np.uint8).reshape(-1, 3), axis=0))
    assert colours > 200, (name, colours)
print("ok:", {k: m[k] for k in ("zmp_margin_min", "zmp_outside_fraction", "compute_us_p50", "compute_us_p99")},
      f"{len(segments)} segments")
