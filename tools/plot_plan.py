"""Draws the PRONK_PLAN messages of an LCM log as one PNG (see tools/plot-plan)."""
import argparse
import math
import struct
import sys

import lcm
import matplotlib.pyplot as plt
import numpy as np
from pronk_lcm import plan_t

LEGS = ["LF", "RF", "LH", "RH"]  # per-leg arrays are in role order (model::kRoleLabels)


def read_plans(path, channel):
    plans = []
    try:
        log = lcm.EventLog(path, "r")
    except OSError as e:
        sys.exit(f"plot-plan: {path}: {e}")
    for ev in log:
        if ev.channel != channel:
            continue
        try:
            plans.append(plan_t.decode(ev.data))
        except (ValueError, struct.error) as e:  # a truncated message is a struct.error
            print(f"plot-plan: skipped a malformed {channel} message: {e}", file=sys.stderr)
    return plans


def stitched(plans, field, dims):
    """The part of each plan that was in force: from its start to the next plan's start."""
    ts, vs = [], []
    for k, p in enumerate(plans):
        t0 = p.utime * 1e-6
        t_end = plans[k + 1].utime * 1e-6 if k + 1 < len(plans) else t0 + (p.t[-1] if p.num_samples else 0)
        for i in range(p.num_samples):
            t = t0 + p.t[i]
            if t > t_end + 1e-9:
                break
            ts.append(t)
            vs.append(getattr(p, field)[i][:dims])
    return np.array(ts), np.array(vs).reshape(-1, dims)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("log")
    ap.add_argument("-o", "--output", default="plan.png")
    ap.add_argument("--channel", default="PRONK_PLAN")
    a = ap.parse_args()
    plans = read_plans(a.log, a.channel)
    if not plans:
        sys.exit(f"plot-plan: no {a.channel} messages in {a.log}")
    for p in plans:  # boolean arrays decode as iterators
        p.leg_swings = list(p.leg_swings)
    last = plans[-1]
    fig, ax = plt.subplots(2, 2, figsize=(14, 9))

    # CoM plan (the stitched parts in force, and the last plan's horizon) against the estimate.
    t, com = stitched(plans, "com", 3)
    est_t = np.array([p.utime * 1e-6 for p in plans])
    est = np.array([p.com_estimate for p in plans])
    a0 = ax[0, 0]
    for i, (name, c) in enumerate(zip("xyz", ["C0", "C1", "C2"])):
        a0.plot(t, com[:, i], color=c, label=f"plan {name}")
        a0.plot(est_t, est[:, i], "o", color=c, ms=3, label=f"estimate {name}")
    lt = last.utime * 1e-6 + np.array(last.t)
    a0.plot(lt, np.array(last.com)[:, 0], "--", color="C0", lw=0.8, label="last plan x")
    a0.set_xlabel("time (s)")
    a0.set_ylabel("CoM (m)")
    a0.set_title("CoM plan and estimate")
    a0.legend(fontsize=7, ncol=2)

    # Ground plane: the last plan's polygons and footholds, the ZMP and CoM paths.
    a1 = ax[0, 1]
    verts = np.array(last.vertex).reshape(-1, 2)
    for ph in range(last.num_phases):
        v = verts[np.array(last.vertex_phase, dtype=int) == ph] if last.num_vertices else np.zeros((0, 2))
        if len(v) == 0:
            continue
        closed = np.vstack([v, v[:1]])
        a1.fill(closed[:, 0], closed[:, 1], alpha=0.12, color=f"C{ph % 10}")
        a1.plot(closed[:, 0], closed[:, 1], color=f"C{ph % 10}", lw=0.8)
    zt, zmp = stitched(plans, "zmp", 2)
    a1.plot(zmp[:, 0], zmp[:, 1], ".", ms=2, color="k", label="ZMP (stitched)")
    a1.plot(com[:, 0], com[:, 1], color="C3", lw=1, label="CoM (stitched)")
    lz = np.array(last.zmp)
    a1.plot(lz[:, 0], lz[:, 1], color="k", lw=0.6, label="ZMP (last plan)")
    for leg in range(4):
        f = last.foothold[leg]
        a1.plot(f[0], f[1], "s" if last.leg_swings[leg] else "o", color="C4", ms=6)
        a1.annotate(LEGS[leg], (f[0], f[1]), fontsize=7, xytext=(3, 3), textcoords="offset points")
    a1.set_aspect("equal", "datalim")
    a1.set_xlabel("x (m)")
    a1.set_ylabel("y (m)")
    a1.set_title("ground plane: last plan's support polygons, footholds (squares: next landing)")
    a1.legend(fontsize=7)

    # Contact timeline, stitched from each plan's schedule while it was in force.
    a2 = ax[1, 0]
    for k, p in enumerate(plans):
        t0 = p.utime * 1e-6
        t_end = plans[k + 1].utime * 1e-6 if k + 1 < len(plans) else t0 + (p.phase_end[-1] if p.num_phases else 0)
        for s, e, bits in zip(p.phase_start, p.phase_end, p.phase_stance):
            s, e = t0 + s, min(t0 + e, t_end)
            if e <= s:
                continue
            for leg in range(4):
                if bits & (1 << leg):
                    a2.broken_barh([(s, e - s)], (leg - 0.4, 0.8), color=f"C{leg}")
    a2.set_yticks(range(4), LEGS)
    a2.set_xlabel("time (s)")
    a2.set_title("contact timeline (bars: stance)")

    # ZMP over time, and the re-plans' solve times.
    a3 = ax[1, 1]
    a3.plot(zt, zmp[:, 0], label="ZMP x")
    a3.plot(zt, zmp[:, 1], label="ZMP y")
    a3.set_xlabel("time (s)")
    a3.set_ylabel("ZMP (m)")
    a3b = a3.twinx()
    a3b.plot(est_t, [p.solve_ms for p in plans], "k.", ms=3, label="solve ms")
    a3b.set_ylabel("re-plan (ms)")
    a3.legend(loc="upper left", fontsize=7)
    a3.set_title(f"ZMP and solve time ({len(plans)} plans, "
                 f"{sum(1 for p in plans if not p.ok)} failed)")
    fig.tight_layout()
    fig.savefig(a.output, dpi=100)
    print(f"plot-plan: {len(plans)} plans -> {a.output}")


if __name__ == "__main__":
    main()
