"""Ctrl-C: a run from Python that gets SIGINT stops at the end of a generation with a
checkpoint and an "interrupted" summary, as `crumble run` does, raises KeyboardInterrupt
(which ends the script), and `crumble.resume` finishes it with the same files as a run that
was never interrupted.

Independent oracle: the uninterrupted run (generation by generation from the seed, no
checkpoint in between); the interrupted-and-resumed one must equal it to the byte (timing
fields aside). The signal is a real SIGINT sent to a separate Python process, as a
terminal's Ctrl-C or a notebook's "interrupt kernel" sends it.
"""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time

import crumble
from conftest import SCENES, assert_same_tree

# Long enough (a few seconds) that the signal lands mid-run, short enough for CI.
SETS = ["particles=262144", "width=512", "generations=150"]
# Rows of generations.csv (header and generation 0 included) before the signal is sent.
ROWS_BEFORE_SIGNAL = 4
# Bounds on waiting for the child (a loaded CI machine is slow; never a pass criterion).
START_TIMEOUT_S = 120
STOP_TIMEOUT_S = 120

SCRIPT = """
import sys, crumble
s = crumble.Scene.from_file(sys.argv[1]).with_overrides(*sys.argv[3:])
try:
    crumble.run(s, out=sys.argv[2], progress=False)
    print("finished")
except KeyboardInterrupt as stop:
    # A notebook's next cell: the interrupt flag was cleared, this run goes on.
    small = s.with_overrides("particles=4096", "width=64", "generations=5")
    after = crumble.run(small, out=sys.argv[2] + "_next", progress=False)
    print("next run:", after.summary["status"])
    raise
"""


def rows(path):
    try:
        return path.read_text().count("\n")
    except FileNotFoundError:
        return 0


def test_sigint_checkpoints_and_resume_finishes_identically(tmp_path):
    out = tmp_path / "interrupted"
    child = subprocess.Popen(
        [sys.executable, "-c", SCRIPT, str(SCENES / "lattice.ron"), str(out), *SETS],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    t0 = time.monotonic()
    while rows(out / "generations.csv") < ROWS_BEFORE_SIGNAL:
        assert child.poll() is None, f"the run ended before the signal: {child.communicate()}"
        assert time.monotonic() - t0 < START_TIMEOUT_S, "the run did not start"
        time.sleep(0.01)
    child.send_signal(signal.SIGINT)
    stdout, stderr = child.communicate(timeout=STOP_TIMEOUT_S)
    # KeyboardInterrupt reached the script (uncaught, Python ends by SIGINT) with the
    # run's message; the run did not finish.
    assert "finished" not in stdout.splitlines()
    assert "next run: finished" in stdout, (stdout, stderr)
    assert "KeyboardInterrupt" in stderr and "checkpoint written" in stderr, stderr
    assert child.returncode == -signal.SIGINT, (child.returncode, stderr)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "interrupted" and summary["signal"] == "SIGINT"
    g = summary["generation"]
    assert 1 <= g < 150
    assert (out / "checkpoint.bin").exists()
    assert f"after generation {g}" in stderr

    # Resumed on one worker thread (the interrupted run had all cores): the files do not
    # depend on it, and the resumed run's summary records the count asked for.
    rd = crumble.resume(out, progress=False, threads=1)
    assert rd.summary["status"] == "finished"
    assert rd.summary["timing"]["threads"] == 1
    assert not (out / "checkpoint.bin").exists()
    assert len(rd.generations) == 151

    whole = tmp_path / "whole"
    crumble.run(crumble.Scene.from_file(SCENES / "lattice.ron").with_overrides(*SETS),
                out=whole, progress=False)
    assert_same_tree(whole, out)
