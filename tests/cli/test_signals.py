"""A run stopped by SIGTERM or Ctrl-C leaves nothing beside its output: no run folder, no
hidden scratch folder (``.NAME.xxxxxxxx``), and says so in one line."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest
from conftest import SCENARIOS

#: How long to wait for the run to start writing (imports, model, linearisation) and to end
#: after the signal (one chunk of steps, then the cleanup).
START_TIMEOUT_S = 60.0
STOP_TIMEOUT_S = 30.0
#: Enough dwells that the run is still stepping when the signal comes (about a minute).
LONG_RUN = ["--set", "analysis.frequencies_hz={spacing: log, start_hz: 1.0, stop_hz: 200.0, "
            "count: 2000}"]


@pytest.mark.parametrize("signum,code,line", [
    (signal.SIGTERM, 128 + signal.SIGTERM, "satsim run: terminated (SIGTERM)"),
    (signal.SIGINT, 130, "satsim run: interrupted"),
], ids=["SIGTERM", "SIGINT"])
def test_signal_removes_the_scratch_folder(tmp_path, signum, code, line):
    out = tmp_path / "run"
    proc = subprocess.Popen(
        [sys.executable, "-m", "satsim", "run", str(SCENARIOS / "lumped_2stage.yaml"),
         "--out", str(out), "--quiet", *LONG_RUN],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
        # A pytest-xdist worker ignores SIGINT and a child inherits that (Python then installs
        # no KeyboardInterrupt handler): the run starts with the default, as from a shell.
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        deadline = time.monotonic() + START_TIMEOUT_S
        while not list(tmp_path.glob(".run.*")):
            assert proc.poll() is None, proc.communicate()
            assert time.monotonic() < deadline, "no scratch folder appeared"
            time.sleep(0.05)
        time.sleep(0.5)  # into the stepping
        proc.send_signal(signum)
        _, err = proc.communicate(timeout=STOP_TIMEOUT_S)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == code, err
    assert err.strip().splitlines() == [line]
    assert list(tmp_path.iterdir()) == [], list(tmp_path.iterdir())
