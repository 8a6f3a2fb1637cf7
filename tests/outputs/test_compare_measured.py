"""satsim compare RUN_DIR MEASURED: correlation with a synthetic measurement.

The "measurement" is the exact lumped chain (satsim.theory.chain, numpy only, no MuJoCo) with
every stiffness scaled by s^2 and every damping by s: then H_s(f) = H(f / s) exactly (same
damping ratios, every natural frequency times s), so the expected peak shift is (s - 1) and
the expected FRAC follows from the exact curves alone. Multiplicative complex noise is added,
on a grid of its own.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest
import pyuff
import yaml

from satsim.analysis import correlation
from satsim.cli import main
from satsim.outputs.frf.uff import CHANNELS_CSV
from satsim.theory.chain import chain_response

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "scenarios" / "lumped_2stage.yaml"
#: Run grid: 1-120 Hz every 0.25 Hz (the 52 Hz mode's half-power band, 3.3 Hz, is resolved).
RUN_GRID = "analysis.frequencies_hz={spacing: linear, start_hz: 1.0, stop_hz: 120.0, count: 477}"
#: Measured grid: 4-100 Hz every 0.1 Hz, a band inside the run's.
MEASURED_HZ = np.round(np.arange(4.0, 100.0 + 1e-9, 0.1), 10)
#: Relative noise (complex, seeded) on the measurement.
NOISE = 0.01
#: 1 % noise gives |dB| errors of ~0.087 dB rms; their mean stays well below this.
NOISE_DB_BOUND = 0.2
#: FRAC of a noisy copy: 1 - ~NOISE^2 / 2 per point; 1e-3 leaves room.
FRAC_CLEAN_BOUND = 1 - 1e-3
#: Peak frequency: the parabola fit over the top 0.5 dB of each peak on the 0.25 Hz / 0.1 Hz
#: grids with 1 % noise; 0.15 percentage points on a 3 % shift (measured: < 0.05).
SHIFT_TOL_PERCENT = 0.15
#: FRAC from noisy interpolated data vs the exact curves' FRAC on the run grid.
FRAC_TOL = 0.01


def chain():
    sc = yaml.safe_load(SCENARIO.read_text())["model"]["chain"]
    return ([s["mass"] for s in sc], [s["stiffness"] for s in sc], [s["damping"] for s in sc],
            [s["name"] for s in sc])


def exact(freqs_hz: np.ndarray, shift: float = 1.0) -> dict[str, np.ndarray]:
    """The chain's outputs by satsim output name, every natural frequency times ``shift``."""
    m, k, c, names = chain()
    sol = chain_response(m, [shift**2 * x for x in k], [shift * x for x in c], freqs_hz)
    out = {"transmissibility": sol["transmissibility"]}
    out.update({f"accel_{n}": sol["acceleration"][:, i] for i, n in enumerate(names)})
    return out


def noisy(h: np.ndarray, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return h * (1 + NOISE * (rng.standard_normal(h.shape) + 1j * rng.standard_normal(h.shape))
                / np.sqrt(2))


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("compare") / "lumped"
    assert main(["run", str(SCENARIO), "--out", str(out), "--quiet",
                 "--set", "analysis.method=frequency_domain", "--set", RUN_GRID,
                 "--set", "outputs.log.mcap=false", "--set", "outputs.log.rerun=false",
                 "--set", "outputs.plot=false"]) == 0
    return out


def channels(run: Path) -> dict[str, dict]:
    with (run / CHANNELS_CSV).open() as fh:
        return {r["output"]: r for r in csv.DictReader(fh)}


def write_uff(path: Path, run: Path, shift: float, *, flip: bool = False,
              node_offset: int = 0, freqs_hz: np.ndarray = MEASURED_HZ) -> None:
    """One dataset 58 per chain output with the run's node numbers (frf_channels.csv)."""
    sets = []
    for i, (name, h) in enumerate(exact(freqs_hz, shift).items()):
        ch = channels(run)[name]
        sign = -1 if flip else 1
        sets.append({
            "type": 58, "binary": 0, "func_type": 4, "id1": f"measured {name}",
            "rsp_node": int(ch["response_node"]) + node_offset,
            "rsp_dir": sign * int(ch["response_direction"]),
            "ref_node": int(ch["reference_node"]), "ref_dir": int(ch["reference_direction"]),
            "abscissa_spacing": 1, "abscissa_spec_data_type": 18,
            "ordinate_spec_data_type": 12, "orddenom_spec_data_type": 13,
            "x": freqs_hz, "data": sign * noisy(h, seed=i)})
    pyuff.UFF(str(path)).write_sets(sets, mode="overwrite")


def write_csv(path: Path, shift: float, *, phase: bool) -> None:
    cols = {"frequency_hz": MEASURED_HZ}
    for i, (name, h) in enumerate(exact(MEASURED_HZ, shift).items()):
        h = noisy(h, seed=i)
        if phase:
            cols[f"{name}_mag"] = np.abs(h)
            cols[f"{name}_phase_deg"] = np.degrees(np.angle(h))
        else:
            cols[f"{name}_db"] = 20 * np.log10(np.abs(h))
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(cols)
        w.writerows(zip(*cols.values()))


def compare(run: Path, measured: Path, out: Path) -> dict:
    assert main(["compare", str(run), str(measured), "--out", str(out)]) == 0
    assert (out / "compare.png").stat().st_size > 0
    return json.loads((out / "compare.json").read_text())


def expected_frac(run: Path, name: str, shift: float) -> float:
    """FRAC of the exact curves (no noise) on the run's grid inside the measured band."""
    with (run / "frf.csv").open() as fh:
        f = np.array([float(r["frequency_hz"]) for r in csv.DictReader(fh)])
    f = f[(f >= MEASURED_HZ[0]) & (f <= MEASURED_HZ[-1])]
    a, b = exact(f)[name], exact(f, shift)[name]
    return float(np.abs(np.vdot(a, b)) ** 2 / (np.vdot(a, a).real * np.vdot(b, b).real))


def test_frac_definition():
    rng = np.random.default_rng(1)
    a = rng.standard_normal(50) + 1j * rng.standard_normal(50)
    assert correlation.frac(a, (2 - 3j) * a) == pytest.approx(1.0, abs=1e-12)
    b = np.zeros(50, complex)
    b[::2] = 1.0
    c = np.zeros(50, complex)
    c[1::2] = 1.0
    assert correlation.frac(b, c) == 0.0


@pytest.mark.parametrize("flip", [False, True])
def test_uff_measurement_without_shift(run_dir, tmp_path, flip):
    meas = tmp_path / "measured.uff"
    write_uff(meas, run_dir, 1.0, flip=flip)  # flipped response direction and sign: same FRF
    result = compare(run_dir, meas, tmp_path / "cmp")
    assert result["format"] == "uff"
    assert {r["output"] for r in result["matched"]} == {
        "transmissibility / drive", "accel_plate / drive", "accel_flywheel / drive"}
    for row in result["matched"]:
        assert row["band_hz"] == pytest.approx([MEASURED_HZ[0], MEASURED_HZ[-1]])
        assert row["phase_used"] is True
        assert row["frac"] > FRAC_CLEAN_BOUND
        assert row["mean_abs_db_difference"] < NOISE_DB_BOUND
    paired = [p for r in result["matched"] for p in r["peaks"] if p["shift_percent"] is not None]
    assert len(paired) >= 3  # 12 Hz and 52 Hz in the transmissibility, 52 Hz at the plate
    for p in paired:
        assert abs(p["shift_percent"]) < SHIFT_TOL_PERCENT
    assert result["unmatched_measured"] == [] and result["unmatched_run"] == []


def test_uff_measurement_with_known_shift(run_dir, tmp_path):
    shift = 1.03
    meas = tmp_path / "measured.uff"
    write_uff(meas, run_dir, shift)
    result = compare(run_dir, meas, tmp_path / "cmp")
    rows = {r["output"].split(" / ")[0]: r for r in result["matched"]}
    for name, row in rows.items():
        want = expected_frac(run_dir, name, shift)
        assert row["frac"] == pytest.approx(want, abs=FRAC_TOL)
        assert row["frac"] < FRAC_CLEAN_BOUND  # the shift is seen
        for p in row["peaks"]:
            assert p["shift_percent"] == pytest.approx(100 * (shift - 1), abs=SHIFT_TOL_PERCENT)
    # The 52 Hz plate mode is a peak of the transmissibility and of the plate's acceleration;
    # the flywheel's acceleration has only a 1.3 dB hump, too flat to count.
    for name in ("transmissibility", "accel_plate"):
        assert any(abs(p["model_hz"] - 52.0) < 1.5 for p in rows[name]["peaks"])
    assert rows["accel_flywheel"]["peaks"] == []


@pytest.mark.parametrize("phase", [True, False])
def test_csv_measurement_matched_by_column(run_dir, tmp_path, phase):
    meas = tmp_path / "measured.csv"
    write_csv(meas, 1.03, phase=phase)
    result = compare(run_dir, meas, tmp_path / "cmp")
    assert result["format"] == "csv"
    rows = {r["output"]: r for r in result["matched"]}
    assert set(rows) == {"transmissibility", "accel_plate", "accel_flywheel"}
    for name, row in rows.items():
        assert row["phase_used"] is phase
        if phase:
            assert row["frac"] == pytest.approx(expected_frac(run_dir, name, 1.03), abs=FRAC_TOL)
        for p in row["peaks"]:
            assert p["shift_percent"] == pytest.approx(3.0, abs=SHIFT_TOL_PERCENT)


def test_measurement_that_matches_nothing(run_dir, tmp_path, capsys):
    meas = tmp_path / "other_nodes.uff"
    write_uff(meas, run_dir, 1.0, node_offset=7)
    out = tmp_path / "cmp"
    assert main(["compare", str(run_dir), str(meas), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"satsim compare: error: MEASURED {meas}: none of its 3 FRF(s) "
                          f"matches an output of {run_dir} by response/reference node and "
                          "direction (frf_nodes.csv, frf_channels.csv); measured: measured "
                          "transmissibility")
    assert not out.exists()
    bad = tmp_path / "names.csv"
    bad.write_text("frequency_hz,foo_mag\n1,2\n3,4\n")
    assert main(["compare", str(run_dir), str(bad), "--out", str(out)]) == 2
    assert "by column name (<output>_mag, <output>_db)" in capsys.readouterr().err
    assert not out.exists()


def test_measurement_without_common_band(run_dir, tmp_path, capsys):
    meas = tmp_path / "high.uff"
    write_uff(meas, run_dir, 1.0, freqs_hz=np.arange(300.0, 400.0, 1.0))
    out = tmp_path / "cmp"
    assert main(["compare", str(run_dir), str(meas), "--out", str(out)]) == 2
    assert capsys.readouterr().err == (
        f"satsim compare: error: MEASURED {meas}: covers no common band with {run_dir} (at "
        "least two of the run's frequencies inside the measured range); e.g. transmissibility "
        "/ drive: run 1-120 Hz, measured 300-399 Hz\n")
    assert not out.exists()


def test_unreadable_measurement(run_dir, tmp_path, capsys):
    meas = tmp_path / "junk.uff"
    meas.write_text("    -1\n    58\nnot a dataset\n")
    assert main(["compare", str(run_dir), str(meas), "--out", str(tmp_path / "c")]) == 2
    assert capsys.readouterr().err.startswith(f"satsim compare: error: MEASURED {meas}: ")


def test_two_run_folders_still_compare(run_dir, tmp_path):
    """Two run folders whose summaries differ by known amounts (B's mean acceleration 10 %
    above A's, its mean transmissibility 2 dB above): compare reports B - A with its sign."""
    import shutil

    runs = {}
    for name, accel, trans_db in (("a", 0.02, -10.0), ("b", 0.022, -8.0)):
        runs[name] = tmp_path / name
        shutil.copytree(run_dir, runs[name])
        summary = json.loads((runs[name] / "summary.json").read_text())
        summary["mean_accel_1_100hz"] = {"top": accel}
        summary["mean_transmissibility_db_30_200hz"] = {"transmissibility": trans_db}
        (runs[name] / "summary.json").write_text(json.dumps(summary))
    out = tmp_path / "cmp"
    assert main(["compare", str(runs["a"]), str(runs["b"]), "--out", str(out)]) == 0
    result = json.loads((out / "compare.json").read_text())
    assert (result["run_a"], result["run_b"]) == (str(runs["a"]), str(runs["b"]))
    assert result["mean_accel_change_percent"]["top"] == pytest.approx(10.0, rel=1e-9)
    assert result["mean_transmissibility_change_db"]["transmissibility"] == pytest.approx(2.0)
    assert (out / "compare.png").stat().st_size > 1000
