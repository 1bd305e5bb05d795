"""ROS 2 node ``analysis_node``: the paper's quantities, online, from the contract topics.

A thin adapter over :class:`filament_lab_analysis.pipeline.Pipeline` (the object ``reprocess`` uses
on bags)
in its bounded form: a rolling window of ``window_frames`` frames for ℓ_p and the pooled P(s),
the latest ``max_W_windows`` sweep widths, and an ⟨s⟩(t) history thinned to ``max_rows`` rows,
so cost per frame is bounded and memory flat. Frames from any source (simulator, tracker,
replay) are paired by header stamp with :class:`filament_lab_bags.frames.FrameAssembler` and
decoded with
the numpy path of :mod:`filament_lab_bags.cdr` (no per-pose objects).

Published per frame, in this order (Float64, one topic per scalar, so each plots directly in
Foxglove or PlotJuggler): ``/analysis/mean_cluster_size`` (⟨s⟩), ``/analysis/n_clusters``,
``/analysis/mean_radius_m`` (⟨r⟩), then ``/analysis/cluster_size_histogram``
(Float64MultiArray: P(s) for s = 1, 2, … pooled over the rolling window). Every
``refresh_period_s`` of the node's clock (so ``use_sim_time`` paces it with /clock):
``/analysis/persistence_length_m`` (ℓ_p), ``/analysis/sweep_width_m`` (W),
``/analysis/t_star_s`` (t*), ``/analysis/s_L`` and ``/analysis/k_eff_per_s`` (the ⟨s⟩(t)
fit, only once the series has saturated: docs/analysis.md), ``/analysis/s_L_forecast`` (the
forecast of the end state s_L from the master curve at the W measured so far, refined by the
⟨s⟩(t) series so far: :mod:`filament_lab_analysis.forecast`; its 95 % interval is
``s_L_forecast_low`` and
``_high`` in the summary), each only once it can be computed,
and ``/analysis/summary`` (String, JSON, nulls for
what cannot be computed yet, plus ``processing_ms``: median and p99 of the time from receiving
the message that completes a frame to having published its results, over the latest 2 000
frames). Every ``marker_period_s``: ``/analysis/markers``
(MarkerArray: the arena wall, the filament with its head, tracers coloured by cluster).

Bad input is logged once per kind and never stops the node: a frame_id other than ``arena``,
NaN positions (dropped), the tracer count changing, /arena late (up to ``max_held_frames``
frames are held) or never, a malformed /arena or PoseArray.

QoS: /chain and /tracers are subscribed sensor-data (best effort) by default, or reliable with
``reliable`` (depth ``queue_depth``), for replays that must lose nothing.
"""

from __future__ import annotations

import json
import math
import sys
import time
from collections import deque
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from filament_lab_bags import cdr, rosnode
from filament_lab_bags.contract import ARENA_TOPIC, CHAIN_TOPIC, FRAME_ID, TRACERS_TOPIC, Arena
from filament_lab_bags.errors import ContractError
from filament_lab_bags.frames import Frame, FrameAssembler
from filament_lab_bags.params import Param
from geometry_msgs.msg import Point, PoseArray
from std_msgs.msg import ColorRGBA, Float64, Float64MultiArray, String
from visualization_msgs.msg import Marker, MarkerArray

from .clusters import DEFAULT_LINK_FACTOR
from .defaults import MAX_LINK_FACTOR
from .forecast import MasterCurve, SizeForecast
from .live_view import FoxgloveView, tracer_colours
from .pipeline import TIMESERIES_COLUMNS, Pipeline, growth_record

PREFIX = "/analysis/"
PER_FRAME = ("mean_cluster_size", "n_clusters", "mean_radius_m")
_ROW_INDEX = {name: TIMESERIES_COLUMNS.index(name) for name in PER_FRAME}
#: The refreshed topics (the design's names) and the RunSummary field each carries.
TOPIC_OF_FIELD = {"persistence_length_m": "lp_m", "sweep_width_m": "W_m", "t_star_s": "t_star",
                  "s_L": "s_L", "k_eff_per_s": "k_eff", "s_L_forecast": "s_L_forecast"}
REFRESHED = tuple(TOPIC_OF_FIELD)
HISTOGRAM = PREFIX + "cluster_size_histogram"
SUMMARY = PREFIX + "summary"
MARKERS = PREFIX + "markers"


#: The analysis node's parameters: the node reference is made from these rows.
PARAMETERS = (
    Param(name="link_factor", default=DEFAULT_LINK_FACTOR, unit="tracer diameters",
          positive=True, maximum=MAX_LINK_FACTOR,
          description="Two tracers are linked (one cluster) when their centres are closer "
                      "than this many diameters (.tex line 83)."),
    Param(name="window_frames", default=200, unit="frames", minimum=1,
          description="Rolling window for ℓ_p and the pooled P(s)."),
    Param(name="max_W_windows", default=20, minimum=1,
          description="How many of the latest sweep-width windows W is averaged over."),
    Param(name="max_rows", default=4096, minimum=1,
          description="Rows of the ⟨s⟩(t) history kept (thinned beyond)."),
    Param(name="max_held_frames", default=50, unit="frames", minimum=0,
          description="Frames held while /arena is missing or the recorder is not yet there."),
    Param(name="reliable", default=False,
          description="Subscribe /chain and /tracers reliable (a replay that must lose "
                      "nothing) instead of sensor data."),
    Param(name="queue_depth", default=100, unit="messages", minimum=1,
          description="Depth of the reliable subscriptions."),
    Param(name="refresh_period_s", default=1.0, unit="s", positive=True, live=True,
          description="Period of ℓ_p, W, t*, s_L and the forecast (the node's clock: "
                      "use_sim_time paces it with /clock)."),
    Param(name="marker_period_s", default=0.2, unit="s", minimum=0.0, live=True,
          description="Period of /analysis/markers; 0 turns them off."),
    Param(name="foxglove", default=False,
          description="Serve the Foxglove live view (WebSocket)."),
    Param(name="foxglove_host", default="127.0.0.1",
          description="Address the Foxglove live view listens on."),
    Param(name="foxglove_port", default=8765, minimum=0, maximum=65535,
          description="TCP port of the Foxglove live view (0: any free one)."),
    Param(name="master_curve", default="",
          description="The master curve for the forecast of s_L: empty for the packaged one, "
                      "a JSON file, or none for the ⟨s⟩(t) series alone."),
    Param(name="wait_for_subscribers", default=0, minimum=0,
          description="Hold frames (up to max_held_frames) until the results have this many "
                      "subscribers (a recording launch's recorder)."),
)


class AnalysisNode(rosnode.FilamentNode):
    """Computes clusters, P(s), ⟨s⟩(t), ℓ_p, W and t* online."""

    def __init__(self) -> None:
        super().__init__("analysis_node", PARAMETERS)
        param = self.param
        self.link_factor = param["link_factor"]
        # Frames are held (up to max_held_frames) until a recorder subscribes to the results.
        self.gate = rosnode.SubscriberGate(self, param["wait_for_subscribers"], timeout_s=10.0,
                                           settle_s=0.3)
        self.window_frames, self.max_W_windows = param["window_frames"], param["max_W_windows"]
        self.max_rows, self.max_held = param["max_rows"], param["max_held_frames"]
        reliable, depth = param["reliable"], param["queue_depth"]
        refresh, markers = param["refresh_period_s"], param["marker_period_s"]
        # The master curve for the forecast: "" the packaged one, "none" the series alone.
        curve_path = param["master_curve"]
        try:
            self.master_curve = None if curve_path == "none" else MasterCurve.load(
                Path(curve_path) if curve_path else None)
        except ValueError as exc:
            raise ValueError(f"parameter master_curve: {exc}") from None
        frames_qos = rosnode.frames_in(reliable=reliable, depth=depth)
        _warm_up()
        # Outputs before inputs: a source that waits for this node's subscriptions finds its
        # /analysis topics already in the graph, for a recorder to pick up.
        self.pub = {name: self.create_publisher(Float64, PREFIX + name, 10)
                    for name in (*PER_FRAME, *REFRESHED)}
        self.pub_histogram = self.create_publisher(Float64MultiArray, HISTOGRAM, 10)
        self.pub_summary = self.create_publisher(String, SUMMARY, 10)
        self.pub_markers = self.create_publisher(MarkerArray, MARKERS, 2)
        # /arena latched (a late start still gets it) and volatile (a lab's own node that does
        # not latch): a volatile subscription matches both kinds of publisher, a latched one
        # only latched publishers; the same /arena twice is ignored.
        self.create_subscription(String, ARENA_TOPIC, self._on_arena, rosnode.LATCHED,
                                 event_callbacks=rosnode.quiet())
        self.create_subscription(String, ARENA_TOPIC, self._on_arena, rosnode.reliable_qos(1),
                                 event_callbacks=rosnode.quiet())
        self._frames_qos, self._hint = frames_qos, "reliable:=false takes both" if reliable else ""
        self.inputs_open = False
        if self.gate.count:
            # Inputs only once the outputs have their subscribers (a recording launch's
            # recorder): a source that waits for this node's subscription then cannot start
            # before the recorder takes /analysis, however slow discovery is.
            self.input_timer = self.create_timer(0.05, self._open_inputs, clock=rosnode.steady())
        else:
            self._open_inputs()
        self.assembler = FrameAssembler()
        self.pipeline: Pipeline | None = None
        self.held: deque[Frame] = deque(maxlen=self.max_held)
        self.latest: Frame | None = None
        self.last_count: int | None = None
        self.last_stamp_ns: int | None = None
        self.refreshed_at = -1
        self.warned: set[str] = set()
        self.processing_ms: deque[float] = deque(maxlen=2000)
        self.refresh_timer = self.create_timer(refresh, self._refresh)
        self.marker_timer = self.create_timer(markers if markers > 0 else 1.0,
                                              self._publish_markers)
        if markers <= 0:
            self.marker_timer.cancel()
        self.create_timer(5.0, self._check_arena)
        self.view: FoxgloveView | None = None
        if param["foxglove"]:
            self.view = FoxgloveView(host=param["foxglove_host"], port=param["foxglove_port"],
                                     scalars=[PREFIX + n for n in (*PER_FRAME, *REFRESHED)],
                                     histogram=HISTOGRAM, summary=SUMMARY)
            self.get_logger().info(f"Foxglove live view on {self.view.url}")
        if self.master_curve is not None:  # logged once every parameter has been accepted
            curve = self.master_curve
            self.get_logger().info(
                f"forecast of s_L from the master curve {curve_path or '(packaged)'}: "
                f"⟨s⟩_L = {curve.prefactor:.3g} (W/D)^{curve.exponent:.2f}, {curve.n_runs} runs, "
                f"N_t = {curve.n_tracers}, W/D {curve.W_over_D_min:.3g}…{curve.W_over_D_max:.3g}")

    def live_setters(self) -> dict[str, Callable[[Any], None]]:
        """``refresh_period_s`` and ``marker_period_s``."""
        return {"refresh_period_s": self._set_refresh_period,
                "marker_period_s": self._set_marker_period}

    def _set_refresh_period(self, seconds: float) -> None:
        self.refresh_timer.timer_period_ns = int(seconds * 1e9)
        self.refresh_timer.reset()

    def _set_marker_period(self, seconds: float) -> None:
        if seconds > 0:
            self.marker_timer.timer_period_ns = int(seconds * 1e9)
            self.marker_timer.reset()
        else:
            self.marker_timer.cancel()

    def _open_inputs(self) -> None:
        if self.inputs_open or (self.gate.count
                                and not self.gate.poll([self.pub["mean_cluster_size"]])):
            return
        self.inputs_open = True
        if self.gate.count:
            self.input_timer.cancel()
        for topic, callback in ((CHAIN_TOPIC, self._on_chain), (TRACERS_TOPIC, self._on_tracers)):
            self.create_subscription(
                PoseArray, topic, callback, self._frames_qos, raw=True,
                event_callbacks=rosnode.qos_mismatch_line(self, topic, self._frames_qos,
                                                          self._hint))

    def _warn_once(self, kind: str, text: str) -> None:
        if kind not in self.warned:
            self.warned.add(kind)
            self.get_logger().warning(text + " (logged once)")

    def _on_arena(self, msg: String) -> None:
        try:
            arena = Arena.from_json(msg.data)
        except ContractError as err:
            self._warn_once("arena", f"ignoring a malformed /arena: {err}")
            return
        if self.pipeline is not None and arena == self.pipeline.arena:
            return
        if self.pipeline is not None:
            self.get_logger().info("a new /arena: starting a new analysis")
        self._restart(arena)
        held, self.held = list(self.held), deque(maxlen=self.max_held)
        for frame in held:
            self._analyse(frame)

    def _restart(self, arena: Arena) -> None:
        self.pipeline = Pipeline(arena, link_factor=self.link_factor,
                                 window_frames=self.window_frames,
                                 max_W_windows=self.max_W_windows, max_rows=self.max_rows,
                                 master_curve=self.master_curve)
        self.last_count = None
        self.last_stamp_ns = None
        self.refreshed_at = -1

    def _check_arena(self) -> None:
        if self.pipeline is None and (self.held or self.latest is not None):
            self._warn_once("no_arena", "frames arrive but no /arena has been received; "
                                        f"holding the latest {self.max_held}")

    def _decode(self, data: bytes) -> tuple[int, np.ndarray] | None:
        try:
            stamp, frame_id, xy = cdr.pose_array_xy(data)
        except ContractError as err:
            self._warn_once("malformed",
                            f"ignoring an undecodable /chain or /tracers message: {err}")
            return None
        if frame_id != FRAME_ID:
            self._warn_once("frame_id", f"frame_id {frame_id!r} is not {FRAME_ID!r}; "
                                        "positions are used as if in the arena frame")
        if not np.isfinite(xy).all():
            self._warn_once("nan", "non-finite positions received; they are dropped")
        return stamp, xy

    def _on_chain(self, data: bytes) -> None:
        self._on_frame_half(data, self.assembler.push_chain)

    def _on_tracers(self, data: bytes) -> None:
        self._on_frame_half(data, self.assembler.push_tracers)

    def _on_frame_half(self, data: bytes, push) -> None:  # noqa: ANN001 - an assembler method
        start = time.perf_counter()
        decoded = self._decode(data)
        if decoded is None:
            return
        analysed = False
        for frame in push(*decoded):
            analysed = self._analyse(frame) or analysed
        if analysed:
            self.processing_ms.append((time.perf_counter() - start) * 1e3)

    def _analyse(self, frame: Frame) -> bool:
        self.latest = frame
        if self.pipeline is None or not self.gate.poll([self.pub["mean_cluster_size"]]):
            self.held.append(frame)
            return False
        if self.held:  # the gate has just opened
            held, self.held = list(self.held), deque(maxlen=self.max_held)
            for early in held:
                self._analyse(early)
        if self.last_stamp_ns is not None and frame.stamp_ns < self.last_stamp_ns:
            self.get_logger().info("time went backwards (a looped replay?): a new analysis")
            self._restart(self.pipeline.arena)
        self.last_stamp_ns = frame.stamp_ns
        count = len(frame.tracers)
        if self.last_count is not None and count != self.last_count:
            self._warn_once("count", f"the tracer count changed ({self.last_count} → {count})")
        self.last_count = count
        row = self.pipeline.push(frame)
        for name, i in _ROW_INDEX.items():
            self.pub[name].publish(Float64(data=float(row[i])))
        counts = self.pipeline.window_size_counts[1:].astype(np.float64)
        total = counts.sum()
        histogram = (counts / total if total else counts).tolist()
        self.pub_histogram.publish(Float64MultiArray(data=histogram))
        if self.view is not None:
            for name, i in _ROW_INDEX.items():
                self.view.scalar(PREFIX + name, row[i], frame.stamp_ns)
            self.view.array(histogram, frame.stamp_ns)
        return True

    def _refresh(self) -> None:
        if self.held and self.pipeline is not None and self.latest is not None \
                and self.gate.poll([self.pub["mean_cluster_size"]]):
            self._analyse(self.held.pop())  # a source that stopped while frames were held
        pipeline = self.pipeline
        if pipeline is None or pipeline.n_frames == self.refreshed_at:
            return
        self.refreshed_at = pipeline.n_frames
        fit = pipeline.growth()
        try:
            forecast = pipeline.forecast(growth=fit)
        except (ArithmeticError, ValueError) as exc:  # never stop the node for the forecast
            self._warn_once("forecast", f"no forecast of s_L: {exc}")
            forecast = SizeForecast(None)
        record = pipeline.record(growth=fit, forecast=forecast)
        stamp = self.latest.stamp_ns if self.latest is not None else 0
        for name, key in TOPIC_OF_FIELD.items():
            value = getattr(record, key)
            if value is not None and math.isfinite(value):
                self.pub[name].publish(Float64(data=float(value)))
                if self.view is not None:
                    self.view.scalar(PREFIX + name, value, stamp)
        summary = {  # the same names as summary.json (filament_lab_analysis.summary.RunSummary)
            **record.to_dict(), "window_frames": self.window_frames,
            "growth": growth_record(fit, has_tracers=bool(pipeline.arena.n_tracers)),
            "forecast": forecast.to_dict(),
            "warnings": sorted(self.warned),
            "processing_ms": _percentiles(self.processing_ms),
        }
        self.pub_summary.publish(String(data=json.dumps(summary)))
        if self.view is not None:
            self.view.json(summary, stamp)

    def _publish_markers(self) -> None:
        if self.pipeline is None or self.latest is None:
            return
        if self.pub_markers.get_subscription_count():
            self.pub_markers.publish(markers(self.pipeline, self.latest))
        if self.view is not None:
            arena = self.pipeline.arena
            xy, rgb = coloured_tracers(self.pipeline, self.latest)
            self.view.draw(arena_radius_m=arena.arena_radius_m,
                           bead_diameter_m=arena.bead_diameter_m,
                           tracer_diameter_m=arena.tracer_diameter_m, beads_m=self.latest.beads,
                           tracers_m=xy, colours=rgb, stamp_ns=self.latest.stamp_ns)

    def close(self) -> None:
        """Stop the Foxglove live view, if one was served."""
        if self.view is not None:
            self.view.close()
            self.view = None


def _percentiles(values: deque[float]) -> dict[str, float] | None:
    """Median and p99 of the per-frame processing times (ms) of the latest frames."""
    if not values:
        return None
    data = np.fromiter(values, dtype=np.float64)
    return {"median": float(np.median(data)), "p99": float(np.percentile(data, 99)),
            "frames": len(data)}


def _warm_up() -> None:
    """Load the compiled kernels before the first frame arrives (it would wait ~1 s)."""
    arena = Arena(system="sim", arena_diameter_m=10.0, tracer_diameter_m=0.5, n_tracers=3,
                  bead_diameter_m=1.0, n_beads=4, contour_length_m=3.0)
    pipeline = Pipeline(arena, window_frames=4, max_W_windows=2, max_rows=8)
    rng = np.random.default_rng(0)
    for k in range(3):
        beads = np.column_stack([np.arange(4.0) + k, 0.1 * rng.normal(size=4)])
        pipeline.push(Frame(k * 10**9, rng.uniform(-3, 3, (3, 2)), beads))
    pipeline.lp_m, pipeline.growth()


def markers(pipeline: Pipeline, frame: Frame) -> MarkerArray:
    """The arena wall, the filament (line and head) and tracers coloured by cluster."""
    arena = pipeline.arena
    sec, nanosec = divmod(frame.stamp_ns, 1_000_000_000)

    def marker(ns: str, kind: int, scale: float, rgba: tuple[float, ...]) -> Marker:
        m = Marker(ns=ns, id=0, type=kind, action=Marker.ADD)
        m.header.frame_id = FRAME_ID
        m.header.stamp.sec, m.header.stamp.nanosec = sec, nanosec
        m.pose.orientation.w = 1.0
        m.scale.x = m.scale.y = m.scale.z = scale
        m.color = ColorRGBA(r=rgba[0], g=rgba[1], b=rgba[2], a=rgba[3])
        return m

    angle = np.linspace(0, 2 * np.pi, 121)
    wall = marker("arena", Marker.LINE_STRIP, arena.bead_diameter_m / 4, (0.6, 0.6, 0.6, 1.0))
    wall.points = _points(arena.arena_radius_m * np.column_stack([np.cos(angle), np.sin(angle)]))
    chain = marker("filament", Marker.LINE_STRIP, arena.bead_diameter_m, (0.1, 0.3, 0.9, 1.0))
    chain.points = _points(frame.beads)
    head = marker("head", Marker.SPHERE, 1.5 * arena.bead_diameter_m, (1.0, 0.8, 0.0, 1.0))
    if len(frame.beads):
        head.pose.position.x, head.pose.position.y = map(float, frame.beads[0])
    tracers = marker("tracers", Marker.SPHERE_LIST, arena.tracer_diameter_m, (1, 1, 1, 1))
    xy, rgb = coloured_tracers(pipeline, frame)
    tracers.points = _points(xy)
    tracers.colors = [ColorRGBA(r=r, g=g, b=b, a=1.0) for r, g, b in rgb.tolist()]
    return MarkerArray(markers=[wall, chain, head, tracers])


def coloured_tracers(pipeline: Pipeline, frame: Frame) -> tuple[np.ndarray, np.ndarray]:
    """The frame's finite tracer positions (m), shape (n, 2), and their cluster colours, shape
    (n, 3); none when the clusters are not of this frame."""
    xy = frame.tracers[np.isfinite(frame.tracers).all(axis=1)]
    clusters = pipeline.clusters
    if not len(xy) or len(clusters.labels) != len(xy):
        return xy[:0], np.zeros((0, 3))
    return xy, tracer_colours(clusters.labels, clusters.sizes)


def _points(xy: np.ndarray) -> list[Point]:
    return [Point(x=x, y=y, z=0.0) for x, y in np.asarray(xy, dtype=np.float64).tolist()]


def main(args: list[str] | None = None) -> int:
    """Console script and ``ros2 run filament_lab_analysis analysis_node``."""
    return rosnode.run("analysis_node", AnalysisNode, args)


if __name__ == "__main__":
    sys.exit(main())
