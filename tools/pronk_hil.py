"""Runs HIL scenarios (config/scenarios/*.yaml): emulator and controller as two processes over CAN,
the scenario's commands sent over LCM at their simulated times, everything recorded to an LCM
log, then a JSON report per scenario and robot with its pass criteria judged (see tools/pronk-hil).
The parts are in tools/hil/: scenario (the model), runner, metrics, criteria, plots.
"""
import argparse
import json
import multiprocessing
import os
import sys
from concurrent.futures import ProcessPoolExecutor, as_completed

from hil.runner import run_one
from hil.scenario import ROOT, SCENARIOS, ScenarioError, load_scenario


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
    ap.add_argument("--controller-config", help="the robot config the controller runs with (default: the robot's own, "
                    "which the emulator always takes for the truth), e.g. one `pronk-bringup calibrate` wrote")
    ap.add_argument("--jobs", type=int, default=1, help="lockstep runs at once, each in a process of its own (default 1; "
                    "a lockstep pair keeps about one core busy, so up to the number of cores)")
    ap.add_argument("--list", action="store_true")
    a = ap.parse_args()
    if a.jobs < 1:
        ap.error("--jobs must be at least 1")
    if a.jobs > 1 and a.clock != "lockstep":
        ap.error("--jobs above 1 needs --clock lockstep: runs in real time would share the cores they time")
    if a.jobs > 1 and a.lcm_url:
        ap.error("--jobs above 1 needs an LCM URL per run: leave out --lcm-url")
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
        runs = [(s, robot) for s in scenarios for robot in s["robots"]
                if not (a.robot and robot not in a.robot) and not (a.ci and robot not in s["ci"])]
        # Each run's index gives it LCM and bus ports of its own, so runs at once do not hear each other.
        if a.jobs == 1:
            results = []
            for index, (s, robot) in enumerate(runs):
                results.append(run_reported(s, robot, a, index))
                print_result(results[-1])
        else:
            # Processes, not threads: each run's command sender keeps to the simulated clock by itself.
            ctx = multiprocessing.get_context("fork")
            with ProcessPoolExecutor(max_workers=a.jobs, mp_context=ctx) as pool:
                futures = [pool.submit(run_reported, s, robot, a, index) for index, (s, robot) in enumerate(runs)]
                for fu in as_completed(futures):
                    print_result(fu.result())
                results = [fu.result() for fu in futures]  # in the order of the runs, for the summary
        with open(os.path.join(a.out, "summary.json"), "w") as f:
            json.dump([{k: r[k] for k in ("scenario", "robot", "passed", "metrics", "checks")} for r in results], f,
                      indent=2)
        passed = sum(r["passed"] for r in results)
        print(f"pronk-hil: {passed} of {len(results)} passed; reports in {a.out}")
        return 0 if passed == len(results) else 1
    except ScenarioError as e:
        print(f"pronk-hil: {e}", file=sys.stderr)
        return 2


def run_reported(s, robot, a, index):
    try:
        return run_one(s, robot, a, index)
    except ScenarioError as e:  # this run could not be made: reported, and the suite goes on
        return {"scenario": s["name"], "robot": robot, "passed": False, "error": str(e), "checks": {}, "metrics": {},
                "wall_seconds": 0.0}


def print_result(rep):
    mark = "PASS" if rep["passed"] else "FAIL"
    fails = "; ".join(f"{k}: {v['detail']}" for k, v in rep["checks"].items() if not v["passed"])
    met = rep["metrics"]
    print(f"pronk-hil: {mark} {rep['scenario']} on {rep['robot']} ({rep['wall_seconds']} s wall): velocity RMS "
          f"{fmt(met.get('velocity_rms'))} m/s, top speed {fmt(met.get('top_speed'))} m/s, max tilt "
          f"{fmt(max(met.get('max_roll', 0), met.get('max_pitch', 0)))} rad, falls {met.get('falls')}"
          + (f" -- {fails}" if fails else "") + (f" -- {rep['error']}" if rep.get("error") else ""), flush=True)


def fmt(x):
    return "n/a" if x is None else f"{x:.3f}"


if __name__ == "__main__":
    sys.exit(main())
