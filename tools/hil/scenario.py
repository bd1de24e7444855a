"""The scenario model: a scenario file read and checked, its command timeline, its world file with
overrides, and the facts of a robot that the judgement needs (read independently of the C++ model)."""
import os
import random
import xml.etree.ElementTree as ET

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCENARIOS = os.path.join(ROOT, "config", "scenarios")
MOTION_KEYS = {"vx", "vy", "yaw_rate", "height", "gait"}
MODES = {"keep": 0, "stand": 1, "walk": 2, "reset": 3}


class ScenarioError(Exception):
    pass


def load_scenario(path):
    """A scenario file, validated whole before anything runs (hil.schema)."""
    from hil.schema import validate_scenario
    try:
        s = validate_scenario(path, ROOT)
    except ValueError as e:
        raise ScenarioError(str(e))
    s["name"] = os.path.splitext(os.path.basename(path))[0]
    s["path"] = path
    return s


def command_timeline(s):
    """The scenario's commands, with random_commands expanded (seeded): (time, mode, motion) in order,
    motion the full state that holds from that time on."""
    out = []
    motion = {"vx": 0.0, "vy": 0.0, "yaw_rate": 0.0, "height": 0.0, "gait": ""}
    for c in s["commands"]:
        for k in MOTION_KEYS & c.keys():
            motion[k] = c[k]
        out.append((float(c["at"]), c.get("mode", "keep"), dict(motion)))
    r = s.get("random_commands")
    if r:
        rng = random.Random(r.get("seed", 1))
        t = float(r["start"])
        lo, hi = r.get("every", [2.0, 4.0])
        while t < r["end"]:
            m = dict(out[-1][2] if out and out[-1][0] <= t else motion)
            for k in ("vx", "vy", "yaw_rate"):
                if k in r:
                    m[k] = round(rng.uniform(*r[k]), 3)
            out.append((t, "keep", m))
            t += rng.uniform(lo, hi)
        m = dict(out[-1][2])
        m.update(vx=0.0, vy=0.0, yaw_rate=0.0)
        out.append((float(r["end"]), "keep", m))
        out.sort(key=lambda e: e[0])
    return out


def world_of(s):
    """The scenario's world file as read, its world_overrides applied (a section's keys one by one),
    and the file's path."""
    base = s["world"]
    path = base if base.endswith(".yaml") else os.path.join(ROOT, "config", "worlds", base + ".yaml")
    with open(path) as f:
        w = yaml.safe_load(f)
    for k, v in (s.get("world_overrides") or {}).items():
        if isinstance(v, dict) and isinstance(w.get(k), dict):
            w[k].update(v)
        else:
            w[k] = v
    return w, path


def merged_world(s, out_dir):
    w, path = world_of(s)
    w["description"] = f"{s['name']}: {w.get('description', '')} (written by pronk-hil from {os.path.relpath(path, ROOT)})"
    dst = os.path.join(out_dir, "world.yaml")
    with open(dst, "w") as f:
        yaml.safe_dump(w, f, sort_keys=False)
    return dst


def robot_facts(robot):
    """Mass, nominal base height, joint limits and torque limits, read independently of the C++ model."""
    cfg_path = os.path.join(ROOT, "config", "robots", robot + ".yaml")
    with open(cfg_path) as f:
        cfg = yaml.safe_load(f)
    urdf = ET.parse(os.path.join(os.path.dirname(cfg_path), cfg["urdf"])).getroot()
    mass = sum(float(m.get("value")) for m in urdf.iter("mass"))
    # Joints in the model's order: legs in role order (a config may list them in any).
    roles = ["front_left", "front_right", "hind_left", "hind_right"]
    names = [j for leg in sorted(cfg["legs"], key=lambda leg: roles.index(leg["role"])) for j in leg["joints"]]
    limits = [cfg["joint_limits"][n]["position"] for n in names]
    effort = [float(cfg["joint_limits"][n]["effort"]) for n in names]
    hard = {}
    for j in urdf.iter("joint"):
        lim = j.find("limit")
        if lim is not None and j.get("name") in names:
            hard[j.get("name")] = (float(lim.get("lower")), float(lim.get("upper")))
    return {"config": cfg_path, "mass": mass, "base_height": cfg["nominal_stance"]["base_height"],
            "joints": names, "limits": limits, "effort": effort, "hard_limits": [hard[n] for n in names]}
