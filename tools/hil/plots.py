"""The plots of a run, each drawn to answer one question, with units on every axis and the run's
modes (and the gait while walking) shaded behind the time plots, up to the controller's own
stop (after it the robot is only let down):
  velocity.png       does it go where it is told? (v_x, v_y, yaw rate against the command)
  footholds_zmp.png  is the ZMP inside the support polygon in force? (plan view, margin in time)
  torques.png        how close are the joints to their torque limits? (per leg, measured and
                     feed-forward commanded, the limits drawn)
  loop_timing.png    does the loop keep its period? (compute and jitter, the period, p50, p99)"""
import json
import os

import numpy as np

from hil.metrics import AVERAGE_WINDOW, heading_frame, moving_average, zmp_series

LEGS = ["LF", "RF", "LH", "RH"]  # per-leg arrays are in role order (model::kRoleLabels)
MODE_COLOURS = {"PASSIVE": "0.92", "STAND_UP": "#fde7c8", "STAND": "#e3f0e3", "LOCOMOTION": "#dde8f7",
                "DAMPING": "#f7d4d4", "E_STOP": "#f2b8b8"}


def plot(out_dir, report, rec, facts, timeline):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t_stop = stop_time(report, rec)
    spans = mode_spans(report, t_stop)
    gaits = gait_spans(timeline, spans)
    title = f"{report['scenario']} on {report['robot']}"
    files = []

    # Velocity: one quantity per axis, each with its unit.
    t = np.array([g.utime * 1e-6 for g in rec.truth])
    keep = t <= t_stop
    t = t[keep]
    v_w = np.array([g.linear_velocity for g in rec.truth])[keep]
    _, v_h, yaw_rate = heading_frame(t, [g.quaternion for g, k in zip(rec.truth, keep) if k], v_w)
    v_avg = moving_average(t, v_h, AVERAGE_WINDOW)
    yr_avg = moving_average(t, yaw_rate[:, None], AVERAGE_WINDOW)[:, 0]
    states = [s for s in rec.state if s.utime * 1e-6 <= t_stop]
    st_t = np.array([s.utime * 1e-6 for s in states])
    _, v_est, yr_est = heading_frame(st_t, [s.quaternion for s in states], np.array([s.velocity for s in states]))
    cmd_t, cmd_v = command_series(timeline, spans, t_stop)
    fig, ax = plt.subplots(3, 1, figsize=(11, 8), sharex=True)
    for i, (label, unit) in enumerate([("v_x, heading frame", "m/s"), ("v_y, heading frame", "m/s"),
                                       ("yaw rate", "rad/s")]):
        true_i = v_h[:, i] if i < 2 else yaw_rate
        avg_i = v_avg[:, i] if i < 2 else yr_avg
        est_i = v_est[:, i] if i < 2 else yr_est
        ax[i].plot(t, true_i, color="0.75", lw=0.5, label="true, instantaneous")
        ax[i].plot(t, avg_i, color="tab:blue", lw=1.0, label=f"true, {AVERAGE_WINDOW} s average")
        ax[i].plot(st_t, est_i, color="tab:green", lw=0.6, alpha=0.8, label="estimated")
        ax[i].step(cmd_t, cmd_v[:, i], where="post", color="k", lw=1.0, label="command")
        ax[i].set_ylabel(f"{label} ({unit})")
        shade(ax[i], spans, gaits if i == 0 else None)
    ax[0].legend(fontsize=7, loc="upper left", ncol=4)
    ax[-1].set_xlabel("simulated time (s)")
    ax[-1].set_xlim(0, t_stop)
    fig.suptitle(f"{title}: velocity tracking (modes shaded, gaits named)")
    files.append(save(fig, out_dir, "velocity.png"))

    # The ZMP against the support polygon in force, in the plane and as a margin over time.
    z_t, zmp, margin, polygons = zmp_series([pl for pl in rec.plans if pl.utime * 1e-6 <= t_stop])
    before_stop = z_t <= t_stop
    z_t, zmp, margin = z_t[before_stop], zmp[before_stop], margin[before_stop]
    polygons = [p for p, keep_it in zip(polygons, before_stop) if keep_it]
    fig, ax = plt.subplots(2, 1, figsize=(11, 8), gridspec_kw={"height_ratios": [3, 2]})
    p = np.array([g.position for g in rec.truth])[keep]
    step = max(1, len(polygons) // 150)  # enough outlines to see the sequence, not a solid block
    for k in range(0, len(polygons), step):
        poly = np.array(polygons[k] + [polygons[k][0]])
        ax[0].plot(poly[:, 0], poly[:, 1], color="0.6", lw=0.4, alpha=0.6,
                   label="support polygon in force" if k == 0 else None)
    if len(zmp):
        ax[0].plot(zmp[:, 0], zmp[:, 1], color="tab:orange", lw=0.8, label="ZMP (plan in force)")
    ax[0].plot(p[:, 0], p[:, 1], color="k", lw=0.8, label="base (true)")
    colours = ["tab:blue", "tab:red", "tab:green", "tab:purple"]
    for leg in range(4):
        pts = np.array([pl.foothold[leg][:2] for pl in rec.plans if pl.leg_swings[leg] and pl.utime * 1e-6 <= t_stop])
        if len(pts):
            ax[0].scatter(pts[:, 0], pts[:, 1], s=5, color=colours[leg], label=f"foothold {LEGS[leg]}")
    ax[0].set_xlabel("x, world (m)")
    ax[0].set_ylabel("y, world (m)")
    ax[0].legend(fontsize=7, markerscale=2, loc="best")
    ax[0].set_title(f"plan view ({len(rec.plans)} plans; not to scale: y stretched to show the detail)")
    if len(margin):
        ax[1].plot(z_t, margin * 100, ".", ms=1.5, color="tab:orange", label="ZMP margin to the polygon in force")
    ax[1].axhline(0, color="r", lw=0.8, label="the polygon's edge (below: outside)")
    ax[1].set_ylabel("margin (cm, > 0 inside)")
    ax[1].set_xlabel("simulated time (s)")
    ax[1].set_xlim(0, t_stop)
    shade(ax[1], spans, gaits)
    m = report["metrics"]
    ax[1].legend(fontsize=7, loc="upper left")
    ax[1].set_title(f"smallest margin {fmt(m.get('zmp_margin_min'), 100, 'cm')}, "
                    f"outside in {fmt(m.get('zmp_outside_fraction'), 100, '%')} of the stance samples")
    fig.suptitle(f"{title}: footholds and ZMP")
    files.append(save(fig, out_dir, "footholds_zmp.png"))

    # Torques, one panel per leg: measured (the drivers' replies) and feed-forward commanded.
    tau_m = np.array([s.tau_measured for s in states])
    tau_c = np.array([s.tau_command for s in states])
    effort = facts["effort"]
    fig, ax = plt.subplots(2, 2, figsize=(12, 7), sharex=True, sharey=True)
    joint_colours = ["tab:blue", "tab:orange", "tab:green"]
    for leg in range(4):
        a = ax[leg // 2][leg % 2]
        for j in range(3):
            k = 3 * leg + j
            name = facts["joints"][k]
            a.plot(st_t, tau_m[:, k], color=joint_colours[j], lw=0.6, label=f"{name} measured")
            a.plot(st_t, tau_c[:, k], color=joint_colours[j], lw=0.6, ls="--", alpha=0.7, label=f"{name} commanded (ff)")
        lim = max(effort[3 * leg:3 * leg + 3])
        for sign in (1, -1):
            a.axhline(sign * lim, color="r", lw=0.8, ls=":", label="torque limit" if sign == 1 else None)
        a.set_title(LEGS[leg])
        a.set_ylabel("torque (N·m)")
        shade(a, spans, None)
        a.legend(fontsize=6, ncol=2, loc="lower left")
    for a in ax[1]:
        a.set_xlabel("simulated time (s)")
        a.set_xlim(0, t_stop)
    fig.suptitle(f"{title}: joint torques per leg (dashed: the feed-forward part of the command)")
    files.append(save(fig, out_dir, "torques.png"))

    # Loop timing against the period.
    fig, ax = plt.subplots(figsize=(11, 4.5))
    ax.plot(st_t, [s.compute_us_max for s in states], lw=0.6, label="compute, the largest between two messages")
    ax.plot(st_t, [s.wake_jitter_us_max for s in states], lw=0.6, label="wake-up jitter, the largest")
    rate = m.get("rate_hz") or 1000.0
    ax.axhline(1e6 / rate, color="r", lw=1.0, label=f"the period ({1e6 / rate:.0f} µs at {rate:.0f} Hz)")
    for key, style in (("compute_us_p50", "--"), ("compute_us_p99", ":")):
        if m.get(key) is not None:
            ax.axhline(m[key], color="k", lw=0.8, ls=style, label=f"compute {key[-3:]} over the run ({m[key]:.0f} µs)")
    ax.set_yscale("log")
    ax.set_ylabel("time (µs)")
    ax.set_xlabel("simulated time (s)")
    ax.set_xlim(0, t_stop)
    shade(ax, spans, None)
    ax.legend(fontsize=7, loc="upper left", ncol=2)
    ax.set_title(f"{title}: loop timing ({report['clock']}); deadline misses: {m['deadline_misses']}")
    files.append(save(fig, out_dir, "loop_timing.png"))
    report["plots"] = files
    report["plots_until"] = round(t_stop, 4)  # s: the controller's own stop
    with open(os.path.join(out_dir, "report.json"), "w") as f:
        json.dump(report, f, indent=2)


def fmt(v, scale, unit):
    return "n/a" if v is None else f"{v * scale:.1f} {unit}"


def stop_time(report, rec):
    """When the controller began its own stop (or the last sample)."""
    stops = [tr["t"] for tr in report.get("transitions", []) if tr["reason"] == "controller stopping"]
    last = rec.truth[-1].utime * 1e-6 if rec.truth else float(report["duration"])
    return min(stops + [last])


def mode_spans(report, t_stop):
    """(start, end, mode) over the run, from its transitions."""
    spans, start, mode = [], 0.0, "PASSIVE"
    for tr in report.get("transitions", []):
        if tr["t"] >= t_stop:
            break
        spans.append((start, tr["t"], mode))
        start, mode = tr["t"], tr["to"]
    spans.append((start, t_stop, mode))
    return [s for s in spans if s[1] > s[0]]


def gait_spans(timeline, spans):
    """(start, end, gait) within LOCOMOTION, from the gaits the commands asked for."""
    out = []
    for start, end, mode in spans:
        if mode != "LOCOMOTION":
            continue
        gait, t0 = "trot", start  # the controller's default until one is named
        for at, _, motion in timeline:
            if at <= start and motion["gait"]:
                gait = motion["gait"]
            elif start < at < end and motion["gait"] and motion["gait"] != gait:
                out.append((t0, at, gait))
                gait, t0 = motion["gait"], at
        out.append((t0, end, gait))
    return out


def shade(ax, spans, gaits):
    for start, end, mode in spans:
        ax.axvspan(start, end, color=MODE_COLOURS.get(mode, "0.9"), lw=0, zorder=0)
    top = ax.get_ylim()[1]
    for start, end, mode in spans:
        ax.text(0.5 * (start + end), top, mode, fontsize=6, ha="center", va="top", color="0.35", clip_on=True)
    for start, end, gait in gaits or []:
        ax.text(0.5 * (start + end), top, f"\n{gait}", fontsize=7, ha="center", va="top", color="tab:blue")


def command_series(timeline, spans, t_end):
    """The command in force (zero outside LOCOMOTION, as the controller takes it), as steps."""
    walking = [(s, e) for s, e, mode in spans if mode == "LOCOMOTION"]
    times = sorted({0.0, t_end} | {at for at, _, _ in timeline} | {x for span in walking for x in span})
    pts = []
    for ti in times:
        motion = None
        for at, _, mo in timeline:
            if at <= ti:
                motion = mo
        on = any(s <= ti < e for s, e in walking)
        pts.append((ti, *((motion["vx"], motion["vy"], motion["yaw_rate"]) if on and motion else (0.0, 0.0, 0.0))))
    a = np.array(pts)
    return a[:, 0], a[:, 1:]


def save(fig, out_dir, name):
    path = os.path.join(out_dir, name)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    import matplotlib.pyplot as plt
    plt.close(fig)
    return path
