#!/usr/bin/env python3
"""The Java types that lcm-spy loads (tools/lcm-spy's class path) carry the same fingerprints as
the Python (and C++) types the processes publish with, for every .lcm file: so lcm-spy decodes
every channel. Also: each Python type decodes what it encodes.

usage: test_lcm_jar.py <source dir> <build dir>
"""
import glob
import os
import subprocess
import sys

src, build = sys.argv[1:3]
sys.path.insert(0, f"{build}/firmware_if/lcm_gen/python")
import pronk_lcm  # noqa: E402

names = sorted(os.path.basename(p)[:-4] for p in glob.glob(f"{src}/firmware_if/lcm/*.lcm"))
assert len(names) >= 6, names
env = dict(os.environ, PRONK_BUILD_DIR=build)
cp = subprocess.run([f"{src}/tools/lcm-spy", "--classpath"], capture_output=True, text=True, env=env, check=True)
classpath = cp.stdout.strip()
out = subprocess.run(["java", "-cp", classpath, f"{src}/test/tools/LcmJarCheck.java"] +
                     [f"pronk_lcm.{n}" for n in names], capture_output=True, text=True, timeout=300)
assert out.returncode == 0, out.stderr
java = {line.split()[0]: int(line.split()[1]) for line in out.stdout.splitlines()}
for n in names:
    t = getattr(pronk_lcm, n)
    py = t._get_packed_fingerprint()
    jv = java[f"pronk_lcm.{n}"] & 0xFFFFFFFFFFFFFFFF
    assert int.from_bytes(py, "big") == jv, (n, py.hex(), hex(jv))
    # A default message decodes (boolean arrays come back as iterators: lcm-gen's Python).
    t.decode(t().encode())
print("ok:", ", ".join(names))
