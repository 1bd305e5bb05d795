"""ROS 2 node ``sim_node``: the Brownian-dynamics engine in-process, publishing the contract topics.

A thin adapter over :class:`sim_node.run.Simulation`. Its ROS parameters are the engine's: a
``preset`` (the names of ``filament-lab sim --preset``), then every ``--set`` key of the command
line (``n_beads``, ``n_tracers``, ``kappa``, ``f_p``, ``arena_diameter`` σ, ``record_every`` τ̃,
``length_unit_m``, ``time_unit_s``, …; ``topology_args`` as JSON), each defaulting to the
preset's value. Node parameters:

- ``duration`` (τ̃; 0 = until stopped);
- ``real_time_factor`` (0 = as fast as the engine goes; r > 0 paces the run so that r seconds
  of simulated time (τ̃ × ``time_unit_s``) pass per wall second; when the engine falls behind
  by more than a frame, the schedule restarts from there instead of catching up in a burst,
  with a warning at most every 10 s);
- ``wait_for_subscribers`` (0): start only once /chain and /tracers each have this many
  subscribers (at most ``wait_timeout_s``, 10 s), so that a recorder misses nothing.

``duration`` and ``real_time_factor`` can be changed while it runs (``ros2 param set``); the
engine's parameters are fixed at start-up, and setting one is refused with that reason. The
engine runs in a timer, a frame at a time and at most 50 ms per call, so the node's parameter
services answer while it publishes.

Every ``record_every`` τ̃ it publishes /clock, /chain and /tracers, all stamped with the
simulated time in seconds (τ̃ × ``time_unit_s``), in metres; /arena is published once,
transient-local. Frames are encoded by :func:`bags.cdr.serialize_pose_array` and published as
bytes. A guard of the engine (NaN, overlap, escape) ends the node with one line naming the step
and the particle.
"""

from __future__ import annotations

import dataclasses
import json
import sys
import time

from bags import rosnode
from bags.contract import ARENA_TOPIC, CHAIN_TOPIC, CLOCK_TOPIC, TRACERS_TOPIC
from bags.writer import frame_messages
from geometry_msgs.msg import PoseArray
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from std_msgs.msg import String

from .model import ParameterError, SimParams, steps_in
from .presets import preset
from .run import Simulation

_NOT_PARAMETERS = ("preset", "topology_args")
#: Longest wall time one timer call runs the engine before the executor gets control back (s).
_BUDGET_S = 0.05


def parameter_names() -> list[str]:
    """The engine parameters the node declares besides ``preset`` and ``topology_args``."""
    return [f.name for f in dataclasses.fields(SimParams) if f.name not in _NOT_PARAMETERS]


class SimNode(Node):
    """Runs a simulation and publishes it frame by frame."""

    def __init__(self) -> None:
        super().__init__("sim_node")
        name = self.declare_parameter("preset", "paper").value
        base = preset(name)
        updates = {}
        for key in parameter_names():
            default = getattr(base, key)
            value = self.declare_parameter(key, default, rosnode.DYNAMIC).value
            if isinstance(default, bool) or not isinstance(default, (int, float)):
                try:
                    updates[key] = type(default)(value)
                except (TypeError, ValueError):
                    raise ValueError(f"parameter {key} needs {type(default).__name__}, "
                                     f"got {value!r}") from None
            elif isinstance(default, int):
                updates[key] = rosnode.integer(key, value, minimum=0)
            else:
                updates[key] = rosnode.as_number(key, value)
        args = self.declare_parameter("topology_args", json.dumps(base.topology_args)).value
        try:
            updates["topology_args"] = json.loads(args or "{}")
        except json.JSONDecodeError:
            raise ValueError(f"topology_args must be JSON, got {args!r}") from None
        self.duration = rosnode.number(self, "duration", 0.0)
        self.rtf = rosnode.number(self, "real_time_factor", 0.0)
        self.min_subscribers = rosnode.integer(
            "wait_for_subscribers", self.declare_parameter("wait_for_subscribers", 0).value,
            minimum=0)
        self.wait_timeout_s = rosnode.number(self, "wait_timeout_s", 10.0)
        rosnode.refuse_undeclared(self)  # before the engine is built
        if self.duration < 0 or self.rtf < 0:
            raise ValueError("duration and real_time_factor must be non-negative")
        self.params = base.with_updates(updates).validate()
        self.sim = Simulation(self.params)
        self.pub_arena = self.create_publisher(String, ARENA_TOPIC, rosnode.LATCHED)
        self.pub_clock = self.create_publisher(Clock, CLOCK_TOPIC, rosnode.FRAMES_OUT)
        self.pub_chain = self.create_publisher(PoseArray, CHAIN_TOPIC, rosnode.FRAMES_OUT)
        self.pub_tracers = self.create_publisher(PoseArray, TRACERS_TOPIC, rosnode.FRAMES_OUT)
        self.pub_arena.publish(String(data=self.sim.arena().to_json()))
        self.publishers_by_topic = {CLOCK_TOPIC: self.pub_clock, CHAIN_TOPIC: self.pub_chain,
                                    TRACERS_TOPIC: self.pub_tracers}
        self.frames = 0
        p = self.params
        self.every = max(int(round(p.record_every / p.dt)), 1)
        self.start_step = self.sim.step
        self._set_duration(self.duration)
        self.gate = rosnode.SubscriberGate(self, self.min_subscribers,
                                           timeout_s=self.wait_timeout_s)
        self.wall0, self.sim0 = time.monotonic(), self.sim.time
        self.logged, self.logged_step = time.monotonic(), self.sim.step
        self.started = self.done = False
        #: What ``ros2 param set`` changes while the node runs; the engine's are fixed.
        self.fixed_parameters = rosnode.CLOCK_SOURCE
        self.live_parameters = {"duration": self._set_duration,
                                "real_time_factor": self._set_rtf}
        # Wall time, whatever use_sim_time says: this node is where /clock comes from.
        self.timer = self.create_timer(self._period_s(), self._tick, clock=rosnode.steady())

    def _publish(self) -> None:
        stamp, beads, tracers = self.sim.frame_si()
        for topic, data in frame_messages(stamp, tracers_m=tracers, beads_m=beads):
            self.publishers_by_topic[topic].publish(data)
        self.frames += 1

    def _set_duration(self, value: object) -> None:
        duration = rosnode.as_number("duration", value)
        if duration < 0:
            raise ValueError("must be non-negative (τ̃; 0 = until stopped)")
        try:
            steps = steps_in(duration, self.params.dt, name="duration") if duration else 0
        except ParameterError as err:
            raise ValueError(str(err)) from None
        self.duration = duration
        self.end = self.start_step + steps if duration else None

    def _set_rtf(self, value: object) -> None:
        rtf = rosnode.as_number("real_time_factor", value)
        if rtf < 0:
            raise ValueError("must be non-negative (0 = as fast as possible)")
        self.rtf = rtf
        self.wall0, self.sim0 = time.monotonic(), self.sim.time  # pace from now on
        self.timer.timer_period_ns = int(self._period_s() * 1e9)

    def _period_s(self) -> float:
        """The timer's period: 0 (always ready: as fast as the engine goes, services answered
        in between) or, when paced, a quarter of a frame's wall time, at most 10 ms."""
        p = self.params
        return min(p.record_every * p.time_unit_s / self.rtf / 4, 0.01) if self.rtf else 0.0

    def _tick(self) -> None:
        """Advance the engine a frame at a time and publish each frame, for at most
        ``_BUDGET_S`` of wall time per call, so that services are answered in between."""
        p = self.params
        if not self.started:
            if not self.gate.poll([self.pub_chain, self.pub_tracers]):
                return
            self.started = True
            self.get_logger().info(
                f"preset {p.preset}: N = {p.n_beads}, N_t = {p.n_tracers}, κ = {p.kappa}, "
                f"f_p = {p.f_p}, D = {p.arena_diameter} σ; a frame every {p.record_every} τ̃")
            self.wall0, self.sim0 = time.monotonic(), self.sim.time
            self._publish()
        budget = time.monotonic() + _BUDGET_S
        while self.end is None or self.sim.step < self.end:
            if self.rtf:
                frame_s = p.record_every * p.time_unit_s / self.rtf
                due = self.wall0 + (self.sim.time - self.sim0) * p.time_unit_s / self.rtf \
                    + frame_s
                now = time.monotonic()
                if due > now:
                    break
                if now - due > frame_s:  # fell behind (the first compile, a busy machine):
                    if self.frames > 1:
                        self.get_logger().warning(
                            f"{now - due:.1f} s behind real_time_factor {self.rtf:g} (a busy "
                            "machine, or a factor the engine cannot keep up with); the pace "
                            "goes on from here", throttle_duration_sec=10.0)
                    self.wall0, self.sim0 = now - frame_s, self.sim.time  # no burst after
            self.sim.run(self.every if self.end is None else min(self.every,
                                                                 self.end - self.sim.step))
            self._publish()
            if time.monotonic() > budget:
                break
        self.done = self.end is not None and self.sim.step >= self.end
        now = time.monotonic()
        if now - self.logged > 10:
            rate = (self.sim.step - self.logged_step) / (now - self.logged)
            self.get_logger().info(f"t = {self.sim.time:.1f} τ̃, {rate:,.0f} steps/s")
            self.logged, self.logged_step = now, self.sim.step

    def finish(self, *, interrupted: bool) -> None:
        """Let reliable subscribers take the last frames (unless interrupted); a summary line."""
        if not interrupted:
            rosnode.drain(self, list(self.publishers_by_topic.values()))
        print(f"sim_node: published {self.frames} frames to t = {self.sim.time:.2f} τ̃",
              file=sys.stderr)


def main(args: list[str] | None = None) -> int:
    """Console script and ``ros2 run sim_node sim_node``."""
    return rosnode.run("sim_node", SimNode, args)


if __name__ == "__main__":
    sys.exit(main())
