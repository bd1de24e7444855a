#!/usr/bin/env python3
"""Ten minutes of real time (label slow): pronk-emulator and pronk-controller both on the wall
clock at 1 kHz over the userspace bus, the robot standing, telemetry on. The controller's
resident size is sampled every 10 s; after the first minute it must not grow (64 KiB slack for
the kernel's accounting). Its timing summary is printed. Runs inside test/support/in-netns.

usage: test_memory_flat.py <tools dir> <source dir> [seconds]
"""
import ctypes
import signal
import subprocess
import sys
import time

tools, src = sys.argv[1:3]
seconds = float(sys.argv[3]) if len(sys.argv) > 3 else 600.0
robot = f"{src}/config/robots/a30.yaml"
BUS = "udp:239.74.163.2:24100"
URL = "udpm://239.255.76.67:7685?ttl=0"

def die_with_this_test():
    """In the child: SIGKILL when this script dies (a ctest timeout), so nothing is left running."""
    ctypes.CDLL("libc.so.6").prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG


emu = subprocess.Popen([f"{tools}/pronk-emulator", robot, "--world", f"{src}/config/worlds/flat_lying.yaml",
                        "--bus", BUS, "--clock", "realtime", "--lcm", URL], stdout=subprocess.PIPE, text=True,
                       preexec_fn=die_with_this_test)
assert "ready" in emu.stdout.readline()
ctl = subprocess.Popen([f"{tools}/pronk-controller", robot, "--bus", BUS, "--clock", "realtime", "--lcm", URL,
                        "--stand", "--duration", str(seconds)], stdout=subprocess.PIPE, text=True,
                       preexec_fn=die_with_this_test)
assert "running" in ctl.stdout.readline()


def rss_kib(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return -1


samples = []
start = time.time()
try:
    while ctl.poll() is None and time.time() - start < seconds - 1:
        samples.append((time.time() - start, rss_kib(ctl.pid)))
        time.sleep(10)
    out = ctl.communicate(timeout=120)[0]
finally:
    ctl.kill() if ctl.poll() is None else None
    emu.terminate()
    emu.communicate(timeout=60)
print(out)
print("resident KiB over time:", samples)
settled = [r for t, r in samples if t >= 60]
assert ctl.returncode == 0, ctl.returncode
assert len(settled) >= 2, samples
growth = max(settled) - settled[0]
print(f"growth after the first minute: {growth} KiB")
assert growth <= 64, growth
