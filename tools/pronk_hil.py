"""Runs HIL scenarios (config/scenarios/*.yaml): emulator and controller as two processes over CAN,
the scenario's commands sent over LCM at their simulated times, everything recorded to an LCM
log, then a JSON report per scenario and robot with its pass criteria judged (see tools/pronk-hil).
"""
import argparse
import json
import math
import os
import random
import signal
import struct
import subprocess
import sys
import time
import xml.etree.ElementTree as ET

import lcm
import numpy as np
import yaml
from pronk_lcm import command_t, controller_state_t, ground_truth_t, safety_event_t

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENARIOS = os.path.join(ROOT, "config", "scenarios")
MOTION_KEYS = {"vx", "vy", "yaw_rate", "height", "gait"}
COMMAND_KEYS = {"at", "mode"} | MOTION_KEYS
MODES = {"keep": 0, "stand": 1, "walk": 2, "reset": 3}
AVERAGE_WINDOW = 0.5  # s: tracking is judged on the true velocity averaged over this
CRITERIA = {"hard_stop_speed", "no_fall", "velocity_rms", "yaw_rate_rms", "min_distance", "top_speed", "final_mode", "mode_reached",
            "max_tilt", "joint_limit_violation", "estimator_velocity_rms", "max_deadline_misses", "min_height",
            "no_mode"}


class ScenarioError(Exception):
    pass


# ---------------------------------------------------------------------------------------- scenario
def load_scenario(path):
    name = os.path.splitext(os.path.basename(path))[0]
    try:
        with open(path) as f:
            s = yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as e:
        raise ScenarioError(f"{path}: {e}")
    if not isinstance(s, dict):
        raise ScenarioError(f"{path}: not a mapping")
    known = {"description", "robots", "world", "world_overrides", "duration", "commands", "random_commands",
             "criteria", "ci"}
    for k in s:
        if k not in known:
            raise ScenarioError(f"{path}: unknown key '{k}'")
    for k in ("robots", "world", "duration", "commands", "criteria"):
        if k not in s:
            raise ScenarioError(f"{path}: '{k}' is required")
    if not (isinstance(s["duration"], (int, float)) and 0 < s["duration"] <= 600):
        raise ScenarioError(f"{path}: duration: must be in (0, 600] s")
    last = -1.0
    for c in s["commands"]:
        if not isinstance(c, dict) or "at" not in c:
            raise ScenarioError(f"{path}: commands: each needs 'at'")
        for k in c:
            if k not in COMMAND_KEYS:
                raise ScenarioError(f"{path}: commands: unknown key '{k}'")
        if c["at"] < last:
            raise ScenarioError(f"{path}: commands: times must not decrease")
        if "mode" in c and c["mode"] not in MODES:
            raise ScenarioError(f"{path}: commands: mode must be one of {sorted(MODES)}")
        last = c["at"]
    if "ci" in s and not (isinstance(s["ci"], list) and set(s["ci"]) <= set(s["robots"])):
        raise ScenarioError(f"{path}: ci: a list of the scenario's robots")
    for k in s["criteria"]:
        if k not in CRITERIA:
            raise ScenarioError(f"{path}: criteria: unknown '{k}'")
    s["name"] = name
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


def merged_world(s, out_dir):
    base = s["world"]
    path = base if base.endswith(".yaml") else os.path.join(ROOT, "config", "worlds", base + ".yaml")
    with open(path) as f:
        w = yaml.safe_load(f)
    for k, v in (s.get("world_overrides") or {}).items():
        if isinstance(v, dict) and isinstance(w.get(k), dict):
            w[k].update(v)
        else:
            w[k] = v
    w["description"] = f"{s['name']}: {w.get('description', '')} (written by pronk-hil from {os.path.relpath(path, ROOT)})"
    dst = os.path.join(out_dir, "world.yaml")
    with open(dst, "w") as f:
        yaml.safe_dump(w, f, sort_keys=False)
    return dst


# ------------------------------------------------------------------------------------------ robot
def robot_facts(robot):
    """Mass, nominal base height and joint limits, read independently of the C++ model."""
    cfg_path = os.path.join(ROOT, "config", "robots", robot + ".yaml")
    with open(cfg_path) as f:
        cfg = yaml.safe_load(f)
    urdf = ET.parse(os.path.join(os.path.dirname(cfg_path), cfg["urdf"])).getroot()
    mass = sum(float(m.get("value")) for m in urdf.iter("mass"))
    names = [j for leg in cfg["legs"] for j in leg["joints"]]
    limits = [cfg["joint_limits"][n]["position"] for n in names]
    hard = {}
    for j in urdf.iter("joint"):
        lim = j.find("limit")
        if lim is not None and j.get("name") in names:
            hard[j.get("name")] = (float(lim.get("lower")), float(lim.get("upper")))
    return {"config": cfg_path, "mass": mass, "base_height": cfg["nominal_stance"]["base_height"],
            "joints": names, "limits": limits, "hard_limits": [hard[n] for n in names]}


# -------------------------------------------------------------------------------------------- run
class Recorder:
    """The run's LCM traffic: lcm-logger (C, never falls behind) writes the log; this process
    follows only the controller's state live, for the simulated clock the commands go by, and
    reads everything back from the log when the run is over."""

    def __init__(self, url, log_path):
        self.lc = lcm.LCM(url)
        self.log_path = log_path
        self.logger = subprocess.Popen(["lcm-logger", "-q", "--lcm-url=" + url, "-f", log_path, "--force"],
                                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                       preexec_fn=_die_with_parent)
        self.truth, self.state, self.events = [], [], []
        self.sim_time = 0.0
        self.live_states = 0
        self.lc.subscribe("PRONK_STATE", self.on_state)

    def on_state(self, channel, data):
        try:
            self.sim_time = controller_state_t.decode(data).utime * 1e-6
            self.live_states += 1
        except (ValueError, struct.error):
            pass

    def finish(self):
        time.sleep(0.3)  # the last messages in flight
        self.logger.send_signal(signal.SIGINT)
        try:
            self.logger.wait(10)
        except subprocess.TimeoutExpired:
            self.logger.kill()
        decoders = {"PRONK_GROUND_TRUTH": (ground_truth_t, self.truth), "PRONK_STATE": (controller_state_t, self.state),
                    "PRONK_SAFETY": (safety_event_t, self.events)}
        try:
            log = lcm.EventLog(self.log_path, "r")
        except OSError as e:
            raise ScenarioError(f"{self.log_path}: {e}")
        for ev in log:
            d = decoders.get(ev.channel)
            if d is None:
                continue
            try:
                d[1].append(d[0].decode(ev.data))
            except (ValueError, struct.error) as e:  # a truncated message is a struct.error
                print(f"pronk-hil: skipped a malformed {ev.channel} message: {e}", file=sys.stderr)


def spawn(argv, log_path):
    f = open(log_path, "w")
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=f, start_new_session=True,
                            preexec_fn=_die_with_parent)
    os.set_blocking(proc.stdout.fileno(), False)
    return proc, f


def read_available(proc):
    try:
        data = os.read(proc.stdout.fileno(), 65536)
    except BlockingIOError:
        return ""
    return data.decode(errors="replace")


def _die_with_parent():
    try:
        import ctypes
        ctypes.CDLL("libc.so.6").prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except OSError:
        pass


def read_line_until(proc, needle, timeout):
    end = time.monotonic() + timeout
    buf = ""
    while time.monotonic() < end:
        chunk = read_available(proc)
        if chunk:
            buf += chunk
            if needle in buf:
                return buf
        if proc.poll() is not None:
            return buf
        time.sleep(0.02)
    return buf


def run_one(s, robot, args, index):
    out_dir = os.path.join(args.out, f"{s['name']}.{robot}")
    os.makedirs(out_dir, exist_ok=True)
    facts = robot_facts(robot)
    world = merged_world(s, out_dir)
    url = args.lcm_url or f"udpm://239.255.76.67:{args.lcm_port + index}?ttl=0"
    bus = args.bus
    if bus == "udp":
        bus = f"udp:239.74.164.{1 + index % 200}:{44000 + index}"
    tools = os.path.join(args.build, "tools")
    print(f"pronk-hil: {s['name']} on {robot}: {args.bus}, {args.clock}, LCM {url}, reports in {out_dir}", flush=True)
    rec = Recorder(url, os.path.join(out_dir, "log.lcm"))
    emu_argv = [os.path.join(tools, "pronk-emulator"), facts["config"], "--world", world, "--bus", bus, "--clock",
                args.clock, "--lcm", url, "--ground-truth-every", "5", "--idle-timeout", "60"]
    ctl_argv = [os.path.join(tools, "pronk-controller"), facts["config"], "--bus", bus, "--clock", args.clock,
                "--lcm", url, "--decimation", "5", "--duration", str(s["duration"]), "--lockstep-timeout", "60",
                "--gaits", os.path.join(ROOT, "config", "gaits.yaml")]
    timeline = command_timeline(s)
    if timeline and timeline[0][0] <= 0.0 and timeline[0][1] == "stand":
        ctl_argv.append("--stand")  # from the first period, not when the first message arrives
    if args.clock == "lockstep":
        # The commands come on the wall clock into a controller on the simulated one, which runs
        # faster than real time here: a hiccup of this process must not read as a lost operator.
        ctl_argv += ["--command-timeout", "2.0"]
    emu, emu_log = spawn(emu_argv, os.path.join(out_dir, "emulator.log"))
    ctl = None
    summary = ""
    wall0 = time.monotonic()
    try:
        if "ready" not in read_line_until(emu, "ready", 120):
            raise ScenarioError("the emulator did not come up: see " + os.path.join(out_dir, "emulator.log"))
        ctl, ctl_log = spawn(ctl_argv, os.path.join(out_dir, "controller.log"))
        sent_modes = set()
        seq = 0
        next_send = 0.0
        wall_limit = args.wall_limit if args.wall_limit > 0 else 120 + 40 * s["duration"]
        while True:
            rec.lc.handle_timeout(5)
            summary += read_available(ctl)
            if ctl.poll() is not None:
                time.sleep(0.05)
                summary += read_available(ctl)
                break
            if time.monotonic() - wall0 > wall_limit:
                raise ScenarioError(f"wall-clock limit of {wall_limit:.0f} s reached at simulated {rec.sim_time:.2f} s")
            if not rec.live_states:
                continue  # the controller is not up yet
            t = rec.sim_time
            current = None
            for k, (at, mode, motion) in enumerate(timeline):
                if at > t:
                    break
                current = (k, mode, motion)
            if current is None:
                continue
            k, mode, motion = current
            now = time.monotonic()
            fresh_mode = mode != "keep" and k not in sent_modes
            if fresh_mode or now >= next_send:
                m = command_t()
                m.utime = int(time.time() * 1e6)
                seq += 1
                m.sequence = m.utime * 16 + seq % 16
                m.mode = MODES[mode] if fresh_mode else 0
                m.estop = False
                m.v_x, m.v_y, m.yaw_rate = motion["vx"], motion["vy"], motion["yaw_rate"]
                m.body_height = motion["height"]
                m.gait = motion["gait"]
                rec.lc.publish("PRONK_COMMAND", m.encode())
                if fresh_mode:
                    sent_modes.add(k)
                next_send = now + 0.03
    finally:
        for p in (ctl, emu):
            if p is not None and p.poll() is None:
                p.send_signal(signal.SIGTERM)
                try:
                    p.wait(10)
                except subprocess.TimeoutExpired:
                    p.kill()
        emu_log.close()
        rec.finish()
        if ctl is not None:
            with open(os.path.join(out_dir, "controller.log"), "a") as f:
                f.write(summary)
    wall = time.monotonic() - wall0
    report = evaluate(s, robot, facts, rec, summary, timeline, args.clock)
    report.update(wall_seconds=round(wall, 1), bus=args.bus, clock=args.clock,
                  log=os.path.join(out_dir, "log.lcm"), world=world)
    with open(os.path.join(out_dir, "report.json"), "w") as f:
        json.dump(report, f, indent=2)
    if args.plots:
        plot(out_dir, report, rec, facts, timeline)
    return report


# --------------------------------------------------------------------------------------- analysis
def yaw_of(q):
    x, y, z, w = q
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def heading_frame(t, quats, v_w):
    """Unwrapped heading, heading-frame (x, y) velocity and yaw rate of the samples."""
    yaw = np.unwrap(np.array([yaw_of(q) for q in quats]))
    c, sn = np.cos(yaw), np.sin(yaw)
    v_h = np.stack([c * v_w[:, 0] + sn * v_w[:, 1], -sn * v_w[:, 0] + c * v_w[:, 1]], axis=1)
    return yaw, v_h, np.gradient(yaw, t)


def roll_pitch(q):
    x, y, z, w = q
    # The world's z axis in the base frame: tilt without a wrap-around.
    zx = 2 * (x * z - w * y)
    zy = 2 * (y * z + w * x)
    zz = 1 - 2 * (x * x + y * y)
    return math.atan2(zy, zz), -math.asin(max(-1.0, min(1.0, zx)))


def moving_average(t, v, width):
    """Centred average of v over `width` seconds (samples roughly uniform)."""
    if len(t) < 2:
        return v.copy()
    dt = max(np.median(np.diff(t)), 1e-6)
    n = max(1, int(round(width / dt)))
    kernel = np.ones(n) / n
    pad = n // 2
    padded = np.concatenate([np.repeat(v[:1], pad, axis=0), v, np.repeat(v[-1:], n - 1 - pad, axis=0)])
    return np.stack([np.convolve(padded[:, i], kernel, mode="valid") for i in range(v.shape[1])], axis=1)


def evaluate(s, robot, facts, rec, summary, timeline, clock):
    crit = s["criteria"]
    r = {"scenario": s["name"], "robot": robot, "description": s.get("description", "").strip(),
         "duration": s["duration"], "checks": {}, "metrics": {}}
    m = r["metrics"]
    checks = r["checks"]
    if len(rec.truth) < 10:
        r["passed"] = False
        r["error"] = "no ground truth recorded"
        return r
    t = np.array([g.utime * 1e-6 for g in rec.truth])
    # Until the controller's own stop (then it damps and lets the robot down).
    stop_times = [e.utime * 1e-6 for e in rec.events if e.reason == "controller stopping"]
    running = t < min(stop_times + [float(s["duration"])])
    p = np.array([g.position for g in rec.truth])
    v_w = np.array([g.linear_velocity for g in rec.truth])
    quat = [g.quaternion for g in rec.truth]
    rp = np.array([roll_pitch(q) for q in quat])
    _, v_h, yaw_rate = heading_frame(t, quat, v_w)
    v_avg = moving_average(t, v_h, AVERAGE_WINDOW)
    yr_avg = moving_average(t, yaw_rate[:, None], AVERAGE_WINDOW)[:, 0]

    # The command in force at each sample, and where tracking is judged: walking, a gait that moves,
    # and `settle` seconds after every change of command.
    v_crit = crit.get("velocity_rms")
    settle = float(v_crit.get("settle", 1.5)) if isinstance(v_crit, dict) else 1.5
    cmd = np.zeros((len(t), 3))
    judged = np.zeros(len(t), dtype=bool)
    walking = False
    gait = ""
    k = 0
    last_change = 0.0
    for i, ti in enumerate(t):
        while k < len(timeline) and timeline[k][0] <= ti:
            at, mode, motion = timeline[k]
            if mode == "walk":
                walking = True
            if mode == "stand":
                walking = False
            gait = motion["gait"] or gait
            last_change = at
            k += 1
        if k > 0:
            mo = timeline[k - 1][2]
            cmd[i] = (mo["vx"], mo["vy"], mo["yaw_rate"]) if walking else (0, 0, 0)
        judged[i] = walking and gait not in ("", "stand") and ti >= last_change + settle
    judged &= running

    def rms(x):
        return float(np.sqrt(np.mean(np.square(x)))) if len(x) else None

    e_v = v_avg - cmd[:, :2]
    m["velocity_rms"] = rms(np.linalg.norm(e_v[judged], axis=1))
    m["velocity_rms_instantaneous"] = rms(np.linalg.norm((v_h - cmd[:, :2])[judged], axis=1))
    m["yaw_rate_rms"] = rms((yr_avg - cmd[:, 2])[judged])
    m["judged_seconds"] = round(float(np.sum(judged)) * float(np.median(np.diff(t))), 2)
    m["average_window"] = AVERAGE_WINDOW
    m["top_speed"] = float(np.max(np.linalg.norm(v_avg, axis=1)))
    # Roll and pitch while the controller runs (after its own stop the robot is let down).
    m["max_roll"] = float(np.max(np.abs(rp[running, 0]))) if np.any(running) else 0.0
    m["max_pitch"] = float(np.max(np.abs(rp[running, 1]))) if np.any(running) else 0.0
    m["distance"] = float(np.sum(np.linalg.norm(np.diff(p[::20, :2], axis=0), axis=1)))
    m["final_position"] = [round(float(x), 3) for x in p[-1]]

    # Falls: tipped over, or the base sunk to half its height above the lowest feet, after stand-up.
    feet = [np.array(g.foot_position) for g in rec.truth]
    ground = np.array([np.sort(f[:, 2])[:2].mean() if len(f) else 0.0 for f in feet])
    height = p[:, 2] - ground
    # From the end of the stand-up to the controller's own stop (it then lets the robot down).
    up = (t > 3.0) & running
    tipped = (np.abs(rp[:, 0]) > 1.0) | (np.abs(rp[:, 1]) > 1.0)
    # Sunk: below half the nominal height for half a second on end (a hard landing that
    # recovers is not a fall).
    low = up & (height < 0.5 * facts["base_height"])
    sunk = np.zeros(len(t), dtype=bool)
    start = None
    for i in range(len(t)):
        if low[i]:
            start = t[i] if start is None else start
            sunk[i] = t[i] - start >= 0.5
        else:
            start = None
    fall_idx = np.where(up & (tipped | sunk))[0]
    m["falls"] = 0 if len(fall_idx) == 0 else 1
    m["fall_time"] = float(t[fall_idx[0]]) if len(fall_idx) else None
    m["min_height"] = float(np.min(height[up])) if np.any(up) else None

    # Joint limits (the controller's, from the robot config): the worst excursion beyond them.
    q = np.array([g.q for g in rec.truth])
    lo = np.array([l[0] for l in facts["limits"]])
    hi = np.array([l[1] for l in facts["limits"]])
    # A joint whose driver the scenario kills is limp and cannot be held: it is left out.
    dead = set(((s.get("world_overrides") or {}).get("faults") or {}).get("silent_joints", []))
    keep = [j for j, n in enumerate(facts["joints"]) if n not in dead]
    excess = np.maximum(q - hi, lo - q)[:, keep].max(axis=1)
    m["joint_limit_violation"] = float(max(0.0, excess.max()))
    m["joints_left_out"] = sorted(dead)
    # How hard the powered joints reach the hardware's stops (the URDF's limits): the fastest
    # joint speed within 0.05 rad of a stop. A robot let down gently reaches them slowly or not at all.
    qd_all = np.array([g.qd for g in rec.truth])
    hlo = np.array([l[0] for l in facts["hard_limits"]])
    hhi = np.array([l[1] for l in facts["hard_limits"]])
    near = (np.minimum(q - hlo, hhi - q) < 0.05)[:, keep]
    speeds = np.abs(qd_all[:, keep])[near]
    m["hard_stop_speed"] = float(speeds.max()) if speeds.size else 0.0

    # Cost of transport: positive mechanical power of the joints over weight × distance walked.
    tau = np.array([g.tau for g in rec.truth])
    qd = np.array([g.qd for g in rec.truth])
    power = np.clip(np.sum(tau * qd, axis=1), 0, None)
    walk = np.array([c.any() for c in (cmd != 0)])
    dt = np.diff(t, prepend=t[0])
    energy = float(np.sum(power[walk] * dt[walk]))
    dist_walk = float(np.sum(np.linalg.norm(np.diff(p[:, :2], axis=0), axis=1)[walk[1:]])) if len(p) > 1 else 0.0
    m["cost_of_transport"] = energy / (facts["mass"] * 9.81 * dist_walk) if dist_walk > 0.5 else None

    # The controller's side: modes, deadline misses, the estimator against the truth.
    modes = [(e.utime * 1e-6, e.from_mode, e.to_mode, e.reason) for e in rec.events]
    r["transitions"] = [{"t": round(a, 4), "from": b, "to": c2, "reason": d} for a, b, c2, d in modes]
    r["final_mode"] = rec.state[-1].mode if rec.state else None
    # The last state before the controller's own shutdown.
    before_stop = [st for st in rec.state if not any(ev.reason == "controller stopping" and st.utime >= ev.utime
                                                       for ev in rec.events)]
    r["mode_at_end"] = before_stop[-1].mode if before_stop else None
    m["deadline_misses"] = int(rec.state[-1].deadline_misses) if rec.state else None
    m["compute_us_max"] = float(max((st.compute_us_max for st in rec.state), default=0.0))
    st_t = np.array([st.utime * 1e-6 for st in rec.state]) if rec.state else np.zeros(0)
    # Both clocks are the simulated time only in lockstep; in real time they start apart.
    if len(st_t) and clock == "lockstep":
        # The nearest truth sample to each state (the controller's state of period k is stamped k + 1).
        hi = np.clip(np.searchsorted(t, st_t), 1, len(t) - 1)
        idx = np.where(np.abs(t[hi] - st_t) < np.abs(t[hi - 1] - st_t), hi, hi - 1)
        ok = np.abs(t[idx] - st_t) <= 1.5e-3
        est_v = np.array([st.velocity for st in rec.state])
        err = est_v[ok] - v_w[idx][ok]
        in_use = np.array([st.mode in ("STAND", "LOCOMOTION") for st in rec.state])[ok]
        m["estimator_velocity_rms"] = rms(np.linalg.norm(err[in_use], axis=1)) if np.any(in_use) else None
    m["controller_summary"] = summary.strip().splitlines()[-1] if summary.strip() else ""

    # The criteria.
    def check(name, ok, detail):
        checks[name] = {"passed": bool(ok), "detail": detail}

    if crit.get("no_fall"):
        check("no_fall", m["falls"] == 0, f"fall at {m['fall_time']}" if m["falls"] else "no fall")
    if "velocity_rms" in crit:
        lim = v_crit["max"] if isinstance(v_crit, dict) else v_crit
        v = m["velocity_rms"]
        check("velocity_rms", v is not None and v <= lim, f"{v} m/s (limit {lim}) over {m['judged_seconds']} s")
    if "yaw_rate_rms" in crit:
        v = m["yaw_rate_rms"]
        check("yaw_rate_rms", v is not None and v <= crit["yaw_rate_rms"], f"{v} rad/s (limit {crit['yaw_rate_rms']})")
    if "min_distance" in crit:
        check("min_distance", m["distance"] >= crit["min_distance"], f"{m['distance']:.2f} m")
    if "top_speed" in crit:
        check("top_speed", m["top_speed"] >= crit["top_speed"], f"{m['top_speed']:.2f} m/s")
    if "max_tilt" in crit:
        tilt = max(m["max_roll"], m["max_pitch"])
        check("max_tilt", tilt <= crit["max_tilt"], f"{tilt:.3f} rad")
    if "min_height" in crit:
        check("min_height", m["min_height"] is not None and m["min_height"] >= crit["min_height"],
              f"{m['min_height']} m")
    if "joint_limit_violation" in crit:
        check("joint_limit_violation", m["joint_limit_violation"] <= crit["joint_limit_violation"],
              f"{m['joint_limit_violation']:.3f} rad")
    if "hard_stop_speed" in crit:
        check("hard_stop_speed", m["hard_stop_speed"] <= crit["hard_stop_speed"],
              f"{m['hard_stop_speed']:.2f} rad/s within 0.05 rad of a hard stop")
    if "estimator_velocity_rms" in crit:
        v = m.get("estimator_velocity_rms")
        check("estimator_velocity_rms", v is not None and v <= crit["estimator_velocity_rms"], f"{v} m/s")
    if "max_deadline_misses" in crit:
        check("max_deadline_misses", (m["deadline_misses"] or 0) <= crit["max_deadline_misses"],
              f"{m['deadline_misses']}")
    if "final_mode" in crit:
        check("final_mode", r["mode_at_end"] == crit["final_mode"], f"{r['mode_at_end']}")
    if "mode_reached" in crit:
        want = crit["mode_reached"]
        hit = [tr for tr in r["transitions"] if tr["to"] == want["mode"] and tr["t"] >= want.get("after", 0.0)]
        ok = bool(hit) and hit[0]["t"] <= want.get("before", 1e9) and \
            ("reason" not in want or hit[0]["reason"] == want["reason"])
        check("mode_reached", ok, f"{hit[0] if hit else 'never'}")
    if "no_mode" in crit:
        bad = [tr for tr in r["transitions"] if tr["to"] in crit["no_mode"] and tr["reason"] != "controller stopping"]
        check("no_mode", not bad, f"{bad[0] if bad else 'none'}")
    r["passed"] = all(c["passed"] for c in checks.values())
    return r


# ------------------------------------------------------------------------------------------ plots
def plot(out_dir, report, rec, facts, timeline):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from pronk_lcm import plan_t

    t = np.array([g.utime * 1e-6 for g in rec.truth])
    v_w = np.array([g.linear_velocity for g in rec.truth])
    _, v_h, yaw_rate = heading_frame(t, [g.quaternion for g in rec.truth], v_w)
    v_avg = moving_average(t, v_h, AVERAGE_WINDOW)
    st_t = np.array([s.utime * 1e-6 for s in rec.state])
    _, v_est, _ = heading_frame(st_t, [s.quaternion for s in rec.state], np.array([s.velocity for s in rec.state]))
    files = []

    fig, ax = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    ax[0].plot(t, v_h[:, 0], color="0.8", lw=0.6, label="true (instantaneous)")
    ax[0].plot(t, v_avg[:, 0], label="true (0.5 s average)")
    ax[0].plot(st_t, v_est[:, 0], lw=0.6, label="estimated")
    cmd_t, cmd_v = command_series(timeline, t[-1])
    ax[0].step(cmd_t, cmd_v[:, 0], where="post", color="k", label="command")
    ax[0].set_ylabel("v_x heading (m/s)")
    ax[0].legend(fontsize=7)
    ax[1].plot(t, v_avg[:, 1], label="true v_y (0.5 s average)")
    ax[1].step(cmd_t, cmd_v[:, 1], where="post", color="k", label="command v_y")
    ax[1].plot(t, yaw_rate, lw=0.5, alpha=0.6, label="yaw rate (rad/s)")
    ax[1].step(cmd_t, cmd_v[:, 2], where="post", color="r", lw=0.8, label="command yaw rate")
    ax[1].set_xlabel("simulated time (s)")
    ax[1].legend(fontsize=7)
    fig.suptitle(f"{report['scenario']} on {report['robot']}: velocity tracking")
    files.append(save(fig, out_dir, "velocity.png"))

    # Footholds and ZMP in the plane, from the controller's plans.
    plans = []
    for ev in lcm.EventLog(os.path.join(out_dir, "log.lcm"), "r"):
        if ev.channel == "PRONK_PLAN":
            try:
                pl = plan_t.decode(ev.data)
            except (ValueError, struct.error):
                continue
            pl.leg_swings = list(pl.leg_swings)  # lcm-python gives a one-pass iterator
            pl.foothold = [list(f) for f in pl.foothold]
            plans.append(pl)
    fig, ax = plt.subplots(figsize=(10, 5))
    p = np.array([g.position for g in rec.truth])
    ax.plot(p[:, 0], p[:, 1], color="k", lw=0.8, label="base (true)")
    for k, pl in enumerate(plans):
        end = plans[k + 1].utime if k + 1 < len(plans) else pl.utime + 1e9
        n = [i for i in range(pl.num_samples) if pl.utime + pl.t[i] * 1e6 <= end]
        if n:
            z = np.array([pl.zmp[i] for i in n])
            ax.plot(z[:, 0], z[:, 1], color="tab:orange", lw=0.6, label="ZMP (plan in force)" if k == 0 else None)
    colours = ["tab:blue", "tab:red", "tab:green", "tab:purple"]
    for leg in range(4):
        pts = np.array([pl.foothold[leg][:2] for pl in plans if pl.leg_swings[leg]])
        if len(pts):
            ax.scatter(pts[:, 0], pts[:, 1], s=4, color=colours[leg], label=f"foothold {['LF', 'RF', 'LH', 'RH'][leg]}")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(fontsize=7, markerscale=3)
    ax.set_title(f"footholds and ZMP ({len(plans)} plans)")
    files.append(save(fig, out_dir, "footholds_zmp.png"))

    fig, ax = plt.subplots(figsize=(10, 5))
    tau = np.array([s.tau_command for s in rec.state])
    for j in range(tau.shape[1]):
        ax.plot(st_t, tau[:, j], lw=0.5, label=facts["joints"][j])
    ax.set_xlabel("time (s)")
    ax.set_ylabel("feed-forward torque (N·m)")
    ax.legend(fontsize=6, ncol=4)
    ax.set_title("joint torques commanded")
    files.append(save(fig, out_dir, "torques.png"))

    fig, ax = plt.subplots(figsize=(10, 4))
    ax.plot(st_t, [s.compute_us_max for s in rec.state], lw=0.6, label="compute, max per message (µs)")
    ax.plot(st_t, [s.wake_jitter_us_max for s in rec.state], lw=0.6, label="wake-up jitter, max (µs)")
    ax.set_yscale("log")
    ax.set_xlabel("time (s)")
    ax.legend(fontsize=7)
    ax.set_title(f"loop timing ({report['clock']}); deadline misses: {report['metrics']['deadline_misses']}")
    files.append(save(fig, out_dir, "loop_timing.png"))
    report["plots"] = files
    with open(os.path.join(out_dir, "report.json"), "w") as f:
        json.dump(report, f, indent=2)


def command_series(timeline, t_end):
    pts = [(0.0, 0.0, 0.0, 0.0)]
    for at, mode, motion in timeline:
        pts.append((at, motion["vx"], motion["vy"], motion["yaw_rate"]))
    pts.append((t_end,) + pts[-1][1:])
    a = np.array(pts)
    return a[:, 0], a[:, 1:]


def save(fig, out_dir, name):
    path = os.path.join(out_dir, name)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    import matplotlib.pyplot as plt
    plt.close(fig)
    return path


# ------------------------------------------------------------------------------------------- main
def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenarios", nargs="*", help="scenario names or files (default with --all: every one)")
    ap.add_argument("--all", action="store_true", help="every scenario in config/scenarios")
    ap.add_argument("--ci", action="store_true", help="the scenarios marked ci: true")
    ap.add_argument("--robot", action="append", help="only this robot (repeatable)")
    ap.add_argument("--bus", default="udp", help="udp (the userspace bus) or vcan0 / can0 (SocketCAN)")
    ap.add_argument("--clock", default="lockstep", choices=["lockstep", "realtime"])
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "hil"), help="report folder")
    ap.add_argument("--build", default=os.environ.get("PRONK_BUILD_DIR", os.path.join(ROOT, "build", "release")))
    ap.add_argument("--plots", action="store_true", help="velocity, footholds/ZMP, torques and timing PNGs")
    ap.add_argument("--lcm-port", type=int, default=7720, help="runs use LCM on ports from this one up (ttl=0)")
    ap.add_argument("--lcm-url", help="one LCM URL for every run instead, e.g. the default one lcm-spy listens on")
    ap.add_argument("--wall-limit", type=float, default=0, help="wall s per run (0: 120 + 40 × duration)")
    ap.add_argument("--list", action="store_true")
    a = ap.parse_args()
    try:
        paths = []
        if a.all or a.ci or a.list:
            paths = sorted(os.path.join(SCENARIOS, f) for f in os.listdir(SCENARIOS) if f.endswith(".yaml"))
        for n in a.scenarios:
            paths.append(n if n.endswith(".yaml") else os.path.join(SCENARIOS, n + ".yaml"))
        if not paths:
            ap.error("name a scenario, or --all / --ci / --list")
        scenarios = [load_scenario(p) for p in paths]
        if a.ci:
            scenarios = [s for s in scenarios if s.get("ci")]
        if a.list:
            for s in scenarios:
                print(f"{s['name']:28s} {','.join(s['robots']):10s} {s['duration']:5.0f} s  {s.get('description', '').strip()}")
            return 0
        os.makedirs(a.out, exist_ok=True)
        results = []
        index = 0
        for s in scenarios:
            for robot in s["robots"]:
                if a.robot and robot not in a.robot:
                    continue
                if a.ci and robot not in s["ci"]:
                    continue
                rep = run_one(s, robot, a, index)
                index += 1
                results.append(rep)
                mark = "PASS" if rep["passed"] else "FAIL"
                fails = "; ".join(f"{k}: {v['detail']}" for k, v in rep["checks"].items() if not v["passed"])
                met = rep["metrics"]
                print(f"pronk-hil: {mark} {s['name']} on {robot} ({rep['wall_seconds']} s wall): velocity RMS "
                      f"{fmt(met.get('velocity_rms'))} m/s, top speed {fmt(met.get('top_speed'))} m/s, max tilt "
                      f"{fmt(max(met.get('max_roll', 0), met.get('max_pitch', 0)))} rad, falls {met.get('falls')}"
                      + (f" -- {fails}" if fails else "") + (f" -- {rep['error']}" if rep.get("error") else ""),
                      flush=True)
        with open(os.path.join(a.out, "summary.json"), "w") as f:
            json.dump([{k: r[k] for k in ("scenario", "robot", "passed", "metrics", "checks")} for r in results], f,
                      indent=2)
        passed = sum(r["passed"] for r in results)
        print(f"pronk-hil: {passed} of {len(results)} passed; reports in {a.out}")
        return 0 if passed == len(results) else 1
    except ScenarioError as e:
        print(f"pronk-hil: {e}", file=sys.stderr)
        return 2


def fmt(x):
    return "n/a" if x is None else f"{x:.3f}"


if __name__ == "__main__":
    sys.exit(main())
