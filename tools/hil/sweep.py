"""Scenario sweeps (tools/pronk-sweep): a sweep file names scenarios, robots, world parameters as
lists or ranges, and seeds; every combination is one point, run as tools/pronk-hil runs it (in
lockstep, in a network namespace of its own) and judged by the scenario's criteria. Each point's
result is kept in its own folder, so a sweep run again resumes where it stopped; a point that
failed or could not run is reported and not run again (--retry-failed asks for it). The points run
on this machine's cores or on a Dask cluster (--dask tcp://HOST:PORT): Dask schedules
them and carries their results back; this module only says what one point is."""
import csv
import itertools
import json
import math
import os
import random
import re
import subprocess
import sys
from typing import Dict, List, Union

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from hil.scenario import ROOT, SCENARIOS, ScenarioError, load_scenario, world_of


class Interrupted(Exception):
    """A point's run was stopped by a signal (Ctrl-C, a kill): no result, the point runs next time."""


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class Range(_Strict):
    start: float = Field(alias="from")
    to: float
    step: float = Field(gt=0)

    def values(self):
        n = int(math.floor((self.to - self.start) / self.step + 1e-9)) + 1
        return [round(self.start + i * self.step, 10) for i in range(max(n, 0))]


class SweepFile(_Strict):
    description: str = ""
    scenarios: List[str] = Field(min_length=1)
    robots: List[str] = []  # default: each scenario's own
    parameters: Dict[str, Union[List[float], Range]] = {}
    seeds: Union[List[int], Range] = [1]

    @model_validator(mode="after")
    def _known(self):
        for k in self.parameters:
            if k not in PARAMETERS:
                raise ValueError(f"parameters.{k}: unknown (one of {', '.join(sorted(PARAMETERS))})")
        return self


def _patches(world, kind):
    return [p for p in world.get("terrain", []) if kind in p]


def _set_step(world, h):
    # Every box's top at h above the plane, its bottom on it: the step the robot walks off or onto.
    boxes = _patches(world, "box")
    if not boxes:
        raise ScenarioError("step_height: the world has no box to set")
    for p in boxes:
        p["box"]["center"][2] = h / 2
        p["box"]["size"][2] = h


def _set_rough(key):
    def f(world, v):
        rough = _patches(world, "rough")
        if not rough:
            raise ScenarioError(f"rough_{key}: the world has no rough patch")
        for p in rough:
            p["rough"][key] = v
    return f


def _set_slope(world, deg):
    planes = _patches(world, "plane")
    if not planes:
        raise ScenarioError("slope_deg: the world has no plane")
    for p in planes:
        p["plane"] = {"slope_deg": deg}


def _set_friction(world, mu):
    for p in world.get("terrain", []):
        p["friction"] = mu


def _set_in(section, key):
    def f(world, v):
        world.setdefault(section, {})[key] = v
    return f


def _push(world, params):
    # One push on the base: push_force N for push_duration s from push_start s, towards
    # push_direction degrees (0: +x, the way the robot faces at the start; 90: its left). Without
    # push_force, push_direction turns the scenario's own pushes (a sweep over the robots'
    # scenarios pushes each robot as hard as its scenario does).
    f = params.get("push_force")
    if f is None:
        if "push_direction" in params:
            pushes = world.get("disturbances") or []
            if not pushes:
                raise ScenarioError("push_direction: no push_force and the world has no push to turn")
            a = math.radians(params["push_direction"])
            for d in pushes:
                fx, fy, fz = d["force"]
                d["force"] = [math.hypot(fx, fy) * math.cos(a), math.hypot(fx, fy) * math.sin(a), fz]
        return
    a = math.radians(params.get("push_direction", 0.0))
    world["disturbances"] = [{"start": params.get("push_start", 6.0), "duration": params.get("push_duration", 0.2),
                              "force": [f * math.cos(a), f * math.sin(a), 0.0], "torque": [0.0, 0.0, 0.0]}]


# What each world parameter sets (the push's four act together, in _push).
PARAMETERS = {
    "step_height": _set_step,
    "rough_height": _set_rough("height"),
    "rough_cell": _set_rough("cell"),
    "slope_deg": _set_slope,
    "friction": _set_friction,
    "gyro_noise": _set_in("imu", "gyro_noise"),
    "accel_noise": _set_in("imu", "accel_noise"),
    "orientation_noise": _set_in("imu", "orientation_noise"),
    "latency": _set_in("drivers", "latency"),
    "frame_loss": _set_in("faults", "frame_loss"),
    "push_force": None, "push_direction": None, "push_start": None, "push_duration": None,
}


def load_sweep(path):
    """A sweep file, checked whole: its values expanded, its scenarios loaded."""
    try:
        with open(path) as f:
            data = yaml.safe_load(f)
        spec = SweepFile.model_validate(data if data is not None else {})
    except (OSError, yaml.YAMLError) as e:
        raise ScenarioError(f"{path}: {e}")
    except ValidationError as e:
        first = e.errors()[0]
        raise ScenarioError(f"{path}: {'.'.join(str(p) for p in first['loc'])}: {first['msg']}")
    for r in spec.robots:
        if not os.path.exists(os.path.join(ROOT, "config", "robots", r + ".yaml")):
            raise ScenarioError(f"{path}: robots: '{r}' is not in config/robots")
    scenarios = [load_scenario(n if n.endswith(".yaml") else os.path.join(SCENARIOS, n + ".yaml"))
                 for n in spec.scenarios]
    values = {k: (v.values() if isinstance(v, Range) else list(v)) for k, v in spec.parameters.items()}
    seeds = [int(s) for s in (spec.seeds.values() if isinstance(spec.seeds, Range) else spec.seeds)]
    return spec, scenarios, values, seeds


def points(spec, scenarios, values, seeds):
    """Every combination, in a fixed order: scenario, robot, parameters (in the file's order), seed."""
    names = list(values)
    out = []
    for s in scenarios:
        for robot in spec.robots or s["robots"]:
            for combo in itertools.product(*(values[n] for n in names)):
                for seed in seeds:
                    params = dict(zip(names, combo))
                    out.append({"id": point_id(s["name"], robot, params, seed), "scenario": s["name"],
                                "scenario_path": s["path"], "robot": robot, "params": params, "seed": seed})
    return out


def point_id(scenario, robot, params, seed):
    parts = [scenario, robot] + [f"{k}={v:g}" for k, v in params.items()] + [f"seed={seed}"]
    return re.sub(r"[^A-Za-z0-9_.,=+-]", "_", ",".join(parts))


def seeded_scenario(s, world, seed):
    """The scenario and world a seed makes of them: the terrain's and the faults' random streams, the
    start (±2 cm, ±3° about where the scenario puts it) and the commands after the first (all moved
    by 0..0.1 s). The start's position: the world's, or its nominal-height marker z < 0 kept."""
    rng = random.Random(seed)
    for p in _patches(world, "rough"):
        p["rough"]["seed"] = seed
    world.setdefault("faults", {})["seed"] = seed
    start = world.setdefault("start", {})
    pos = list(start.get("position", [0.0, 0.0, -1.0]))
    pos[0] += rng.uniform(-0.02, 0.02)
    pos[1] += rng.uniform(-0.02, 0.02)
    start["position"] = pos
    start["yaw_deg"] = start.get("yaw_deg", 0.0) + rng.uniform(-3.0, 3.0)
    shift = rng.uniform(0.0, 0.1)
    for c in s["commands"][1:]:
        c["at"] = min(float(c["at"]) + shift, float(s["duration"]))
    return s, world


def prepare(point, out_dir):
    """The point's scenario and world files in its folder: the scenario's world with the point's
    parameters and seed, the scenario pointing at it."""
    with open(point["scenario_path"]) as f:
        s = yaml.safe_load(f)
    world, _ = world_of(s)
    s.pop("world_overrides", None)
    for k, v in point["params"].items():
        if PARAMETERS[k] is not None:
            PARAMETERS[k](world, v)
    _push(world, point["params"])
    s, world = seeded_scenario(s, world, point["seed"])
    os.makedirs(out_dir, exist_ok=True)
    world_file = os.path.join(out_dir, "world.yaml")
    with open(world_file, "w") as f:
        yaml.safe_dump(world, f, sort_keys=False)
    s["world"] = world_file
    s["robots"] = [point["robot"]]
    s["ci"] = []
    scenario_file = os.path.join(out_dir, point["scenario"] + ".yaml")
    with open(scenario_file, "w") as f:
        yaml.safe_dump(s, f, sort_keys=False)
    return scenario_file


def run_point(point, out_root, build_dir, retry_failed=False):
    """One point, run by tools/pronk-hil in a network namespace of its own (so that runs beside it
    cannot hear it), its result kept in out_root/ID/result.json. A result there already is the
    answer (a sweep run again resumes); one that failed is run again only with retry_failed."""
    d = os.path.join(out_root, point["id"])
    done = os.path.join(d, "result.json")
    if os.path.exists(done):
        with open(done) as f:
            r = json.load(f)
        if not (retry_failed and not r["passed"]):
            r["resumed"] = True
            return r
    r = {k: point[k] for k in ("id", "scenario", "robot", "params", "seed")}
    try:
        scenario_file = prepare(point, d)
        env = {k: v for k, v in os.environ.items() if k != "PRONK_IN_NETNS"}
        env["PRONK_BUILD_DIR"] = build_dir
        proc = subprocess.run([os.path.join(ROOT, "test", "support", "in-netns"), os.path.join(ROOT, "tools", "pronk-hil"),
                               scenario_file, "--robot", point["robot"], "--out", d, "--build", build_dir],
                              env=env, capture_output=True, text=True, timeout=3600)
        with open(os.path.join(d, "pronk-hil.log"), "w") as f:
            f.write(proc.stdout + proc.stderr)
        # The same Ctrl-C reaches pronk-hil, which may end by exit status (130, or 1 after its
        # KeyboardInterrupt) before this process hears it: that run is interrupted, not failed.
        if proc.returncode < 0 or proc.returncode == 130 or (
                proc.returncode != 0 and "KeyboardInterrupt" in (proc.stderr or "")[-4000:]):
            raise Interrupted(f"{point['id']}: pronk-hil stopped by signal or Ctrl-C (exit {proc.returncode})")
        rep_file = os.path.join(d, f"{point['scenario']}.{point['robot']}", "report.json")
        if proc.returncode not in (0, 1) or not os.path.exists(rep_file):
            tail = (proc.stderr or proc.stdout).strip().splitlines()[-1:] or ["no output"]
            raise RuntimeError(f"pronk-hil exited {proc.returncode}: {tail[0]}")
        with open(rep_file) as f:
            rep = json.load(f)
        r.update(passed=bool(rep["passed"]), error=rep.get("error"),
                 failed_checks=sorted(k for k, c in rep["checks"].items() if not c["passed"]),
                 metrics={k: v for k, v in rep["metrics"].items() if isinstance(v, (int, float)) or v is None})
    except (OSError, subprocess.SubprocessError, RuntimeError, ScenarioError, KeyError, ValueError) as e:
        r.update(passed=False, error=str(e), failed_checks=[], metrics={})
    os.makedirs(d, exist_ok=True)
    with open(done, "w") as f:
        json.dump(r, f, indent=1)
    return r


def run_local(pts, out_root, build_dir, workers, retry_failed, report):
    from concurrent.futures import ThreadPoolExecutor, as_completed
    results = []
    pool = ThreadPoolExecutor(max_workers=workers)
    try:
        futures = [pool.submit(run_point, p, out_root, build_dir, retry_failed) for p in pts]
        for fu in as_completed(futures):
            results.append(fu.result())
            report(results[-1])
    except (KeyboardInterrupt, Interrupted):
        pool.shutdown(wait=True, cancel_futures=True)  # the points under way stop with the same Ctrl-C
        raise
    pool.shutdown()
    return results


def run_dask(pts, out_root, build_dir, address, retry_failed, report):
    """On a Dask cluster: every worker needs this repository and the build at the same paths (a
    shared file system) and tools/ on its PYTHONPATH; Dask does the scheduling and carries the
    results back, with no retries (a point that fails is a result)."""
    from dask.distributed import Client, as_completed
    with Client(address) as client:
        futures = client.map(run_point, pts, out_root=out_root, build_dir=build_dir, retry_failed=retry_failed,
                             key=[f"pronk-sweep-{p['id']}" for p in pts], pure=False, retries=0)
        results = []
        for fu in as_completed(futures):
            results.append(fu.result())
            report(results[-1])
    return results


def write_table(results, names, out_root):
    """table.json and table.csv: one row per point, in the points' order (parameters, seed,
    pass/fail, failed checks, every scalar metric)."""
    rows = sorted(results, key=lambda r: r["id"])
    with open(os.path.join(out_root, "table.json"), "w") as f:
        json.dump(rows, f, indent=1)
    metrics = sorted({k for r in rows for k in r["metrics"]})
    with open(os.path.join(out_root, "table.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["scenario", "robot"] + names + ["seed", "passed", "failed_checks", "error"] + metrics)
        for r in rows:
            w.writerow([r["scenario"], r["robot"]] + [r["params"].get(n) for n in names] +
                       [r["seed"], int(r["passed"]), " ".join(r["failed_checks"]), r.get("error") or ""] +
                       [r["metrics"].get(m) for m in metrics])
    return rows


def pass_rates(rows, by):
    """{(robot, values of `by`): (passed, runs)}."""
    out = {}
    for r in rows:
        k = (r["robot"],) + tuple(r["params"].get(n) for n in by)
        p, n = out.get(k, (0, 0))
        out[k] = (p + int(r["passed"]), n + 1)
    return out


def plot(rows, names, out_root):
    """Pass rate against each parameter, one line per robot; a heat map per robot for the first two."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    d = os.path.join(out_root, "plots")
    os.makedirs(d, exist_ok=True)
    files = []
    robots = sorted({r["robot"] for r in rows})
    for n in names:
        rates = pass_rates(rows, [n])
        fig, ax = plt.subplots(figsize=(5, 3.5))
        for robot in robots:
            xs = sorted(k[1] for k in rates if k[0] == robot)
            ax.plot(xs, [100 * rates[(robot, x)][0] / rates[(robot, x)][1] for x in xs], "o-", label=robot)
        ax.set_xlabel(n)
        ax.set_ylabel("pass rate, %")
        ax.set_ylim(-5, 105)
        ax.grid(alpha=0.3)
        ax.legend()
        fig.tight_layout()
        files.append(os.path.join(d, f"pass_rate_{n}.png"))
        fig.savefig(files[-1], dpi=90)
        plt.close(fig)
    if len(names) >= 2:
        a, b = names[:2]
        rates = pass_rates(rows, [a, b])
        for robot in robots:
            xs = sorted({k[1] for k in rates if k[0] == robot})
            ys = sorted({k[2] for k in rates if k[0] == robot})
            grid = [[100 * rates[(robot, x, y)][0] / rates[(robot, x, y)][1] if (robot, x, y) in rates else float("nan")
                     for x in xs] for y in ys]
            fig, ax = plt.subplots(figsize=(5, 4))
            im = ax.imshow(grid, origin="lower", vmin=0, vmax=100, cmap="RdYlGn", aspect="auto")
            ax.set_xticks(range(len(xs)), [f"{x:g}" for x in xs])
            ax.set_yticks(range(len(ys)), [f"{y:g}" for y in ys])
            ax.set_xlabel(a)
            ax.set_ylabel(b)
            ax.set_title(f"{robot}: pass rate, %")
            fig.colorbar(im)
            fig.tight_layout()
            files.append(os.path.join(d, f"heatmap_{a}_{b}_{robot}.png"))
            fig.savefig(files[-1], dpi=90)
            plt.close(fig)
    return files


def main(argv=None):
    import argparse
    ap = argparse.ArgumentParser(prog="pronk-sweep", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sweep", help="a sweep file (config/sweeps/*.yaml)")
    ap.add_argument("--out", help="results folder (default build/sweeps/NAME)")
    ap.add_argument("--build", default=os.environ.get("PRONK_BUILD_DIR", os.path.join(ROOT, "build", "release")))
    ap.add_argument("--dask", metavar="ADDRESS", help="run on the Dask cluster whose scheduler is at ADDRESS "
                                                    "(tcp://host:8786) instead of this machine's cores")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="local runs at once (default: cores)")
    ap.add_argument("--retry-failed", action="store_true", help="run again the points that failed before")
    ap.add_argument("--list", action="store_true", help="print the points and stop")
    a = ap.parse_args(argv)
    try:
        spec, scenarios, values, seeds = load_sweep(a.sweep)
    except ScenarioError as e:
        print(f"pronk-sweep: {e}", file=sys.stderr)
        return 2
    pts = points(spec, scenarios, values, seeds)
    if a.list:
        for p in pts:
            print(p["id"])
        return 0
    out_root = os.path.abspath(a.out or os.path.join(ROOT, "build", "sweeps",
                                                     os.path.splitext(os.path.basename(a.sweep))[0]))
    os.makedirs(out_root, exist_ok=True)
    before = sum(os.path.exists(os.path.join(out_root, p["id"], "result.json")) for p in pts)
    where = f"Dask at {a.dask}" if a.dask else f"this machine, {a.workers} at once"
    print(f"pronk-sweep: {len(pts)} points, {before} done before, on {where}; results in {out_root}", flush=True)

    def report(r):
        mark = "PASS" if r["passed"] else "FAIL"
        why = r.get("error") or " ".join(r["failed_checks"])
        print(f"pronk-sweep: {mark}{' (before)' if r.get('resumed') else ''} {r['id']}{' -- ' + why if why else ''}",
              flush=True)

    try:
        if a.dask:
            results = run_dask(pts, out_root, a.build, a.dask, a.retry_failed, report)
        else:
            results = run_local(pts, out_root, a.build, a.workers, a.retry_failed, report)
    except (KeyboardInterrupt, Interrupted):
        done = sum(os.path.exists(os.path.join(out_root, p["id"], "result.json")) for p in pts)
        print(f"pronk-sweep: interrupted with {done} of {len(pts)} points done; run it again to resume", flush=True)
        return 130
    names = list(values)
    rows = write_table(results, names, out_root)
    plot(rows, names, out_root)
    passed = sum(r["passed"] for r in rows)
    errors = sum(bool(r.get("error")) and not r["metrics"] for r in rows)
    print(f"pronk-sweep: {passed} of {len(rows)} passed ({errors} could not run); table.csv, table.json and "
          f"plots/ in {out_root}")
    return 0
