"""AMR LCM messages as Foxglove topics: the conversion shared by ``amr_log2mcap`` (an LCM log
into an MCAP file) and ``amr_foxglove`` (the live bridge on the Foxglove WebSocket protocol).

Every decoded LCM channel ``C`` (``AMR<id>/TOPIC``, robots and channels as found) becomes
the topic ``/C`` with the LCM message as JSON (message encoding ``json``, schema encoding
``jsonschema``, schema name ``amr_msgs.<type>``, generated from the lcm-gen class's fields:
every field plots; a non-finite float is ``null``). Some LCM types give, beside it, one
message of a Foxglove schema (``foxglove-schemas-protobuf``, protobuf) per LCM message:

============================  =====================================================
LCM channel (type)            MCAP topics (schema)
============================  =====================================================
``R/STATE`` (state_t)         ``/R/STATE`` (amr_msgs.state_t), ``/R/STATE/tf``
                              (foxglove.FrameTransform ``map`` -> ``R/base_link``),
                              ``/R/STATE/pose`` (foxglove.PoseInFrame, frame ``map``)
``R/TRUTH`` (state_t)         ``/R/TRUTH``, ``/R/TRUTH/tf`` (``map`` ->
                              ``R/base_link_truth``), ``/R/TRUTH/pose``
``R/PATH`` (path_t)           ``/R/PATH``, ``/R/PATH/scene`` (foxglove.SceneUpdate: the
                              first n_points points as a line strip, entity ``R/PATH``)
``R/TRAJ`` (traj_t)           ``/R/TRAJ``, ``/R/TRAJ/scene`` (the same, entity ``R/TRAJ``)
``R/EVENT`` (event_t)         ``/R/EVENT``, ``/R/EVENT/log`` (foxglove.Log, name ``R``)
``R/WHEEL_CMD``, ...          ``/R/WHEEL_CMD``, ... (JSON only)
(the map file)                ``/map`` (foxglove.Grid, frame ``map``, uint8 field
                              ``occupancy``: 100 occupied, 0 free)
============================  =====================================================

A state_t channel ``T`` other than STATE and TRUTH gets ``/R/T/tf`` (child
``R/base_link_<t>``) and ``/R/T/pose`` the same way. The map: one Grid at the start and,
for a scenario with timed events (an obstacle appears or vanishes), one more after each
event, stamped with the event's time: the logs do not carry map changes (the EVENTs say
that a path was blocked, not where), so the scenario's events are applied to the grid as
``amr_sim`` applies them (``sim_host/sim.c``: the cells whose squares overlap the
rectangle's interior). Times (log and publish time, and the Foxglove messages'
timestamps): the message's ``utime`` (us, simulated time) in ns, else the LCM event's
timestamp; the bridge adds an offset so that live messages are stamped in wall time.
"""
from __future__ import annotations

import importlib
import json
import math
import os
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import yaml
from foxglove_schemas_protobuf.FrameTransform_pb2 import FrameTransform
from foxglove_schemas_protobuf.Grid_pb2 import Grid
from foxglove_schemas_protobuf.LinePrimitive_pb2 import LinePrimitive
from foxglove_schemas_protobuf.Log_pb2 import Log
from foxglove_schemas_protobuf.PackedElementField_pb2 import PackedElementField
from foxglove_schemas_protobuf.PoseInFrame_pb2 import PoseInFrame
from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate
from google.protobuf.message import Message as ProtoMessage
from google.protobuf.timestamp_pb2 import Timestamp
from mcap_protobuf.schema import build_file_descriptor_set

from amrtools import amrlog, amrmap

MAP_FRAME = "map"
MAP_TOPIC = "/map"
OCCUPIED = 100
FREE = 0
#: amr_sim's tolerance when it applies a timed event (sim_host/sim.c apply_events)
EVENT_EPS_S = 1e-4
LOG_LEVELS = {1: Log.Level.INFO, 2: Log.Level.ERROR, 3: Log.Level.WARNING, 4: Log.Level.WARNING}
#: line colours (r, g, b) per robot number, cycled
PALETTE = ((0.13, 0.70, 0.25), (0.90, 0.35, 0.10), (0.20, 0.45, 0.95), (0.80, 0.20, 0.75),
           (0.95, 0.75, 0.10), (0.10, 0.75, 0.80))
_JSON_TYPES = {"int8_t": "integer", "int16_t": "integer", "int32_t": "integer",
               "int64_t": "integer", "byte": "integer", "float": "number", "double": "number",
               "boolean": "boolean", "string": "string"}


class ConvError(Exception):
    """A one-line, user-facing error (a bad map or scenario file)."""


# --------------------------------------------------------------------------- records


@dataclass(frozen=True)
class Schema:
    """A schema as MCAP and the Foxglove SDK take it."""

    name: str
    encoding: str  # "protobuf" (a serialized FileDescriptorSet) or "jsonschema"
    data: bytes


@dataclass
class Message:
    """One output message: its topic, schema, encoding, bytes and times (ns)."""

    topic: str
    schema: Schema
    encoding: str  # "protobuf" or "json"
    data: bytes
    log_time: int
    publish_time: int


@dataclass(frozen=True)
class MapEvent:
    """A scenario's timed event: at t (s) the rectangle's cells become occupied or free."""

    t: float
    appear: bool
    rect: tuple[float, float, float, float]


@dataclass
class World:
    """The map the topics show and the scenario's timed events (none for a plain map)."""

    gmap: amrmap.GridMap
    events: list[MapEvent] = field(default_factory=list)


# --------------------------------------------------------------------------- map and scenario


def _scenario_events(path: str, raw: Any) -> list[MapEvent]:
    events: list[MapEvent] = []
    for k, ev in enumerate(raw or []):
        try:
            action = str(ev["action"])
            rect = tuple(float(v) for v in ev["rect"])
            t = float(ev["t"])
        except (KeyError, TypeError, ValueError) as exc:
            raise ConvError(f"{path}: events[{k}]: {exc}") from None
        if action not in ("appear", "vanish") or len(rect) != 4 or not math.isfinite(t):
            raise ConvError(f"{path}: events[{k}]: want t, action appear|vanish, rect [x0, y0, x1, y1]")
        events.append(MapEvent(t, action == "appear", rect))  # type: ignore[arg-type]
    return sorted(events, key=lambda e: e.t)


def load_world(map_path: str | None = None, scenario_path: str | None = None) -> World | None:
    """The map of --map, or the map and events of --scenario (its map relative to it); None
    when neither is given. Raises ConvError with one line."""
    if scenario_path:
        try:
            with open(scenario_path, encoding="utf-8") as f:
                scn = yaml.safe_load(f)
            map_rel = str(scn["map"])
        except OSError as exc:
            raise ConvError(f"{scenario_path}: {exc.strerror}") from None
        except (KeyError, TypeError) as exc:
            raise ConvError(f"{scenario_path}: no field 'map' ({exc})") from None
        except yaml.YAMLError as exc:
            raise ConvError(f"{scenario_path}: bad YAML: {str(exc).splitlines()[0]}") from None
        events = _scenario_events(scenario_path, scn.get("events"))
        map_path = os.path.join(os.path.dirname(scenario_path), map_rel)
    elif map_path:
        events = []
    else:
        return None
    try:
        gmap = amrmap.load_map(map_path)
    except (OSError, ValueError, KeyError, TypeError, yaml.YAMLError) as exc:
        raise ConvError(f"{map_path}: cannot load the map: {exc}") from None
    return World(amrmap.GridMap(gmap.occ.copy(), gmap.resolution, gmap.origin), events)


def apply_event(gmap: amrmap.GridMap, ev: MapEvent) -> None:
    """Set the cells whose squares overlap the rectangle's interior, as amr_sim does: in
    float32, as sim_host/sim.c event_cells computes them (5.6 m / 0.05 m is row 112 there,
    row 111.99... in double)."""
    f32 = np.float32
    h, w = gmap.occ.shape
    res, ox, oy = f32(gmap.resolution), f32(gmap.origin[0]), f32(gmap.origin[1])
    r = [f32(v) for v in ev.rect]

    def cell(v: np.float32, o: np.float32, n: int) -> float:
        return float(min(max(f32((v - o) / res), f32(0.0)), f32(n)))

    x0, x1 = cell(r[0], ox, w), cell(r[2], ox, w)
    y0, y1 = cell(r[1], oy, h), cell(r[3], oy, h)
    c0, r0, c1, r1 = math.floor(x0), math.floor(y0), math.ceil(x1) - 1, math.ceil(y1) - 1
    if c0 <= c1 and r0 <= r1:
        gmap.occ[r0:r1 + 1, c0:c1 + 1] = ev.appear


# --------------------------------------------------------------------------- schemas


_PROTO_SCHEMAS: dict[str, Schema] = {}


def proto_schema(cls: type[ProtoMessage]) -> Schema:
    """The protobuf schema of a foxglove_schemas_protobuf class (its FileDescriptorSet)."""
    name = cls.DESCRIPTOR.full_name
    if name not in _PROTO_SCHEMAS:
        _PROTO_SCHEMAS[name] = Schema(name, "protobuf",
                                      build_file_descriptor_set(cls).SerializeToString())
    return _PROTO_SCHEMAS[name]


def _nested_class(cls: type, typename: str) -> type | None:
    """The lcm-gen class of a nested struct field ('pkg.name_t' or 'name_t')."""
    pkg, _, name = typename.rpartition(".")
    try:
        mod = importlib.import_module(pkg or cls.__module__.rpartition(".")[0] or amrlog.MSG_PACKAGE)
    except ImportError:
        return None
    return getattr(mod, name, None)


def _field_schema(cls: type, typename: str, dims: list | None) -> dict[str, Any]:
    if typename in _JSON_TYPES:
        item: dict[str, Any] = {"type": _JSON_TYPES[typename]}
    else:
        sub = _nested_class(cls, typename)
        item = lcm_json_schema(sub) if sub is not None else {}
    for d in reversed(dims or []):
        arr: dict[str, Any] = {"type": "array", "items": item}
        if isinstance(d, int):
            arr["minItems"] = arr["maxItems"] = d
        item = arr
    return item


def lcm_json_schema(cls: type) -> dict[str, Any]:
    """A JSON schema of an lcm-gen class: its fields, in order, with JSON types."""
    fields = amrlog.fields_of(cls)
    return {"title": f"{amrlog.MSG_PACKAGE}.{cls.__name__}", "type": "object",
            "properties": {n: _field_schema(cls, t, d) for n, t, d in fields},
            "required": [n for n, _t, _d in fields]}


_JSON_SCHEMAS: dict[type, Schema] = {}


def json_schema(cls: type) -> Schema:
    """The MCAP/Foxglove schema record of an lcm-gen class (cached)."""
    if cls not in _JSON_SCHEMAS:
        _JSON_SCHEMAS[cls] = Schema(f"{amrlog.MSG_PACKAGE}.{cls.__name__}", "jsonschema",
                                    json.dumps(lcm_json_schema(cls)).encode())
    return _JSON_SCHEMAS[cls]


def _jsonable(v: Any) -> Any:
    if isinstance(v, float):
        return v if math.isfinite(v) else None
    if isinstance(v, (bytes, bytearray)):
        return list(v)
    if isinstance(v, (list, tuple)):
        return [_jsonable(x) for x in v]
    if hasattr(v, "__slots__") and hasattr(v, "__typenames__"):
        return lcm_to_dict(v)
    return v


def lcm_to_dict(msg: Any) -> dict[str, Any]:
    """An lcm-gen message as a JSON-ready dict (non-finite floats None)."""
    return {n: _jsonable(getattr(msg, n)) for n, _t, _d in amrlog.fields_of(msg)}


# --------------------------------------------------------------------------- Foxglove messages


def stamp(t_ns: int) -> Timestamp:
    """A protobuf Timestamp of t ns (t >= 0)."""
    s, ns = divmod(max(int(t_ns), 0), 1_000_000_000)
    return Timestamp(seconds=s, nanos=ns)


def grid_msg(gmap: amrmap.GridMap, t_ns: int) -> Grid:
    """The occupancy grid: cell (0, 0) at the map's origin, rows along +y (occ's order)."""
    h, w = gmap.occ.shape
    g = Grid(timestamp=stamp(t_ns), frame_id=MAP_FRAME, column_count=w, row_stride=w, cell_stride=1,
             data=np.where(gmap.occ, OCCUPIED, FREE).astype(np.uint8).tobytes())
    g.pose.position.x, g.pose.position.y = float(gmap.origin[0]), float(gmap.origin[1])
    g.pose.orientation.w = 1.0
    g.cell_size.x = g.cell_size.y = float(gmap.resolution)
    g.fields.append(PackedElementField(name="occupancy", offset=0, type=PackedElementField.UINT8))
    return g


def robot_colour(robot: str) -> tuple[float, float, float]:
    digits = "".join(c for c in robot if c.isdigit())
    return PALETTE[int(digits) % len(PALETTE) if digits else 0]


def line_msg(robot: str, entity: str, xs: Any, ys: Any, n: int, t_ns: int, thickness: float,
             alpha: float) -> SceneUpdate:
    """A SceneUpdate with one entity (replaced by the next of its id): a line strip, map frame."""
    upd = SceneUpdate()
    ent = upd.entities.add(timestamp=stamp(t_ns), frame_id=MAP_FRAME, id=entity, frame_locked=False)
    line = ent.lines.add(type=LinePrimitive.LINE_STRIP, thickness=thickness, scale_invariant=False)
    line.pose.orientation.w = 1.0
    r, g, b = robot_colour(robot)
    line.color.r, line.color.g, line.color.b, line.color.a = r, g, b, alpha
    for i in range(max(0, min(n, len(xs), len(ys)))):
        line.points.add(x=float(xs[i]), y=float(ys[i]), z=0.02)
    return upd


def _yaw(theta: float) -> tuple[float, float]:
    """(z, w) of the quaternion of a turn theta about +z."""
    return math.sin(theta / 2.0), math.cos(theta / 2.0)


def transform_msg(msg: Any, child: str, t_ns: int) -> FrameTransform:
    ft = FrameTransform(timestamp=stamp(t_ns), parent_frame_id=MAP_FRAME, child_frame_id=child)
    ft.translation.x, ft.translation.y = float(msg.x), float(msg.y)
    ft.rotation.z, ft.rotation.w = _yaw(float(msg.theta))
    return ft


def pose_msg(msg: Any, t_ns: int) -> PoseInFrame:
    p = PoseInFrame(timestamp=stamp(t_ns), frame_id=MAP_FRAME)
    p.pose.position.x, p.pose.position.y = float(msg.x), float(msg.y)
    p.pose.orientation.z, p.pose.orientation.w = _yaw(float(msg.theta))
    return p


def log_msg(robot: str, msg: Any, t_ns: int) -> Log:
    kind = int(msg.kind)
    state = amrlog.MISSION_STATES.get(int(msg.state), str(int(msg.state)))
    text = f"{amrlog.EVENT_KINDS.get(kind, str(kind))} -> {state}: {msg.detail}"
    if int(msg.code):
        text += f" (code {int(msg.code)})"
    return Log(timestamp=stamp(t_ns), level=LOG_LEVELS.get(kind, Log.Level.UNKNOWN), message=text,
               name=robot or "amr", file="", line=0)


def frame_suffix(topic: str) -> str:
    """The child frame's suffix of a state_t channel: '' for STATE, '_truth' for TRUTH."""
    return "" if topic == "STATE" else "_" + topic.lower()


def base_link(robot: str, topic: str) -> str:
    """The frame a state_t channel moves: 'AMR0/base_link', 'AMR0/base_link_truth'."""
    return (f"{robot}/" if robot else "") + "base_link" + frame_suffix(topic)


# --------------------------------------------------------------------------- the converter


def message_time_ns(msg: Any, timestamp_us: int) -> int:
    """The message's utime in ns, else the LCM event's timestamp."""
    utime = getattr(msg, "utime", None)
    return int(utime if utime is not None else timestamp_us) * 1000


class Converter:
    """LCM messages in, Foxglove messages out (see the module docstring).

    ``convert`` takes one message at a time in log order; before the message's own topics it
    yields the map updates of the scenario's events that are due by the message's time.
    ``latched`` holds the last Grid and SceneUpdate per topic (the bridge sends them again
    to clients that connect late).
    """

    def __init__(self, world: World | None) -> None:
        self.world = world
        self.initial = world.gmap.occ.copy() if world is not None else None
        self.next_event = 0
        self.map_sent = False
        self.latched: dict[str, Message] = {}

    def reset_map(self) -> None:
        """Back to the map as its file has it (a new run): the next message sends it again and
        the scenario's events apply anew."""
        if self.world is not None and self.initial is not None:
            self.world.gmap.occ = self.initial.copy()
            self.next_event = 0
            self.map_sent = False

    def _out(self, topic: str, proto: ProtoMessage, t_ns: int) -> Message:
        m = Message(topic, proto_schema(type(proto)), "protobuf", proto.SerializeToString(), t_ns, t_ns)
        if isinstance(proto, (Grid, SceneUpdate)):
            self.latched[topic] = m
        return m

    def _grid(self, t_ns: int) -> Message:
        assert self.world is not None
        return self._out(MAP_TOPIC, grid_msg(self.world.gmap, t_ns), t_ns)

    def map_updates(self, t_ns: int, offset_ns: int = 0, final: bool = False) -> list[Message]:
        """The first Grid (at t_ns) and the Grids of the events due by t_ns - offset_ns (all
        that are left when final)."""
        if self.world is None:
            return []
        out = []
        if not self.map_sent:
            self.map_sent = True
            out.append(self._grid(t_ns))
        evs = self.world.events
        while self.next_event < len(evs) and (
                final or evs[self.next_event].t <= (t_ns - offset_ns) / 1e9 + EVENT_EPS_S):
            ev = evs[self.next_event]
            apply_event(self.world.gmap, ev)
            self.next_event += 1
            ev_ns = int(round(ev.t * 1e9)) + offset_ns
            out.append(self._grid(max(ev_ns, out[-1].log_time if out else ev_ns)))
        return out

    def convert(self, channel: str, msg: Any, timestamp_us: int, offset_ns: int = 0) -> list[Message]:
        """The messages of one LCM message (after the map updates due by then)."""
        t_ns = message_time_ns(msg, timestamp_us) + offset_ns
        out = self.map_updates(t_ns, offset_ns)
        robot, topic = amrlog.split_channel(channel)
        raw = "/" + channel
        out.append(Message(raw, json_schema(type(msg)), "json",
                           json.dumps(lcm_to_dict(msg), allow_nan=False).encode(), t_ns, t_ns))
        name = amrlog.type_name(msg)
        if name == "state_t":
            out.append(self._out(raw + "/tf", transform_msg(msg, base_link(robot, topic), t_ns), t_ns))
            out.append(self._out(raw + "/pose", pose_msg(msg, t_ns), t_ns))
        elif name in ("path_t", "traj_t"):
            thick, alpha = (0.04, 1.0) if name == "path_t" else (0.025, 0.6)
            n = int(msg.n_points) if name == "traj_t" or msg.success else 0
            out.append(self._out(raw + "/scene", line_msg(robot, channel, msg.x, msg.y, n, t_ns,
                                                          thick, alpha), t_ns))
        elif name == "event_t":
            out.append(self._out(raw + "/log", log_msg(robot, msg, t_ns), t_ns))
        return out
