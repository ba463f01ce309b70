"""Ctrl-C during a long simulate raises KeyboardInterrupt in Python, promptly, and the
interpreter lives on (the library's own signal handler, which ends the process, is installed
only when an output set is written, which simulate never does)."""

import os
import signal
import subprocess
import sys
import time

CHILD = r"""
import sys, time
import mecanum
# 1e8 RK4 steps of the paper's circle, metrics only: about 20 s of work.
text = '[robot]\npreset = "paper"\n[trajectory]\n[simulation]\nduration = 1e5\nsettling_time = 0\n'
print("running", flush=True)
start = time.monotonic()
try:
    mecanum.simulate_toml(text, "long.toml", log=False)
except KeyboardInterrupt:
    print(f"interrupted after {time.monotonic() - start:.3f} s", flush=True)
else:
    print("finished", flush=True)
    sys.exit(1)
# The interpreter and the package still work.
k, s, e = mecanum.lqr([[0, 1], [0, 0]], [[0], [1]], [[1, 0], [0, 1]], 1)
print("alive", round(float(k[0, 0]), 12), flush=True)
"""


def test_ctrl_c_raises_keyboard_interrupt_and_the_interpreter_lives_on():
    child = subprocess.Popen(
        [sys.executable, "-c", CHILD],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert child.stdout.readline().strip() == "running"
        time.sleep(1.0)  # well inside the run
        sent = time.monotonic()
        os.kill(child.pid, signal.SIGINT)
        out, err = child.communicate(timeout=30)
        reacted = time.monotonic() - sent
    finally:
        child.kill()
    assert child.returncode == 0, err
    lines = out.splitlines()
    assert lines[0].startswith("interrupted after "), out
    assert lines[1] == "alive 1.0", out
    # Stopped within the poll interval (50 ms) plus start-up slack, not after the whole run.
    assert reacted < 3.0, reacted
