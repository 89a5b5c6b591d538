"""Stopping a run's children: a recorder finalising its bag is not killed while it works; a hung one is."""

from __future__ import annotations

import subprocess
import sys
import time

from hydraulic_loading.runs.launch import Child, GraphRun

# on SIGINT: work (CPU) for 3 s, then exit 0 (a recorder finalising a long run's bag)
FINALISING = """
import signal, sys, time
done = []
signal.signal(signal.SIGINT, lambda *a: done.append(1))
while not done:
    time.sleep(0.01)
end = time.monotonic() + 3.0
while time.monotonic() < end:
    pass
sys.exit(0)
"""
HUNG = "import signal, time\nsignal.signal(signal.SIGINT, signal.SIG_IGN)\ntime.sleep(60)\n"


def _child(tmp_path, name: str, code: str) -> Child:
    log = tmp_path / f"{name}.log"
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=log.open("w"), stderr=subprocess.STDOUT)
    time.sleep(0.5)  # its handler is in place
    return Child(name, proc, log)


def test_a_recorder_that_works_is_waited_for_past_the_timeout(tmp_path):
    run = GraphRun([_child(tmp_path, "bag_recorder", FINALISING)])
    said: list[str] = []
    t0 = time.monotonic()
    run.stop(timeout=1.0, progress=said.append)
    assert run.exit_codes["bag_recorder"] == 0 and time.monotonic() - t0 > 2.5


def test_a_hung_recorder_is_killed_after_the_timeout_without_progress(tmp_path):
    run = GraphRun([_child(tmp_path, "bag_recorder", HUNG)])
    t0 = time.monotonic()
    run.stop(timeout=1.0)
    assert run.exit_codes["bag_recorder"] == -9 and time.monotonic() - t0 < 10.0
