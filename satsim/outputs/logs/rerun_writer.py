"""``recording.rrd``: the Rerun recording (default layout, run info, the model's motion,
scalar series, FRF curves) of the logged traces.

``rerun`` is imported only when the file is written. Entities and units: docs/logging.md.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np

from satsim.analysis.frf import to_db
from satsim.outputs.logs.common import (
    AUTO_MAGNIFY_FRACTION,
    LOG_PACKAGES,
    LogExtension,
    entity_path,
    require,
)
from satsim.outputs.logs.kinematics import Poses, poses, reference_vertices, scaled_qpos
from satsim.outputs.logs.model import ModelInfo
from satsim.outputs.logs.rerun_shapes import (
    displacement_colors,
    log_geometry,
    rgba8,
    vertex_normals,
)
from satsim.outputs.logs.timeline import frame_freqs
from satsim.outputs.provenance import simulation_settings, versions
from satsim.scenario.schema import Method
from satsim.simulation.plant import site_force_directions

#: Drive arrows: the largest drive force is drawn this long, as a fraction of the model size.
ARROW_FRACTION = 0.25
#: Default Rerun camera: from the model centre, this many model sizes along x, y (up), z.
EYE_OFFSET = (0.75, 0.4, 0.95)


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


def write_rrd(path: Path, *, scenario_text: str, scenario, results, infos, segments, true,
               magnify: float, auto: bool, ext: LogExtension) -> None:
    rr = require("rerun", "rerun", "rerun-sdk")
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
        ver = versions(*LOG_PACKAGES)
        sim = simulation_settings(scenario, first)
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
            log_geometry(rr, rec, info, start)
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
                p = entity_path("series/accel", name, a)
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
                p = entity_path("series/hinge", name, q)
                if p not in seen:
                    rec.log(p, rr.SeriesLines(names=f"{name} {q} ({u})"), static=True)
                    seen.add(p)


def _output_path(name: str, unit: str) -> str:
    return entity_path("series/force" if unit == "N" else "series/output", name)


def _rrd_case(rr, rec, info: ModelInfo, segs, magnify: float, arrow: float) -> None:
    """Time-varying data of one case: poses, mesh, legs, drive arrows, scalar series."""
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

    _rrd_bodies(rr, rec, info, vis, state_idx)
    _rrd_flexes(rr, rec, info, segs, bounds, magnify, state_idx, n)
    if info.tendons:
        _rrd_legs(rr, rec, info, vis, state_idx, n, float(t_state[0]))
    drive = None
    if all(s.trace.drive_n is not None for s, _ in segs):  # dwells (a run-up has none)
        drive = cat([np.asarray(s.trace.drive_n, dtype=float) for s, _ in segs])
        _rrd_drive(rr, rec, info, segs, bounds, drive, vis, sens_idx, float(t_sens[0]), arrow)
    _rrd_case_series(rr, rec, info, segs, qpos, drive, sens_idx, state_idx)


def _rrd_bodies(rr, rec, info: ModelInfo, vis: Poses, state_idx) -> None:
    """Body transforms at the (magnified) poses ``vis``."""
    for i, bname in enumerate(info.body_names):
        quat = np.column_stack([vis.xquat[:, i, 1:], vis.xquat[:, i, :1]])
        rec.send_columns(entity_path("world/bodies", bname), indexes=state_idx,
                         columns=rr.Transform3D.columns(translation=vis.xpos[:, i],
                                                        quaternion=quat))


def _rrd_flexes(rr, rec, info: ModelInfo, segs, bounds, magnify: float, state_idx,
                n: int) -> None:
    """Flexes: magnified line strips (dim 1) or meshes coloured by displacement."""
    cat = np.concatenate
    ref = reference_vertices(info) if info.flexes else None
    for f in info.flexes:
        sl = slice(f.vertadr, f.vertadr + f.vertnum)
        moved = cat([p.flexvert[:, sl] for _, p in segs]) - ref[None, sl]
        shown = ref[None, sl] + magnify * moved
        path = entity_path("world/flex", f.name)
        if f.dim == 1:
            rec.send_columns(path, indexes=state_idx, columns=rr.LineStrips3D.columns(
                strips=shown[:, f.cells].reshape(-1, 2, 3)).partition([len(f.cells)] * n))
            continue
        # Colour: displacement magnitude relative to the largest of its dwell (the shape of
        # the response at every frequency); geometry: magnified by one factor for the run.
        disp = np.linalg.norm(moved, axis=-1)
        base = rgba8(f.rgba)
        colors = np.concatenate([displacement_colors(disp[a:b], base) for a, b in bounds])
        rec.send_columns(path, indexes=state_idx, columns=rr.Mesh3D.columns(
            vertex_positions=shown.reshape(-1, 3),
            vertex_normals=vertex_normals(shown, f.cells).reshape(-1, 3),
            vertex_colors=colors.reshape(-1, 4)).partition([f.vertnum] * n))


def _rrd_legs(rr, rec, info: ModelInfo, vis: Poses, state_idx, n: int, t0: float) -> None:
    """Legs (tendons) as line strips through their (magnified) sites."""
    m = info.model
    lengths = {len(sites) for _, sites in info.tendons}
    if len(lengths) == 1:  # one array: much faster to convert than a list of strips
        idx = np.array([sites for _, sites in info.tendons])
        strips = vis.site_xpos[:, idx].reshape(-1, lengths.pop(), 3)
    else:
        strips = [vis.site_xpos[k, sites] for k in range(n) for _, sites in info.tendons]
    rec.send_columns("world/legs", indexes=state_idx, columns=rr.LineStrips3D.columns(
        strips=strips).partition([len(info.tendons)] * n))
    rgba = [rgba8(m.tendon_rgba[m.tendon(name).id]) for name, _ in info.tendons]
    rec.set_time("time", duration=t0)
    rec.log("world/legs", rr.LineStrips3D.from_fields(
        colors=rgba, radii=[0.004 * info.extent] * len(rgba),
        labels=[name for name, _ in info.tendons], show_labels=False))
    rec.reset_time()


def _rrd_case_series(rr, rec, info: ModelInfo, segs, qpos: np.ndarray, drive, sens_idx,
                     state_idx) -> None:
    """Scalar series of one case: drive, frequency, accelerometers, outputs, hinges."""
    cat = np.concatenate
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
            series(entity_path("series/accel", name, a), sens[:, adr + i], sens_idx)
    if info.output_names:
        values = sens @ info.W0.T + info.offsets
        for i, (o, u) in enumerate(zip(info.output_names, info.value_units)):
            series(_output_path(o, u), values[:, i], sens_idx)
    for name, qadr, dadr in info.hinges:
        series(entity_path("series/hinge", name, "angle"), qpos[:, qadr], state_idx)
        series(entity_path("series/hinge", name, "speed"), qvel[:, dadr], state_idx)


def _rrd_drive(rr, rec, info: ModelInfo, segs, bounds, drive: np.ndarray, vis: Poses, sens_idx,
               t0: float, arrow: float) -> None:
    """Drive arrows: one per driven site actuator, at its (magnified) site position."""
    m = info.model
    per_act = site_force_directions(m)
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
                if h is None or (kind == "linear" and sweep.method == Method.FREQUENCY_DOMAIN):
                    continue
                parts = ["frf", out.name] + ([f"case{c}"] if study is not None else []) + [kind]
                p = entity_path(*parts)
                db = to_db(np.asarray(h))
                db = np.where(np.isfinite(db), db, np.nan)
                rec.log(p, rr.SeriesLines(names=f"{out.name} {kind} (dB re 1 {out.unit}){label}"),
                        static=True)
                rec.send_columns(p, indexes=idx, columns=rr.Scalars.columns(scalars=db))
