#!/usr/bin/env python3
"""The model against an independent rigid-body library: Pinocchio (PyPI `pin`, a test-only
dependency) builds each robot from the same URDF, and M, h, the feet's positions, Jacobians and
J̇u of pronk-model agree with it at random states, on the bundled robots and on the published
ones (ANYmal B, Go1, Solo-12, as their makers ship their URDFs).

Pinocchio's free-flyer velocity is the base's in base axes, ours has its linear part in world
axes: with v = S u, S = diag(Rᵀ, I, P) (P: our joint order to Pinocchio's), M = Sᵀ M_pin S,
h = Sᵀ (h_pin + M_pin Ṡ u), J = J_pin S, and our J̇u (the foot's acceleration at u̇ = 0) is
Pinocchio's classical acceleration at v̇ = Ṡ u. The loader's documented rule, links under 0.01 %
of the robot's mass are massless (the published ANYmal's 1 µg root and 1 g feet, the Go1's
cameras), is applied to the URDF text before Pinocchio reads it; everything else it reads as
shipped.

usage: test_model_reference.py <pronk-model> <source dir>
"""
import json
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import yaml

exe, src = sys.argv[1:3]
ROBOTS = ["a30", "m9", "anymal_b", "go1", "solo12"]
rng = np.random.default_rng(11)
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def skew(w):
    return np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


def pronk_model(cfg, q, u):
    p = subprocess.run([exe, cfg, "--q", " ".join(repr(float(x)) for x in q), "--u", " ".join(repr(float(x)) for x in u)], capture_output=True,
                       text=True)
    if p.returncode != 0:
        sys.exit(f"FAIL: pronk-model {cfg}: {p.stderr}")
    return json.loads(p.stdout)


def foot_offset(urdf_root, link, config_leg):
    """The contact sphere's centre in the foot link's frame: the config's contact, else the URDF's sphere."""
    if "contact" in config_leg:
        return np.array(config_leg["contact"]["centre"], dtype=float)
    for ln in urdf_root.iter("link"):
        if ln.get("name") != link:
            continue
        for c in ln.findall("collision"):
            if c.find("geometry/sphere") is not None:
                o = c.find("origin")
                return np.array([float(x) for x in (o.get("xyz") if o is not None else "0 0 0").split()])
    sys.exit(f"FAIL: no sphere on {link}")


for robot in ROBOTS:
    cfg_path = f"{src}/config/robots/{robot}.yaml"
    cfg = yaml.safe_load(open(cfg_path))
    urdf = os.path.normpath(os.path.join(os.path.dirname(cfg_path), cfg["urdf"]))
    urdf_root = ET.parse(urdf).getroot()
    masses = [m for m in urdf_root.iter("mass")]
    total = sum(float(m.get("value")) for m in masses)
    for ln in urdf_root.iter("link"):
        inertial = ln.find("inertial")
        if inertial is not None and float(inertial.find("mass").get("value")) < 1e-4 * total:
            ln.remove(inertial)
    model = pin.buildModelFromXML(ET.tostring(urdf_root, encoding="unicode"), pin.JointModelFreeFlyer())
    data = model.createData()
    first = pronk_model(cfg_path, [0, 0, 0.5, 0, 0, 0, 1] + [0.1] * 12, [0.0] * 18)
    names = first["joint_names"]
    # Our joint k is Pinocchio's velocity index idx_v[k].
    idx_q = [model.joints[model.getJointId(n)].idx_q for n in names]
    idx_v = [model.joints[model.getJointId(n)].idx_v for n in names]
    legs = {leg["foot"]: leg for leg in cfg["legs"]}
    frames = {}
    for f in first["feet"]:
        link = f["frame"].split("/")[0]
        base = model.getFrameId(link)
        placement = model.frames[base].placement * pin.SE3(np.eye(3), foot_offset(urdf_root, link, legs[link]))
        frames[f["frame"]] = model.addFrame(pin.Frame(f["frame"] + "#ref", model.frames[base].parentJoint, base,
                                                      placement, pin.FrameType.OP_FRAME))
    data = model.createData()
    worst = {"M": 0.0, "h": 0.0, "p": 0.0, "J": 0.0, "a": 0.0}
    for trial in range(4):
        quat = rng.normal(size=4)
        quat /= np.linalg.norm(quat)
        qj = rng.uniform(-1.0, 1.0, 12)
        q = np.concatenate([rng.uniform(-1, 1, 3), quat, qj])
        u = rng.normal(size=18)
        out = pronk_model(cfg_path, list(q), list(u))
        R = pin.Quaternion(quat[3], quat[0], quat[1], quat[2]).toRotationMatrix()
        q_pin = np.zeros(model.nq)
        q_pin[:7] = q[:7]
        S = np.zeros((model.nv, 18))
        S[:3, :3] = R.T
        S[3:6, 3:6] = np.eye(3)
        for k in range(12):
            q_pin[idx_q[k]] = qj[k]
            S[idx_v[k], 6 + k] = 1.0
        v = S @ u
        Sdot_u = np.zeros(model.nv)
        Sdot_u[:3] = -skew(u[3:6]) @ R.T @ u[:3]
        M_pin = pin.crba(model, data, q_pin)
        M_pin = np.triu(M_pin) + np.triu(M_pin, 1).T
        h_pin = pin.rnea(model, data, q_pin, v, np.zeros(model.nv))
        M = S.T @ M_pin @ S
        h = S.T @ (h_pin + M_pin @ Sdot_u)
        worst["M"] = max(worst["M"], np.abs(np.array(out["M"]) - M).max() / np.abs(M).max())
        worst["h"] = max(worst["h"], np.abs(np.array(out["h"]) - h).max() / np.abs(h).max())
        pin.forwardKinematics(model, data, q_pin, v, Sdot_u)
        pin.updateFramePlacements(model, data)
        pin.computeJointJacobians(model, data, q_pin)
        for f in out["feet"]:
            fid = frames[f["frame"]]
            p = data.oMf[fid].translation
            J = pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)[:3] @ S
            a = pin.getFrameClassicalAcceleration(model, data, fid, pin.LOCAL_WORLD_ALIGNED).linear
            worst["p"] = max(worst["p"], np.abs(np.array(f["position"]) - p).max())
            worst["J"] = max(worst["J"], np.abs(np.array(f["jacobian"]) - J).max() / np.abs(J).max())
            worst["a"] = max(worst["a"], np.abs(np.array(f["jdot_u"]) - a).max() / max(np.abs(a).max(), 1.0))
    for k, tol in (("M", 1e-12), ("h", 1e-12), ("p", 1e-12), ("J", 1e-12), ("a", 1e-12)):
        check(worst[k] < tol, f"{robot}: {k} differs from Pinocchio's by {worst[k]:.2e} (tolerance {tol})")
    print(f"{robot}: worst relative difference to Pinocchio {pin.__version__}: M {worst['M']:.1e}, h {worst['h']:.1e}, "
          f"feet {worst['p']:.1e} m, J {worst['J']:.1e}, J̇u {worst['a']:.1e}")

if failures:
    sys.exit(f"{len(failures)} failures")
print("ok: the model agrees with Pinocchio on", len(ROBOTS), "robots")
