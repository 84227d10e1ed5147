"""Ctrl-C: SIGINT during a long simulate() or mc() raises KeyboardInterrupt within about a second
(the call polls Python's signal handlers; the GIL is released meanwhile). Each case runs in its
own /usr/bin/python3 process, every wait bounded, so a hang fails the test instead of blocking."""
import os
import select
import signal
import subprocess
import time

import pytest

from conftest import ROOT

INPUT = {"simulate": str(ROOT / "assets" / "scenarios" / "wheels_pyramid.toml"),
         "mc": str(ROOT / "assets" / "scenarios" / "paper_mc.toml")}

# The child prints "start" right before the long call, then "interrupted SECONDS" from its
# KeyboardInterrupt handler (SECONDS: from the signal to the exception) and whether the module
# still works afterwards; it exits 3 if the call ever returns.
CHILD = r"""
import sys
import marsadcs
call = sys.argv[1]
print("start", flush=True)
try:
    if call == "simulate":
        # Four reaction wheels, 4.3 million steps: several seconds on any machine, well beyond
        # the second the test waits.
        marsadcs.simulate(marsadcs.Scenario.load(sys.argv[2]), case="mission", dt=0.0015)
    else:
        marsadcs.mc(sys.argv[2], runs=100000, seed=1, jobs=2)
except KeyboardInterrupt:
    print("interrupted", flush=True)
    # The module is usable afterwards (mc: the stop flag is down again).
    if call == "simulate":
        ok = len(marsadcs.simulate(marsadcs.Scenario.paper(), case="sun", duration=5.0)) == 6
    else:
        ok = len(marsadcs.mc(sys.argv[2], runs=2, seed=1).runs["run"]) == 2
    print("usable" if ok else "broken", flush=True)
    sys.exit(0)
print("returned", flush=True)
sys.exit(3)
"""


def read_until(p, buf, text, deadline):
    """The child's stdout so far once it holds text; fails at deadline (monotonic) or its exit."""
    fd = p.stdout.fileno()
    while text not in buf:
        left = deadline - time.monotonic()
        assert left > 0, f"no {text!r} in time: {buf!r}"
        ready, _, _ = select.select([fd], [], [], left)
        if ready:
            chunk = os.read(fd, 4096).decode()
            assert chunk, f"the child ended without {text!r}: {buf!r} {p.stderr.read()!r}"
            buf += chunk
    return buf


@pytest.mark.parametrize("call", ["simulate", "mc"])
def test_sigint_raises_keyboard_interrupt_within_a_second(call):
    env = dict(os.environ, PYTHONPATH=str(ROOT / "build" / "python"))
    p = subprocess.Popen(["/usr/bin/python3", "-c", CHILD, call, INPUT[call]], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, env=env)
    try:
        out = read_until(p, "", "start\n", time.monotonic() + 30.0)  # import and set-up
        time.sleep(1.0)  # well inside the long call
        assert p.poll() is None, "the call ended by itself before the signal"
        sent = time.monotonic()
        p.send_signal(signal.SIGINT)
        out = read_until(p, out, "interrupted\n", sent + 3.0)
        assert time.monotonic() - sent < 1.5  # within about a second
        rest, err = (b.decode() for b in p.communicate(timeout=30))
        assert p.returncode == 0, (p.returncode, out + rest, err)
        assert (out + rest).split() == ["start", "interrupted", "usable"], (out + rest, err)
    finally:
        if p.poll() is None:
            p.kill()
            p.communicate(timeout=10)
