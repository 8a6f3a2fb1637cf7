"""Time-domain logs of a run: ``log.mcap`` (JSON channels) and ``recording.rrd`` (Rerun).

Both are built from the decimated dwell traces (``CaseResult.traces``). The dwells, which
each restart at t = 0 in simulation, are laid end to end on one time line (in the order
case, input, frequency); every message also carries its dwell's own ``t_s``, ``freq_hz``,
``input`` and ``case``. A run-up (``satsim.outputs.runup_logs``) is one trace on its own
time line, with a frequency per frame and its own channels added through a
``LogExtension``. ``mcap`` and ``rerun`` are imported only here, and only when a log is
written, so the physics stays importable without them. Channels, entities and units:
docs/logging.md.
"""

from __future__ import annotations

import base64
import hashlib
import json
import platform
from dataclasses import dataclass, field
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

import satsim
from satsim.analysis.frf import to_db
from satsim.errors import SatsimError
from satsim.simulation.plant import compile_plant

MCAP_FILE = "log.mcap"
RRD_FILE = "recording.rrd"

#: Automatic magnification: the largest displacement is drawn as this fraction of the model
#: size (MuJoCo's ``model.stat.extent``), big enough to see, small enough to stay linear.
AUTO_MAGNIFY_FRACTION = 0.05
#: Drive arrows: the largest drive force is drawn this long, as a fraction of the model size.
ARROW_FRACTION = 0.25
#: Default Rerun camera: from the model centre, this many model sizes along x, y (up), z.
EYE_OFFSET = (0.75, 0.4, 0.95)
#: foxglove.NumericType FLOAT64 (PackedElementField.type): vertex data keep full precision.
_FLOAT64 = 8
_NS = 1_000_000_000


# ------------------------------------------------------------------------ model description


@dataclass(frozen=True)
class FlexInfo:
    """One flex: its vertices in ``MjData.flexvert_xpos`` and its drawable cells.

    Attributes:
      name: flex name. vertadr, vertnum: its vertex range.
      dim: 1 (lines), 2 (triangles) or 3 (tetrahedra; drawn by their surface triangles).
      cells: (k x 2) edges for dim 1, else (k x 3) triangles, vertex ids local to the flex.
      rgba: (4,) colour, 0..1.
    """

    name: str
    vertadr: int
    vertnum: int
    dim: int
    cells: np.ndarray
    rgba: np.ndarray


@dataclass(frozen=True)
class ModelInfo:
    """What the logs draw and report of one case's compiled model.

    Attributes:
      model: the compiled MjModel.
      input_names: (n_inputs,). G: (n_inputs x nu) ctrl per unit of each input.
      drive_world: (n_inputs x 3) total world force per unit input at qpos0 (NaN for inputs
        that drive non-site actuators).
      output_names, value_units: (n_outputs,) names and units of W0 s + offset.
      W0: (n_outputs x nsensordata), offsets: (n_outputs,), complete: (n_outputs,) True where
        the output has no rate (W1) or direct (Wu) part, i.e. W0 s + offset is all of it.
      bodies, body_names: bodies logged with poses (not the world, not bare flex vertices).
      hinges: (name, qposadr, dofadr) of each hinge joint.
      accelerometers: (sensor name, sensordata address, site name).
      tendons: (name, site ids of its path) of each tendon that runs through sites.
      flexes: FlexInfo of each flex.
      keep_dofs: (nv,) True for DOFs drawn unmagnified (hinges without stiffness: rotors).
      extent: model size (m), MuJoCo's stat.extent.
    """

    model: mujoco.MjModel
    input_names: tuple[str, ...]
    G: np.ndarray
    drive_world: np.ndarray
    output_names: tuple[str, ...]
    value_units: tuple[str, ...]
    W0: np.ndarray
    offsets: np.ndarray
    complete: np.ndarray
    bodies: np.ndarray
    body_names: tuple[str, ...]
    hinges: tuple[tuple[str, int, int], ...]
    accelerometers: tuple[tuple[str, int, str], ...]
    tendons: tuple[tuple[str, np.ndarray], ...]
    flexes: tuple[FlexInfo, ...]
    keep_dofs: np.ndarray
    extent: float


def _name(model: mujoco.MjModel, obj: mujoco.mjtObj, i: int, prefix: str) -> str:
    return mujoco.mj_id2name(model, obj, i) or f"{prefix}{i}"


def value_unit(frf_unit: str) -> str:
    """Unit of an output's value from its FRF unit (per newton of drive): "N/N" -> "N"."""
    return frf_unit[:-2] if frf_unit.endswith("/N") else f"{frf_unit}*N"


def _flex_cells(model: mujoco.MjModel, f: int) -> np.ndarray:
    dim = int(model.flex_dim[f])
    if dim == 3:  # tetrahedra: draw the surface (shell fragments are triangles)
        adr, num = int(model.flex_shelldataadr[f]), int(model.flex_shellnum[f])
        return np.asarray(model.flex_shell[adr:adr + 3 * num], dtype=np.uint32).reshape(-1, 3)
    adr, num = int(model.flex_elemdataadr[f]), int(model.flex_elemnum[f])
    k = dim + 1
    return np.asarray(model.flex_elem[adr:adr + k * num], dtype=np.uint32).reshape(-1, k)


def _drive_directions(model: mujoco.MjModel) -> np.ndarray:
    """(nu x 3) world force per unit ctrl of each site actuator at qpos0; NaN for others."""
    d = mujoco.MjData(model)
    mujoco.mj_kinematics(model, d)
    out = np.full((model.nu, 3), np.nan)
    for a in range(model.nu):
        if model.actuator_trntype[a] == mujoco.mjtTrn.mjTRN_SITE:
            site = model.actuator_trnid[a, 0]
            out[a] = d.site_xmat[site].reshape(3, 3) @ model.actuator_gear[a, :3]
    return out


def model_info(generated, *, absolute_outputs: bool = False, plant=None) -> ModelInfo:
    """Describe ``generated`` (a GeneratedModel) for the logs; ``absolute_outputs``: its
    output units are already absolute (a run-up's N, m/s^2), not per newton of drive;
    ``plant``: ``generated`` compiled already."""
    plant = plant or compile_plant(generated)
    m = plant.model
    per_actuator = _drive_directions(m)
    G = np.asarray(plant.G, dtype=float)
    drive_world = np.full((len(G), 3), np.nan)
    for j, row in enumerate(G):
        used = row != 0
        if not np.isnan(per_actuator[used]).any():
            drive_world[j] = row[used] @ per_actuator[used]
    flex_bodies = set(np.asarray(m.flex_vertbodyid).tolist()) if m.nflex else set()
    bodies = np.array([b for b in range(1, m.nbody)
                       if b not in flex_bodies or m.body_geomnum[b] > 0], dtype=int)
    hinges = tuple((_name(m, mujoco.mjtObj.mjOBJ_JOINT, j, "joint"), int(m.jnt_qposadr[j]),
                    int(m.jnt_dofadr[j]))
                   for j in range(m.njnt) if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE)
    keep = np.zeros(m.nv, dtype=bool)
    for j in range(m.njnt):
        if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE and m.jnt_stiffness[j] == 0:
            keep[m.jnt_dofadr[j]] = True
    accels = tuple((_name(m, mujoco.mjtObj.mjOBJ_SENSOR, s, "sensor"), int(m.sensor_adr[s]),
                    _name(m, mujoco.mjtObj.mjOBJ_SITE, int(m.sensor_objid[s]), "site"))
                   for s in range(m.nsensor)
                   if m.sensor_type[s] == mujoco.mjtSensor.mjSENS_ACCELEROMETER)
    tendons = []  # spatial tendons, whose path starts at a site (not the shells' fixed ones)
    is_site = np.asarray(m.wrap_type) == mujoco.mjtWrap.mjWRAP_SITE
    for t in np.flatnonzero(is_site[m.tendon_adr]) if m.ntendon else []:
        adr, num = int(m.tendon_adr[t]), int(m.tendon_num[t])
        sites = [int(m.wrap_objid[w]) for w in range(adr, adr + num) if is_site[w]]
        if len(sites) >= 2:
            tendons.append((_name(m, mujoco.mjtObj.mjOBJ_TENDON, int(t), "tendon"),
                            np.array(sites)))
    flexes = tuple(FlexInfo(name=_name(m, mujoco.mjtObj.mjOBJ_FLEX, f, "flex"),
                            vertadr=int(m.flex_vertadr[f]), vertnum=int(m.flex_vertnum[f]),
                            dim=int(m.flex_dim[f]), cells=_flex_cells(m, f),
                            rgba=np.array(m.flex_rgba[f], dtype=float))
                   for f in range(m.nflex))
    rate_part = np.any(plant.W1 != 0, axis=1) | np.any(plant.Wu != 0, axis=1)
    return ModelInfo(
        model=m, input_names=tuple(plant.input_names), G=G, drive_world=drive_world,
        output_names=tuple(plant.output_names),
        value_units=tuple(u if absolute_outputs else value_unit(u) for u in plant.output_units),
        W0=np.asarray(plant.W0), offsets=np.asarray(plant.offsets), complete=~rate_part,
        bodies=bodies,
        body_names=tuple(_name(m, mujoco.mjtObj.mjOBJ_BODY, int(b), "body") for b in bodies),
        hinges=hinges, accelerometers=accels, tendons=tuple(tendons), flexes=flexes,
        keep_dofs=keep, extent=float(m.stat.extent))


# --------------------------------------------------------------------------- kinematics


@dataclass(frozen=True)
class Poses:
    """World poses at each frame (n frames).

    Attributes:
      xpos: (n x nb x 3) positions (m) and xquat: (n x nb x 4) quaternions (w, x, y, z) of
        ``ModelInfo.bodies``; site_xpos: (n x nsite x 3) (m); flexvert: (n x nflexvert x 3) (m).
    """

    xpos: np.ndarray
    xquat: np.ndarray
    site_xpos: np.ndarray
    flexvert: np.ndarray


def poses(info: ModelInfo, qpos: np.ndarray, *, flex: bool = True) -> Poses:
    """Forward kinematics (``mj_kinematics``, and ``mj_flex`` if ``flex``) of each row of qpos
    (n x nq); without ``flex`` the vertex array is empty (n x 0 x 3)."""
    m = info.model
    d = mujoco.MjData(m)
    n = len(qpos)
    flex = flex and m.nflex > 0
    xpos = np.empty((n, len(info.bodies), 3))
    xquat = np.empty((n, len(info.bodies), 4))
    sites = np.empty((n, m.nsite, 3))
    verts = np.empty((n, m.nflexvert if flex else 0, 3))
    for k in range(n):
        d.qpos[:] = qpos[k]
        mujoco.mj_kinematics(m, d)
        if flex:
            mujoco.mj_flex(m, d)
            verts[k] = d.flexvert_xpos
        xpos[k] = d.xpos[info.bodies]
        xquat[k] = d.xquat[info.bodies]
        sites[k] = d.site_xpos
    return Poses(xpos, xquat, sites, verts)


def reference_vertices(info: ModelInfo) -> np.ndarray:
    """(nflexvert x 3) flex vertex positions at qpos0 (m)."""
    return poses(info, np.asarray(info.model.qpos0, dtype=float)[None, :]).flexvert[0]


def scaled_qpos(info: ModelInfo, qpos: np.ndarray, factor: float) -> np.ndarray:
    """qpos0 (+) factor * (qpos (-) qpos0) per row (n x nq); rotor DOFs keep their own angle.

    (+)/(-) are MuJoCo's ``mj_integratePos`` / ``mj_differentiatePos``, so free and ball
    joints scale their rotation vector.
    """
    m = info.model
    q0 = np.asarray(m.qpos0, dtype=float)
    out = np.empty_like(qpos)
    dq = np.empty(m.nv)
    scale = np.where(info.keep_dofs, 1.0, factor)
    for k in range(len(qpos)):
        mujoco.mj_differentiatePos(m, dq, 1.0, q0, qpos[k])
        q = q0.copy()
        mujoco.mj_integratePos(m, q, dq * scale, 1.0)
        out[k] = q
    return out


def max_displacement(info: ModelInfo, qpos: np.ndarray, true: Poses) -> float:
    """Largest distance (m) of a body origin, site or flex vertex from its reference position.

    The reference is qpos0 with the rotors turned to their angle of the frame, so a spinning
    wheel is not counted as a displacement (flex vertices: their positions at qpos0).
    """
    if not len(qpos):
        return 0.0
    q0 = np.asarray(info.model.qpos0, dtype=float)[None, :]
    ref = poses(info, scaled_qpos(info, qpos, 0.0) if info.keep_dofs.any() else q0, flex=False)
    rigid = np.concatenate([true.xpos - ref.xpos, true.site_xpos - ref.site_xpos], axis=1)
    out = float(np.max(np.linalg.norm(rigid, axis=-1), initial=0.0))
    if true.flexvert.shape[1]:
        moved = true.flexvert - reference_vertices(info)[None]
        out = max(out, float(np.max(np.linalg.norm(moved, axis=-1))))
    return out


# --------------------------------------------------------------------------- time line


@dataclass(frozen=True)
class Segment:
    """One dwell trace on the run's time line: timeline t = offset_s + (t_dwell - t0_s).

    ``input_index`` is -1 for a trace without a drive input (a run-up)."""

    case: int
    input_index: int
    trace: Any  # satsim.simulation.dwell.Trace
    offset_s: float
    t0_s: float

    def timeline(self, t: np.ndarray) -> np.ndarray:
        return self.offset_s + (np.asarray(t, dtype=float) - self.t0_s)

    @property
    def end_s(self) -> float:
        return float(self.timeline(self.trace.state_time_s[-1]))


def layout(results, infos: list[ModelInfo]) -> list[Segment]:
    """Dwells end to end: each starts one frame interval after the previous one's last state."""
    out = []
    offset = 0.0
    for c, (res, info) in enumerate(zip(results, infos)):
        for tr in res.traces:
            t = np.asarray(tr.time_s, dtype=float)
            if not len(t):
                continue
            h = float(tr.state_time_s[0] - t[0])
            step = float(t[1] - t[0]) if len(t) > 1 else h
            index = (info.input_names.index(tr.input_name)
                     if tr.input_name in info.input_names else -1)
            seg = Segment(case=c, input_index=index, trace=tr, offset_s=offset,
                          t0_s=float(t[0]))
            out.append(seg)
            offset = seg.end_s + step
    return out


def _ns(t_s: np.ndarray) -> np.ndarray:
    return np.round(np.asarray(t_s) * _NS).astype(np.int64)


def frame_freqs(trace) -> np.ndarray:
    """(n,) frequency of each frame (Hz): a dwell's drive frequency, or a run-up's per frame."""
    return np.broadcast_to(np.asarray(trace.freq_hz, dtype=float), np.shape(trace.time_s))


def _freq_meta(trace):
    """A trace's frequency for the timeline metadata: a number, or [first, last] per frame."""
    f = np.asarray(trace.freq_hz, dtype=float)
    return float(f) if f.ndim == 0 else [float(f[0]), float(f[-1])]


# ------------------------------------------------------------------------------ entry


@dataclass(frozen=True)
class LogSummary:
    """What write_logs wrote: files, frames, messages per MCAP topic, the magnification."""

    files: tuple[Path, ...]
    frames: int
    messages: dict[str, int] = field(default_factory=dict)
    magnify: float = 1.0
    magnify_auto: bool = True


class LogExtension:
    """What a caller adds to ``write_logs`` (a run-up: satsim.outputs.runup_logs); these
    defaults add nothing.

    Attributes:
      absolute_outputs: the outputs' units are absolute (N, m/s^2), not per newton of drive.
      frequency_label: name of the ``series/drive_frequency_hz`` series.
      timeline_text: what the ``time`` timeline is (Rerun's run info).
    """

    absolute_outputs = False
    frequency_label = "drive frequency (Hz)"
    timeline_text = ("Time line `time`: the dwells laid end to end (each dwell restarts at "
                     "t = 0 in simulation); `series/drive_frequency_hz` says which dwell is on "
                     "screen. FRF curves are on the `frequency_mHz` timeline (millihertz).")

    def metadata(self) -> dict[str, dict[str, str]]:
        """More MCAP metadata records, name -> {key: text}."""
        return {}

    def mcap(self, ch: _Channels, infos: list[ModelInfo], segments: list[Segment]) -> None:
        """Add MCAP channels and messages (``ch.channel``, ``ch.add``)."""

    def rerun(self, rr, rec, infos: list[ModelInfo], segments: list[Segment]) -> None:
        """Log more Rerun entities into the recording stream ``rec``."""

    def views(self, rrb) -> list:
        """More tabs for the default Rerun layout."""
        return []


def write_logs(folder: Path, *, scenario_text: str, scenario, results,
               extension: LogExtension | None = None) -> LogSummary:
    """Write ``log.mcap`` and/or ``recording.rrd`` into ``folder``.

    Args:
      folder: the run folder (being written).
      scenario_text: the scenario YAML as run (stored in both files).
      scenario: the validated Scenario; ``scenario.outputs.log`` says what to write.
      results: list of satsim.pipeline.CaseResult, one per study case, with ``traces``
        (anything with ``generated``, ``traces``, ``frf`` (None: no FRF curves) and
        ``study_value``).
      extension: more channels and views (see LogExtension), e.g. a run-up's.
    """
    folder = Path(folder)
    if not results:
        raise ValueError("write_logs: results is empty; give one CaseResult per study case")
    log = scenario.outputs.log
    ext = extension or LogExtension()
    infos = [model_info(r.generated, absolute_outputs=ext.absolute_outputs,
                        plant=r.plant) for r in results]
    segments = layout(results, infos)
    true = [poses(infos[s.case], np.asarray(s.trace.qpos)) for s in segments]
    files: list[Path] = []
    messages: dict[str, int] = {}
    if log.mcap:
        path = folder / MCAP_FILE
        messages = _write_mcap(path, scenario_text=scenario_text, scenario=scenario,
                               results=results, infos=infos, segments=segments, true=true,
                               ext=ext)
        files.append(path)
    magnify, auto = 1.0, log.magnify is None
    if log.rerun:
        if auto:
            disp = max((max_displacement(infos[s.case], np.asarray(s.trace.qpos), p)
                        for s, p in zip(segments, true)), default=0.0)
            size = max(i.extent for i in infos)
            magnify = AUTO_MAGNIFY_FRACTION * size / disp if disp > 0 else 1.0
        else:
            magnify = float(log.magnify)
        path = folder / RRD_FILE
        _write_rrd(path, scenario_text=scenario_text, scenario=scenario, results=results,
                   infos=infos, segments=segments, true=true, magnify=magnify, auto=auto,
                   ext=ext)
        files.append(path)
    frames = sum(len(s.trace.time_s) for s in segments)
    return LogSummary(tuple(files), frames, messages, magnify, auto)


def _require(module: str, key: str, package: str):
    try:
        return __import__(module, fromlist=["_"])
    except ImportError as err:
        raise SatsimError(f"outputs.log.{key}: true needs the Python package {package!r} "
                          f"({err}); install it or set outputs.log.{key}: false") from err


def versions() -> dict[str, str]:
    out = {"satsim": satsim.__version__, "mujoco": mujoco.__version__,
           "numpy": np.__version__, "python": platform.python_version()}
    for pkg in ("mcap", "rerun-sdk"):
        try:
            out[pkg] = version(pkg)
        except PackageNotFoundError:
            out[pkg] = "not installed"
    return out


def _simulation_meta(scenario, infos: list[ModelInfo]) -> dict[str, str]:
    a, log = scenario.analysis, scenario.outputs.log
    m = infos[0].model if infos else None
    return {
        "method": a.method.value,
        "timestep_s": repr(float(m.opt.timestep if m else a.timestep_s)),
        "integrator": a.integrator.value,
        "mujoco_integrator": (mujoco.mjtIntegrator(m.opt.integrator).name if m else ""),
        "force_amplitude_n": repr(float(a.force_amplitude_n)),
        "frames_per_period": str(log.frames_per_period),
        "periods": repr(float(log.periods)),
        "gravity_m_s2": json.dumps(m.opt.gravity.tolist() if m else None),
    }


# -------------------------------------------------------------------------------- MCAP

_COMMON = {
    "t_s": {"type": "number", "description": "time within this dwell (s); each dwell starts "
            "at t = 0 in simulation; the message log time is the run's continuous time line "
            "(a run-up: its simulation time)"},
    "freq_hz": {"type": "number", "description": "drive frequency of this dwell (Hz); in a "
                "run-up the wheel rotation frequency (order 1) of the speed schedule at this "
                "frame (Hz)"},
    "input": {"type": "string", "description": "the drive input swept in this dwell "
              "('run_up' in a run-up)"},
    "case": {"type": "integer", "description": "study case index (0 without a study); "
             "metadata record 'cases' gives its parameter value"},
}
_VEC3 = {"type": "object", "properties": {a: {"type": "number"} for a in "xyz"},
         "required": list("xyz")}
_QUAT = {"type": "object", "properties": {a: {"type": "number"} for a in "xyzw"},
         "required": list("xyzw")}
_TIME = {"type": "object", "title": "time", "properties": {
    "sec": {"type": "integer", "minimum": 0},
    "nsec": {"type": "integer", "minimum": 0, "maximum": 999999999}}}


def _schema(title: str, description: str, properties: dict) -> bytes:
    props = {**properties, **_COMMON}
    return json.dumps({"title": title, "description": description, "type": "object",
                       "properties": props, "required": list(props)}).encode()


def _vec(description: str) -> dict:
    return {**_VEC3, "description": description}


class _Channels:
    """Registers (topic, schema) pairs once; counts messages per topic."""

    def __init__(self, writer):
        self.writer = writer
        self.ids: dict[tuple[str, bytes], int] = {}
        self.schemas: dict[bytes, int] = {}
        self.counts: dict[str, int] = {}

    def channel(self, topic: str, title: str, schema: bytes, metadata: dict[str, str]) -> int:
        key = (topic, schema + json.dumps(metadata, sort_keys=True).encode())
        if key not in self.ids:
            if schema not in self.schemas:
                self.schemas[schema] = self.writer.register_schema(title, "jsonschema", schema)
            self.ids[key] = self.writer.register_channel(topic, "json", self.schemas[schema],
                                                         metadata)
            self.counts.setdefault(topic, 0)
        return self.ids[key]

    def add(self, channel: int, topic: str, ns: np.ndarray, messages: list[str]) -> None:
        """Messages (JSON text) stamped with log times ns (n,)."""
        count = self.counts[topic]
        add = self.writer.add_message
        for seq, (t, text) in enumerate(zip(ns.tolist(), messages), start=count):
            add(channel, t, text.encode(), t, seq)
        self.counts[topic] = count + len(messages)


#: Placeholders in message templates: a float (written as repr, which is what json writes
#: for a finite float: it round-trips exactly), an int, a string without JSON escapes.
_F, _I, _S = "\x00f", "\x00i", "\x00s"


def _template(message: dict) -> str:
    """A %-format string of ``message``'s JSON text with the placeholders as %r / %d / %s.

    Formatting rows into one template is several times faster than json.dumps per message.
    """
    text = json.dumps(message, separators=(",", ":")).replace("%", "%%")
    for mark, spec in ((_F, "%r"), (_I, "%d"), (_S, "\"%s\"")):
        text = text.replace(json.dumps(mark), spec)
    return text


def _rows(template: str, table: np.ndarray, topic: str) -> list[str]:
    """One message per row of ``table`` (n x placeholders), all finite."""
    if not np.isfinite(table).all():
        raise ValueError(f"{topic}: non-finite values in the trace; the simulation diverged")
    return [template % tuple(row) for row in table.tolist()]


def _write_mcap(path: Path, *, scenario_text: str, scenario, results, infos, segments,
                true, ext: LogExtension) -> dict[str, int]:
    mcap_writer = _require("mcap.writer", "mcap", "mcap")
    with open(path, "wb") as fh:
        writer = mcap_writer.Writer(fh)
        writer.start(profile="", library=f"satsim {satsim.__version__}")
        writer.add_metadata("scenario", {"name": scenario.name, "yaml": scenario_text})
        writer.add_metadata("versions", versions())
        writer.add_metadata("simulation", _simulation_meta(scenario, infos))
        study = scenario.study
        writer.add_metadata("cases", {
            "count": str(len(results)),
            "parameter": study.parameter if study else "",
            "values": json.dumps([_jsonable(r.study_value) for r in results]),
        })
        writer.add_metadata("timeline", {
            "description": "dwells laid end to end; log_time (ns) = (offset_s + t_s - t0_s) "
                           "* 1e9 for each segment",
            "segments": json.dumps([{
                "case": s.case, "input": s.trace.input_name, "freq_hz": _freq_meta(s.trace),
                "offset_s": s.offset_s, "t0_s": s.t0_s, "end_s": s.end_s,
                "frames": len(s.trace.time_s)} for s in segments]),
        })
        for c, (res, info) in enumerate(zip(results, infos)):
            writer.add_attachment(create_time=0, log_time=0, name=f"model_case{c}.xml",
                                  media_type="application/xml",
                                  data=res.generated.xml.encode())
            for f in info.flexes:
                writer.add_metadata(f"flex/{f.name}/case{c}", {
                    "dim": str(f.dim), "vertex_count": str(f.vertnum),
                    "cells": json.dumps(f.cells.tolist()),
                    "description": "cells: vertex ids (local to the flex, the order of the "
                                   "/flex points) of each triangle (dim 2, 3) or edge (dim 1)"})
        for name, record in ext.metadata().items():
            writer.add_metadata(name, record)
        ch = _Channels(writer)
        for seg, p in zip(segments, true):
            _segment_messages(ch, infos[seg.case], seg, p)
        ext.mcap(ch, infos, segments)
        writer.finish()
    return dict(ch.counts)


def _jsonable(value):
    try:
        json.dumps(value)
        return value
    except TypeError:
        return repr(value)


def _drive_messages(ch: _Channels, info: ModelInfo, seg: Segment, drive: np.ndarray,
                    ns_sens: np.ndarray, t_s: np.ndarray, common: dict) -> None:
    """/drive: the swept input's drive signal (dwells and multisines)."""
    drive_id = ch.channel("/drive", "satsim.Drive", _schema(
        "satsim.Drive", "Applied drive force of the swept input, held over the step "
        "[t_s, t_s + timestep] (MuJoCo zero-order hold)",
        {"force_n": {"type": "number", "description": "drive signal u (N); actuator ctrl = "
                     "u times the input's pattern"},
         "force_world_n": _vec("total world force of the input, u times its directions at "
                               "the reference pose (N); null if it drives non-site actuators")}),
        {"unit": "N", "frame": "world"})
    direction = info.drive_world[seg.input_index]
    if np.isnan(direction).any():
        fmt = _template({"force_n": _F, "force_world_n": None, **common})
        table = np.column_stack([drive, t_s])
    else:
        fmt = _template({"force_n": _F, "force_world_n": dict.fromkeys("xyz", _F), **common})
        table = np.column_stack([drive, drive[:, None] * direction[None, :], t_s])
    ch.add(drive_id, "/drive", ns_sens, _rows(fmt, table, "/drive"))


def _segment_messages(ch: _Channels, info: ModelInfo, seg: Segment, p: Poses) -> None:
    """All messages of one dwell, channel by channel."""
    tr = seg.trace
    t_s = np.asarray(tr.time_s, dtype=float)
    ts_s = np.asarray(tr.state_time_s, dtype=float)
    ns_sens, ns_state = _ns(seg.timeline(t_s)), _ns(seg.timeline(ts_s))
    # Every table ends with the columns t_s, freq_hz (the frame's time and frequency).
    common = {"t_s": _F, "freq_hz": _F, "input": tr.input_name, "case": seg.case}
    freq = frame_freqs(tr)
    t_s, ts_s = np.column_stack([t_s, freq]), np.column_stack([ts_s, freq])
    sens = np.asarray(tr.sensordata, dtype=float)
    qpos, qvel = np.asarray(tr.qpos, dtype=float), np.asarray(tr.qvel, dtype=float)
    xyz = dict.fromkeys("xyz", _F)
    stamp = {"sec": _I, "nsec": _I}
    sec_nsec = np.column_stack([ns_state // _NS, ns_state % _NS])
    if tr.drive_n is not None:
        _drive_messages(ch, info, seg, np.asarray(tr.drive_n, dtype=float), ns_sens, t_s,
                        common)

    for name, adr, site in info.accelerometers:
        topic = f"/accel/{name}"
        cid = ch.channel(topic, "satsim.Acceleration", _schema(
            "satsim.Acceleration", f"MuJoCo accelerometer '{name}' at site '{site}': linear "
            "acceleration in the site's frame (m/s^2), at t_s",
            {"acceleration_m_s2": _vec("acceleration, site frame (m/s^2)")}),
            {"unit": "m/s^2", "frame": f"site {site}", "sensor": name})
        fmt = _template({"acceleration_m_s2": xyz, **common})
        ch.add(cid, topic, ns_sens, _rows(fmt, np.column_stack([sens[:, adr:adr + 3], t_s]),
                                          topic))

    if info.output_names:
        values = sens @ info.W0.T + info.offsets
        props = {o: {"type": "number", "description": f"{o} (sensor part W0 s + offset), {u}"
                     + ("" if full else "; the output also has a rate or drive part not "
                        "included here")}
                 for o, u, full in zip(info.output_names, info.value_units, info.complete)}
        cid = ch.channel("/outputs", "satsim.Outputs", _schema(
            "satsim.Outputs", "Each FRF output's sensor part W0 sensordata + offset at t_s, "
            "for the drive amplitude of the run (not normalised): e.g. the reaction force "
            "into the base or boundary (N), or an acceleration (m/s^2)",
            {"values": {"type": "object", "properties": props, "required": list(props)}}),
            {"units": json.dumps(dict(zip(info.output_names, info.value_units)))})
        fmt = _template({"values": dict.fromkeys(info.output_names, _F), **common})
        ch.add(cid, "/outputs", ns_sens, _rows(fmt, np.column_stack([values, t_s]), "/outputs"))

    for name, qadr, dadr in info.hinges:
        topic = f"/hinge/{name}"
        cid = ch.channel(topic, "satsim.Hinge", _schema(
            "satsim.Hinge", f"Hinge joint '{name}' (e.g. a wheel's spin): angle and speed "
            "after the step, at t_s",
            {"angle_rad": {"type": "number", "description": "joint angle (rad)"},
             "speed_rad_s": {"type": "number", "description": "joint speed (rad/s)"}}),
            {"unit": "rad, rad/s", "joint": name})
        fmt = _template({"angle_rad": _F, "speed_rad_s": _F, **common})
        table = np.column_stack([qpos[:, qadr], qvel[:, dadr], ts_s])
        ch.add(cid, topic, ns_state, _rows(fmt, table, topic))

    if len(info.bodies):
        cid = ch.channel("/bodies", "foxglove.PosesInFrame", _schema(
            "foxglove.PosesInFrame", "World poses of the bodies (true, not magnified) after "
            "the step, at t_s: position (m), orientation quaternion; poses[i] is body "
            "names[i] of the channel metadata 'bodies' (" + ", ".join(info.body_names) + ")",
            {"timestamp": {**_TIME, "description": "log time"},
             "frame_id": {"type": "string", "description": "always 'world'"},
             "poses": {"type": "array", "items": {
                 "title": "foxglove.Pose", "type": "object",
                 "properties": {"position": _vec("body origin, world (m)"),
                                "orientation": {**_QUAT, "description": "world"}},
                 "required": ["position", "orientation"]}}}),
            {"bodies": json.dumps(list(info.body_names)), "unit": "m", "frame": "world"})
        pose = {"position": xyz, "orientation": dict.fromkeys("xyzw", _F)}
        fmt = _template({"timestamp": stamp, "frame_id": "world",
                         "poses": [pose] * len(info.bodies), **common})
        quat_xyzw = np.concatenate([p.xquat[..., 1:], p.xquat[..., :1]], axis=-1)
        per_body = np.concatenate([p.xpos, quat_xyzw], axis=-1).reshape(len(ts_s), -1)
        ch.add(cid, "/bodies", ns_state,
               _rows(fmt, np.column_stack([sec_nsec, per_body, ts_s]), "/bodies"))

    for f in info.flexes:
        topic = f"/flex/{f.name}"
        cid = ch.channel(topic, "foxglove.PointCloud", _schema(
            "foxglove.PointCloud", f"Vertex positions of flex '{f.name}' (world, m, true, not "
            "magnified) after the step, at t_s: float64 x, y, z per vertex in 'data' (base64, "
            "little-endian); triangles in metadata record 'flex/<name>/case<k>'",
            {"timestamp": {**_TIME, "description": "log time"},
             "frame_id": {"type": "string"},
             "pose": {"type": "object", "properties": {"position": _VEC3,
                                                       "orientation": _QUAT}},
             "point_stride": {"type": "integer", "description": "bytes per point (24)"},
             "fields": {"type": "array", "items": {"type": "object", "properties": {
                 "name": {"type": "string"}, "offset": {"type": "integer"},
                 "type": {"type": "integer", "description": "foxglove.NumericType, 8 = "
                          "FLOAT64"}}}},
             "data": {"type": "string", "contentEncoding": "base64",
                      "description": "vertex positions (m)"}}),
            {"unit": "m", "frame": "world", "vertex_count": str(f.vertnum)})
        fmt = _template({
            "timestamp": stamp, "frame_id": "world",
            "pose": {"position": dict.fromkeys("xyz", 0.0),
                     "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}},
            "point_stride": 24,
            "fields": [{"name": a, "offset": 8 * i, "type": _FLOAT64} for i, a in enumerate("xyz")],
            "data": _S, **common})
        v = np.ascontiguousarray(p.flexvert[:, f.vertadr:f.vertadr + f.vertnum], dtype="<f8")
        if not np.isfinite(v).all():
            raise ValueError(f"{topic}: non-finite values in the trace; the simulation diverged")
        ch.add(cid, topic, ns_state, [
            fmt % (sec, nsec, base64.b64encode(v[k].tobytes()).decode(), *tail)
            for k, ((sec, nsec), tail) in enumerate(zip(sec_nsec.tolist(), ts_s.tolist()))])


def read_flex_points(message: dict) -> np.ndarray:
    """(nvert x 3) vertex positions from a decoded ``/flex/<name>`` message."""
    return np.frombuffer(base64.b64decode(message["data"]), dtype="<f8").reshape(-1, 3)


# ------------------------------------------------------------------------------- Rerun


def _rgba8(rgba) -> np.ndarray:
    return np.clip(np.round(np.asarray(rgba, dtype=float) * 255), 0, 255).astype(np.uint8)


def _xyzw(wxyz) -> list[float]:
    w, x, y, z = (float(v) for v in wxyz)
    return [x, y, z, w]


def _geom_archetype(rr, m: mujoco.MjModel, g: int):
    """A Rerun archetype drawing geom g in its body's frame, or None (planes, meshes, ...)."""
    kind = m.geom_type[g]
    size = np.asarray(m.geom_size[g], dtype=float)
    pose = {"centers": [m.geom_pos[g].tolist()],
            "quaternions": [rr.Quaternion(xyzw=_xyzw(m.geom_quat[g]))],
            "colors": [_rgba8(m.geom_rgba[g])], "fill_mode": "solid"}
    T = mujoco.mjtGeom
    if kind == T.mjGEOM_BOX:
        return rr.Boxes3D(half_sizes=[size.tolist()], **pose)
    if kind == T.mjGEOM_CYLINDER:
        return rr.Cylinders3D(lengths=[2 * size[1]], radii=[size[0]], **pose)
    if kind == T.mjGEOM_SPHERE:
        return rr.Ellipsoids3D(half_sizes=[[size[0]] * 3], **pose)
    if kind == T.mjGEOM_ELLIPSOID:
        return rr.Ellipsoids3D(half_sizes=[size.tolist()], **pose)
    if kind == T.mjGEOM_CAPSULE:
        q = np.asarray(m.geom_quat[g], dtype=float)
        mat = np.zeros(9)
        mujoco.mju_quat2Mat(mat, q)
        start = m.geom_pos[g] - mat.reshape(3, 3)[:, 2] * size[1]
        return rr.Capsules3D(lengths=[2 * size[1]], radii=[size[0]],
                             translations=[start.tolist()],
                             quaternions=pose["quaternions"], colors=pose["colors"])
    return None


def _path(*parts: str) -> str:
    import rerun as rr

    return "/".join([parts[0], *(rr.escape_entity_path_part(p) for p in parts[1:])])


def _blueprint(rrb, magnify: float, auto: bool, has_hinges: bool, has_other: bool,
               center: np.ndarray, size: float, *, frf: bool = True, extra: list = (),
               frequency_label: str = LogExtension.frequency_label):
    how = "auto" if auto else "outputs.log.magnify"
    eye = rrb.archetypes.EyeControls3D(position=(center + size * np.array(EYE_OFFSET)).tolist(),
                                       look_target=center.tolist(), eye_up=[0.0, 1.0, 0.0])
    views = [rrb.TimeSeriesView(origin="series/force", name="forces (N)"),
             rrb.TimeSeriesView(origin="series/accel", name="accelerations (m/s²)")]
    tabs = [*extra, rrb.TextDocumentView(origin="info", name="run info")]
    if frf:
        tabs.insert(0, rrb.TimeSeriesView(origin="frf", name="FRF (dB) — timeline frequency_mHz"))
    if has_other:
        tabs.insert(0, rrb.TimeSeriesView(origin="series/output", name="other outputs"))
    if has_hinges:
        tabs.insert(0, rrb.TimeSeriesView(origin="series/hinge", name="hinges (rad, rad/s)"))
    tabs.insert(0, rrb.TimeSeriesView(origin="series/drive_frequency_hz", name=frequency_label))
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(origin="world", eye_controls=eye,
                              name=f"model — displacements ×{magnify:.4g} ({how})"),
            rrb.Vertical(*views, rrb.Tabs(*tabs)),
            column_shares=[3, 2]),
        collapse_panels=False)


def _write_rrd(path: Path, *, scenario_text: str, scenario, results, infos, segments, true,
               magnify: float, auto: bool, ext: LogExtension) -> None:
    rr = _require("rerun", "rerun", "rerun-sdk")
    import rerun.blueprint as rrb

    # One id per scenario text: two different runs opened together stay apart.
    digest = hashlib.sha1(scenario_text.encode()).hexdigest()[:12]
    rec = rr.RecordingStream("satsim", recording_id=f"{scenario.name}-{digest}",
                             send_properties=False)
    rec.set_log_time_enabled(False)
    rec.set_log_tick_enabled(False)
    has_hinges = any(i.hinges for i in infos)
    has_other = any(u != "N" for i in infos for u in i.value_units)
    first = infos[0].model if infos else None
    center = np.asarray(first.stat.center, dtype=float) if first else np.zeros(3)
    has_frf = any(r.frf is not None for r in results)
    rec.save(path, default_blueprint=_blueprint(
        rrb, magnify, auto, has_hinges, has_other, center,
        max((i.extent for i in infos), default=1.0), frf=has_frf, extra=ext.views(rrb),
        frequency_label=ext.frequency_label))
    try:
        size = max((i.extent for i in infos), default=1.0)
        amp = max((float(np.max(np.abs(s.trace.drive_n))) for s in segments
                   if s.trace.drive_n is not None), default=0.0)
        arrow = ARROW_FRACTION * size / amp if amp > 0 else 0.0
        rec.send_recording_name(scenario.name)
        rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Y_UP, static=True)
        ver = versions()
        sim = _simulation_meta(scenario, infos)
        how = (f"automatic: the largest displacement is {AUTO_MAGNIFY_FRACTION * 100:g} % of "
               "the model size" if auto else "outputs.log.magnify")
        info_md = "\n".join([
            f"# {scenario.name}",
            (f"**Displacements magnified ×{magnify:.6g}** ({how}); model size (MuJoCo "
             f"stat.extent) {size:.4g} m."),
            f"Drive arrows: {arrow:.4g} m per N." if arrow else "",
            ext.timeline_text,
            "", "| setting | value |", "|---|---|",
            *(f"| {k} | {v} |" for k, v in {**sim, **ver}.items()),
        ])
        rec.log("info/run", rr.TextDocument(info_md, media_type="text/markdown"), static=True)
        rec.log("info/scenario", rr.TextDocument(f"```yaml\n{scenario_text}\n```",
                                                 media_type="text/markdown"), static=True)
        rec.send_property("satsim", rr.AnyValues(
            magnify=magnify, magnify_auto=auto, arrow_m_per_n=arrow,
            scenario=scenario.name, timestep_s=float(sim["timestep_s"]),
            integrator=sim["integrator"], satsim_version=ver["satsim"],
            mujoco_version=ver["mujoco"]))
        _rrd_series_styles(rr, rec, infos, drive=any(s.trace.drive_n is not None
                                                     for s in segments),
                           frequency_label=ext.frequency_label)
        for c, info in enumerate(infos):
            segs = [(s, p) for s, p in zip(segments, true) if s.case == c]
            start = segs[0][0].offset_s if segs else 0.0
            _rrd_geometry(rr, rec, info, start)
            if segs:
                _rrd_case(rr, rec, info, segs, magnify, arrow)
        if has_frf:
            _rrd_frf(rr, rec, results, scenario)
        ext.rerun(rr, rec, infos, segments)
        rec.flush()
    finally:
        rec.disconnect()


def _rrd_series_styles(rr, rec, infos: list[ModelInfo], *, drive: bool = True,
                       frequency_label: str = LogExtension.frequency_label) -> None:
    if drive:
        rec.log("series/force/drive", rr.SeriesLines(names="drive force (N)"), static=True)
    rec.log("series/drive_frequency_hz", rr.SeriesLines(names=frequency_label), static=True)
    seen = set()
    for info in infos:
        for name, _, _ in info.accelerometers:
            for a in "xyz":
                p = _path("series/accel", name, a)
                if p not in seen:
                    rec.log(p, rr.SeriesLines(names=f"{name} {a} (m/s²)"), static=True)
                    seen.add(p)
        for o, u in zip(info.output_names, info.value_units):
            p = _output_path(o, u)
            if p not in seen:
                rec.log(p, rr.SeriesLines(names=f"{o} ({u})"), static=True)
                seen.add(p)
        for name, _, _ in info.hinges:
            for q, u in (("angle", "rad"), ("speed", "rad/s")):
                p = _path("series/hinge", name, q)
                if p not in seen:
                    rec.log(p, rr.SeriesLines(names=f"{name} {q} ({u})"), static=True)
                    seen.add(p)


def _output_path(name: str, unit: str) -> str:
    return _path("series/force" if unit == "N" else "series/output", name)


def _rrd_geometry(rr, rec, info: ModelInfo, start_s: float) -> None:
    """Shapes of the world's geoms and of each body in its frame, flex cells (at start_s)."""
    m = info.model
    rec.set_time("time", duration=start_s)
    for g in np.flatnonzero(m.geom_bodyid == 0):
        arch = _geom_archetype(rr, m, int(g))
        if arch is not None:
            rec.log(_path("world/ground", _name(m, mujoco.mjtObj.mjOBJ_GEOM, int(g), "geom")), arch)
    for b, bname in zip(info.bodies, info.body_names):
        geoms = np.flatnonzero(m.geom_bodyid == b)
        for g in geoms:
            arch = _geom_archetype(rr, m, int(g))
            if arch is not None:
                rec.log(_path("world/bodies", bname,
                              _name(m, mujoco.mjtObj.mjOBJ_GEOM, int(g), "geom")), arch)
        if not len(geoms):
            rec.log(_path("world/bodies", bname, "origin"),
                    rr.Points3D([[0.0, 0.0, 0.0]], radii=[0.01 * info.extent]))
    for f in info.flexes:
        color = _rgba8(f.rgba)
        p = _path("world/flex", f.name)
        if f.dim == 1:
            rec.log(p, rr.LineStrips3D.from_fields(colors=[color]))
        else:
            rec.log(p, rr.Mesh3D.from_fields(triangle_indices=f.cells,
                                             face_rendering="DoubleSided"))
    rec.reset_time()


def _displacement_colors(disp: np.ndarray, base: np.ndarray) -> np.ndarray:
    """(n x nv) displacement magnitudes -> (n x nv x 4) colours from ``base`` (still) to red
    (the largest displacement of these frames)."""
    top = float(np.max(disp, initial=0.0))
    s = (disp / top if top > 0 else np.zeros_like(disp)).astype(np.float32)[..., None]
    base = np.asarray(base, dtype=np.float32)
    hot = np.array([230.0, 40.0, 30.0, 255.0], dtype=np.float32)
    return (base + s * (hot - base) + 0.5).astype(np.uint8)


def vertex_normals(positions: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Area-weighted unit vertex normals (n x nv x 3, float32) of a triangle mesh per frame.

    Args:
      positions: (n x nv x 3) vertex positions; triangles: (k x 3) vertex ids.
    """
    import scipy.sparse

    n, nv, _ = positions.shape
    tri = np.asarray(triangles, dtype=np.int64)
    k = len(tri)
    by_vertex = np.ascontiguousarray(positions.transpose(1, 0, 2), dtype=np.float32)
    a, b, c = (by_vertex[tri[:, i]] for i in range(3))  # (k x n x 3) each
    u, v = b - a, c - a
    face = np.empty_like(u)  # u x v: length = twice the triangle's area
    face[..., 0] = u[..., 1] * v[..., 2] - u[..., 2] * v[..., 1]
    face[..., 1] = u[..., 2] * v[..., 0] - u[..., 0] * v[..., 2]
    face[..., 2] = u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]
    incidence = scipy.sparse.csr_matrix(
        (np.ones(3 * k, dtype=np.float32), (tri.ravel(), np.repeat(np.arange(k), 3))),
        shape=(nv, k))
    out = np.asarray(incidence @ face.reshape(k, 3 * n)).reshape(nv, n, 3).transpose(1, 0, 2)
    norm = np.sqrt(np.einsum("ijk,ijk->ij", out, out))[..., None]
    return np.divide(out, norm, out=np.zeros_like(out), where=norm > 0)


def _rrd_case(rr, rec, info: ModelInfo, segs, magnify: float, arrow: float) -> None:
    """Time-varying data of one case: poses, mesh, legs, drive arrows, scalar series."""
    m = info.model
    cat = np.concatenate
    t_sens = cat([s.timeline(s.trace.time_s) for s, _ in segs])
    t_state = cat([s.timeline(s.trace.state_time_s) for s, _ in segs])
    state_idx = [rr.TimeColumn("time", duration=t_state)]
    sens_idx = [rr.TimeColumn("time", duration=t_sens)]
    qpos = cat([np.asarray(s.trace.qpos, dtype=float) for s, _ in segs])
    # Bodies and sites: kinematics of the magnified qpos; flex vertices: x0 + a (x - x0).
    vis = poses(info, scaled_qpos(info, qpos, magnify), flex=False)
    n = len(t_state)
    ends = np.cumsum([len(s.trace.time_s) for s, _ in segs])
    bounds = list(zip(np.concatenate([[0], ends[:-1]]), ends))  # frames of each dwell

    for i, bname in enumerate(info.body_names):
        quat = np.column_stack([vis.xquat[:, i, 1:], vis.xquat[:, i, :1]])
        rec.send_columns(_path("world/bodies", bname), indexes=state_idx,
                         columns=rr.Transform3D.columns(translation=vis.xpos[:, i],
                                                        quaternion=quat))
    ref = reference_vertices(info) if info.flexes else None
    for f in info.flexes:
        sl = slice(f.vertadr, f.vertadr + f.vertnum)
        moved = cat([p.flexvert[:, sl] for _, p in segs]) - ref[None, sl]
        shown = ref[None, sl] + magnify * moved
        path = _path("world/flex", f.name)
        if f.dim == 1:
            rec.send_columns(path, indexes=state_idx, columns=rr.LineStrips3D.columns(
                strips=shown[:, f.cells].reshape(-1, 2, 3)).partition([len(f.cells)] * n))
            continue
        # Colour: displacement magnitude relative to the largest of its dwell (the shape of
        # the response at every frequency); geometry: magnified by one factor for the run.
        disp = np.linalg.norm(moved, axis=-1)
        base = _rgba8(f.rgba)
        colors = np.concatenate([_displacement_colors(disp[a:b], base) for a, b in bounds])
        rec.send_columns(path, indexes=state_idx, columns=rr.Mesh3D.columns(
            vertex_positions=shown.reshape(-1, 3),
            vertex_normals=vertex_normals(shown, f.cells).reshape(-1, 3),
            vertex_colors=colors.reshape(-1, 4)).partition([f.vertnum] * n))
    if info.tendons:
        lengths = {len(sites) for _, sites in info.tendons}
        if len(lengths) == 1:  # one array: much faster to convert than a list of strips
            idx = np.array([sites for _, sites in info.tendons])
            strips = vis.site_xpos[:, idx].reshape(-1, lengths.pop(), 3)
        else:
            strips = [vis.site_xpos[k, sites] for k in range(n) for _, sites in info.tendons]
        rec.send_columns("world/legs", indexes=state_idx, columns=rr.LineStrips3D.columns(
            strips=strips).partition([len(info.tendons)] * n))
        rgba = [_rgba8(m.tendon_rgba[m.tendon(name).id]) for name, _ in info.tendons]
        rec.set_time("time", duration=float(t_state[0]))
        rec.log("world/legs", rr.LineStrips3D.from_fields(
            colors=rgba, radii=[0.004 * info.extent] * len(rgba),
            labels=[name for name, _ in info.tendons], show_labels=False))
        rec.reset_time()

    drive = None
    if all(s.trace.drive_n is not None for s, _ in segs):  # dwells (a run-up has none)
        drive = cat([np.asarray(s.trace.drive_n, dtype=float) for s, _ in segs])
        _rrd_drive(rr, rec, info, segs, bounds, drive, vis, sens_idx, float(t_sens[0]), arrow)

    # Scalar series.
    sens = cat([np.asarray(s.trace.sensordata, dtype=float) for s, _ in segs])
    qvel = cat([np.asarray(s.trace.qvel, dtype=float) for s, _ in segs])
    freq = cat([frame_freqs(s.trace) for s, _ in segs])

    def series(path: str, values: np.ndarray, idx) -> None:
        rec.send_columns(path, indexes=idx, columns=rr.Scalars.columns(scalars=values))

    if drive is not None:
        series("series/force/drive", drive, sens_idx)
    series("series/drive_frequency_hz", freq, sens_idx)
    for name, adr, _ in info.accelerometers:
        for i, a in enumerate("xyz"):
            series(_path("series/accel", name, a), sens[:, adr + i], sens_idx)
    if info.output_names:
        values = sens @ info.W0.T + info.offsets
        for i, (o, u) in enumerate(zip(info.output_names, info.value_units)):
            series(_output_path(o, u), values[:, i], sens_idx)
    for name, qadr, dadr in info.hinges:
        series(_path("series/hinge", name, "angle"), qpos[:, qadr], state_idx)
        series(_path("series/hinge", name, "speed"), qvel[:, dadr], state_idx)


def _rrd_drive(rr, rec, info: ModelInfo, segs, bounds, drive: np.ndarray, vis: Poses, sens_idx,
               t0: float, arrow: float) -> None:
    """Drive arrows: one per driven site actuator, at its (magnified) site position."""
    m = info.model
    per_act = _drive_directions(m)
    arrows_v, arrows_o, counts = [], [], []
    for (a, b), (seg, _) in zip(bounds, segs):
        acts = [i for i in np.flatnonzero(info.G[seg.input_index])
                if not np.isnan(per_act[i]).any()]
        weight = info.G[seg.input_index, acts][:, None] * per_act[acts]  # (k x 3) N per unit
        arrows_v.append((arrow * drive[a:b, None, None] * weight[None]).reshape(-1, 3))
        arrows_o.append(vis.site_xpos[a:b][:, m.actuator_trnid[acts, 0]].reshape(-1, 3))
        counts += [len(acts)] * (b - a)
    if sum(counts):
        rec.send_columns("world/drive", indexes=sens_idx, columns=rr.Arrows3D.columns(
            vectors=np.concatenate(arrows_v), origins=np.concatenate(arrows_o)).partition(counts))
        rec.set_time("time", duration=t0)
        rec.log("world/drive", rr.Arrows3D.from_fields(colors=[[220, 30, 30, 255]],
                                                        radii=[0.006 * info.extent]))
        rec.reset_time()


def _rrd_frf(rr, rec, results, scenario) -> None:
    """FRF curves (dB) as scalar series on the ``frequency_mHz`` timeline."""
    study = scenario.study
    for c, res in enumerate(results):
        sweep = res.frf
        idx = [rr.TimeColumn("frequency_mHz",
                             sequence=np.round(np.asarray(sweep.freqs_hz) * 1000).astype(np.int64))]
        label = ""
        if study is not None:
            label = f" [{study.label or study.parameter} = {res.study_value}]"
        for out in sweep.outputs:
            curves = {sweep.method: out.response, "linear": out.linear, "exact": out.exact}
            for kind, h in curves.items():
                if h is None or (kind == "linear" and sweep.method == "frequency_domain"):
                    continue
                parts = ["frf", out.name] + ([f"case{c}"] if study is not None else []) + [kind]
                p = _path(*parts)
                db = to_db(np.asarray(h))
                db = np.where(np.isfinite(db), db, np.nan)
                rec.log(p, rr.SeriesLines(names=f"{out.name} {kind} (dB re 1 {out.unit}){label}"),
                        static=True)
                rec.send_columns(p, indexes=idx, columns=rr.Scalars.columns(scalars=db))
