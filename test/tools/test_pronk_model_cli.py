#!/usr/bin/env python3
"""pronk-model end to end: its JSON read back and checked with plain Python arithmetic.

usage: test_pronk_model_cli.py <pronk-model> <config/robots folder>
"""
import json
import math
import subprocess
import sys

exe, robots = sys.argv[1], sys.argv[2]


def run(*args, ok=True):
    p = subprocess.run([exe, *args], capture_output=True, text=True)
    if ok and p.returncode != 0:
        sys.exit(f"FAIL: pronk-model {' '.join(args)} exited {p.returncode}: {p.stderr}")
    return p


failures = 0


def check(cond, what):
    global failures
    if not cond:
        failures += 1
        print("FAIL:", what)


for robot, mass in (("a30", 30.0), ("m9", 9.0)):
    cfg = f"{robots}/{robot}.yaml"
    out = json.loads(run(cfg).stdout)
    nu = out["nu"]
    M = out["M"]
    check(out["nq"] == nu + 1 == 19, f"{robot}: nq/nu")
    check(abs(out["total_mass"] - mass) < 0.1 * mass, f"{robot}: mass {out['total_mass']}")
    check(all(abs(M[i][j] - M[j][i]) < 1e-12 for i in range(nu) for j in range(nu)), f"{robot}: M symmetric")
    check(all(abs(M[i][i] - out["total_mass"]) < 1e-9 for i in range(3)), f"{robot}: M base block = m I")
    # At rest, h is gravity, and its vertical base component carries the weight.
    check(max(abs(a - b) for a, b in zip(out["h"], out["gravity"])) < 1e-12, f"{robot}: h = g at rest")
    check(abs(out["gravity"][2] - 9.81 * out["total_mass"]) < 1e-9, f"{robot}: weight")
    feet = out["feet"]
    check([f["leg"] for f in feet] == ["LF", "RF", "LH", "RH"], f"{robot}: legs")
    for f in feet:
        J = f["jacobian"]
        check(len(J) == 3 and all(len(r) == nu for r in J), f"{robot}: J shape")
        # Translational base columns are the identity for every foot.
        check(all(abs(J[i][j] - (1.0 if i == j else 0.0)) < 1e-15 for i in range(3) for j in range(3)),
              f"{robot}: J base columns")
        check(all(abs(x) < 1e-15 for x in f["jdot_u"]), f"{robot}: J̇u = 0 at rest")
    # Moving: a pure yaw rate w about z gives each foot the velocity w × r in the plane and a
    # centripetal J̇u = −w² r_xy, whatever the robot.
    q = out["q"]
    w = 0.7
    u = [0.0] * nu
    u[5] = w
    moving = json.loads(run(cfg, "--q", " ".join(map(repr, q)), "--u", ",".join(map(repr, u))).stdout)
    for f in moving["feet"]:
        x, y, _ = f["position"]
        v = [sum(J_ij * u_j for J_ij, u_j in zip(row, u)) for row in f["jacobian"]]
        check(math.isclose(v[0], -w * y, abs_tol=1e-12) and math.isclose(v[1], w * x, abs_tol=1e-12),
              f"{robot}: yawing foot velocity")
        a = f["jdot_u"]
        check(math.isclose(a[0], -w * w * x, abs_tol=1e-12) and math.isclose(a[1], -w * w * y, abs_tol=1e-12),
              f"{robot}: centripetal J̇u {a} vs {(-w * w * x, -w * w * y)}")
    summary = run(cfg, "--summary").stdout
    check("total mass" in summary and "LF_FOOT" in summary, f"{robot}: summary")

# Bad input: one clear error, exit code 2, never a crash.
cfg = f"{robots}/a30.yaml"
for args, fragment in ((["--q", "1 2 3"], "q has 3 entries"),
                       (["--q", "0 0 0.5 0 0 0 2" + " 0" * 12], "quaternion"),
                       (["--q", "0 0 0.5 0 0 0 1" + " 0" * 11 + " nan"], "NaN"),
                       (["--u", "1 2 x"], "'x' is not a number"),
                       (["--u", "0 0 0"], "--u: has 3 numbers")):
    p = run(cfg, *args, ok=False)
    check(p.returncode == 2 and fragment in p.stderr, f"bad input {args}: rc {p.returncode}, {p.stderr.strip()}")
p = run("/nonexistent.yaml", ok=False)
check(p.returncode == 2 and "/nonexistent.yaml" in p.stderr, "missing config")

print(f"{'FAILED' if failures else 'passed'}: pronk-model CLI, {failures} failure(s)")
sys.exit(1 if failures else 0)
