"""analysis_node's Foxglove live view, through a real WebSocket client.

The client (the ``websockets`` library) speaks the Foxglove WebSocket protocol as the Foxglove
app does: it reads ``serverInfo`` and ``advertise``, subscribes to every channel and decodes
the binary message frames: JSON for the scalars, protobuf for ``/analysis/scene`` with
foxglove-schemas-protobuf (the published .proto schemas, not the SDK that encoded them).
"""

from __future__ import annotations

import asyncio
import json
import re
import struct
import subprocess
import threading
import time

import pytest
from ros_graph import Graph, executable, publish_frames
from support import ROOT

pytest.importorskip("rclpy")
pytest.importorskip("foxglove")


def _client(url: str, received: list, subscribed: threading.Event, stop: threading.Event):
    import websockets

    async def run() -> None:
        async with websockets.connect(url, subprotocols=["foxglove.sdk.v1"]) as ws:
            channels: dict[int, dict] = {}
            while not subscribed.is_set():
                msg = json.loads(await ws.recv())
                if msg["op"] == "advertise":
                    channels.update({c["id"]: c for c in msg["channels"]})
                    received.extend(("advertise", c) for c in msg["channels"])
                    await ws.send(json.dumps({"op": "subscribe", "subscriptions": [
                        {"id": cid, "channelId": cid} for cid in channels]}))
                    subscribed.set()
            while not stop.is_set():
                try:
                    data = await asyncio.wait_for(ws.recv(), 0.2)
                except TimeoutError:
                    continue
                if isinstance(data, bytes) and data[0] == 1:  # message data
                    sub, stamp = struct.unpack_from("<IQ", data, 1)
                    received.append((channels[sub], stamp, data[13:]))

    asyncio.run(run())


def _refusal(url: str, subprotocol: str) -> int | None:
    """The HTTP status a client offering only ``subprotocol`` gets (None: it connected)."""
    import websockets

    async def run() -> int | None:
        try:
            async with websockets.connect(url, subprotocols=[subprotocol]):
                return None
        except websockets.exceptions.InvalidStatus as err:
            return err.response.status_code

    return asyncio.run(run())


def _scene(payload: bytes):
    from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate

    update = SceneUpdate()
    update.ParseFromString(payload)
    return {e.id: e for e in update.entities}


def test_a_foxglove_client_sees_the_filament_tracers_by_cluster_and_scalars(tmp_path):
    from rclpy.qos import QoSProfile, ReliabilityPolicy

    with Graph(tmp_path) as graph:
        graph.start("analysis", "analysis_node", reliable=True, foxglove=True, foxglove_port=0,
                    marker_period_s=0.1)
        assert graph.spin_until(lambda: "Foxglove live view on" in graph.log("analysis"), 30)
        url = re.search(r"Foxglove live view on (ws://\S+)", graph.log("analysis"))[1]
        assert url.startswith("ws://127.0.0.1:")  # local only unless foxglove_host says so
        received: list = []
        subscribed, stop = threading.Event(), threading.Event()
        thread = threading.Thread(target=_client, args=(url, received, subscribed, stop))
        thread.start()
        assert subscribed.wait(20)
        time.sleep(0.5)
        reliable = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
        ros = publish_frames(graph, arena_qos=reliable, frames_qos=reliable, n=10)
        graph.spin(1.0)
        ros_types = {name: types[0] for name, types in
                     graph.listener().get_topic_names_and_types()}
        old_client = _refusal(url, "foxglove.websocket.v1")  # as Lichtblick before 1.21
        stop.set()
        thread.join(10)
        assert graph.stop("analysis") == 0, graph.log("analysis")
    advertised = {c["topic"]: c for kind, c in (r for r in received if len(r) == 2)}
    received = [r for r in received if len(r) == 3]
    by_topic: dict[str, list] = {}
    for channel, stamp, payload in received:
        by_topic.setdefault(channel["topic"], []).append((channel, stamp, payload))
    scalars = [json.loads(p)["data"] for _, _, p in by_topic["/analysis/mean_cluster_size"]]
    assert scalars == ros == [1.5] * 10
    assert {json.loads(p)["data"] for _, _, p in by_topic["/analysis/n_clusters"]} == {2.0}
    histogram = json.loads(by_topic["/analysis/cluster_size_histogram"][-1][2])["data"]
    assert histogram == [0.5, 0.5]  # one single and one pair per frame
    channel, stamp, payload = by_topic["/analysis/scene"][-1]
    assert channel["schemaName"] == "foxglove.SceneUpdate" and stamp == 10 * 10**8
    entities = _scene(payload)
    spheres = entities["tracers"].spheres
    assert [(round(s.pose.position.x, 3), round(s.pose.position.y, 3)) for s in spheres] == [
        (0.0, 0.0), (0.021, 0.0), (0.3, 0.3)]
    colours = [(s.color.r, s.color.g, s.color.b) for s in spheres]
    assert colours[0] == colours[1] != colours[2] and colours[2] == (0.75, 0.75, 0.75)
    assert all(s.size.x == pytest.approx(0.02) for s in spheres)
    filament = entities["filament"]
    assert len(filament.lines[0].points) == 4
    assert filament.spheres[0].pose.position.x == pytest.approx(filament.lines[0].points[0].x)
    assert len(entities["arena"].lines[0].points) == 120
    # What docs/nodes.md says an older client sees: an HTTP 400 at the handshake.
    assert old_client == 400
    summary = json.loads(json.loads(by_topic["/analysis/summary"][-1][2])["data"])
    assert summary["n_frames"] == 10
    # Every message path of the shipped layout, over this connection: its topic is advertised
    # and a message on it has the field (an outside read: the summary panel read
    # `/analysis/summary.data`, and the SDK's summary had no `data`).
    for topic, fields in _layout_paths():
        if topic in SDK_LESS:
            continue
        assert topic in advertised, f"the layout reads {topic}, which the live view does not send"
        schema = json.loads(advertised[topic]["schema"])
        assert fields[0] in schema["properties"], (topic, fields, schema)
        if topic in by_topic:  # and the messages sent hold it
            assert fields[0] in json.loads(by_topic[topic][-1][2]), (topic, fields)
    # ... and over ROS (foxglove_bridge, or a bag): each field is one of its message type's.
    import importlib

    for topic, fields in _layout_paths():
        kind = ros_types.get(topic) or ROS_ONLY.get(topic)
        assert kind, f"the layout reads {topic}, which analysis_node does not publish"
        package, _, name = kind.split("/")
        message = getattr(importlib.import_module(f"{package}.msg"), name)
        assert fields[0] in message.get_fields_and_field_types(), (topic, kind, fields)


#: Topics of the layout that the live view does not send (the analysis node's markers for RViz,
#: the camera image of tracker_node): they are there over foxglove_bridge or in a bag.
SDK_LESS = {"/analysis/markers", "/tracker/image", "/chain", "/tracers"}
#: The types of the layout's topics that other nodes publish.
ROS_ONLY = {"/tracker/image": "sensor_msgs/msg/Image", "/chain": "geometry_msgs/msg/PoseArray",
            "/tracers": "geometry_msgs/msg/PoseArray"}


def _layout_paths() -> list[tuple[str, list[str]]]:
    """(topic, fields) of every message path in the shipped layout: Plot paths, and the raw
    message panel's topicPath. ``/analysis/x.data[:]`` is ("/analysis/x", ["data"])."""
    layout = json.loads((ROOT / "ros_ws" / "src" / "filament_lab_bringup" / "foxglove" /
                         "filament_lab.json").read_text())
    paths = []
    for config in layout["configById"].values():
        paths += [p["value"] for p in config.get("paths", [])]
        if "topicPath" in config:
            paths.append(config["topicPath"])
    out = []
    for path in paths:
        topic, _, rest = path.partition(".")
        out.append((topic, [f for f in re.split(r"[.\[]", rest) if f and not f.endswith("]")]))
    assert len(out) >= 9
    return out


def test_a_port_in_use_is_one_line(tmp_path):
    import socket

    with socket.socket() as taken, Graph(tmp_path) as graph:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        proc = subprocess.run([executable("analysis_node"), "--ros-args", "-p", "foxglove:=true",
                               "-p", f"foxglove_port:={port}"], env=graph.env,
                              capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.strip().splitlines() == [
        f"analysis_node: error: Foxglove live view on 127.0.0.1:{port}: FoxgloveError: Failed "
        "to bind port: Address already in use (os error 98)"], proc.stderr


def test_the_shipped_layout_shows_the_scene():
    layout = json.loads((ROOT / "ros_ws" / "src" / "filament_lab_bringup" / "foxglove" /
                         "filament_lab.json").read_text())
    panels = [c for k, c in layout["configById"].items() if k.startswith("3D")]
    assert panels and panels[0]["topics"]["/analysis/scene"]["visible"] is True
