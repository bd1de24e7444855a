#!/usr/bin/env python3
"""tools/hil/metrics.py's smoothness metrics against closed forms: contact forces and joint torques
that ramp at known rates, with a touch-down (a jump) that the force rate must leave out.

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

for f in failures:
    print("FAIL:", f)
sys.exit(1 if failures else 0)
