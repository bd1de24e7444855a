"""The pass criteria of a scenario: each a function of its limit, the report's metrics and the
report, giving (passed, detail). Each check in the report carries its limit and unit."""


def _velocity_rms(lim, m, r):
    lim = lim["max"] if isinstance(lim, dict) else lim
    v = m["velocity_rms"]
    return v is not None and v <= lim, f"{v} m/s (limit {lim}) over {m['judged_seconds']} s"


def _yaw_rate_rms(lim, m, r):
    v = m["yaw_rate_rms"]
    return v is not None and v <= lim, f"{v} rad/s (limit {lim})"


def _max_tilt(lim, m, r):
    tilt = max(m["max_roll"], m["max_pitch"])
    return tilt <= lim, f"{tilt:.3f} rad"


def _mode_reached(want, m, r):
    hit = [tr for tr in r["transitions"] if tr["to"] == want["mode"] and tr["t"] >= want.get("after", 0.0)]
    ok = bool(hit) and hit[0]["t"] <= want.get("before", 1e9) and ("reason" not in want or hit[0]["reason"] == want["reason"])
    return ok, f"{hit[0] if hit else 'never'}"


def _no_mode(modes, m, r):
    bad = [tr for tr in r["transitions"] if tr["to"] in modes and tr["reason"] != "controller stopping"]
    return not bad, f"{bad[0] if bad else 'none'}"


CRITERIA = {
    "no_fall": lambda want, m, r: (not want or m["falls"] == 0, f"fall at {m['fall_time']}" if m["falls"] else "no fall"),
    "velocity_rms": _velocity_rms,
    "yaw_rate_rms": _yaw_rate_rms,
    "min_distance": lambda lim, m, r: (m["distance"] >= lim, f"{m['distance']:.2f} m"),
    "top_speed": lambda lim, m, r: (m["top_speed"] >= lim, f"{m['top_speed']:.2f} m/s"),
    "max_tilt": _max_tilt,
    "min_height": lambda lim, m, r: (m["min_height"] is not None and m["min_height"] >= lim, f"{m['min_height']} m"),
    "joint_limit_violation": lambda lim, m, r: (m["joint_limit_violation"] <= lim,
                                                f"{m['joint_limit_violation']:.3f} rad"),
    "hard_stop_speed": lambda lim, m, r: (m["hard_stop_speed"] <= lim,
                                          f"{m['hard_stop_speed']:.2f} rad/s within 0.05 rad of a hard stop"),
    "estimator_velocity_rms": lambda lim, m, r: (m.get("estimator_velocity_rms") is not None
                                                 and m["estimator_velocity_rms"] <= lim,
                                                 f"{m.get('estimator_velocity_rms')} m/s"),
    "estimator_height_error": lambda lim, m, r: (m.get("estimator_height_error") is not None
                                                 and m["estimator_height_error"] <= lim,
                                                 f"{m.get('estimator_height_error')} m at most"),
    "max_deadline_misses": lambda lim, m, r: ((m["deadline_misses"] or 0) <= lim, f"{m['deadline_misses']}"),
    "final_mode": lambda want, m, r: (r["final_mode"] == want, f"{r['final_mode']}"),
    "mode_reached": _mode_reached,
    "no_mode": _no_mode,
}


CHECK_UNITS = {"velocity_rms": "m/s", "yaw_rate_rms": "rad/s", "min_distance": "m", "top_speed": "m/s",
               "max_tilt": "rad", "min_height": "m", "joint_limit_violation": "rad", "hard_stop_speed": "rad/s",
               "estimator_velocity_rms": "m/s", "estimator_height_error": "m", "max_deadline_misses": "count",
               "no_fall": "", "final_mode": "mode", "mode_reached": "mode", "no_mode": "modes"}


def judge(s, r):
    """The scenario's criteria against the report: r["checks"] and r["passed"]."""
    if r.get("error"):
        r["passed"] = False
        return r
    for name, limit in s["criteria"].items():
        if name == "no_fall" and not limit:
            continue  # asked not to judge falls
        ok, detail = CRITERIA[name](limit, r["metrics"], r)
        r["checks"][name] = {"passed": bool(ok), "detail": detail, "limit": limit, "unit": CHECK_UNITS.get(name, "")}
    r["passed"] = all(c["passed"] for c in r["checks"].values())
    return r
