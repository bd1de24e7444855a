#!/usr/bin/env python3
"""tools/hil/metrics.py's smoothness metrics against closed forms: contact forces and joint torques
that ramp at known rates, with a touch-down (a jump) that the force rate must leave out. And the
stance centre: a base walking at a known speed and heading, its feet landing a known distance
ahead of where they stand, gives the mean of a linear stance travel. And the CoM against its
plans: a CoM on a straight line seen through a drifted base estimate, a plan 1 cm off it and the
next on it. And the friction used and the feet's slide on a slope.

usage: test_hil_metrics.py <source dir>
"""
import sys
import types

import numpy as np

sys.path.insert(0, sys.argv[1] + "/tools")
from hil import metrics  # noqa: E402

failures = []
dt, n = 0.001, 400
t = np.arange(n) * dt
truth = []
for i in range(n):
    # Foot 0 down all along, its force rising at (30, 40, 0) N/s: a rate of 50 N/s. Foot 1 lands at
    # sample 200 with 300 N at once, then holds it. Every joint torque rises at 5 N·m/s.
    f0 = [30.0 * t[i], 40.0 * t[i], 100.0]
    down1 = i >= 200
    f1 = [0.0, 0.0, 300.0 if down1 else 0.0]
    truth.append(types.SimpleNamespace(foot_force=f0 + f1, foot_contact=[True, down1],
                                       tau=[5.0 * t[i]] * 3))
rec = types.SimpleNamespace(truth=truth)
x = {"t": t}
judged = np.ones(n, dtype=bool)
m = metrics.smoothness_metrics(x, rec, judged)
# Foot 0: 50 N/s at all 399 differences; foot 1: 0 N/s at the 199 where it was down at both ends.
want_force = np.sqrt((399 * 50.0**2) / (399 + 199))
if abs(m["force_rate_rms"] - want_force) > 1e-6:
    failures.append(f"force rate {m['force_rate_rms']} N/s, want {want_force}")
# The torques: 5 N·m/s, at every difference without a contact change.
if abs(m["torque_rate_rms"] - 5.0) > 1e-9:
    failures.append(f"torque rate {m['torque_rate_rms']} N·m/s, want 5")
# Nothing judged: no figure rather than a zero.
none = metrics.smoothness_metrics(x, rec, np.zeros(n, dtype=bool))
if none["force_rate_rms"] is not None or none["torque_rate_rms"] is not None:
    failures.append(f"nothing judged gave {none}")

# Stance centre. The base stands 1 s at the origin, then walks at v along its heading ψ = 0.6 rad
# from t = 1 s. Foot 0 stands at a = (0.3, 0.2) from the base (heading frame); walking, it lands
# d = 0.05 m ahead of that and stays T = 0.4 s, so relative to the base it slides back by v T:
# its mean offset is d − v T / 2 forward, 0 lateral. Foot 1 is in the air while walking (left
# out); the walk's first stance starts at the first walking sample.
psi, v, T, d = 0.6, 0.5, 0.4, 0.05
a = np.array([0.3, 0.2])
R = np.array([[np.cos(psi), -np.sin(psi)], [np.sin(psi), np.cos(psi)]])
t2 = np.arange(0.0, 1.0 + T, dt)
truth2 = []
for ti in t2:
    walking = ti >= 1.0
    base = R @ np.array([v * (ti - 1.0) if walking else 0.0, 0.0])
    if walking:  # the foot fixed in the world from the first walking sample
        foot0 = R @ (a + np.array([d, 0.0]))
    else:
        foot0 = base + R @ a
    foot1 = base + R @ np.array([-0.3, -0.2])
    truth2.append(types.SimpleNamespace(
        quaternion=[0.0, 0.0, np.sin(psi / 2), np.cos(psi / 2)], position=[base[0], base[1], 0.45],
        foot_position=[foot0[0], foot0[1], 0.0, foot1[0], foot1[1], 0.0], foot_contact=[True, not walking]))
rec2 = types.SimpleNamespace(truth=truth2)
x2 = {"t": t2}
walking = t2 >= 1.0
timeline = [(0.0, "stand", {}), (1.0, "walk", {})]
centre = metrics.stance_centre(x2, rec2, walking, timeline)
got = np.array(centre(np.ones(len(t2), dtype=bool)))
# The samples' mean of d − v (t − 1): the sampled stance ends one dt short of T.
n2 = int(np.sum(walking))
want = np.array([d - v * dt * (n2 - 1) / 2, 0.0])
if np.max(np.abs(got - want)) > 1e-4:
    failures.append(f"stance centre {got}, want {want}")
if abs(want[0] - (d - v * T / 2)) > 1e-3:
    failures.append(f"the test's own closed form: {want[0]} against {d - v * T / 2}")
# No stand before the walk: no figure.
if metrics.stance_centre(x2, rec2, walking, [(0.0, "walk", {})])(walking) is not None:
    failures.append("a walk from t = 0 gave a stance centre")

# CoM. The true CoM moves at 0.5 m/s along x for 0.4 s, 5 cm ahead of the true base; the
# controller's base estimate has drifted 0.3 m ahead of the truth, so it sees the CoM 0.3 m further
# on. The first plan (from 0 s) has the CoM 1 cm to the side of that and starts with the
# estimate 1 cm off too; the second (from 0.1 s) has it on the line and its estimate 2 mm below.
# A plan's samples are 10 ms apart on a straight line, so the interpolation is exact: the error
# is 1 cm for the 100 states before 0.1 s and 0 for the 300 after.
t3 = np.arange(400) * dt
truth3 = [types.SimpleNamespace(com=[0.5 * ti + 0.05, 0.0, 0.45]) for ti in t3]
states3 = [types.SimpleNamespace(utime=int(round(ti * 1e6)), position=[0.5 * ti + 0.3, 0.0, 0.42]) for ti in t3]
x3 = {"t": t3, "p": np.array([[0.5 * ti, 0.0, 0.42] for ti in t3])}


def plan(t0, offset, start_offset):
    ts = np.arange(0.0, 0.5, 0.01)
    com = [[0.5 * (t0 + ti) + 0.35 + offset[0], offset[1], 0.45 + offset[2]] for ti in ts]
    est = [0.5 * t0 + 0.35 + start_offset[0], start_offset[1], 0.45 + start_offset[2]]
    return types.SimpleNamespace(utime=int(round(t0 * 1e6)), num_samples=len(ts), t=list(ts), com=com,
                                 com_estimate=est)


rec3 = types.SimpleNamespace(truth=truth3, state=states3, plans=[plan(0.0, (0, 0.01, 0), (0, 0.01, 0)),
                                                                 plan(0.1, (0, 0, 0), (0, 0, -0.002))])
c = metrics.com_metrics(x3, rec3, np.ones(len(t3), dtype=bool))
want_plan = np.sqrt(100 * 0.01**2 / 400)
if c["com_plan_error_rms"] is None or abs(c["com_plan_error_rms"] - want_plan) > 1e-9:
    failures.append(f"CoM plan error {c['com_plan_error_rms']}, want {want_plan}")
want_start = np.sqrt((0.01**2 + 0.002**2) / 2)
if c["com_start_error_rms"] is None or abs(c["com_start_error_rms"] - want_start) > 1e-9:
    failures.append(f"CoM start error {c['com_start_error_rms']}, want {want_start}")

# Friction use on a 20° slope (rising towards +x): a foot pushing 10° from the vertical towards +x
# is 30° from the normal (10° from the vertical: a metric about e_z gets it wrong); one pushing
# along the normal uses none; a foot with 1 % of its share of the weight, or not in contact, is
# left out. The 99th percentile of half the samples at tan 30° and half at 0 is tan 30°.
th = np.radians(20.0)
normal = metrics.ground_normal({"terrain": [{"plane": {"slope_deg": 20.0}, "friction": 0.8}]})
if normal is None or np.linalg.norm(normal - [-np.sin(th), 0.0, np.cos(th)]) > 1e-12:
    failures.append(f"ground normal {normal}")
weight = 300.0
lean = list(60.0 * np.array([np.sin(np.radians(10.0)), 0.0, np.cos(np.radians(10.0))]))
along = list(60.0 * np.array([-np.sin(th), 0.0, np.cos(th)]))
# The slide: foot 0 moves 1 mm a sample along the slope and 0.5 mm along its normal (pressed in,
# not a slide), foot 1 stands, the light foot 2 and the foot 3 in the air move 1 cm a sample: 99
# samples of 1 mm. The slips counted are the controller's last count.
up_slope = np.array([np.cos(th), 0.0, np.sin(th)])


def feet_at(i):
    moving = list(1e-3 * i * up_slope + 5e-4 * i * normal)
    return moving + [0.5, 0.2, 0.0] + [0.01 * i, 0.0, 0.0] + [0.0, 0.01 * i, 0.3]


truth4 = [types.SimpleNamespace(foot_force=lean + along + [0.0, 0.0, 0.5] + lean, foot_position=feet_at(i),
                                foot_contact=[True, True, True, False]) for i in range(100)]
states4 = [types.SimpleNamespace(slips=min(i // 30, 2)) for i in range(100)]
f4 = metrics.friction_metrics({"t": np.arange(100) * dt}, types.SimpleNamespace(truth=truth4, state=states4),
                              np.ones(100, dtype=bool), normal, weight)
if f4["friction_use_p99"] is None or abs(f4["friction_use_p99"] - np.tan(np.radians(30.0))) > 1e-9:
    failures.append(f"friction use {f4['friction_use_p99']}, want {np.tan(np.radians(30.0))}")
if f4["foot_slide"] is None or abs(f4["foot_slide"] - 99e-3) > 1e-9:
    failures.append(f"foot slide {f4['foot_slide']}, want 0.099")
if f4["slips"] != 2:
    failures.append(f"slips {f4['slips']}, want 2")
if metrics.ground_normal({"terrain": [{"rough": {"cell": 0.2}}, {"plane": {}}]}) is not None:
    failures.append("rough ground has no one normal")

for f in failures:
    print("FAIL:", f)
sys.exit(1 if failures else 0)
