"""amr-log2mcap and amr-foxglove (issue 20): LCM logs of the real amr_sim (Case A, Case B, the
dynamic door) become MCAP files that the mcap reader opens, every channel with a schema; per
LCM channel C (type) the MCAP topics are

    C (every type)          -> /C (JSON, schema amr_msgs.<type>)
    C (state_t: STATE, ..)  -> /C/tf (foxglove.FrameTransform), /C/pose (foxglove.PoseInFrame)
    C (path_t, traj_t)      -> /C/scene (foxglove.SceneUpdate)
    C (event_t)             -> /C/log (foxglove.Log)
    (the map)               -> /map (foxglove.Grid), one + one per scenario event

each with as many messages as the LCM channel has, log times monotone, and every message
decodes with its schema to the LCM values. The live bridge serves the same topics over the
Foxglove WebSocket protocol to a client (websockets) while the recorded messages of a log are
published on a private LCM multicast port."""
from __future__ import annotations

import base64
import json
import math
import os
import resource
import signal
import struct
import subprocess
import sys
import threading
import time
from collections import Counter, defaultdict
from typing import Any

import lcm
import numpy as np
import pytest
from google.protobuf.descriptor_pb2 import FileDescriptorSet
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory
from foxglove_schemas_protobuf.Grid_pb2 import Grid
from foxglove_schemas_protobuf.PoseInFrame_pb2 import PoseInFrame
from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate
from websockets.sync.client import connect

from amrtools import amr_log2mcap, amrlog, amrmap
from amrtools.paths import REPO

MAPS = os.path.join(REPO, "maps")
CASE_A = ["--map", os.path.join(MAPS, "case_a.yaml"), "--start", "0.75,7.5", "--goal", "4.7,3.0"]
SCENARIOS = os.path.join(MAPS, "scenarios")
DERIVED = {"state_t": ("/tf", "/pose"), "path_t": ("/scene",), "traj_t": ("/scene",),
           "event_t": ("/log",)}
JSON_TYPES = {"integer": int, "number": (int, float), "boolean": bool, "string": str}


# --------------------------------------------------------------------------- fixtures


def _sim_log(amr_sim: str, out: str, args: list[str]) -> str:
    p = subprocess.run([amr_sim, "run", *args, "--lcm-url", "none", "--log", out],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    return out


@pytest.fixture(scope="module")
def runs(amr_sim: str, tmp_path_factory: pytest.TempPathFactory) -> dict[str, tuple[str, str, list[str]]]:
    """name -> (LCM log, MCAP file, the map option given)."""
    d = tmp_path_factory.mktemp("mcap")
    # --polish, as make demo runs it: the log then has CONVERGENCE too
    cases = {"a": (CASE_A + ["--polish"], ["--map", CASE_A[1]]),
             "b": (["--scenario", os.path.join(SCENARIOS, "case_b.yaml")],
                   ["--scenario", os.path.join(SCENARIOS, "case_b.yaml")]),
             "door": (["--scenario", os.path.join(SCENARIOS, "dynamic_door.yaml")],
                      ["--scenario", os.path.join(SCENARIOS, "dynamic_door.yaml")])}
    out = {}
    for name, (sim_args, map_args) in cases.items():
        log = _sim_log(amr_sim, str(d / f"{name}.lcm"), sim_args)
        mcap_path = str(d / f"{name}.mcap")
        assert amr_log2mcap.main([log, "-o", mcap_path, *map_args]) == 0
        out[name] = (log, mcap_path, map_args)
    return out


def read_mcap(path: str) -> tuple[Any, list[tuple[Any, Any, Any, Any]]]:
    """The summary and (schema, channel, message, decoded) of every message, in log-time order;
    protobuf decoded by mcap-protobuf-support, JSON by json."""
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        out = []
        for schema, channel, message in reader.iter_messages(log_time_order=False):
            if channel.message_encoding == "json":
                decoded = json.loads(message.data)
            else:
                decoded = DecoderFactory().decoder_for(channel.message_encoding, schema)(message.data)
            out.append((schema, channel, message, decoded))
    return summary, out


def by_topic(msgs: list) -> dict[str, list]:
    out: dict[str, list] = defaultdict(list)
    for rec in msgs:
        out[rec[1].topic].append(rec)
    return out


def schema_of(decoded: Any) -> str:
    """The protobuf full name of a decoded message (the decoder builds its own classes)."""
    return type(decoded).DESCRIPTOR.full_name


def yaw(q: Any) -> float:
    return 2.0 * math.atan2(q.z, q.w)


def same_angle(a: float, b: float) -> bool:
    return abs(math.remainder(a - b, 2 * math.pi)) < 1e-6


# --------------------------------------------------------------------------- the file


@pytest.mark.parametrize("name", ["a", "b"])
def test_opens_and_every_channel_has_a_schema(runs, name: str) -> None:
    summary, msgs = read_mcap(runs[name][1])
    assert summary.statistics.message_count == len(msgs) > 0
    for ch in summary.channels.values():
        assert ch.schema_id in summary.schemas, ch.topic
        schema = summary.schemas[ch.schema_id]
        if ch.message_encoding == "protobuf":
            assert schema.encoding == "protobuf" and schema.name.startswith("foxglove.")
            fds = FileDescriptorSet.FromString(schema.data)
            assert any(f.package == "foxglove" for f in fds.file)
        else:
            assert (ch.message_encoding, schema.encoding) == ("json", "jsonschema")
            js = json.loads(schema.data)
            assert schema.name == js["title"] == ch.metadata["lcm_type"]


@pytest.mark.parametrize("name", ["a", "b", "door"])
def test_counts_per_lcm_channel(runs, name: str) -> None:
    log = amrlog.load(runs[name][0])
    summary, msgs = read_mcap(runs[name][1])
    counts = Counter(ch.topic for _s, ch, _m, _d in msgs)
    want: Counter = Counter()
    for channel, n in log.channel_counts.items():
        for suffix in ("",) + DERIVED.get(log.channel_types[channel], ()):
            want["/" + channel + suffix] = n
    assert {t: n for t, n in counts.items() if t != "/map"} == dict(want)
    robots = {amrlog.split_channel(c)[0] for c in log.channel_counts}
    assert robots == ({"AMR0", "AMR1"} if name == "b" else {"AMR0"})
    if name == "a":
        assert log.channel_counts["AMR0/CONVERGENCE"] > 0
    for ch in summary.channels.values():
        if ch.topic != "/map":
            assert ch.topic.startswith("/" + ch.metadata["lcm_channel"])


@pytest.mark.parametrize("name", ["a", "b"])
def test_log_times_monotone_and_from_utime(runs, name: str) -> None:
    _summary, msgs = read_mcap(runs[name][1])
    for topic, recs in by_topic(msgs).items():
        times = [m.log_time for _s, _c, m, _d in recs]
        assert times == sorted(times), topic
        assert all(m.publish_time == m.log_time for _s, _c, m, _d in recs)
        if not topic.startswith("/map") and topic.count("/") == 2:  # the JSON topics
            assert [d["utime"] * 1000 for _s, _c, _m, d in recs] == times, topic


def check_json(schema: Any, decoded: dict, msg: Any) -> None:
    """The JSON message has the schema's fields and types, and the LCM message's values."""
    js = json.loads(schema.data)
    assert list(decoded) == list(js["properties"]) == list(msg.__slots__)
    for field, spec in js["properties"].items():
        value = decoded[field]
        if spec["type"] == "array":
            assert isinstance(value, list) and len(value) == spec["maxItems"]
            assert all(isinstance(v, JSON_TYPES[spec["items"]["type"]]) for v in value)
            assert value == list(getattr(msg, field)), field
        else:
            assert isinstance(value, JSON_TYPES[spec["type"]]), field
            assert value == getattr(msg, field), field


@pytest.mark.parametrize("name", ["a", "b"])
def test_messages_decode_to_the_lcm_values(runs, name: str) -> None:
    log = amrlog.load(runs[name][0])
    _summary, msgs = read_mcap(runs[name][1])
    topics = by_topic(msgs)
    for channel in log.channels():
        recs = log.channel_records(channel)
        raw = topics["/" + channel]
        for rec, (schema, _c, _m, decoded) in zip(recs, raw, strict=True):
            check_json(schema, decoded, rec.msg)
        kind = log.channel_types[channel]
        robot, topic = amrlog.split_channel(channel)
        if kind == "state_t":
            child = f"{robot}/base_link" + ("" if topic == "STATE" else "_" + topic.lower())
            for rec, tf, pose in zip(recs, topics[f"/{channel}/tf"], topics[f"/{channel}/pose"],
                                     strict=True):
                t, p, s = tf[3], pose[3], rec.msg
                assert (schema_of(t), schema_of(p)) == ("foxglove.FrameTransform", "foxglove.PoseInFrame")
                assert (t.parent_frame_id, t.child_frame_id, p.frame_id) == ("map", child, "map")
                assert (t.translation.x, t.translation.y) == (s.x, s.y)
                assert (p.pose.position.x, p.pose.position.y) == (s.x, s.y)
                assert same_angle(yaw(t.rotation), s.theta) and same_angle(yaw(p.pose.orientation), s.theta)
                assert t.timestamp.ToNanoseconds() == s.utime * 1000
        elif kind in ("path_t", "traj_t"):
            for rec, scene in zip(recs, topics[f"/{channel}/scene"], strict=True):
                upd = scene[3]
                assert schema_of(upd) == "foxglove.SceneUpdate" and len(upd.entities) == 1
                ent = upd.entities[0]
                assert (ent.id, ent.frame_id) == (channel, "map")
                pts = [(q.x, q.y) for q in ent.lines[0].points]
                n = rec.msg.n_points
                assert pts == list(zip(rec.msg.x[:n], rec.msg.y[:n])) and n >= 2
        elif kind == "event_t":
            for rec, entry in zip(recs, topics[f"/{channel}/log"], strict=True):
                assert schema_of(entry[3]) == "foxglove.Log"
                assert entry[3].name == robot and rec.msg.detail in entry[3].message
    if "AMR0/WHEEL_CMD" in log.channel_counts:  # the plotted fields, spelt out
        first = topics["/AMR0/WHEEL_CMD"][10][3]
        cmd = log.channel_records("AMR0/WHEEL_CMD")[10].msg
        assert (first["v_r"], first["v_l"], first["tau_r"], first["tau_l"], first["v"], first["w"]) == \
            (cmd.v_r, cmd.v_l, cmd.tau_r, cmd.tau_l, cmd.v, cmd.w)


def grids(path: str) -> list[tuple[int, Any]]:
    _summary, msgs = read_mcap(path)
    out = [(m.log_time, d) for _s, c, m, d in msgs if c.topic == "/map"]
    assert all(schema_of(g) == "foxglove.Grid" for _t, g in out)
    return out


def occ_of(g: Any) -> np.ndarray:
    return np.frombuffer(g.data, dtype=np.uint8).reshape(-1, g.row_stride) == 100


def test_grid_is_the_map(runs) -> None:
    gs = grids(runs["a"][1])
    assert len(gs) == 1 and gs[0][0] == 0
    g = gs[0][1]
    m = amrmap.load_map(CASE_A[1])
    assert g.frame_id == "map" and g.column_count == m.occ.shape[1] and g.cell_stride == 1
    assert (g.cell_size.x, g.pose.position.x, g.pose.position.y) == pytest.approx(
        (m.resolution, m.origin[0], m.origin[1]))
    assert np.array_equal(occ_of(g), m.occ)


def test_dynamic_scenario_updates_the_grid(runs) -> None:
    gs = grids(runs["door"][1])
    assert len(gs) == 2 and [t for t, _g in gs] == [0, 4_000_000_000]
    before, after = occ_of(gs[0][1]), occ_of(gs[1][1])
    new = np.argwhere(after & ~before)
    assert not np.any(before & ~after) and len(new) > 0
    # the door [1.6, 5.6, 2.4, 5.8] lies on cell edges (0.05 m cells, origin 0): exactly
    # columns 32..47 and rows 112..115 overlap its interior, as amr_sim fills them
    m = amrmap.load_map(CASE_A[1])
    assert m.resolution == pytest.approx(0.05) and m.origin == pytest.approx((0.0, 0.0))
    door = np.zeros_like(before)
    door[112:116, 32:48] = True
    assert np.array_equal(after, before | door)


def test_errors_are_one_line(runs, tmp_path) -> None:
    log = runs["a"][0]
    cases = [[str(tmp_path / "missing.lcm"), "-o", str(tmp_path / "x.mcap")],
             [log, "-o", "/dev/full"],
             [log, "-o", str(tmp_path / "no_dir" / "x.mcap")],
             [log, "-o", str(tmp_path / "x.mcap"), "--scenario", str(tmp_path / "none.yaml")],
             [log, "-o", str(tmp_path / "x.mcap"), "--map", str(tmp_path / "none.yaml")]]
    for args in cases:
        p = subprocess.run([sys.executable, "-m", "amrtools.amr_log2mcap", *args],
                           capture_output=True, text=True, timeout=60)
        assert p.returncode == 1 and p.stdout == "", (args, p.stdout)
        assert len(p.stderr.strip().splitlines()) == 1 and "Traceback" not in p.stderr, p.stderr
        assert p.stderr.startswith("amr_log2mcap: error: ")


def _small_files() -> None:
    """preexec_fn: files may not grow beyond 4096 bytes; write fails (EFBIG), no signal."""
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (4096, 4096))


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="no /dev/full")
def test_write_failures_are_reported(runs, tmp_path) -> None:
    """stdout on /dev/full, and an MCAP over a file-size limit: exit 1, one line (outputs.py)."""
    cmd = [sys.executable, "-m", "amrtools.amr_log2mcap", runs["a"][0]]
    with open("/dev/full", "w") as full:
        p = subprocess.run([*cmd, "-o", str(tmp_path / "a.mcap")], stdout=full,
                           stderr=subprocess.PIPE, text=True, timeout=60)
    assert p.returncode == 1 and p.stderr.strip() == \
        "amr_log2mcap: write to stdout: No space left on device"
    big = tmp_path / "b.mcap"
    p = subprocess.run([*cmd, "-o", str(big)], capture_output=True, text=True, timeout=60,
                       preexec_fn=_small_files)
    assert p.returncode == 1 and p.stderr.strip() == \
        f"amr_log2mcap: error: -o: write to {big}: File too large", p.stderr


# --------------------------------------------------------------------------- the live bridge

# foxglove-sdk's server speaks the Foxglove WebSocket protocol under the subprotocol name
# foxglove.sdk.v1 (the protocol of foxglove.websocket.v1, renamed) and answers HTTP 400 to a
# client that offers foxglove.websocket.v1 only; this client offers both, as recent
# Foxglove apps do, and the server picks foxglove.sdk.v1.
WS_PROTOCOLS = ["foxglove.sdk.v1", "foxglove.websocket.v1"]
WANTED = ("/map", "/AMR0/PATH/scene", "/AMR0/STATE/pose", "/AMR0/STATE/tf", "/AMR0/WHEEL_CMD")


def lcm_url() -> str:
    """A multicast port of this test run's own: the loopback group amr_sim uses, ttl 0."""
    return f"udpm://239.255.76.67:{20000 + os.getpid() % 20000}?ttl=0"


def replay(url: str, log_path: str, stop: threading.Event) -> None:
    """Publish the log's events on url, again and again, until stop is set."""
    lc = lcm.LCM(url)
    log = lcm.EventLog(log_path, "r")
    events = [(ev.channel, ev.data) for ev in log]
    log.close()
    while not stop.is_set():
        for channel, data in events:
            lc.publish(channel, data)
            time.sleep(0.0005)
        stop.wait(0.2)


def receive(uri: str, deadline: float, wanted: tuple[str, ...] = WANTED
            ) -> tuple[dict, dict[str, dict], dict[str, list[bytes]]]:
    """Speak the Foxglove WebSocket protocol: serverInfo, advertise, subscribe, messageData.
    Returns serverInfo, the advertised channels by topic and the payloads of the wanted topics."""
    got: dict[str, list[bytes]] = defaultdict(list)
    channels: dict[str, dict] = {}
    subs: dict[int, str] = {}
    with connect(uri, subprotocols=WS_PROTOCOLS, open_timeout=10) as ws:
        assert ws.subprotocol in WS_PROTOCOLS
        info = json.loads(ws.recv(timeout=10))
        assert info["op"] == "serverInfo"
        while time.monotonic() < deadline and not all(got.get(t) for t in wanted):
            try:
                frame = ws.recv(timeout=max(0.1, deadline - time.monotonic()))
            except TimeoutError:
                break
            if isinstance(frame, str):
                op = json.loads(frame)
                if op["op"] != "advertise":
                    continue
                new = []
                for ch in op["channels"]:
                    channels[ch["topic"]] = ch
                    if ch["topic"] in wanted and ch["topic"] not in subs.values():
                        sid = len(subs) + 1
                        subs[sid] = ch["topic"]
                        new.append({"id": sid, "channelId": ch["id"]})
                if new:
                    ws.send(json.dumps({"op": "subscribe", "subscriptions": new}))
            elif frame[0] == 0x01:  # messageData: opcode, u32 subscription, u64 time, payload
                sid, _t = struct.unpack_from("<IQ", frame, 1)
                got[subs[sid]].append(bytes(frame[13:]))
    return info, channels, got


def start_bridge(url: str, map_args: list[str]) -> tuple[subprocess.Popen, str]:
    """amr_foxglove on a free port; its process and ws:// address."""
    bridge = subprocess.Popen([sys.executable, "-m", "amrtools.amr_foxglove", "--lcm-url", url,
                               "--port", "0", *map_args, "--latch-period", "0.5"],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    line = bridge.stdout.readline() if bridge.stdout else ""
    if "serving ws://127.0.0.1:" not in line:
        bridge.kill()
        pytest.fail(f"amr_foxglove did not start: {line!r} {bridge.communicate()[1]}")
    return bridge, line.split("serving ")[1].split()[0]


def stop_bridge(bridge: subprocess.Popen) -> str:
    """SIGTERM, then its stderr; it must exit 0."""
    bridge.terminate()
    try:
        _out, err = bridge.communicate(timeout=20)
    except subprocess.TimeoutExpired:
        bridge.kill()
        _out, err = bridge.communicate()
    assert bridge.returncode == 0, err
    return err


def test_bridge_serves_the_topics_live(runs) -> None:
    """Recorded messages of Case A, published again: each topic arrives with the log's values."""
    log_path = runs["a"][0]
    url = lcm_url()
    bridge, uri = start_bridge(url, ["--map", CASE_A[1]])
    stop = threading.Event()
    pub = threading.Thread(target=replay, args=(url, log_path, stop), daemon=True)
    try:
        pub.start()
        _info, channels, got = receive(uri, time.monotonic() + 30)
    finally:
        stop.set()
        pub.join(timeout=10)
        err = stop_bridge(bridge)
    assert {t: bool(got.get(t)) for t in WANTED} == {t: True for t in WANTED}, (sorted(channels), err)
    assert channels["/map"]["schemaName"] == "foxglove.Grid" and channels["/map"]["encoding"] == "protobuf"
    FileDescriptorSet.FromString(base64.b64decode(channels["/map"]["schema"]))
    assert channels["/AMR0/WHEEL_CMD"]["schemaEncoding"] == "jsonschema"
    log = amrlog.load(log_path)
    g = Grid.FromString(got["/map"][0])
    assert np.array_equal(occ_of(g), amrmap.load_map(CASE_A[1]).occ)
    path = log.channel_records("AMR0/PATH")[-1].msg
    ent = SceneUpdate.FromString(got["/AMR0/PATH/scene"][0]).entities[0]
    assert [(q.x, q.y) for q in ent.lines[0].points] == list(zip(path.x[:path.n_points], path.y[:path.n_points]))
    xy = {(r.msg.x, r.msg.y) for r in log.channel_records("AMR0/STATE")}
    for data in got["/AMR0/STATE/pose"]:
        p = PoseInFrame.FromString(data)
        assert (p.pose.position.x, p.pose.position.y) in xy and p.frame_id == "map"
    cmds = {r.msg.utime: r.msg for r in log.channel_records("AMR0/WHEEL_CMD")}
    for data in got["/AMR0/WHEEL_CMD"]:
        d = json.loads(data)
        c = cmds[d["utime"]]
        assert (d["v_r"], d["v_l"], d["tau_r"], d["tau_l"]) == (c.v_r, c.v_l, c.tau_r, c.tau_l)


def test_bridge_beside_a_live_amr_sim(amr_sim: str) -> None:
    """amr_sim drives Case A in real time for 4 s on a private LCM port: the client, which
    connects after the plan was published, still gets the map and the path (sent again every
    0.5 s), and the poses and wheel commands as they come."""
    url = lcm_url()
    bridge, uri = start_bridge(url, ["--map", CASE_A[1]])
    sim = subprocess.Popen([amr_sim, "run", *CASE_A, "--realtime", "--max-time", "4", "--lcm-url", url],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        _info, channels, got = receive(uri, time.monotonic() + 30)
    finally:
        try:
            sim.communicate(timeout=60)
        finally:
            err = stop_bridge(bridge)
    assert {t: bool(got.get(t)) for t in WANTED} == {t: True for t in WANTED}, (sorted(channels), err)
    ent = SceneUpdate.FromString(got["/AMR0/PATH/scene"][-1]).entities[0]
    first = ent.lines[0].points[0]
    assert (first.x, first.y) == pytest.approx((0.75, 7.5), abs=1e-6)
    m = amrmap.load_map(CASE_A[1])
    x0, y0, x1, y1 = m.bounds()
    for data in got["/AMR0/STATE/pose"]:
        p = PoseInFrame.FromString(data).pose.position
        assert x0 <= p.x <= x1 and y0 <= p.y <= y1
    for data in got["/AMR0/WHEEL_CMD"]:
        assert set(json.loads(data)) == {"utime", "v_r", "v_l", "tau_r", "tau_l", "v", "w", "force",
                                         "torque", "acc_lin", "acc_ang"}


# --------------------------------------------------------------------------- the layout

LAYOUT = os.path.join(REPO, "tools", "foxglove", "amr_layout.json")


def layout_panels(node: Any) -> list[str]:
    """The panel ids of a layout tree (mosaic: strings, or {first, second, direction})."""
    if isinstance(node, str):
        return [node]
    return layout_panels(node["first"]) + layout_panels(node["second"])


def test_layout_names_topics_the_converter_writes(runs) -> None:
    with open(LAYOUT, encoding="utf-8") as f:
        layout = json.load(f)
    panels = layout_panels(layout["layout"])
    assert sorted(panels) == sorted(layout["configById"]) and len(set(panels)) == len(panels)
    kinds = {p.split("!")[0] for p in panels}
    assert {"3D", "Plot"} <= kinds
    topics: set[str] = set()
    for name in ("a", "b"):
        topics |= {c.topic for c in read_mcap(runs[name][1])[0].channels.values()}
    cfg = layout["configById"]
    referenced = set(cfg["3D!amr"]["topics"])
    assert {"/map", "/AMR0/PATH/scene", "/AMR0/TRAJ/scene", "/AMR0/STATE/pose"} <= referenced
    fields = set(amrlog.import_msgs().wheel_cmd_t.__slots__)
    plotted = set()
    for pid, c in cfg.items():
        if pid.startswith("Plot!"):
            for series in c["paths"]:
                topic, _, field = series["value"].rpartition(".")
                referenced.add(topic)
                assert field in fields, series
                plotted.add(field)
        elif pid.startswith("Log!"):
            referenced.add(c["topicToRender"])
    assert referenced <= topics, sorted(referenced - topics)
    # Figs. 7-10: wheel speeds, platform V and omega, force and torque, wheel torques
    assert plotted == {"v_r", "v_l", "v", "w", "force", "torque", "tau_r", "tau_l"}


def test_bridge_errors_are_one_line(tmp_path) -> None:
    """A map that is not there, a port that is taken, a bad LCM URL: exit 1, one line."""
    import socket
    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        port = busy.getsockname()[1]
        cases = [["--map", str(tmp_path / "none.yaml")],
                 ["--lcm-url", lcm_url(), "--port", str(port)],
                 ["--lcm-url", "nosuchprovider://x", "--port", "0"],
                 ["--port", "70000"]]
        for args in cases:
            p = subprocess.run([sys.executable, "-m", "amrtools.amr_foxglove", *args],
                               capture_output=True, text=True, timeout=60)
            assert p.returncode == 1, (args, p.stderr)
            lines = [ln for ln in p.stderr.splitlines() if ln.startswith("amr_foxglove: error: ")]
            assert len(lines) == 1 and "Traceback" not in p.stderr, (args, p.stderr)
