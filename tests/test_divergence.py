"""A diverging simulation stops with a message naming the element, the step and the fix."""

from __future__ import annotations

from conftest import SCENARIOS

from satsim.cli import main


def test_explicit_step_too_large_names_dof_and_limit(tmp_path, capsys):
    # The 3-stage chain's plate mode (87.7 Hz) under Euler needs h < 2/omega = 3.6 ms.
    out = tmp_path / "run"
    code = main(["run", str(SCENARIOS / "lumped_3stage_y.yaml"), "--out", str(out), "--quiet",
                 "--set", "analysis.integrator=Euler", "--set", "analysis.timestep_s=0.005",
                 "--set", "analysis.frequencies_hz=[1.0, 2.0]"])
    err = capsys.readouterr().err
    assert code == 3, err
    assert "simulation diverged (sine dwell at 1 Hz) at step" in err
    assert "joint 'plate_slide', body 'plate'" in err
    assert "analysis.timestep_s < 2/omega_max = 0.00363 s" in err
    assert not out.exists() and not list(tmp_path.iterdir())
