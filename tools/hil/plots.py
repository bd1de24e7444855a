"""The plots of a run: velocity tracking, footholds and ZMP, joint torques, loop timing."""
import json
import os
import struct

import lcm
import numpy as np

from hil.metrics import AVERAGE_WINDOW, heading_frame, moving_average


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
