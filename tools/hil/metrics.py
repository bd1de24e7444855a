"""Metrics of a run, each from the recorded ground truth and the controller's telemetry: velocity
and yaw-rate tracking in the heading frame (over the run and per command segment), falls, joint
limits and hard stops, cost of transport, the ZMP against the support polygon in force, and the
controller's side (modes, deadline misses, timing, the estimator against the truth). UNITS gives
every metric's unit."""
import math
import re

import numpy as np

AVERAGE_WINDOW = 0.5  # s: tracking is judged on the true velocity averaged over this

UNITS = {
    "velocity_rms": "m/s", "velocity_rms_instantaneous": "m/s", "yaw_rate_rms": "rad/s", "judged_seconds": "s",
    "average_window": "s", "top_speed": "m/s", "max_roll": "rad", "max_pitch": "rad", "distance": "m",
    "final_position": "m", "falls": "count", "fall_time": "s", "min_height": "m", "joint_limit_violation": "rad",
    "joints_left_out": "joint names", "hard_stop_speed": "rad/s", "cost_of_transport": "1 (energy / weight × distance)",
    "deadline_misses": "count", "frames_clamped": "count", "compute_us_max": "µs", "compute_us_p50": "µs",
    "compute_us_p99": "µs", "rate_hz": "Hz", "estimator_velocity_rms": "m/s", "estimator_height_error": "m",
    "zmp_margin_min": "m (> 0 inside the support polygon)", "zmp_outside_fraction": "1 (of the samples in stance)",
    "force_rate_rms": "N/s (stance feet, while walking)", "torque_rate_rms": "N·m/s (per joint, while walking)",
    "com_plan_error_rms": "m (true CoM from the plan in force, while walking, in the controller's frame)",
    "com_start_error_rms": "m (each plan's start, the controller's CoM, against the true CoM then)",
    "friction_use_p99": "1 (|tangential| / normal force of the loaded stance feet about the ground's normal, "
                        "while walking, 99th percentile; the world's friction caps it)",
    "foot_slide": "m (how far the loaded stance feet slid along the ground while walking, summed over the feet)",
    "slips": "count (stance feet the controller saw sliding, since the walk began)",
    "stance_centre": "m, heading frame (forward, lateral): where the stance feet sit while walking, time-averaged, "
                     "relative to where they stand before the walk; 0 is a stance centred under the hips",
    "plans": "count", "segments": "per command segment: t s, command m/s m/s rad/s, mean_velocity m/s m/s rad/s, "
                                  "velocity_rms m/s, yaw_rate_rms rad/s, stance_centre m m",
    "controller_summary": "text",
}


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


def rms(x):
    return float(np.sqrt(np.mean(np.square(x)))) if len(x) else None


def truth_series(s, rec):
    """The ground truth as arrays, and where the controller still runs (after its own stop it
    damps and lets the robot down)."""
    t = np.array([g.utime * 1e-6 for g in rec.truth])
    stop_times = [e.utime * 1e-6 for e in rec.events if e.reason == "controller stopping"]
    quat = [g.quaternion for g in rec.truth]
    v_w = np.array([g.linear_velocity for g in rec.truth])
    _, v_h, yaw_rate = heading_frame(t, quat, v_w)
    return {"t": t, "running": t < min(stop_times + [float(s["duration"])]), "p": np.array([g.position for g in rec.truth]),
            "v_w": v_w, "rp": np.array([roll_pitch(q) for q in quat]), "v_h": v_h, "yaw_rate": yaw_rate,
            "v_avg": moving_average(t, v_h, AVERAGE_WINDOW),
            "yr_avg": moving_average(t, yaw_rate[:, None], AVERAGE_WINDOW)[:, 0]}


def settle_time(s):
    v_crit = s["criteria"].get("velocity_rms")
    return float(v_crit.get("settle", 1.5)) if isinstance(v_crit, dict) else 1.5


def command_in_force(timeline, t, settle):
    """The command in force at each sample, and where tracking is judged: walking, a gait that
    moves, and `settle` seconds after every change of command."""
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
    return cmd, judged


def segment_metrics(x, cmd, judged, timeline, centre):
    """Tracking and the stance's centre per command segment (from one timeline entry to the next),
    judged as the whole."""
    t, out = x["t"], []
    bounds = [at for at, _, _ in timeline] + [float(t[-1])]
    for k, (at, mode, motion) in enumerate(timeline):
        sel = judged & (t >= at) & (t < bounds[k + 1])
        if not np.any(sel):
            continue
        c = cmd[sel][0]
        e_v = x["v_avg"][sel] - cmd[sel, :2]
        mean = [float(np.mean(x["v_avg"][sel, 0])), float(np.mean(x["v_avg"][sel, 1])), float(np.mean(x["yr_avg"][sel]))]
        out.append({"t": [round(at, 3), round(bounds[k + 1], 3)], "gait": motion["gait"],
                    "command": [float(v) for v in c], "mean_velocity": [round(v, 4) for v in mean],
                    "velocity_rms": round(rms(np.linalg.norm(e_v, axis=1)), 4),
                    "yaw_rate_rms": round(rms(x["yr_avg"][sel] - c[2]), 4), "stance_centre": centre(sel)})
    return out


def feet_in_heading_frame(rec):
    """Every foot relative to the base origin, in the heading frame (samples × feet × 2), and which
    feet are in contact."""
    yaw = np.array([yaw_of(g.quaternion) for g in rec.truth])
    base = np.array([g.position[:2] for g in rec.truth])
    feet = np.array([np.array(g.foot_position).reshape(-1, 3)[:, :2] for g in rec.truth]) - base[:, None, :]
    c, s = np.cos(yaw)[:, None], np.sin(yaw)[:, None]
    rel = np.stack([c * feet[..., 0] + s * feet[..., 1], -s * feet[..., 0] + c * feet[..., 1]], axis=2)
    return rel, np.array([list(g.foot_contact) for g in rec.truth], dtype=bool)


def stance_centre(x, rec, judged, timeline, stand_window=0.5):
    """Where the stance sits under the hips while walking: each stance foot's offset from where that
    foot stood before the walk (its mean over the last `stand_window` s of the stand, hips above
    it), averaged over the judged samples in stance. A stance centred under the hips gives 0: the
    foot lands half a stance ahead of its hip and lifts off as far behind. Returns a function of a
    sample mask (the run or one segment) giving (forward, lateral) in m, or None when the run has
    no stand before its first walk."""
    t = x["t"]
    walks = [at for at, mode, _ in timeline if mode == "walk"]
    if not walks or len(t) == 0:
        return lambda sel: None
    rel, contact = feet_in_heading_frame(rec)
    stand = (t < walks[0]) & (t >= walks[0] - stand_window)
    if not np.any(stand) or not np.all(contact[stand]):
        return lambda sel: None
    offset = rel - rel[stand].mean(axis=0)[None, :, :]

    def over(sel):
        down = (sel & judged)[:, None] & contact
        return [round(float(v), 4) for v in offset[down].mean(axis=0)] if np.any(down) else None
    return over


def polygon_margin(p, poly):
    """Signed distance from p to a convex polygon (vertices in order, either way round): > 0 inside
    (to the nearest edge), < 0 outside. Two vertices are a segment and one a point: never inside."""
    v, p = np.asarray(poly, dtype=float), np.asarray(p, dtype=float)
    n = len(v)
    if n == 0:
        return None
    if n == 1:
        return -float(np.linalg.norm(p - v[0]))
    edges = [(v[i], v[(i + 1) % n]) for i in range(n)] if n > 2 else [(v[0], v[1])]

    def to_segment(a, b):
        ab = b - a
        s = np.clip(np.dot(p - a, ab) / max(np.dot(ab, ab), 1e-18), 0.0, 1.0)
        return float(np.linalg.norm(p - (a + s * ab)))

    d = min(to_segment(a, b) for a, b in edges)
    if n < 3:
        return -d
    area = sum(v[i, 0] * v[(i + 1) % n, 1] - v[(i + 1) % n, 0] * v[i, 1] for i in range(n))
    inside = all(np.sign(area) * ((b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])) >= 0 for a, b in edges)
    return d if inside else -d


def zmp_series(plans):
    """The ZMP of the plan in force at each of its samples (a plan is in force until the next
    one), with the support polygon of the phase it falls in: times (s), ZMPs (m), margins (m),
    polygons. Samples in flight (no polygon) are left out: the ZMP is undefined there."""
    times, points, margins, polygons = [], [], [], []
    for k, pl in enumerate(plans):
        end = plans[k + 1].utime if k + 1 < len(plans) else pl.utime + 1e12
        for i in range(pl.num_samples):
            t_abs = pl.utime + pl.t[i] * 1e6
            if t_abs > end:
                break
            phase = next((j for j in range(pl.num_phases) if pl.phase_start[j] <= pl.t[i] < pl.phase_end[j]), None)
            if phase is None:
                continue
            poly = [pl.vertex[v] for v in range(pl.num_vertices) if pl.vertex_phase[v] == phase]
            if len(poly) == 0 or not np.all(np.isfinite(pl.zmp[i])):
                continue
            times.append(t_abs * 1e-6)
            points.append(pl.zmp[i])
            margins.append(polygon_margin(pl.zmp[i], poly))
            polygons.append(poly)
    return np.array(times), np.array(points), np.array(margins), polygons


def zmp_metrics(rec):
    t, _, margin, _ = zmp_series(rec.plans)
    if len(t) == 0:
        return {"plans": len(rec.plans), "zmp_margin_min": None, "zmp_outside_fraction": None}
    return {"plans": len(rec.plans), "zmp_margin_min": round(float(np.min(margin)), 4),
            "zmp_outside_fraction": round(float(np.mean(margin < -1e-3)), 4)}


def tracking_metrics(x, cmd, judged):
    t, running, rp, p = x["t"], x["running"], x["rp"], x["p"]
    e_v = x["v_avg"] - cmd[:, :2]
    return {"velocity_rms": rms(np.linalg.norm(e_v[judged], axis=1)),
            "velocity_rms_instantaneous": rms(np.linalg.norm((x["v_h"] - cmd[:, :2])[judged], axis=1)),
            "yaw_rate_rms": rms((x["yr_avg"] - cmd[:, 2])[judged]),
            "judged_seconds": round(float(np.sum(judged)) * float(np.median(np.diff(t))), 2),
            "average_window": AVERAGE_WINDOW,
            "top_speed": float(np.max(np.linalg.norm(x["v_avg"], axis=1))),
            # Roll and pitch while the controller runs (after its own stop the robot is let down).
            "max_roll": float(np.max(np.abs(rp[running, 0]))) if np.any(running) else 0.0,
            "max_pitch": float(np.max(np.abs(rp[running, 1]))) if np.any(running) else 0.0,
            "distance": float(np.sum(np.linalg.norm(np.diff(p[::20, :2], axis=0), axis=1))),
            "final_position": [round(float(v), 3) for v in p[-1]]}


def fall_metrics(x, rec, facts):
    """Falls: tipped over, or the base sunk to half its height above the lowest feet for half a
    second on end (a hard landing that recovers is not a fall), from the end of the stand-up to the
    controller's own stop."""
    t, p, rp = x["t"], x["p"], x["rp"]
    feet = [np.array(g.foot_position) for g in rec.truth]
    ground = np.array([np.sort(f[:, 2])[:2].mean() if len(f) else 0.0 for f in feet])
    height = p[:, 2] - ground
    # The end of the stand-up: the first "stand-up done", or 3 s where the log has none.
    stood = [e.utime * 1e-6 for e in rec.events if e.to_mode == "STAND" and e.reason == "stand-up done"]
    up = (t > (stood[0] if stood else 3.0)) & x["running"]
    tipped = (np.abs(rp[:, 0]) > 1.0) | (np.abs(rp[:, 1]) > 1.0)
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
    return {"falls": 0 if len(fall_idx) == 0 else 1, "fall_time": float(t[fall_idx[0]]) if len(fall_idx) else None,
            "min_height": float(np.min(height[up])) if np.any(up) else None}


def joint_metrics(s, rec, facts):
    """The worst excursion beyond the config's joint limits, and how fast the powered joints reach
    the hardware's stops (the URDF's limits): the fastest joint speed within 0.05 rad of a stop. A
    joint whose driver the scenario kills is limp and cannot be held: it is left out."""
    q = np.array([g.q for g in rec.truth])
    lo = np.array([lim[0] for lim in facts["limits"]])
    hi = np.array([lim[1] for lim in facts["limits"]])
    dead = set(((s.get("world_overrides") or {}).get("faults") or {}).get("silent_joints", []))
    keep = [j for j, n in enumerate(facts["joints"]) if n not in dead]
    excess = np.maximum(q - hi, lo - q)[:, keep].max(axis=1)
    qd = np.array([g.qd for g in rec.truth])
    hlo = np.array([lim[0] for lim in facts["hard_limits"]])
    hhi = np.array([lim[1] for lim in facts["hard_limits"]])
    near = (np.minimum(q - hlo, hhi - q) < 0.05)[:, keep]
    speeds = np.abs(qd[:, keep])[near]
    return {"joint_limit_violation": float(max(0.0, excess.max())), "joints_left_out": sorted(dead),
            "hard_stop_speed": float(speeds.max()) if speeds.size else 0.0}


def cost_of_transport(x, cmd, rec, facts):
    """Positive mechanical power of the joints over weight × distance walked."""
    t, p = x["t"], x["p"]
    tau = np.array([g.tau for g in rec.truth])
    qd = np.array([g.qd for g in rec.truth])
    power = np.clip(np.sum(tau * qd, axis=1), 0, None)
    walk = np.array([c.any() for c in (cmd != 0)])
    dt = np.diff(t, prepend=t[0])
    energy = float(np.sum(power[walk] * dt[walk]))
    dist_walk = float(np.sum(np.linalg.norm(np.diff(p[:, :2], axis=0), axis=1)[walk[1:]])) if len(p) > 1 else 0.0
    return {"cost_of_transport": energy / (facts["mass"] * 9.81 * dist_walk) if dist_walk > 0.5 else None}


def smoothness_metrics(x, rec, judged):
    """How smoothly the contact forces and joint torques change while walking: the RMS of their
    rates (first differences over the sample interval). A jump in the plan's acceleration shows
    here as one large difference; the feet's own impacts at touch-down are left out by taking
    only feet in contact at both samples and, for the torques, only samples with no contact
    change."""
    t = x["t"]
    if len(t) < 3 or not np.any(judged):
        return {"force_rate_rms": None, "torque_rate_rms": None}
    dt = np.diff(t)
    force = np.array([np.array(g.foot_force).reshape(-1, 3) for g in rec.truth])
    contact = np.array([list(g.foot_contact) for g in rec.truth], dtype=bool)
    tau = np.array([g.tau for g in rec.truth])
    both = judged[1:] & judged[:-1] & (dt > 0)
    still = contact[1:] & contact[:-1]
    df = np.linalg.norm(np.diff(force, axis=0), axis=2) / np.maximum(dt, 1e-9)[:, None]
    f_sel = df[both[:, None] & still]
    no_change = both & np.all(contact[1:] == contact[:-1], axis=1)
    dtau = (np.diff(tau, axis=0) / np.maximum(dt, 1e-9)[:, None])[no_change]
    return {"force_rate_rms": rms(f_sel) if f_sel.size else None,
            "torque_rate_rms": rms(dtau.ravel()) if dtau.size else None}


def ground_normal(world):
    """The ground's normal where the whole ground is one plane (the bundled slopes), or a level
    plane with boxes on it (their tops are level too); None elsewhere (rough cells, a slope with
    boxes)."""
    terrain = (world or {}).get("terrain") or []
    planes = [p["plane"] or {} for p in terrain if "plane" in p]
    if len(planes) != 1 or any("rough" in p for p in terrain):
        return None
    th = math.radians(float(planes[0].get("slope_deg", 0.0)))
    if th != 0.0 and len(terrain) > 1:
        return None
    return np.array([-math.sin(th), 0.0, math.cos(th)])  # a plane rising towards +x


def friction_metrics(x, rec, judged, normal, weight):
    """How much of the ground's friction the stance feet use while walking: |f_t| / f_n about the
    ground's normal (the emulator's true contact forces), over the feet in contact carrying at
    least 5 % of a quarter of the weight (lighter ones touch down or lift off); how far those feet
    slid along it; and how many slides the controller saw."""
    # A log from a controller that did not publish slips has none to count.
    slips = int(max(st.slips for st in rec.state)) if rec.state and hasattr(rec.state[0], "slips") else None
    if normal is None or not np.any(judged):
        return {"friction_use_p99": None, "foot_slide": None, "slips": slips}
    force = np.array([np.array(g.foot_force).reshape(-1, 3) for g in rec.truth])[judged]
    contact = np.array([list(g.foot_contact) for g in rec.truth], dtype=bool)[judged]
    fn = force @ normal
    ft = np.linalg.norm(force - fn[..., None] * normal, axis=2)
    loaded = contact & (fn > 0.05 * weight / 4)
    m = {"friction_use_p99": float(np.percentile(ft[loaded] / fn[loaded], 99)) if np.any(loaded) else None}
    # How far the loaded feet slid along the ground (the truth), against what the controller saw.
    p = np.array([np.array(g.foot_position).reshape(-1, 3) for g in rec.truth])[judged]
    both = loaded[1:] & loaded[:-1]
    dp = p[1:] - p[:-1]
    dp_t = dp - (dp @ normal)[..., None] * normal
    m["foot_slide"] = float(np.sum(np.linalg.norm(dp_t, axis=2)[both]))
    m["slips"] = slips
    return m


def com_metrics(x, rec, judged):
    """The true CoM (all of the emulator's bodies) against the plans while walking, in the
    controller's frame: its base estimate drifts in x and y, so the true CoM is taken as the
    controller would see it, its true offset from the base added to the estimated base. How far
    each plan starts from it (com_start_error_rms: the controller's CoM, the plan's start) and
    how far it is from the plan in force (com_plan_error_rms: the plan's CoM at each controller
    state, interpolated between the plan's samples)."""
    t = x["t"]
    plans = [pl for pl in rec.plans if pl.num_samples > 1]
    if len(t) < 2 or not plans or not rec.state or not np.any(judged):
        return {"com_plan_error_rms": None, "com_start_error_rms": None}
    st_t = np.array([st.utime * 1e-6 for st in rec.state])
    hi = np.clip(np.searchsorted(t, st_t), 1, len(t) - 1)
    idx = np.where(np.abs(t[hi] - st_t) < np.abs(t[hi - 1] - st_t), hi, hi - 1)
    ok = (np.abs(t[idx] - st_t) <= 1.5e-3) & judged[idx]
    com = np.array([g.com for g in rec.truth])
    seen = com[idx] - x["p"][idx] + np.array([st.position for st in rec.state])
    starts = np.array([pl.utime * 1e-6 for pl in plans])
    samples = [(np.array(pl.t[:pl.num_samples]), np.array(pl.com[:pl.num_samples])) for pl in plans]
    errors = []
    for k in np.flatnonzero(ok & (st_t >= starts[0])):
        j = int(np.searchsorted(starts, st_t[k], side="right")) - 1
        ts, c = samples[j]
        tau = st_t[k] - starts[j]
        if tau > ts[-1]:
            continue
        planned = np.array([np.interp(tau, ts, c[:, i]) for i in range(3)])
        errors.append(np.linalg.norm(planned - seen[k]))
    start_errors = []
    for pl, t0 in zip(plans, starts):
        k = int(np.argmin(np.abs(st_t - t0)))
        if abs(st_t[k] - t0) <= 1.5e-3 and ok[k]:
            start_errors.append(np.linalg.norm(np.array(pl.com_estimate) - seen[k]))
    return {"com_plan_error_rms": rms(errors) if errors else None,
            "com_start_error_rms": rms(start_errors) if start_errors else None}


def controller_metrics(x, rec, summary, clock):
    """Deadline misses, compute time, the estimator's velocity against the truth (lockstep only:
    only there are both clocks the simulated time), the controller's exit summary."""
    t, v_w = x["t"], x["v_w"]
    m = {"deadline_misses": int(rec.state[-1].deadline_misses) if rec.state else None,
         # Command frames with a target, rate or torque beyond the actuator's range, sent clamped.
         "frames_clamped": int(rec.state[-1].frames_clamped) if rec.state else None,
         "compute_us_max": float(max((st.compute_us_max for st in rec.state), default=0.0))}
    st_t = np.array([st.utime * 1e-6 for st in rec.state]) if rec.state else np.zeros(0)
    if len(st_t) and clock == "lockstep":
        # The nearest truth sample to each state (the controller's state of period k is stamped k + 1).
        hi = np.clip(np.searchsorted(t, st_t), 1, len(t) - 1)
        idx = np.where(np.abs(t[hi] - st_t) < np.abs(t[hi - 1] - st_t), hi, hi - 1)
        ok = np.abs(t[idx] - st_t) <= 1.5e-3
        est_v = np.array([st.velocity for st in rec.state])
        err = est_v[ok] - v_w[idx][ok]
        in_use = np.array([st.mode in ("STAND", "LOCOMOTION") for st in rec.state])[ok]
        m["estimator_velocity_rms"] = rms(np.linalg.norm(err[in_use], axis=1)) if np.any(in_use) else None
        # The base height: where a drift would show (the feet fix it only while they are down).
        est_z = np.array([st.position[2] for st in rec.state])
        z_err = np.abs(est_z[ok] - x["p"][idx][ok][:, 2])
        m["estimator_height_error"] = float(np.max(z_err[in_use])) if np.any(in_use) else None
    m["controller_summary"] = summary.strip().splitlines()[-1] if summary.strip() else ""
    rate = re.search(r" at (\d+) Hz", summary)
    m["rate_hz"] = float(rate.group(1)) if rate else None
    pct = re.search(r"compute p50 (\d+) p99 (\d+)", summary)
    m["compute_us_p50"], m["compute_us_p99"] = (float(pct.group(1)), float(pct.group(2))) if pct else (None, None)
    return m


def modes(rec):
    """Every transition, and the mode the run ended in: the last before the controller's own stop
    (which always damps)."""
    transitions = [{"t": round(e.utime * 1e-6, 4), "from": e.from_mode, "to": e.to_mode, "reason": e.reason}
                   for e in rec.events]
    before_stop = [st for st in rec.state if not any(ev.reason == "controller stopping" and st.utime >= ev.utime
                                                       for ev in rec.events)]
    return transitions, before_stop[-1].mode if before_stop else None


def evaluate(s, robot, facts, rec, summary, timeline, clock, world=None):
    """The report of a run without its checks (hil.criteria.judge adds them); world: the world
    file as read, for the ground's normal."""
    r = {"scenario": s["name"], "robot": robot, "description": s.get("description", "").strip(),
         "duration": s["duration"], "checks": {}, "metrics": {}, "units": UNITS}
    if len(rec.truth) < 10:
        r["error"] = "no ground truth recorded"
        return r
    x = truth_series(s, rec)
    cmd, judged = command_in_force(timeline, x["t"], settle_time(s))
    judged &= x["running"]
    m = r["metrics"]
    m.update(tracking_metrics(x, cmd, judged))
    centre = stance_centre(x, rec, judged, timeline)
    m["stance_centre"] = centre(judged)
    m["segments"] = segment_metrics(x, cmd, judged, timeline, centre)
    m.update(fall_metrics(x, rec, facts))
    m.update(joint_metrics(s, rec, facts))
    m.update(cost_of_transport(x, cmd, rec, facts))
    m.update(smoothness_metrics(x, rec, judged))
    m.update(com_metrics(x, rec, judged))
    m.update(friction_metrics(x, rec, judged, ground_normal(world), facts["mass"] * 9.81))
    r["transitions"], r["final_mode"] = modes(rec)
    m.update(controller_metrics(x, rec, summary, clock))
    m.update(zmp_metrics(rec))
    return r
