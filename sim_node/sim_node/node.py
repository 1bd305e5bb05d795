"""ROS 2 node ``sim_node``: the Brownian-dynamics engine in-process, publishing the contract topics.

A thin adapter over :class:`sim_node.run.Simulation`. Its ROS parameters are the engine's: a
``preset`` (the names of ``filament-lab sim --preset``), then every ``--set`` key of the command
line (``n_beads``, ``n_tracers``, ``kappa``, ``f_p``, ``arena_diameter`` σ, ``record_every`` τ̃,
``length_unit_m``, ``time_unit_s``, …; ``topology_args`` as JSON), each defaulting to the
preset's value. Node parameters:

- ``duration`` (τ̃; 0 = until stopped);
- ``real_time_factor`` (0 = as fast as the engine goes; r > 0 paces the run so that r seconds
  of simulated time (τ̃ × ``time_unit_s``) pass per wall second);
- ``wait_for_subscribers`` (0): start only once /chain and /tracers each have this many
  subscribers (at most ``wait_timeout_s``, 10 s), so that a recorder misses nothing.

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

import rclpy
from bags import rosnode
from bags.contract import ARENA_TOPIC, CHAIN_TOPIC, CLOCK_TOPIC, TRACERS_TOPIC
from bags.writer import frame_messages
from geometry_msgs.msg import PoseArray
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from std_msgs.msg import String

from .model import SimParams
from .presets import preset
from .run import Simulation

_NOT_PARAMETERS = ("preset", "topology_args")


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
            try:
                updates[key] = type(default)(value)
            except (TypeError, ValueError):
                raise ValueError(f"parameter {key} needs {type(default).__name__}, "
                                 f"got {value!r}") from None
        args = self.declare_parameter("topology_args", json.dumps(base.topology_args)).value
        try:
            updates["topology_args"] = json.loads(args or "{}")
        except json.JSONDecodeError:
            raise ValueError(f"topology_args must be JSON, got {args!r}") from None
        self.duration = rosnode.number(self, "duration", 0.0)
        self.rtf = rosnode.number(self, "real_time_factor", 0.0)
        self.min_subscribers = int(self.declare_parameter("wait_for_subscribers", 0).value)
        self.wait_timeout_s = rosnode.number(self, "wait_timeout_s", 10.0)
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
        self.get_logger().info(
            f"preset {p.preset}: N = {p.n_beads}, N_t = {p.n_tracers}, κ = {p.kappa}, "
            f"f_p = {p.f_p}, D = {p.arena_diameter} σ; a frame every {p.record_every} τ̃")

    def _publish(self) -> None:
        stamp, beads, tracers = self.sim.frame_si()
        for topic, data in frame_messages(stamp, tracers_m=tracers, beads_m=beads):
            self.publishers_by_topic[topic].publish(data)
        self.frames += 1

    def spin(self) -> None:
        """Run to ``duration`` (or until shutdown), publishing a frame every ``record_every``."""
        p = self.params
        every = max(int(round(p.record_every / p.dt)), 1)
        end = self.sim.step + int(round(self.duration / p.dt)) if self.duration else None
        rosnode.wait_for_subscribers(self, [self.pub_chain, self.pub_tracers],
                                     self.min_subscribers, timeout_s=self.wait_timeout_s)
        wall0, sim0 = time.monotonic(), self.sim.time
        logged = wall0
        self._publish()
        while self.context.ok() and (end is None or self.sim.step < end):
            self.sim.run(every if end is None else min(every, end - self.sim.step))
            due = wall0 + (self.sim.time - sim0) * p.time_unit_s / self.rtf if self.rtf else 0
            if not rosnode.sleep_until(self, due):
                break
            self._publish()
            rclpy.spin_once(self, timeout_sec=0)
            now = time.monotonic()
            if now - logged > 10:
                rate = (self.sim.time - sim0) / p.dt / (now - wall0)
                self.get_logger().info(f"t = {self.sim.time:.1f} τ̃, {rate:,.0f} steps/s")
                logged = now
        rosnode.drain(self, list(self.publishers_by_topic.values()))
        print(f"sim_node: published {self.frames} frames to t = {self.sim.time:.2f} τ̃",
              file=sys.stderr)


def main(args: list[str] | None = None) -> int:
    """Console script and ``ros2 run sim_node sim_node``."""
    return rosnode.run("sim_node", SimNode, args)


if __name__ == "__main__":
    sys.exit(main())
