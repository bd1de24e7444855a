#!/usr/bin/env python3
"""The committed DBC files against Pronk's codecs, decoded by cantools, field by field.

usage: test_dbc_cantools.py <pronk-dbc> <can_vectors> <source dir>
"""
import json
import math
import subprocess
import sys

import cantools

dbc_exe, vectors_exe, src = sys.argv[1:4]
failures = 0
checked = 0


def check(cond, what):
    global failures, checked
    checked += 1
    if not cond:
        failures += 1
        if failures < 20:
            print("FAIL:", what)


for robot in ("a30", "m9"):
    cfg = f"{src}/config/robots/{robot}.yaml"
    committed = open(f"{src}/firmware_if/dbc/{robot}.dbc").read()
    generated = subprocess.run([dbc_exe, cfg], capture_output=True, text=True, check=True).stdout
    check(committed == generated, f"{robot}: firmware_if/dbc/{robot}.dbc is stale: regenerate with pronk-dbc")
    db = cantools.database.load_string(committed, "dbc")
    lines = subprocess.run([vectors_exe, cfg, "300"], capture_output=True, text=True, check=True).stdout.splitlines()
    for line in lines:
        v = json.loads(line)
        data = bytes.fromhex(v["data"])
        msg = db.get_message_by_frame_id(v["id"])
        d = msg.decode(data, decode_choices=False, scaling=True)
        if v["kind"] == "command":
            for k in ("p_des", "v_des", "kp", "kd", "t_ff"):
                sig = msg.get_signal_by_name(k)
                check(abs(d[k] - v[k]) <= 0.5 * sig.scale + 1e-9, f"{robot} {msg.name}.{k}: {d[k]} vs {v[k]}")
        elif v["kind"] in ("sync", "done"):
            check(d["period"] == v["period"], f"{robot} {msg.name}.period: {d['period']} vs {v['period']}")
            if v["kind"] == "sync":
                check(d["frames"] == v["frames"], f"{robot} {msg.name}.frames")
        elif v["kind"] == "reply":
            mid = v["motor_id"]
            check(d["motor_id"] == mid, f"{robot} reply id")
            for k in ("p", "v", "t"):
                sig = msg.get_signal_by_name(f"{k}_{mid}")
                check(abs(d[f"{k}_{mid}"] - v[k]) <= 0.5 * sig.scale + 1e-9, f"{robot} reply {k}_{mid}")
        else:
            check(d["sequence"] == v["sequence"], f"{robot} {msg.name}.sequence")
            check(d["status"] == 1, f"{robot} {msg.name}.status")
            if msg.name == "ImuOrientation":
                q = list(v["q"])
                big = max(range(4), key=lambda i: abs(q[i]))
                if q[big] < 0:
                    q = [-x for x in q]
                small = [q[i] for i in range(4) if i != big]
                scale = msg.get_signal_by_name("small_0").scale
                check(d["largest_index"] == big, f"{robot} orientation index {d['largest_index']} vs {big}")
                for i in range(3):
                    check(abs(d[f"small_{i}"] - small[i]) <= 0.5 * scale + 1e-9, f"{robot} small_{i}")
            else:
                key, names = ("rate", ("rate_x", "rate_y", "rate_z")) if msg.name == "ImuRate" else \
                    ("accel", ("accel_x", "accel_y", "accel_z"))
                for i, n in enumerate(names):
                    scale = msg.get_signal_by_name(n).scale
                    check(abs(d[n] - v[key][i]) <= 0.5 * scale + 1e-9, f"{robot} {n}")

print(f"{checked - failures} passed, {failures} failed")
sys.exit(1 if failures else 0)
