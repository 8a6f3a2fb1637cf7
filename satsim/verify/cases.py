"""The verification cases: each builds a shipped scenario, computes its independent reference and
returns the claimed figures (measured value, the tolerance the docs state, where they state it).

A case takes ``overrides``: ``--set`` strings applied to the model side only (never to the
reference), so that breaking one input of a case shows that case fail (tests/cli/test_verify.py).
"""

from __future__ import annotations

import functools
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from satsim.analysis.frf import band_mean, to_db
from satsim.pipeline.frf import build, run_case
from satsim.scenario import load_raw, validate
from satsim.scenario.schema import Scenario
from satsim.simulation import linear
from satsim.theory import chain, cube_fe, hexapod, shell_fe
from satsim.theory import cube_speed_map as spinning_fe
from satsim.theory import laminate_clt as clt
from satsim.theory import mindlin_plate as mindlin
from satsim.theory import plate as plate_theory
from satsim.theory.convergence import richardson
from satsim.theory.wheel_unit import documented_unit

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
#: Modes below this are rigid-body modes (Hz).
RIGID_HZ = 0.5


@dataclass(frozen=True)
class Check:
    """One claimed figure: |measured| <= tolerance, or measured >= tolerance (``bound``)."""

    name: str
    measured: float
    tolerance: float
    unit: str
    claim: str  # where the README or docs state the figure
    #: "at most": |measured| <= tolerance (an error); "at least": measured >= tolerance.
    bound: str = "at most"

    @property
    def passed(self) -> bool:
        if not np.isfinite(self.measured):
            return False
        if self.bound == "at least":
            return bool(self.measured >= self.tolerance)
        return bool(abs(self.measured) <= self.tolerance)


@dataclass(frozen=True)
class Series:
    """What a case's figure draws: model and reference against x."""

    x: np.ndarray
    model: np.ndarray
    reference: np.ndarray
    xlabel: str
    ylabel: str
    model_label: str = "satsim"
    reference_label: str = "reference"


@dataclass
class CaseResult:
    case: str
    title: str
    reference: str  # what the reference is and where it comes from
    checks: list[Check]
    series: Series | None = None
    wall_s: float = 0.0
    figure: str | None = None
    #: The figures the README or docs print from this case: {name, value, unit}.
    values: list[dict] = field(default_factory=list)

    @property
    def passed(self) -> bool:
        return all(c.passed for c in self.checks)


@dataclass(frozen=True)
class Case:
    name: str
    title: str
    quick: bool  # part of ``satsim verify --quick``
    run: Callable[[list[str]], CaseResult]


def _scenario(file: str, sets: list[str]) -> Scenario:
    return validate(load_raw(SCENARIOS / file, sets), source=file)


def _max_rel_percent(got: np.ndarray, ref: np.ndarray) -> float:
    return float(100 * np.max(np.abs(np.asarray(got) / np.asarray(ref) - 1)))


def _modes(sc: Scenario, count: int) -> np.ndarray:
    _, _, lin = build(sc)
    f = linear.modes(lin, count + 6).frequencies_hz
    return f[f > RIGID_HZ][:count]


# ----------------------------------------------------------------------------- lumped chains
def lumped_chain(overrides: list[str]) -> CaseResult:
    """The paper's 3-stage chain (Y): the sine dwell's transmissibility vs the exact solution."""
    ref_sc = _scenario("lumped_3stage_y.yaml", [])
    sc = _scenario("lumped_3stage_y.yaml", overrides)
    case = run_case(sc)
    f = case.frf.freqs_hz
    st = ref_sc.model.chain
    exact = chain.chain_response([s.mass for s in st], [s.stiffness for s in st],
                                 [s.damping for s in st], f)["transmissibility"]
    got = case.frf.output("transmissibility").response
    db = float(np.max(np.abs(to_db(got) - to_db(exact))))
    deg = float(np.max(np.abs(np.degrees(np.angle(got / exact)))))
    return CaseResult(
        "lumped_chain", "3-stage chain (Y): sine-dwell transmissibility vs the exact solution",
        "exact frequency-domain solution of the chain (satsim/theory/chain.py)",
        [Check("transmissibility, largest |dB error| over the lines", db, 0.1, "dB",
               "docs/tests.md (lumped chains)"),
         Check("transmissibility, largest |phase error|", deg, 0.1, "deg",
               "docs/tests.md (lumped chains)")],
        Series(f, to_db(got), to_db(exact), "frequency (Hz)", "transmissibility (dB)"))


# ------------------------------------------------------------------------------------ plates
#: The shear reference's edges for each (boundary, support) the plate cases use.
MINDLIN_EDGES = {("simply_supported", "hard"): "ss_hard", ("simply_supported", "soft"): "ss_soft",
                 ("clamped", "hard"): "clamped", ("free", "hard"): "free"}


def _plate_reference(sc: Scenario, count: int = 6) -> tuple[np.ndarray, str]:
    """The plate's first modes by the theory of its own ``shear`` choice, and where from."""
    p = sc.model.plate
    a, b = p.size
    shell = clt.equivalent_shell(p.laminate)  # the references' own lamination theory
    rho_h = p.mass / (a * b)
    if p.shear == "first_order":
        sx, sz = clt.transverse_shear(p.laminate)
        plate = mindlin.MindlinPlate(a, b, mindlin.isotropic_d(shell.bending, shell.poisson),
                                     sx, sz, rho_h, rotary=clt.rotary_inertia(p.laminate))
        edges = (MINDLIN_EDGES[(p.boundary.value, p.support)],) * 4
        source = ("shear-deformable (Mindlin) plate with the section's rotary inertia, MITC4 "
                  "elements of its own, Richardson of 32/48 (satsim/theory/mindlin_plate.py); "
                  "D, S from the references' own CLT")
        return mindlin.converged_frequencies(plate, edges, count=count), source
    source = "Navier (exact)" if p.boundary.value == "simply_supported" else \
        "Rayleigh-Ritz, 14^2 terms"
    return (plate_theory.kirchhoff_frequencies(a, b, shell.bending, shell.poisson, rho_h,
                                               boundary=p.boundary.value, count=count),
            f"Kirchhoff plate theory, {source}, D from the references' own CLT (satsim/theory)")


def _plate_case(name: str, file: str, boundary: str, tol: float, overrides: list[str]
                ) -> CaseResult:
    ref, source = _plate_reference(_scenario(file, []))
    got = _modes(_scenario(file, overrides), len(ref))
    return CaseResult(
        name, f"1 m paper plate, {boundary.replace('_', ' ')}, default mesh: first six modes",
        source,
        [Check("first six modes, largest |error|", _max_rel_percent(got, ref), tol, "%",
               "docs/plate.md (Mesh)")],
        Series(np.arange(1, len(ref) + 1), got, ref, "mode", "frequency (Hz)"))


def plate_ss(overrides: list[str]) -> CaseResult:
    return _plate_case("plate_ss", "plate_modes_ss.yaml", "simply_supported", 1.0, overrides)


def plate_clamped(overrides: list[str]) -> CaseResult:
    return _plate_case("plate_clamped", "plate_modes_clamped.yaml", "clamped", 1.0, overrides)


#: NAFEMS FV12 (R0015) after the three rigid-body modes, and Leissa's Kirchhoff values.
NAFEMS_FV12_HZ = np.array([1.622, 2.360, 2.922, 4.233, 4.233, 7.416])
LEISSA_FV12_HZ = np.array([1.622, 2.360, 2.922, 4.190, 4.190, 7.356])


def nafems_fv12(overrides: list[str]) -> CaseResult:
    got = _modes(_scenario("nafems_fv12.yaml", overrides), 6)
    return CaseResult(
        "nafems_fv12", "NAFEMS FV12: free thin square steel plate, first six flexible modes",
        "NAFEMS R0015 benchmark values; Leissa's Kirchhoff values",
        [Check("vs Kirchhoff (Leissa), largest |error|", _max_rel_percent(got, LEISSA_FV12_HZ),
               0.4, "%", "docs/plate.md (Mesh)"),
         Check("vs NAFEMS, largest |error|", _max_rel_percent(got, NAFEMS_FV12_HZ), 1.5, "%",
               "docs/plate.md (Mesh)")],
        Series(np.arange(1, 7), got, LEISSA_FV12_HZ, "mode", "frequency (Hz)"))


# --------------------------------------------------------------------------------- isolator
def isolator(overrides: list[str]) -> CaseResult:
    """Flywheel on the six-leg isolator, rigid ground: its six modes vs the rigid body on legs."""
    model = _scenario("isolator_rigid.yaml", []).model
    iso, w = model.isolator, model.flywheel
    geo = documented_unit(iso, w)  # docs/wheel_unit.md, not the generator's geometry
    a = geo.spin_axis
    mass, com, inertia = hexapod.combine_bodies([
        (iso.platform_mass, geo.platform_com, geo.platform_inertia),
        (w.mass, geo.wheel_center, geo.wheel_transverse * (np.eye(3) - np.outer(a, a)))])
    ref = hexapod.natural_frequencies(hexapod.rigid_mass_matrix(mass, com, inertia, com),
                                      hexapod.leg_matrix(geo.base, geo.platform, com,
                                                         iso.leg_stiffness))
    got = _modes(_scenario("isolator_rigid.yaml", overrides), 6)
    return CaseResult(
        "isolator", "Flywheel on the six-leg isolator (rigid ground): six modes",
        "rigid platform + wheel on six axial springs (satsim/theory/hexapod.py, the documented "
        "wheel unit)",
        [Check("six modes, largest |error|", _max_rel_percent(got, ref), 0.5, "%",
               "docs/tests.md (isolator)")],
        Series(np.arange(1, 7), got, ref, "mode", "frequency (Hz)"))


def isolator_runup(overrides: list[str]) -> CaseResult:
    """The shipped isolator run-up (spinning wheel on the legs): the time-domain order-1 track
    against the analytic spinning platform on legs, away from resonance."""
    from satsim.pipeline.runup import run_runup

    r = run_runup(_scenario("isolator_runup.yaml", overrides))
    if r.exact is None:
        raise ValueError("isolator_runup: the run-up gave no analytic prediction")
    # Outputs with an analytic counterpart, each at least 10 % of the largest (the axial leg
    # force of an upright wheel is zero by symmetry: its dB error means nothing).
    finite = [j for j in range(len(r.output_names)) if np.all(np.isfinite(r.exact[:, 0, j]))]
    size = {j: float(np.max(np.abs(r.exact[:, 0, j]))) for j in finite}
    cols = [j for j in finite if size[j] >= 0.1 * max(size.values())]
    # Away from resonance and from where the sweep cannot follow the steady state (the run's
    # own flags: the first windows, while the start transient decays, are such).
    far = ~(r.near_resonance[:, 0] | r.sweep_transient[:, 0])
    track, exact = r.track.amplitude[:, 0][:, cols], r.exact[:, 0][:, cols]
    err = np.abs(to_db(track[far]) - to_db(exact[far]))
    rpm = r.track.speed * 60 / (2 * np.pi)
    return CaseResult(
        "isolator_runup", "Isolator run-up 1000-8000 rpm: order-1 leg forces vs the spinning "
        "rigid body on legs",
        "analytic spinning platform on six legs with the wheel's gyroscopic matrix "
        "(satsim/theory/spinning_hexapod.py)",
        [Check(f"order 1, {', '.join(r.output_names[j] for j in cols)}, {int(far.sum())} of "
               f"{len(far)} windows away from resonance, largest |dB error|",
               float(np.max(err)), 0.05, "dB",
               "docs/runup.md (checks)")],
        Series(rpm, to_db(track[:, 0]), to_db(exact[:, 0]), "wheel speed (rpm)",
               f"{r.output_names[cols[0]]} order 1 (dB re 1 {r.output_units[cols[0]]})"))


PLATE_GRID = "{spacing: linear, start_hz: 1.0, stop_hz: 200.0, count: 200}"
#: The paper's claim, as docs/results.md states the check: the elastic edges lower the mean
#: plate-normal (Y) transmissibility 30-200 Hz by more than 10 dB.
PLATE_ISOLATION_DB = 10.0


def plate_isolator(overrides: list[str]) -> CaseResult:
    """docs/results.md's plate-isolator table: mean transmissibility 30-200 Hz, restrained vs
    elastic edges, per direction; the paper's claim that the elastic edges isolate in Y."""
    from satsim.analysis.frf import band_mean_db

    means, curves = {}, {}
    for edge, file in (("restrained", "plate_rigid.yaml"), ("elastic", "plate_elastic.yaml")):
        case = run_case(_scenario(file, ["analysis.method=frequency_domain",
                                         f"analysis.frequencies_hz={PLATE_GRID}", *overrides]))
        curves[edge] = (case.frf.freqs_hz, to_db(case.frf.output("transmissibility_y").response))
        means[edge] = {a: band_mean_db(case.frf.freqs_hz,
                                       case.frf.output(f"transmissibility_{a}").response,
                                       30.0, 200.0) for a in "xyz"}
    values = [{"name": f"{a.upper()} mean transmissibility 30-200 Hz, {edge}",
               "value": float(m[a]), "unit": "dB"} for edge, m in means.items() for a in "xyz"]
    values += [{"name": f"{a.upper()} change elastic vs restrained", "unit": "dB",
                "value": float(means["elastic"][a] - means["restrained"][a])} for a in "xyz"]
    drop = means["restrained"]["y"] - means["elastic"]["y"]
    return CaseResult(
        "plate_isolator", "Flywheel on the isolator on the paper plate: restrained vs elastic edges",
        "the paper's claim (Sec. 5): the elastic boundary lowers the transmissibility; the figures "
        "themselves are the model's",
        [Check("Y (plate normal): restrained minus elastic, mean 30-200 Hz", drop,
               PLATE_ISOLATION_DB, "dB", "docs/results.md (plate-isolator)", bound="at least")],
        Series(curves["elastic"][0], curves["elastic"][1], curves["restrained"][1],
               "frequency (Hz)", "Y transmissibility (dB)", "elastic edges", "restrained edges"),
        values=values)


# -------------------------------------------------------------------------------------- cube
#: FE meshes (quads per edge) of the cube reference's Richardson value (README's table).
CUBE_FE_MESHES = (16, 24, 32)
#: README's claims on the cube (with the core's shear, model and reference alike): means
#: within 1 %, reductions within 0.2 points, the main job's time domain within 0.12 dB of its
#: FRF at both sensors.
README = "README.md (Results beside the paper and the reference)"
CUBE_MEAN_PERCENT = 1.0
CUBE_REDUCTION_POINTS = 0.2
MAIN_JOB_TD_VS_FD_DB = {"top": 0.12, "side": 0.12}
BAND = "{spacing: linear, start_hz: 1.0, stop_hz: 100.0, count: 100}"


def _cube(joint: str, sets: list[str]) -> Scenario:
    return _scenario(f"cube_{joint}.yaml", ["analysis.method=frequency_domain",
                                            f"analysis.frequencies_hz={BAND}", *sets])


def _fe_shell(model) -> shell_fe.Shell:
    """The cube's faces for the FE reference, with the core's shear where the model has it."""
    c = model.cube
    es = clt.equivalent_shell(c.laminate)
    shear = clt.transverse_shear(c.laminate) if c.shear == "first_order" else None
    return shell_fe.Shell(bending=es.bending, poisson=es.poisson, membrane=es.membrane,
                          mass_per_area=c.plate_mass / c.size**2, shear=shear)


@functools.cache
def _fe_means_of(joint: str) -> dict[str, float]:
    """The shipped cube's FE means (the reference side: never overridden)."""
    return _fe_means(_cube(joint, []))


def _fe_means(sc: Scenario) -> dict[str, float]:
    model = sc.model
    shell = _fe_shell(model)
    runs = [cube_fe.mean_accel_1_100hz(cube_fe.spec_from_model(model, shell, c, wheels=True),
                                       method="reduced") for c in CUBE_FE_MESHES]
    h = 1.0 / np.array(CUBE_FE_MESHES, float)
    out = {}
    for s in ("top", "side"):
        r = richardson(h, [run[s] for run in runs])
        out[s] = r.value if np.isfinite(r.value) else runs[-1][s]
    return out


def cube_means(overrides: list[str]) -> CaseResult:
    """README's results table: the six-wheel cube's mean accelerations and reductions."""
    got, ref = {}, {}
    for joint in ("rigid", "elastic"):
        case = run_case(_cube(joint, overrides))
        f = case.frf.freqs_hz
        got[joint] = {s: band_mean(f, np.abs(case.frf.output(f"accel_{s}").response), 1.0, 100.0)
                      for s in ("top", "side")}
        ref[joint] = _fe_means_of(joint)
    checks = []
    for joint in ("rigid", "elastic"):
        for s in ("top", "side"):
            checks.append(Check(f"{joint} bottom, {s} plate centre, mean 1-100 Hz",
                                100 * (got[joint][s] / ref[joint][s] - 1), CUBE_MEAN_PERCENT,
                                "%", README))
    for s in ("top", "side"):
        red = {k: 100 * (1 - v["elastic"][s] / v["rigid"][s]) for k, v in
               (("model", got), ("reference", ref))}
        checks.append(Check(f"{s} plate centre, elastic vs rigid reduction",
                            red["model"] - red["reference"], CUBE_REDUCTION_POINTS, "points",
                            README))
    labels = [f"{j} {s}" for j in ("rigid", "elastic") for s in ("top", "side")]
    values = [{"name": f"{j} {s} mean, {who}", "value": float(v[j][s]), "unit": "m/s^2 per N"}
              for who, v in (("satsim", got), ("reference", ref))
              for j in ("rigid", "elastic") for s in ("top", "side")]
    values += [{"name": f"{s} change elastic vs rigid, {who}",
                "value": float(100 * (v["elastic"][s] / v["rigid"][s] - 1)), "unit": "%"}
               for who, v in (("satsim", got), ("reference", ref)) for s in ("top", "side")]
    return CaseResult(
        "cube_means", "Cube, six wheel units: mean accelerations 1-100 Hz, rigid and elastic bottom",
        "independent shell FE of the cube (satsim/theory/cube_fe.py), Richardson value of "
        f"{'/'.join(map(str, CUBE_FE_MESHES))} quads per edge",
        checks,
        Series(np.arange(1, 5), np.array([got[j][s] for j in got for s in ("top", "side")]),
               np.array([ref[j][s] for j in ref for s in ("top", "side")]),
               "case (" + ", ".join(labels) + ")", "mean acceleration (m/s^2 per N)"),
        values=values)


#: README's mesh table: MuJoCo cells per edge, FE quads of the modes' Richardson value, the
#: claims at the default mesh (docs/cube.md: rigid 1.1 %, elastic 1.7 %; means 1 %).
MESH_CELLS = (8, 10, 12, 16)
DEFAULT_CELLS = 12
CUBE_FE_MODE_MESHES = (32, 40, 48)
BOX_MODES = 30
BOX_MODES_PERCENT = {"rigid": 1.1, "elastic": 1.7}


def _box_modes_reference(joint: str) -> np.ndarray:
    model = _scenario(f"cube_{joint}.yaml", ["model.wheels=[]"]).model
    runs = []
    for c in CUBE_FE_MODE_MESHES:
        f = cube_fe.cube_modes(cube_fe.spec_from_model(model, _fe_shell(model), c, wheels=False),
                               BOX_MODES + 6).frequencies_hz
        runs.append(f[f > RIGID_HZ][:BOX_MODES])
    h = 1.0 / np.array(CUBE_FE_MODE_MESHES, float)
    ref = np.array([richardson(h, [r[i] for r in runs]).value for i in range(BOX_MODES)])
    return np.sort(np.where(np.isfinite(ref), ref, runs[-1]))  # non-monotone: finest mesh


def cube_mesh(overrides: list[str]) -> CaseResult:
    """README's mesh table: the bare box's first 30 modes and the four means against cells."""
    checks, values = [], []
    errors = {}
    for joint in ("rigid", "elastic"):
        ref = _box_modes_reference(joint)
        for c in MESH_CELLS:
            got = _modes(_scenario(f"cube_{joint}.yaml", ["model.wheels=[]",
                                                         f"model.cube.cells={c}", *overrides]),
                         BOX_MODES)
            err = _max_rel_percent(got, ref)
            errors[(joint, c)] = (got, ref)
            values.append({"name": f"bare box, first {BOX_MODES} modes, {joint} bottom, {c} cells",
                           "value": err, "unit": "%"})
            if c == DEFAULT_CELLS:
                checks.append(Check(f"bare box, first {BOX_MODES} modes, {joint} bottom, default "
                                    f"mesh, largest |error|", err, BOX_MODES_PERCENT[joint], "%",
                                    "docs/cube.md (In short)"))
    for c in MESH_CELLS:
        worst = 0.0
        for joint in ("rigid", "elastic"):
            case = run_case(_cube(joint, [f"model.cube.cells={c}", *overrides]))
            f = case.frf.freqs_hz
            for s in ("top", "side"):
                m = band_mean(f, np.abs(case.frf.output(f"accel_{s}").response), 1.0, 100.0)
                worst = max(worst, abs(100 * (m / _fe_means_of(joint)[s] - 1)))
        values.append({"name": f"the four means, {c} cells", "value": worst, "unit": "%"})
        if c == DEFAULT_CELLS:
            checks.append(Check("the four means, default mesh, largest |error|", worst,
                                CUBE_MEAN_PERCENT, "%", README))
    got, ref = errors[("elastic", DEFAULT_CELLS)]
    return CaseResult(
        "cube_mesh", "Cube against the mesh: bare-box modes and the four means (README's table)",
        f"independent shell FE of the cube, Richardson value of "
        f"{'/'.join(map(str, CUBE_FE_MODE_MESHES))} quads (modes) and "
        f"{'/'.join(map(str, CUBE_FE_MESHES))} quads (means)",
        checks, Series(np.arange(1, BOX_MODES + 1), got, ref, "mode (elastic bottom, 12 cells)",
                       "frequency (Hz)"), values=values)


#: README's jitter-map table: the quantities, and the 10x finer map that shows how well the
#: shipped 200 speeds (and their refined peaks) resolve the payload's narrow 22 Hz peak.
JITTER_QUANTITIES = {"accel_top": "top plate centre acceleration",
                     "accel_side": "side plate centre acceleration",
                     "accel_payload": "payload acceleration", "los_payload": "payload line of sight"}
FINE_SPEEDS = 2000
JITTER_RESOLUTION_PERCENT = 0.1


@functools.cache
def _map(joint: str, overrides: tuple[str, ...], count: int | None = None):
    """The shipped speed map of the cube (``count`` speeds instead of the scenario's)."""
    from satsim.pipeline.speed_map import run_speed_map

    sets = [f"analysis.speed_map.count={count}"] if count else []
    return run_speed_map(_scenario(f"cube_{joint}_speedmap.yaml", [*sets, *overrides]))


def jitter_map(overrides: list[str]) -> CaseResult:
    """README's jitter map: worst cases at their worst speeds, rigid and elastic bottom, and the
    payload's worst line of sight on a 10x finer speed grid."""
    from satsim.analysis.runup import mean_over_speed

    maps = {j: _map(j, tuple(overrides)) for j in ("rigid", "elastic")}
    values, checks = [], []
    for q, label in JITTER_QUANTITIES.items():
        for j, r in maps.items():
            worst, rpm = r.tables[q].worst, r.speeds_rpm[:, 0]
            k = int(np.argmax(worst))
            values += [{"name": f"{label}, {j} bottom, worst case", "value": float(worst[k]),
                        "unit": r.quantity_units[q]},
                       {"name": f"{label}, {j} bottom, worst speed", "value": float(rpm[k]),
                        "unit": "rpm"}]
        worst = {j: r.tables[q].worst.max() for j, r in maps.items()}
        mean = {j: mean_over_speed(r.speeds_rpm[:, 0], r.tables[q].worst)  # each on its points
                for j, r in maps.items()}
        values += [{"name": f"{label}, elastic vs rigid, worst", "unit": "%",
                    "value": float(100 * (worst["elastic"] / worst["rigid"] - 1))},
                   {"name": f"{label}, elastic vs rigid, mean over speed", "unit": "%",
                    "value": float(100 * (mean["elastic"] / mean["rigid"] - 1))}]
    series = None
    for j, r in maps.items():
        fine = _map(j, tuple(overrides), FINE_SPEEDS)
        coarse_los, fine_los = r.tables["los_payload"].worst, fine.tables["los_payload"].worst
        values.append({"name": f"payload line of sight, {j} bottom, worst case at "
                       f"{FINE_SPEEDS} speeds", "value": float(fine_los.max()), "unit": "rad"})
        checks.append(Check(f"{j} bottom: worst line of sight at {len(coarse_los)} speeds vs "
                            f"{FINE_SPEEDS}", 100 * (coarse_los.max() / fine_los.max() - 1),
                            JITTER_RESOLUTION_PERCENT, "%", "docs/speed_map.md (jitter map)"))
        if series is None:
            f_rpm = fine.speeds_rpm[:, 0]
            series = Series(r.speeds_rpm[:, 0], 1e6 * coarse_los,
                            1e6 * np.interp(r.speeds_rpm[:, 0], f_rpm, fine_los), "wheel speed (rpm)",
                            f"{j} bottom: worst line of sight (urad; reference: {FINE_SPEEDS} speeds)")
    return CaseResult(
        "jitter_map", "Jitter map (payload on the cube, six HR12 wheels): README's worst cases",
        f"the same speed map on {FINE_SPEEDS} speeds (resolution); the physical reference of "
        "the figures: case speed_map_fe", checks, series, values=values)


#: The spinning FE cube's meshes (quads per edge) of the speed map's Richardson values.
SPEED_MAP_FE_MESHES = (16, 24, 32)
#: Claims of docs/speed_map.md (Against the spinning FE cube): every quantity's worst case
#: over speed, its mean over the map, its peak (largest over speed) and the peak's speed.
SPEED_MAP_MEAN_PERCENT = 6.0
SPEED_MAP_PEAK_PERCENT = 6.0
SPEED_MAP_PEAK_RPM_PERCENT = 2.0
SPEED_MAP_CLAIM = "docs/speed_map.md (Against the spinning FE cube)"
#: Richardson values only where the fit's order is plausible for these elements (the means
#: and peaks of 2nd-order shells); otherwise the finest mesh's value.
RICHARDSON_ORDERS = (1.0, 4.0)
#: Two variants, each converged in the FE: with the core's shear the plate centres of the
#: cube without the payload; the payload's quantities on the Kirchhoff cube (its plate
#: centres beside the payload, measured 2026-12-24: means within 5.5 %, peaks 6.4 %, the
#: Kirchhoff cube's 12-cell accuracy; not this case's claim). With shear a point mount's
#: local plate compliance is logarithmically singular (Mindlin), so nothing the payload's
#: mounts carry converges with the mesh there, in the FE or in satsim (FE 12-48 quads: the rocking peak at 1345-1394 rpm, 6.9-8.6 urad;
#: Kirchhoff: 1466-1470 rpm, 7.52-7.54 urad).
SPEED_MAP_VARIANTS = {
    "shear, no payload": (("model.payload=null",), ("accel_top", "accel_side")),
    "Kirchhoff, payload": (("model.cube.shear=kirchhoff",), ("accel_payload", "los_payload")),
}


def _extrapolated(h: np.ndarray, values: list[float]) -> float:
    r = richardson(h, values)
    lo, hi = RICHARDSON_ORDERS
    return r.value if np.isfinite(r.value) and lo <= r.order <= hi else values[-1]


@functools.cache
def _spinning_fe(joint: str, variant: str) -> dict[str, dict[str, float]]:
    """The spinning FE cube's worst cases (the scenario's wheels, loads and phases, never
    overridden): per quantity, the mean over FINE_SPEEDS speeds, the peak and its speed
    (refined to 1e-3 rpm), Richardson values over SPEED_MAP_FE_MESHES (_extrapolated)."""
    from satsim.excitation.imbalance import dynamic_phases

    sets, names = SPEED_MAP_VARIANTS[variant]
    sc = _scenario(f"cube_{joint}_speedmap.yaml", list(sets))
    sm, imb = sc.analysis.speed_map, sc.excitation.imbalance
    delta = dynamic_phases(sc)
    rpm = np.linspace(sm.start_rpm, sm.stop_rpm, FINE_SPEEDS)
    runs = []
    for cells in SPEED_MAP_FE_MESHES:
        cube = spinning_fe.SpinningCube(cube_fe.spec_from_model(sc.model, _fe_shell(sc.model),
                                                                cells),
                                        sm.stop_rpm, imb.static, imb.dynamic)
        ref = cube.responses(rpm)
        run = {}
        for q in names:
            worst = ref.worst(q, delta)
            at, top = spinning_fe.peak(cube, rpm, worst, lambda r, q=q: r.worst(q, delta))
            run[q] = {"mean": float(np.trapezoid(worst, rpm) / (rpm[-1] - rpm[0])),
                      "peak": top, "peak_rpm": at}
        runs.append(run)
    h = 1.0 / np.array(SPEED_MAP_FE_MESHES, float)
    return {q: {key: _extrapolated(h, [run[q][key] for run in runs])
                for key in ("mean", "peak", "peak_rpm")} for q in names}


def _worst_figures(result, q: str) -> dict[str, float]:
    from satsim.analysis.runup import mean_over_speed

    rpm, worst = result.speeds_rpm[:, 0], result.tables[q].worst
    k = int(np.argmax(worst))
    return {"mean": mean_over_speed(rpm, worst), "peak": float(worst[k]),
            "peak_rpm": float(rpm[k])}


def speed_map_fe(overrides: list[str]) -> CaseResult:
    """The jitter map's cube against the spinning FE cube (gyroscopic coupling, each wheel's
    static and dynamic imbalance at the configured relative phases): worst cases on 2000
    speeds, in the two variants the FE converges in (SPEED_MAP_VARIANTS)."""
    what = {"mean": ("mean over speed", SPEED_MAP_MEAN_PERCENT),
            "peak": ("peak", SPEED_MAP_PEAK_PERCENT),
            "peak_rpm": ("speed of the peak", SPEED_MAP_PEAK_RPM_PERCENT)}
    checks, values, labels, ratio = [], [], [], []
    for variant, (sets, names) in SPEED_MAP_VARIANTS.items():
        for joint in ("rigid", "elastic"):
            result = _map(joint, (*sets, *overrides), FINE_SPEEDS)
            ref = _spinning_fe(joint, variant)
            for q in names:
                got = _worst_figures(result, q)
                where = f"{variant}, {joint} bottom, {JITTER_QUANTITIES[q]}"
                unit = "rad" if q == "los_payload" else "m/s^2"
                for key, (name, tol) in what.items():
                    checks.append(Check(f"{where}: worst case, {name}",
                                        100 * (got[key] / ref[q][key] - 1), tol, "%",
                                        SPEED_MAP_CLAIM))
                    values += [{"name": f"{where}: worst case, {name}, {who}",
                                "value": float(v[key]),
                                "unit": "rpm" if key == "peak_rpm" else unit}
                               for who, v in (("satsim", got), ("reference", ref[q]))]
                    labels.append(f"{variant[0]} {joint} {q} {key}")
                    ratio.append(got[key] / ref[q][key])
    return CaseResult(
        "speed_map_fe", "Speed map (jitter map's cube) vs the spinning FE cube: worst cases",
        "independent shell FE of the cube with the six wheel units spinning and the payload "
        "(satsim/theory/cube_speed_map.py: gyroscopic coupling, imbalance loads), Richardson "
        f"value of {'/'.join(map(str, SPEED_MAP_FE_MESHES))} quads, {FINE_SPEEDS} speeds, "
        "peaks refined; with the core's shear without the payload, the payload on the "
        "Kirchhoff cube", checks,
        Series(np.arange(1, len(labels) + 1), np.array(ratio), np.ones(len(ratio)),
               "check (" + ", ".join(labels) + ")", "satsim / reference"),
        values=values)


#: docs/runup.md (Checks): the cube run-up's order-1 resultants against the spinning FE cube's
#: steady state (the wheels at the run's angles and relative phases), in every window outside
#: the run's flagged sweep transients, at the FE cube's finest mesh.
CUBE_RUNUP_FE_DB = 1.5
CUBE_RUNUP_FE_CELLS = 32


def cube_runup_fe(overrides: list[str]) -> CaseResult:
    """The shipped rigid-bottom cube run-up (all six wheels, 1000-8000 rpm in 6 s): its
    time-domain order-1 tracks against the spinning FE cube where the sweep follows the
    steady state."""
    from satsim.excitation.imbalance import dynamic_phases, wheel_phases
    from satsim.pipeline.runup import run_runup

    r = run_runup(_scenario("cube_rigid_runup.yaml", overrides))
    sc = _scenario("cube_rigid_runup.yaml", [])  # the reference side: never overridden
    imb = sc.excitation.imbalance
    theta, delta = wheel_phases(sc), dynamic_phases(sc)
    rpm = r.track.speed * 60 / (2 * np.pi)
    cube = spinning_fe.SpinningCube(
        cube_fe.spec_from_model(sc.model, _fe_shell(sc.model), CUBE_RUNUP_FE_CELLS),
        float(rpm.max()), imb.static, imb.dynamic)
    ref = cube.responses(rpm)
    order = int(np.flatnonzero(np.isclose(r.track.orders, 1.0))[0])
    quiet = ~r.sweep_transient[:, order]
    names = list(r.output_names)
    checks, values, series = [], [], None
    for q in ("accel_top", "accel_side"):
        cols = [names.index(f"{q}_{a}") for a in "xyz"]
        td = np.linalg.norm(r.track.amplitude[:, order][:, cols], axis=1)
        fe = ref.coherent(q, theta, delta)
        err = np.abs(to_db(td) - to_db(fe))
        checks.append(Check(f"order 1, {JITTER_QUANTITIES[q]} resultant, {int(quiet.sum())} of "
                            f"{len(quiet)} windows outside the sweep transients, largest |dB "
                            f"error|", float(err[quiet].max()) if quiet.any() else np.nan,
                            CUBE_RUNUP_FE_DB, "dB",
                            "docs/runup.md (Checks)"))
        values += [{"name": f"{JITTER_QUANTITIES[q]}, median |dB error| outside the sweep "
                    "transients", "value": float(np.median(err[quiet])) if quiet.any() else np.nan,
                    "unit": "dB"},
                   {"name": f"{JITTER_QUANTITIES[q]}, linear prediction vs reference, median "
                    "|dB| over every window", "unit": "dB",
                    "value": float(np.median(np.abs(to_db(np.linalg.norm(
                        r.linear[:, order][:, cols], axis=1)) - to_db(fe))))}]
        if series is None:
            series = Series(rpm, to_db(td), to_db(fe), "wheel speed (rpm)",
                            f"{JITTER_QUANTITIES[q]}, order 1 (dB re 1 m/s^2)")
    return CaseResult(
        "cube_runup_fe", "Cube run-up 1000-8000 rpm (rigid bottom, six wheels): order 1 vs the "
        "spinning FE cube",
        "independent shell FE of the cube with the six wheel units spinning "
        f"(satsim/theory/cube_speed_map.py), {CUBE_RUNUP_FE_CELLS} quads per edge, the wheels "
        "at the run's angles and relative phases (docs/runup.md's convention)", checks, series,
        values=values)


def main_job(overrides: list[str]) -> CaseResult:
    """The main job: the multisine's time domain against the linearised model's FRF."""
    case = run_case(_scenario("cube_elastic.yaml", overrides))
    checks, series = [], None
    for s in ("top", "side"):
        td = case.frf.output(f"accel_{s}").response
        fd = case.frf.output(f"accel_{s}").linear
        err = float(np.max(np.abs(to_db(td) - to_db(fd))))
        checks.append(Check(f"{s} plate centre resultant, largest |TD - FD| over the lines", err,
                            MAIN_JOB_TD_VS_FD_DB[s], "dB", README))
        if series is None:
            series = Series(case.frf.freqs_hz, to_db(td), to_db(fd), "frequency (Hz)",
                            f"{s} acceleration (dB re 1 m/s^2 per N)")
    f = case.frf.freqs_hz
    values = [{"name": f"{s} mean 1-100 Hz, time domain", "unit": "m/s^2 per N",
               "value": float(band_mean(f, np.abs(case.frf.output(f"accel_{s}").response),
                                        1.0, 100.0))} for s in ("top", "side")]
    values += [{"name": c.name, "value": c.measured, "unit": c.unit} for c in checks]
    return CaseResult("main_job", "Main job (cube_elastic): time domain vs frequency domain",
                      "the same model's linearised FRF (satsim's frequency domain)", checks, series,
                      values=values)


CASES = (
    Case("lumped_chain", "3-stage chain vs the exact solution", True, lumped_chain),
    Case("plate_ss", "SS plate vs its plate theory", True, plate_ss),
    Case("plate_clamped", "clamped plate vs its plate theory", True, plate_clamped),
    Case("nafems_fv12", "NAFEMS FV12", True, nafems_fv12),
    Case("isolator", "isolator modes vs the rigid body on legs", True, isolator),
    Case("isolator_runup", "isolator run-up vs the spinning rigid body on legs", True,
         isolator_runup),
    Case("plate_isolator", "plate-isolator transmissibility, restrained vs elastic", True,
         plate_isolator),
    Case("cube_means", "cube means vs the shell FE", False, cube_means),
    Case("cube_mesh", "cube modes and means against the mesh", False, cube_mesh),
    Case("main_job", "main job TD vs FD", False, main_job),
    Case("jitter_map", "jitter-map figures and their speed resolution", False, jitter_map),
    Case("speed_map_fe", "speed map vs the spinning FE cube", False, speed_map_fe),
    Case("cube_runup_fe", "cube run-up vs the spinning FE cube", False, cube_runup_fe),
)


def run_one(case: Case, overrides: list[str]) -> CaseResult:
    t0 = time.perf_counter()
    result = case.run(overrides)
    result.wall_s = time.perf_counter() - t0
    return result
