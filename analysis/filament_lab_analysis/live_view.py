"""A live view without ROS tooling: analysis_node speaks the Foxglove WebSocket protocol itself.

A lab PC at the arena often has no foxglove_bridge. With foxglove-sdk, analysis_node (parameter
``foxglove``) serves the filament, the tracers coloured by cluster and the /analysis scalars,
and the Foxglove app connects to ``ws://HOST:PORT`` with the shipped layout
(``foxglove/filament_lab.json``). Every channel keeps its ROS topic name and the ``data`` field
of its ROS message (JSON ``{"data": x}`` for a Float64, ``{"data": [...]}`` for P(s),
``{"data": "<the summary as JSON text>"}`` as std_msgs/String has it), so every message path of
the layout reads either connection (tests/analysis/test_live_view.py checks each); the scene is
``/analysis/scene`` (``foxglove.SceneUpdate``: the arena wall, the filament with its head, a
sphere per tracer). Messages carry the frame's stamp as log time.

Nothing here imports ROS; foxglove-sdk is imported only when a view is made.
"""

from __future__ import annotations

from typing import Any

import numpy as np

#: Cluster colours (RGB, 0–1), cycled by cluster label; singletons are grey.
PALETTE = np.array([[0.90, 0.10, 0.10], [0.10, 0.60, 0.90], [0.20, 0.75, 0.20],
                    [0.95, 0.60, 0.05], [0.60, 0.20, 0.80], [0.05, 0.75, 0.70],
                    [0.85, 0.30, 0.60], [0.55, 0.45, 0.15]])
SINGLETON_GREY = 0.75
SCENE_TOPIC = "/analysis/scene"
_SCALAR = {"type": "object", "properties": {"data": {"type": "number"}}}
_ARRAY = {"type": "object", "properties": {"data": {"type": "array", "items": {"type": "number"}}}}
_STRING = {"type": "object", "properties": {"data": {"type": "string"}}}


def tracer_colours(labels: np.ndarray, sizes: np.ndarray) -> np.ndarray:
    """RGB per tracer, shape (N_t, 3): its cluster's palette colour, grey for singletons.

    Args:
        labels: Cluster label per tracer, shape (N_t,).
        sizes: Size per cluster label, shape (n_clusters,).
    """
    grey = np.full((len(labels), 3), SINGLETON_GREY)
    return np.where((sizes[labels] > 1)[:, None], PALETTE[labels % len(PALETTE)], grey)


class FoxgloveView:
    """A Foxglove WebSocket server with the analysis channels.

    Args:
        host: Address to bind (``127.0.0.1``: this machine only; ``0.0.0.0``: every interface).
        port: TCP port (0: any free one; see :attr:`port`).
        scalars: Topic names of the Float64 scalars.
        histogram: Topic of the P(s) array.
        summary: Topic of the JSON summary.

    Raises:
        OSError: The port cannot be bound, or foxglove-sdk is not installed.
    """

    def __init__(self, *, host: str, port: int, scalars: list[str], histogram: str,
                 summary: str) -> None:
        try:
            import foxglove
            from foxglove.channels import SceneUpdateChannel
        except ImportError:
            raise OSError("the Foxglove live view needs foxglove-sdk (pip install "
                          "foxglove-sdk)") from None
        self.context = foxglove.Context()
        try:
            self.server = foxglove.start_server(name="filament-lab analysis_node", host=host,
                                                port=port, context=self.context)
        except RuntimeError as err:
            raise OSError(f"Foxglove live view on {host}:{port}: {err}") from None
        self.host = host

        def channel(topic: str, schema: dict) -> Any:
            return foxglove.Channel(topic, schema=schema, message_encoding="json",
                                    context=self.context)

        self.scalars = {topic: channel(topic, _SCALAR) for topic in scalars}
        self.histogram = channel(histogram, _ARRAY)
        self.summary = channel(summary, _STRING)
        self.scene = SceneUpdateChannel(SCENE_TOPIC, context=self.context)

    @property
    def port(self) -> int:
        """The TCP port the server listens on."""
        return int(self.server.port)

    @property
    def url(self) -> str:
        """What the Foxglove app opens (Open connection → Foxglove WebSocket)."""
        host = f"[{self.host}]" if ":" in self.host else self.host  # IPv6
        return f"ws://{host}:{self.port}"

    def scalar(self, topic: str, value: float, stamp_ns: int) -> None:
        """One scalar of a frame (or of a refresh)."""
        self.scalars[topic].log({"data": float(value)}, log_time=stamp_ns)

    def array(self, values: list[float], stamp_ns: int) -> None:
        """P(s) for s = 1, 2, …"""
        self.histogram.log({"data": values}, log_time=stamp_ns)

    def json(self, summary: dict, stamp_ns: int) -> None:
        """The refreshed summary, as JSON text in ``data`` (std_msgs/String's field)."""
        import json

        self.summary.log({"data": json.dumps(summary)}, log_time=stamp_ns)

    def draw(self, *, arena_radius_m: float, bead_diameter_m: float, tracer_diameter_m: float,
             beads_m: np.ndarray, tracers_m: np.ndarray, colours: np.ndarray,
             stamp_ns: int) -> None:
        """The scene of one frame: entities ``arena`` (the wall), ``filament`` (its midline and
        a sphere at the head) and ``tracers`` (a sphere each, in ``colours``)."""
        from foxglove.messages import (
            Color,
            LinePrimitive,
            LinePrimitiveLineType,
            Point3,
            Pose,
            Quaternion,
            SceneEntity,
            SceneUpdate,
            SpherePrimitive,
            Timestamp,
            Vector3,
        )

        identity = Quaternion(x=0.0, y=0.0, z=0.0, w=1.0)

        def at(x: float, y: float) -> Pose:
            return Pose(position=Vector3(x=x, y=y, z=0.0), orientation=identity)

        def line(xy: np.ndarray, thickness: float, rgba: tuple, kind: Any) -> LinePrimitive:
            return LinePrimitive(type=kind, pose=at(0.0, 0.0), thickness=thickness,
                                 points=[Point3(x=x, y=y, z=0.0) for x, y in xy.tolist()],
                                 color=Color(r=rgba[0], g=rgba[1], b=rgba[2], a=rgba[3]))

        angle = np.linspace(0, 2 * np.pi, 121)[:-1]
        wall = arena_radius_m * np.column_stack([np.cos(angle), np.sin(angle)])
        d = tracer_diameter_m
        tracers = [SpherePrimitive(pose=at(x, y), size=Vector3(x=d, y=d, z=d),
                                   color=Color(r=r, g=g, b=b, a=1.0))
                   for (x, y), (r, g, b) in zip(tracers_m.tolist(), colours.tolist())]
        filament, head = [], []
        if len(beads_m):
            filament = [line(beads_m, bead_diameter_m, (0.1, 0.3, 0.9, 1.0),
                             LinePrimitiveLineType.LineStrip)]
            h = 1.5 * bead_diameter_m
            head = [SpherePrimitive(pose=at(*map(float, beads_m[0])), size=Vector3(x=h, y=h, z=h),
                                    color=Color(r=1.0, g=0.8, b=0.0, a=1.0))]
        sec, nsec = divmod(stamp_ns, 1_000_000_000)
        stamp = Timestamp(sec=sec, nsec=nsec)
        entities = [
            SceneEntity(timestamp=stamp, frame_id="arena", id="arena", lines=[
                line(wall, bead_diameter_m / 4, (0.6, 0.6, 0.6, 1.0),
                     LinePrimitiveLineType.LineLoop)]),
            SceneEntity(timestamp=stamp, frame_id="arena", id="filament", lines=filament,
                        spheres=head),
            SceneEntity(timestamp=stamp, frame_id="arena", id="tracers", spheres=tracers),
        ]
        self.scene.log(SceneUpdate(entities=entities), log_time=stamp_ns)

    def close(self) -> None:
        """Stop the server (connected clients are dropped)."""
        self.server.stop()
