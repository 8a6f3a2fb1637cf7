"""Progress bars read right: whole units of what each stage works through, the stage's name,
a remaining time that is never negative (issue 14, item 6)."""

from __future__ import annotations

import io
import re

import pytest
from conftest import SCENARIOS

from satsim.cli import main
from satsim.outputs.progress import StageBars, format_amount, whole_units

#: A counted stage's line: "<prefix>: <stage>: NN%|<bar>| <done>/<total> <unit> [mm:ss<mm:ss]",
#: done and total whole numbers or tenths (the remaining time "?" before the first update);
#: an uncounted one: "<prefix>: <stage> [mm:ss]".
COUNTED = re.compile(r"^(?P<desc>.+?): +\d+%\|[^|]*\| (?P<n>\d+(\.\d)?)/(?P<total>\d+(\.\d)?) "
                     r"(?P<unit>[a-z ]+) \[\d\d:\d\d<(\d\d:\d\d|\?)\]$")
OPEN = re.compile(r"^(?P<desc>.+) \[\d\d:\d\d\]$")


def _lines(text: str) -> list[str]:
    return [ln.strip() for ln in re.split(r"[\r\n]", text) if ln.strip()]


def test_amounts_are_whole_units():
    assert format_amount(136.0, 1.0) == "136"
    assert format_amount(6.000000000000001, 0.1) == "6.0"
    assert whole_units(sum([0.1] * 60), 0.1) == 60  # 5.999999999999998 s is 60 tenths
    assert whole_units(0.0999, 0.1) == 0


def test_a_stage_counts_whole_units_and_stops_at_its_total():
    out = io.StringIO()
    bars = StageBars("job", file=out)
    bars.stage("time stepping", 6.0, "s simulated", resolution=0.1)
    for _ in range(70):  # round-off and overshoot: 7 s of 0.1 s steps on a 6 s stage
        bars.advance(0.1)
    bars.stage("linear predictions", 400, "windows")
    for _ in range(136):
        bars.advance(1.0 / 0.68 / 2)  # fractional amounts: whole windows shown
    bars.close()
    lines = _lines(out.getvalue())
    stepping = [COUNTED.match(ln) for ln in lines if ln.startswith("job: time stepping")]
    assert stepping and all(stepping), lines
    assert {m["total"] for m in stepping} == {"6.0"}
    assert stepping[-1]["n"] == "6.0"
    windows = [COUNTED.match(ln) for ln in lines if ln.startswith("job: linear predictions")]
    assert all(windows) and {m["total"] for m in windows} == {"400"}
    assert windows[-1]["n"] == "100"  # 136 x 0.735 = 100.0 windows
    assert not any("<-" in ln for ln in lines)


@pytest.mark.parametrize("method,stages", [
    ("multisine", ["linearising", "linearised FRF", "multisine drive, 54 lines"]),
    ("sine_dwell", ["linearising", "linearised FRF", "sine dwells, 4 lines"]),
])
def test_run_shows_each_stage(tmp_path, capsys, method, stages):
    freqs = ("{spacing: log, start_hz: 1.0, stop_hz: 200.0, count: 80}" if method == "multisine"
             else "[5.0, 20.0, 50.0, 150.0]")
    assert main(["run", str(SCENARIOS / "lumped_2stage.yaml"), "--out", str(tmp_path / "r"),
                 "--set", f"analysis.method={method}",
                 "--set", f"analysis.frequencies_hz={freqs}"]) == 0
    lines = [ln for ln in _lines(capsys.readouterr().err) if not ln.startswith("wrote ")]
    seen = []
    for ln in lines:
        m = COUNTED.match(ln) or OPEN.match(ln)
        assert m, ln
        name = m["desc"].removeprefix("lumped_2stage: ")
        if not seen or seen[-1] != name:
            seen.append(name)
        if "n" in m.groupdict() and m["n"] is not None:
            assert float(m["n"]) <= float(m["total"]), ln
    assert seen == stages
    last = {COUNTED.match(ln)["desc"]: COUNTED.match(ln) for ln in lines if COUNTED.match(ln)}
    assert all(m["n"] == m["total"] for m in last.values()), last
