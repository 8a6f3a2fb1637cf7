"""No input ends in a traceback (issue 31): mutated shipped scenarios through ``satsim validate``
in process, drawn by hypothesis; every case is valid (exit 0), refused naming its fields
(exit 2) or a numerical failure in one line (exit 3). The subprocess run of the same
mutations, as a user hits them: tests/cli/fuzz_validate.py (docs/tests.md)."""

from __future__ import annotations

import contextlib
import io
import tempfile
from pathlib import Path

import pytest
import scenario_mutations as mut
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from satsim.cli import main

#: Cases drawn in the suite (the issue asks for at least 1000 within two minutes).
CASES = 1000
BASES = {p.name: mut.base_raw(p, coarse=True) for p in mut.SHIPPED}
CASE_FILE = Path(tempfile.mkdtemp(prefix="satsim_fuzz_")) / "case.yaml"


def validate_in_process(argv: list[str]) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main(argv)
    return rc, out.getvalue(), err.getvalue()


def check_outcome(rc: int, out: str, err: str, what: str) -> None:
    """Exit 0 with the ok line, 2 with problems each naming a key path, or 3 in one line."""
    lines = err.strip().splitlines()
    assert rc in (0, 2, 3), f"{what}: exit {rc}\n{err}"
    if rc == 0:
        assert ": ok (" in out, what
        return
    assert lines and lines[0].startswith("satsim validate: error: "), f"{what}: {err}"
    if rc == 3:
        assert len(lines) == 1 and " failed: " in lines[0], f"{what}: {err}"
    else:
        body = [lines[0].removeprefix("satsim validate: error: "), *lines[1:]]
        assert all(": " in line for line in body), f"{what}: {err}"


@pytest.mark.slow
@settings(max_examples=CASES, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(name=st.sampled_from(sorted(BASES)), rng=st.randoms(use_true_random=False))
def test_no_mutated_scenario_ends_in_a_traceback(name, rng):
    data, done = mut.mutate(BASES[name], rng, cheap=True)
    mut.write_case(data, CASE_FILE)
    rc, out, err = validate_in_process(["validate", str(CASE_FILE)])
    check_outcome(rc, out, err, f"{name} with {'; '.join(done)}")


#: The three classes of issue 31 and what the fuzzing found, kept as plain cases:
#: (scenario, overrides, exit code, words the message must hold).
FOUND = [
    ("lumped_3stage_z.yaml", ["model.chain.1.mass=1e30"], 2,
     ["model.chain[1].mass", "1e+30 kg", "plausible range", "allow_implausible"]),
    ("lumped_3stage_z.yaml", ["model.chain.1.mass=1e30", "allow_implausible=true"], 3,
     ["time step limit failed", "model.chain[1].mass = 1e+30 kg"]),
    ("cube_elastic.yaml", ["model.cube.size=1e300"], 2, ["model.cube.size", "1e+300 m"]),
    ("plate_elastic.yaml", ["model.plate.damping.ratio=1e30"], 2,
     ["model.plate.damping.ratio", "damping ratio"]),
    ("lumped_2stage.yaml", ["model.chain.0.damping=1e30"], 2,
     ["model.chain[0].damping", "N s/m"]),
]


@pytest.mark.parametrize("name, overrides, code, words", FOUND,
                         ids=[f"{n}:{' '.join(o)}" for n, o, _, _ in FOUND])
def test_found_cases_end_in_one_clear_message(name, overrides, code, words):
    argv = ["validate", str(mut.SCENARIOS / name)]
    for o in overrides:
        argv += ["--set", o]
    rc, out, err = validate_in_process(argv)
    check_outcome(rc, out, err, f"{name} {overrides}")
    assert rc == code, err
    for w in words:
        assert w in err, (w, err)


def test_a_numerical_failure_in_run_writes_nothing(tmp_path, capsys):
    out = tmp_path / "runs" / "x"
    rc = main(["run", str(mut.SCENARIOS / "lumped_3stage_z.yaml"), "--out", str(out), "--quiet",
               "--set", "model.chain.1.mass=1e30", "--set", "allow_implausible=true"])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 3 and len(err) == 1 and "failed: " in err[0], err
    assert "model.chain[1].mass = 1e+30 kg" in err[0]
    assert not out.exists() and not [p for p in tmp_path.rglob("*") if p.is_file()]
