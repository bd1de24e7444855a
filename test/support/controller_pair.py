"""For the process-level tests: pronk-emulator and pronk-controller started as two processes over
CAN (lockstep), both killed if the test dies, and an LCM listener that follows the controller's
PRONK_SAFETY and PRONK_STATE. The tests run inside test/support/in-netns."""
import ctypes
import signal
import subprocess
import sys
import time


def die_with_this_test():
    """In the child: SIGKILL when the test dies (a ctest timeout), so nothing is left running."""
    ctypes.CDLL("libc.so.6").prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG


class ControllerPair:
    def __init__(self, tools, src, build, url, bus, emulator_lcm=None, robot="a30"):
        sys.path.insert(0, f"{build}/firmware_if/lcm_gen/python")
        import lcm
        from pronk_lcm import command_t, controller_state_t, safety_event_t
        self.command_t = command_t
        self.tools, self.url = tools, url
        self.events, self.states = [], []
        self.lc = lcm.LCM(url)
        self.lc.subscribe("PRONK_SAFETY", lambda c, d: self.events.append(safety_event_t.decode(d)))
        self.lc.subscribe("PRONK_STATE", lambda c, d: self.states.append(controller_state_t.decode(d)))
        cfg = f"{src}/config/robots/{robot}.yaml"
        self.emu = subprocess.Popen([f"{tools}/pronk-emulator", cfg, "--bus", bus, "--clock", "lockstep", "--lcm",
                                     emulator_lcm or "none", "--idle-timeout", "30"], stdout=subprocess.PIPE,
                                    stderr=subprocess.PIPE, text=True, preexec_fn=die_with_this_test)
        assert "ready" in self.emu.stdout.readline()
        self.ctl = subprocess.Popen([f"{tools}/pronk-controller", cfg, "--bus", bus, "--clock", "lockstep", "--lcm",
                                     url, "--gaits", f"{src}/config/gaits.yaml", "--decimation", "50"],
                                    stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                    preexec_fn=die_with_this_test)
        assert "running" in self.ctl.stdout.readline()

    def pump(self, seconds):
        end = time.time() + seconds
        while time.time() < end:
            self.lc.handle_timeout(20)

    def wait_for(self, mode, seconds=30):
        end = time.time() + seconds
        while time.time() < end:
            self.lc.handle_timeout(20)
            if self.events and self.events[-1].to_mode == mode:
                return self.events[-1]
        raise AssertionError(f"no transition to {mode}; events: {self.transitions()}")

    def transitions(self):
        return [(e.to_mode, e.reason) for e in self.events]

    def command(self, **fields):
        """A fresh command_t (now, sequence from the clock, no gait) with `fields` set, encoded."""
        m = self.command_t()
        m.utime = int(time.time() * 1e6)
        m.sequence = m.utime
        m.gait = ""
        for k, v in fields.items():
            setattr(m, k, v)
        return m.encode()

    def pronkctl(self, *args, expect=0):
        """Runs pronkctl on the pair's URL; asserts its exit code; returns stdout + stderr."""
        r = subprocess.run([f"{self.tools}/pronkctl", "--lcm", self.url, *args], capture_output=True, text=True,
                           timeout=60)
        assert r.returncode == expect, f"pronkctl {' '.join(args)}: exit {r.returncode}, not {expect}:\n{r.stdout}{r.stderr}"
        return r.stdout + r.stderr

    def stop(self):
        """Ends both; returns (controller stdout, controller stderr, emulator stderr)."""
        self.ctl.terminate()
        out, ctl_err = self.ctl.communicate(timeout=60)
        self.emu.terminate()
        _, emu_err = self.emu.communicate(timeout=60)
        return out, ctl_err, emu_err
