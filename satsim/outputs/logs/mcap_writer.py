"""``log.mcap``: JSON channels (schemas, metadata, one message per frame) of the logged traces.

``mcap`` is imported only when the file is written. Channels and units: docs/logging.md.
"""

from __future__ import annotations

import base64
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import satsim
from satsim.outputs.logs.common import LOG_PACKAGES, Channels, LogExtension, require
from satsim.outputs.logs.kinematics import Poses
from satsim.outputs.logs.model import ModelInfo
from satsim.outputs.logs.timeline import NS, Segment, frame_freqs, freq_meta, log_ns
from satsim.outputs.provenance import simulation_settings, versions

#: foxglove.NumericType FLOAT64 (PackedElementField.type): vertex data keep full precision.
_FLOAT64 = 8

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


def channel_schema(title: str, description: str, properties: dict) -> bytes:
    """A channel's JSON schema: ``properties`` then the fields every message carries
    (t_s, freq_hz, input, case), all required."""
    props = {**properties, **_COMMON}
    return json.dumps({"title": title, "description": description, "type": "object",
                       "properties": props, "required": list(props)}).encode()


def _vec(description: str) -> dict:
    return {**_VEC3, "description": description}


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


def write_mcap(path: Path, *, scenario_text: str, scenario, results, infos, segments,
                true, ext: LogExtension) -> dict[str, int]:
    mcap_writer = require("mcap.writer", "mcap", "mcap")
    with open(path, "wb") as fh:
        writer = mcap_writer.Writer(fh)
        writer.start(profile="", library=f"satsim {satsim.__version__}")
        writer.add_metadata("scenario", {"name": scenario.name, "yaml": scenario_text})
        writer.add_metadata("versions", versions(*LOG_PACKAGES))
        writer.add_metadata("simulation",
                            simulation_settings(scenario, infos[0].model if infos else None))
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
                "case": s.case, "input": s.trace.input_name, "freq_hz": freq_meta(s.trace),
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
        ch = Channels(writer)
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


def _drive_messages(ch: Channels, info: ModelInfo, seg: Segment, drive: np.ndarray,
                    ns_sens: np.ndarray, t_s: np.ndarray, common: dict) -> None:
    """/drive: the swept input's drive signal (dwells and multisines)."""
    drive_id = ch.channel("/drive", "satsim.Drive", channel_schema(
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


@dataclass(frozen=True)
class _Frames:
    """One dwell's frames as the message tables need them (tables end with t_s or ts_s)."""

    ns_sens: np.ndarray  # log times (ns) of the sensor frames
    ns_state: np.ndarray  # log times (ns) of the state frames
    t_s: np.ndarray  # (n x 2) sensor frame time (s), frequency (Hz)
    ts_s: np.ndarray  # (n x 2) state frame time (s), frequency (Hz)
    sec_nsec: np.ndarray  # (n x 2) state log times as (sec, nsec)
    common: dict  # the template of the fields every message carries
    sens: np.ndarray  # sensordata
    qpos: np.ndarray
    qvel: np.ndarray


def _frames(seg: Segment) -> _Frames:
    """The time columns, log times and traces of one dwell."""
    tr = seg.trace
    t_s = np.asarray(tr.time_s, dtype=float)
    ts_s = np.asarray(tr.state_time_s, dtype=float)
    ns_sens, ns_state = log_ns(seg.timeline(t_s)), log_ns(seg.timeline(ts_s))
    freq = frame_freqs(tr)
    return _Frames(
        ns_sens=ns_sens, ns_state=ns_state,
        t_s=np.column_stack([t_s, freq]), ts_s=np.column_stack([ts_s, freq]),
        sec_nsec=np.column_stack([ns_state // NS, ns_state % NS]),
        common={"t_s": _F, "freq_hz": _F, "input": tr.input_name, "case": seg.case},
        sens=np.asarray(tr.sensordata, dtype=float),
        qpos=np.asarray(tr.qpos, dtype=float), qvel=np.asarray(tr.qvel, dtype=float))


def _segment_messages(ch: Channels, info: ModelInfo, seg: Segment, p: Poses) -> None:
    """All messages of one dwell, channel by channel."""
    fr = _frames(seg)
    if seg.trace.drive_n is not None:
        _drive_messages(ch, info, seg, np.asarray(seg.trace.drive_n, dtype=float), fr.ns_sens,
                        fr.t_s, fr.common)
    _accel_messages(ch, info, fr)
    _output_messages(ch, info, fr)
    _hinge_messages(ch, info, fr)
    _body_messages(ch, info, fr, p)
    _flex_messages(ch, info, fr, p)


def _series(ch: Channels, topic: str, schema: str, description: str, fields: dict,
            metadata: dict, row: dict, ns: np.ndarray, table: np.ndarray) -> None:
    """One channel (its JSON schema: ``fields``) and its messages: ``table``'s rows in the
    ``row`` layout at times ``ns``."""
    cid = ch.channel(topic, schema, channel_schema(schema, description, fields), metadata)
    ch.add(cid, topic, ns, _rows(_template(row), table, topic))


def _accel_messages(ch: Channels, info: ModelInfo, fr: _Frames) -> None:
    """/accel/<name>: each accelerometer's reading."""
    for name, adr, site in info.accelerometers:
        _series(ch, f"/accel/{name}", "satsim.Acceleration",
                f"MuJoCo accelerometer '{name}' at site '{site}': linear acceleration in the "
                "site's frame (m/s^2), at t_s",
                {"acceleration_m_s2": _vec("acceleration, site frame (m/s^2)")},
                {"unit": "m/s^2", "frame": f"site {site}", "sensor": name},
                {"acceleration_m_s2": dict.fromkeys("xyz", _F), **fr.common}, fr.ns_sens,
                np.column_stack([fr.sens[:, adr:adr + 3], fr.t_s]))


def _output_messages(ch: Channels, info: ModelInfo, fr: _Frames) -> None:
    """/outputs: each FRF output's sensor part (none without outputs)."""
    if not info.output_names:
        return
    values = fr.sens @ info.W0.T + info.offsets
    props = {o: {"type": "number", "description": f"{o} (sensor part W0 s + offset), {u}"
                 + ("" if full else "; the output also has a rate or drive part not "
                    "included here")}
             for o, u, full in zip(info.output_names, info.value_units, info.complete)}
    _series(ch, "/outputs", "satsim.Outputs",
            "Each FRF output's sensor part W0 sensordata + offset at t_s, for the drive "
            "amplitude of the run (not normalised): e.g. the reaction force into the base or "
            "boundary (N), or an acceleration (m/s^2)",
            {"values": {"type": "object", "properties": props, "required": list(props)}},
            {"units": json.dumps(dict(zip(info.output_names, info.value_units)))},
            {"values": dict.fromkeys(info.output_names, _F), **fr.common}, fr.ns_sens,
            np.column_stack([values, fr.t_s]))


def _hinge_messages(ch: Channels, info: ModelInfo, fr: _Frames) -> None:
    """/hinge/<name>: each hinge joint's angle and speed."""
    for name, qadr, dadr in info.hinges:
        _series(ch, f"/hinge/{name}", "satsim.Hinge",
                f"Hinge joint '{name}' (e.g. a wheel's spin): angle and speed after the step, "
                "at t_s",
                {"angle_rad": {"type": "number", "description": "joint angle (rad)"},
                 "speed_rad_s": {"type": "number", "description": "joint speed (rad/s)"}},
                {"unit": "rad, rad/s", "joint": name},
                {"angle_rad": _F, "speed_rad_s": _F, **fr.common}, fr.ns_state,
                np.column_stack([fr.qpos[:, qadr], fr.qvel[:, dadr], fr.ts_s]))


def _body_messages(ch: Channels, info: ModelInfo, fr: _Frames, p: Poses) -> None:
    """/bodies: the world poses of the bodies (none without bodies)."""
    if not len(info.bodies):
        return
    cid = ch.channel("/bodies", "foxglove.PosesInFrame", channel_schema(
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
    pose = {"position": dict.fromkeys("xyz", _F), "orientation": dict.fromkeys("xyzw", _F)}
    fmt = _template({"timestamp": {"sec": _I, "nsec": _I}, "frame_id": "world",
                     "poses": [pose] * len(info.bodies), **fr.common})
    quat_xyzw = np.concatenate([p.xquat[..., 1:], p.xquat[..., :1]], axis=-1)
    per_body = np.concatenate([p.xpos, quat_xyzw], axis=-1).reshape(len(fr.ts_s), -1)
    ch.add(cid, "/bodies", fr.ns_state,
           _rows(fmt, np.column_stack([fr.sec_nsec, per_body, fr.ts_s]), "/bodies"))


def _flex_schema(f) -> bytes:
    """The foxglove.PointCloud schema of flex ``f``'s channel."""
    return channel_schema(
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
                  "description": "vertex positions (m)"}})


def _flex_messages(ch: Channels, info: ModelInfo, fr: _Frames, p: Poses) -> None:
    """/flex/<name>: each flex's vertex positions (a point cloud)."""
    for f in info.flexes:
        topic = f"/flex/{f.name}"
        cid = ch.channel(topic, "foxglove.PointCloud", _flex_schema(f),
                         {"unit": "m", "frame": "world", "vertex_count": str(f.vertnum)})
        fmt = _template({
            "timestamp": {"sec": _I, "nsec": _I}, "frame_id": "world",
            "pose": {"position": dict.fromkeys("xyz", 0.0),
                     "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}},
            "point_stride": 24,
            "fields": [{"name": a, "offset": 8 * i, "type": _FLOAT64} for i, a in enumerate("xyz")],
            "data": _S, **fr.common})
        v = np.ascontiguousarray(p.flexvert[:, f.vertadr:f.vertadr + f.vertnum], dtype="<f8")
        if not np.isfinite(v).all():
            raise ValueError(f"{topic}: non-finite values in the trace; the simulation diverged")
        ch.add(cid, topic, fr.ns_state, [
            fmt % (sec, nsec, base64.b64encode(v[k].tobytes()).decode(), *tail)
            for k, ((sec, nsec), tail) in enumerate(zip(fr.sec_nsec.tolist(), fr.ts_s.tolist()))])


def read_flex_points(message: dict) -> np.ndarray:
    """(nvert x 3) vertex positions from a decoded ``/flex/<name>`` message."""
    return np.frombuffer(base64.b64decode(message["data"]), dtype="<f8").reshape(-1, 3)
