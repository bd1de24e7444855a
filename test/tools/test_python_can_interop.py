#!/usr/bin/env python3
"""python-can and a Pronk node on the userspace bus, both ways.

python-can's own udp_multicast bus sends MIT-mode commands, packed here by hand from the
protocol's bit layout (an implementation independent of Pronk's codec), to can_echo_node; the
node's replies come back through python-can and are unpacked by hand too.

usage: test_python_can_interop.py <can_echo_node>   (inside test/support/in-netns)
"""
import subprocess
import sys

import can

node_exe = sys.argv[1]
PORT = 23300
# ak80-9: p ±12.5 rad, v ±50 rad/s, kp 0..500, kd 0..5, t ±18 N·m
P, V, KP, KD, T = (-12.5, 12.5), (-50.0, 50.0), (0.0, 500.0), (0.0, 5.0), (-18.0, 18.0)


def to_uint(x, r, bits):
    x = min(max(x, r[0]), r[1])
    return int(round((x - r[0]) * ((1 << bits) - 1) / (r[1] - r[0])))


def from_uint(u, r, bits):
    return u * (r[1] - r[0]) / ((1 << bits) - 1) + r[0]


def pack_command(p, v, kp, kd, t):
    p, v, kp, kd, t = (to_uint(p, P, 16), to_uint(v, V, 12), to_uint(kp, KP, 12), to_uint(kd, KD, 12),
                       to_uint(t, T, 12))
    return bytes([p >> 8, p & 0xFF, v >> 4, ((v & 0xF) << 4) | (kp >> 8), kp & 0xFF, kd >> 4,
                  ((kd & 0xF) << 4) | (t >> 8), t & 0xFF])


def unpack_reply(d):
    return (d[0], from_uint((d[1] << 8) | d[2], P, 16), from_uint((d[3] << 4) | (d[4] >> 4), V, 12),
            from_uint(((d[4] & 0xF) << 8) | d[5], T, 12))


node = subprocess.Popen([node_exe, f"udp:239.74.163.2:{PORT}", "--model", "ak80-9", "--seconds", "30"],
                        stdout=subprocess.PIPE, text=True)
failures = 0
try:
    assert node.stdout.readline().startswith("ready"), "node did not start"
    with can.Bus(interface="udp_multicast", channel="239.74.163.2", port=PORT, hop_limit=0) as bus:
        cases = [(1, 0.5, -3.0, 10.0, 0.2, 1.0), (2, -7.25, 20.0, 0.0, 1.0, -9.5), (3, 12.0, -49.0, 500.0, 5.0, 17.9)]
        for motor, p, v, kp, kd, t in cases:
            bus.send(can.Message(arbitration_id=motor, data=pack_command(p, v, kp, kd, t), is_extended_id=False))
            reply = None
            while True:  # python-can hears its own datagrams too; skip them
                msg = bus.recv(timeout=5.0)
                if msg is None or msg.arbitration_id == 0:
                    reply = msg
                    break
            if reply is None:
                print(f"FAIL: no reply from motor {motor}")
                failures += 1
                continue
            mid, rp, rv, rt = unpack_reply(reply.data)
            ok = (reply.dlc == 6 and mid == motor and abs(rp - p) < 25 / 65535 and abs(rv - v) < 100 / 4095
                  and abs(rt - t) < 36 / 4095)
            print(f"{'ok' if ok else 'FAIL'}: motor {mid} replied p={rp:.5f} v={rv:.4f} t={rt:.4f} "
                  f"to p={p} v={v} t={t}")
            failures += 0 if ok else 1
finally:
    node.terminate()
    node.wait(timeout=10)
print(f"{len(cases) - failures} passed, {failures} failed")
sys.exit(1 if failures else 0)
