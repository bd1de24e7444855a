#!/usr/bin/env python3
"""tools/bench-compare: one build against itself (every ratio near 1, every benchmark in the table
and the JSON), and bad arguments (exit 2, one message, nothing run).

usage: test_bench_compare.py <source dir> <build dir>
"""
import json
import os
import subprocess
import sys
import tempfile

src, build = sys.argv[1:3]
tool = os.path.join(src, "tools", "bench-compare")
failures = []

for bad in (["--rounds", "0"], ["--filter", "("], ["--programs", "bench_nope"], ["--min-time", "-1"]):
    r = subprocess.run([tool, build, build, *bad], capture_output=True, text=True, timeout=60)
    if r.returncode != 2 or "bench-compare: error" not in r.stderr:
        failures.append(f"{' '.join(bad)}: rc {r.returncode}, {r.stderr.strip()[-200:]!r}")
r = subprocess.run([tool, "/nonexistent", build], capture_output=True, text=True, timeout=60)
if r.returncode != 2:
    failures.append(f"a missing build: rc {r.returncode}")

with tempfile.TemporaryDirectory() as d:
    out = os.path.join(d, "compare.json")
    r = subprocess.run([tool, build, build, "--programs", "bench_model", "--rounds", "2", "--repetitions", "2",
                        "--min-time", "0.02", "--json", out], capture_output=True, text=True, timeout=600)
    if r.returncode != 0:
        failures.append(f"self-comparison: rc {r.returncode}, {r.stderr.strip()[-300:]!r}")
    else:
        table = json.load(open(out))["benchmarks"]
        listed = subprocess.run([os.path.join(build, "test", "bench_model"), "--benchmark_list_tests"],
                                capture_output=True, text=True, timeout=60).stdout.split()
        if sorted(row["benchmark"] for row in table) != sorted(listed):
            failures.append(f"benchmarks compared {[row['benchmark'] for row in table]}, listed {listed}")
        for row in table:
            q = row["time_ns"]["ratio"]
            # The same program twice: anything far from 1 is the script pairing the wrong numbers.
            if q is None or not 0.25 < q < 4.0:
                failures.append(f"{row['benchmark']}: ratio {q} of a build against itself")
            if row["benchmark"][:40] not in r.stdout:
                failures.append(f"{row['benchmark']} missing from the printed table")

for f in failures:
    print("FAIL", f)
sys.exit(1 if failures else 0)
