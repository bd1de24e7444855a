#!/usr/bin/env python3
"""tools/pronk-sweep on a small sweep (a short trot, two frictions and a bad point), on this
machine and on a Dask cluster the test starts here (a scheduler and a worker on loopback): every
point in the table with its parameters, verdict and metrics, the plots written, the world files
saying what the parameters and the seed set, a sweep run again resuming (no point run twice,
the failed one reported again and not retried), a point removed run again, a sweep interrupted
with Ctrl-C resuming, and the same point
giving the same verdict and figures on Dask. Runs inside test/support/in-netns; each point gets
a namespace of its own. And what a push's direction makes of a scenario's push, and that every
bundled sweep file loads.

usage: test_sweep.py <tools dir> <source dir> <build dir>
"""
import csv
import json
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time

import yaml

tools, src, build = sys.argv[1:4]
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL:", what, flush=True)


def sweep(args, env=None):
    r = subprocess.run([os.path.join(src, "tools", "pronk-sweep")] + args + ["--build", build], capture_output=True,
                       text=True, timeout=900, env=env)
    print(r.stdout.strip(), r.stderr.strip()[-2000:], sep="\n", flush=True)
    return r


sys.path.insert(0, os.path.join(src, "tools"))
from hil import sweep as sweep_module  # noqa: E402

with tempfile.TemporaryDirectory() as tmp:
    # What a point's world says, made without running it: push_direction alone turns the
    # scenario's own push (100 N to the left in push_trot) and keeps its force; with push_force
    # it makes that push; the bundled sweep files load.
    for params, want in [({"push_direction": 180.0}, [-100.0, 0.0, 0.0]), ({"push_direction": 270.0}, [0.0, -100.0, 0.0]),
                         ({"push_force": 50.0, "push_direction": 0.0}, [50.0, 0.0, 0.0])]:
        point = {"id": "p", "scenario": "push_trot", "robot": "a30", "params": params, "seed": 1,
                 "scenario_path": os.path.join(src, "config", "scenarios", "push_trot.yaml")}
        made = os.path.join(tmp, "made")
        sweep_module.prepare(point, made)
        with open(os.path.join(made, "world.yaml")) as f:
            pushes = yaml.safe_load(f)["disturbances"]
        check(len(pushes) == 1 and all(abs(a - b) < 1e-9 for a, b in zip(pushes[0]["force"], want)),
              f"{params}: pushes {pushes}, want one of {want} N")
    for name in sorted(os.listdir(os.path.join(src, "config", "sweeps"))):
        try:
            sweep_module.load_sweep(os.path.join(src, "config", "sweeps", name))
        except sweep_module.ScenarioError as e:
            check(False, f"config/sweeps/{name}: {e}")

    spec = os.path.join(tmp, "small.yaml")
    with open(spec, "w") as f:
        yaml.safe_dump({"scenarios": ["trot_short"], "robots": ["m9"], "parameters": {"friction": [0.8, 0.5]},
                        "seeds": [3]}, f)
    # A point that cannot be made: this world has no rough patch.
    bad = os.path.join(tmp, "bad.yaml")
    with open(bad, "w") as f:
        yaml.safe_dump({"scenarios": ["trot_short"], "robots": ["m9"], "parameters": {"rough_height": [0.02]}}, f)
    out = os.path.join(tmp, "out")

    r = sweep([spec, "--out", out, "--workers", "2"])
    check(r.returncode == 0, f"sweep exit {r.returncode}")
    with open(os.path.join(out, "table.json")) as f:
        rows = json.load(f)
    check(sorted(x["params"]["friction"] for x in rows) == [0.5, 0.8], f"table rows {[x['params'] for x in rows]}")
    for x in rows:
        check(x["passed"] and x["metrics"].get("distance", 0) > 1.0, f"{x['id']}: {x.get('error')} {x['failed_checks']}")
        with open(os.path.join(out, x["id"], "world.yaml")) as f:
            w = yaml.safe_load(f)
        check(all(p["friction"] == x["params"]["friction"] for p in w["terrain"]), f"{x['id']}: world friction")
        check(w["faults"]["seed"] == 3 and abs(w["start"]["position"][0]) <= 0.02, f"{x['id']}: seeded start")
    with open(os.path.join(out, "table.csv")) as f:
        table = list(csv.DictReader(f))
    check(len(table) == 2 and {"friction", "seed", "passed", "velocity_rms"} <= set(table[0]), "table.csv columns")
    check(os.path.getsize(os.path.join(out, "plots", "pass_rate_friction.png")) > 1000, "pass-rate plot")

    # Run again: nothing runs (the logs stay as they were); remove one result: that one runs again.
    logs = {x["id"]: os.path.getmtime(os.path.join(out, x["id"], "trot_short.m9", "log.lcm")) for x in rows}
    r = sweep([spec, "--out", out])
    check("2 done before" in r.stdout and r.stdout.count("(before)") == 2, "a second run resumes")
    check(all(os.path.getmtime(os.path.join(out, i, "trot_short.m9", "log.lcm")) == t for i, t in logs.items()),
          "a resumed point ran again")
    os.remove(os.path.join(out, rows[0]["id"], "result.json"))
    r = sweep([spec, "--out", out])
    check("1 done before" in r.stdout and r.stdout.count("(before)") == 1, "a removed point runs again")
    with open(os.path.join(out, "table.json")) as f:
        again = {x["id"]: x for x in json.load(f)}
    first = rows[0]
    check(again[first["id"]]["passed"] == first["passed"] and
          abs(again[first["id"]]["metrics"]["distance"] - first["metrics"]["distance"]) < 1e-3,
          "the same point gave another distance")

    # Interrupted (Ctrl-C to its process group) once its first point is done, one at a time: run
    # again, it resumes with that point and runs the other.
    cut = os.path.join(tmp, "cut")
    p = subprocess.Popen([os.path.join(src, "tools", "pronk-sweep"), spec, "--out", cut, "--workers", "1", "--build",
                          build], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True)
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and not any(
            os.path.exists(os.path.join(cut, x["id"], "result.json")) for x in rows):
        time.sleep(0.2)
    os.killpg(p.pid, signal.SIGINT)
    try:
        p.wait(60)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        check(False, "an interrupted sweep did not stop")
    done = sum(os.path.exists(os.path.join(cut, x["id"], "result.json")) for x in rows)
    check(done == 1, f"{done} points done when interrupted")
    r = sweep([spec, "--out", cut])
    check(r.returncode == 0 and "1 done before" in r.stdout and "2 of 2 passed" in r.stdout, "resumed after Ctrl-C")

    # A point that cannot run is reported, once, and not run again.
    bad_out = os.path.join(tmp, "bad")
    r = sweep([bad, "--out", bad_out])
    check(r.returncode == 0 and "FAIL" in r.stdout and "no rough patch" in r.stdout, "the bad point's report")
    r = sweep([bad, "--out", bad_out])
    check("(before)" in r.stdout and "no rough patch" in r.stdout, "a failed point is not retried")

    # On a Dask cluster: a scheduler and a worker on loopback, the worker with tools/ on its path.
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([os.path.join(src, "tools"),
                                         os.path.join(build, "firmware_if", "lcm_gen", "python")])
    dask = os.path.join(os.path.dirname(sys.executable), "dask")
    address = f"tcp://127.0.0.1:{port}"
    procs = [subprocess.Popen([dask, "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
                              env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        time.sleep(3)
        procs.append(subprocess.Popen([dask, "worker", address, "--nthreads", "1", "--nworkers", "1",
                                       "--no-dashboard", "--name", "pronk-test-worker"],
                                      env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        dask_out = os.path.join(tmp, "dask")
        r = sweep([spec, "--out", dask_out, "--dask", address])
        check(r.returncode == 0 and "on Dask" in r.stdout, f"dask sweep exit {r.returncode}")
        with open(os.path.join(dask_out, "table.json")) as f:
            on_dask = {x["id"]: x for x in json.load(f)}
        for x in rows:
            y = on_dask.get(x["id"])
            check(y is not None and y["passed"] == x["passed"] and
                  abs(y["metrics"]["distance"] - x["metrics"]["distance"]) < 1e-3, f"{x['id']} on Dask")
    finally:
        for p in reversed(procs):
            p.terminate()
            try:
                p.wait(20)
            except subprocess.TimeoutExpired:
                p.kill()

for f in failures:
    print("FAIL:", f)
sys.exit(1 if failures else 0)
