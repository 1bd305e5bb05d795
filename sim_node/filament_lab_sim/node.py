"""ROS 2 node ``sim_node``: the Brownian-dynamics engine in-process, publishing the contract topics.

A thin adapter over :class:`filament_lab_sim.run.Simulation`. Its ROS parameters
(:func:`parameters`,
the node reference's table) are the engine's: a ``preset`` (the names of ``filament-lab sim
--preset``), then every ``--set`` key of the command line (``topology_args`` as JSON), each
defaulting to the preset's value; then the node's own (:data:`NODE_PARAMETERS`). When the
engine falls behind ``real_time_factor`` by more than a frame, the schedule restarts from
there instead of catching up in a burst, with a warning at most every 10 s.

``duration`` and ``real_time_factor`` can be changed while it runs (``ros2 param set``); the
engine's parameters are fixed at start-up, and setting one is refused with that reason. The
engine runs in a timer, a frame at a time and at most 50 ms per call, so the node's parameter
services answer while it publishes.

Every ``record_every`` τ̃ it publishes /clock, /chain and /tracers, all stamped with the
simulated time in seconds (τ̃ × ``time_unit_s``), in metres; /arena is published once,
transient-local. Frames are encoded by :func:`filament_lab_bags.cdr.serialize_pose_array` and
published as
bytes. A guard of the engine (NaN, overlap, escape) ends the node with one line naming the step
and the particle.
"""

from __future__ import annotations

import dataclasses
import json
import sys
import time
from collections.abc import Callable
from typing import Any

from filament_lab_bags import rosnode
from filament_lab_bags.contract import ARENA_TOPIC, CHAIN_TOPIC, CLOCK_TOPIC, TRACERS_TOPIC
from filament_lab_bags.params import Param
from filament_lab_bags.writer import frame_messages
from geometry_msgs.msg import PoseArray
from rosgraph_msgs.msg import Clock
from std_msgs.msg import String

from .model import RANGES, TOPOLOGIES, ParameterError, SimParams, field_docs, steps_in
from .presets import PRESETS, preset
from .run import Simulation

#: Longest wall time one timer call runs the engine before the executor gets control back (s).
_BUDGET_S = 0.05
#: The preset, read first: the engine rows' defaults are its values.
PRESET = Param(name="preset", default="paper", choices=tuple(PRESETS),
               description="The named parameter set the engine rows default to "
                           "(filament-lab sim --preset).")
#: The node's own rows, after the engine's.
NODE_PARAMETERS = (
    Param(name="duration", default=0.0, unit="τ̃", minimum=0.0, live=True,
          description="Simulated time to run; 0 runs until stopped."),
    Param(name="real_time_factor", default=0.0, minimum=0.0, live=True,
          description="0 runs as fast as the engine goes; r > 0 paces the run so that r "
                      "seconds of simulated time (τ̃ × time_unit_s) pass per wall second."),
    Param(name="wait_for_subscribers", default=0, minimum=0,
          description="Start only once /chain and /tracers each have this many subscribers "
                      "(at most wait_timeout_s), so that a recorder misses nothing."),
    Param(name="wait_timeout_s", default=10.0, unit="s", minimum=0.0,
          description="The longest wait for wait_for_subscribers."),
)


def parameters(preset_name: str = "paper") -> tuple[Param, ...]:
    """sim_node's table: the preset, every engine parameter (``SimParams``, read-only, its
    default the preset's value, its range ``model.RANGES``), then the node's own rows."""
    base = preset(preset_name)
    docs = field_docs()
    rows = [dataclasses.replace(PRESET, default=preset_name)]
    for f in dataclasses.fields(SimParams):
        if f.name == "preset":
            continue
        low, high, above = RANGES.get(f.name, (None, None, False))
        default = getattr(base, f.name)
        if f.name == "topology_args":
            default = json.dumps(default)
        rows.append(Param(name=f.name, default=default, description=docs[f.name],
                          minimum=low, maximum=high, positive=above,
                          choices=TOPOLOGIES if f.name == "topology" else ()))
    return (*rows, *NODE_PARAMETERS)


def _table(given: dict[str, object]) -> tuple[Param, ...]:
    return parameters(PRESET.check(given.get("preset", PRESET.default)))


class SimNode(rosnode.FilamentNode):
    """Runs a simulation and publishes it frame by frame."""

    #: ``ros2 param set use_sim_time`` is refused: this node is the clock.
    fixed_parameters = rosnode.CLOCK_SOURCE

    def __init__(self) -> None:
        super().__init__("sim_node", _table)  # before the engine is built
        param = self.param
        engine = {f.name for f in dataclasses.fields(SimParams)} - {"preset"}
        updates = {name: param[name] for name in engine}
        try:
            updates["topology_args"] = json.loads(param["topology_args"] or "{}")
        except json.JSONDecodeError:
            raise ValueError(f"parameter topology_args must be JSON, got "
                             f"{param['topology_args']!r}") from None
        self.duration, self.rtf = param["duration"], param["real_time_factor"]
        self.params = preset(param["preset"]).with_updates(updates).validate()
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
        self.gate = rosnode.SubscriberGate(self, param["wait_for_subscribers"],
                                           timeout_s=param["wait_timeout_s"])
        self.wall0, self.sim0 = time.monotonic(), self.sim.time
        self.logged, self.logged_step = time.monotonic(), self.sim.step
        self.started = self.done = False
        # Wall time, whatever use_sim_time says: this node is where /clock comes from.
        self.timer = self.create_timer(self._period_s(), self._tick, clock=rosnode.steady())

    def live_setters(self) -> dict[str, Callable[[Any], None]]:
        """``duration`` and ``real_time_factor``; the engine's parameters are fixed."""
        return {"duration": self._set_duration, "real_time_factor": self._set_rtf}

    def _publish(self) -> None:
        stamp, beads, tracers = self.sim.frame_si()
        for topic, data in frame_messages(stamp, tracers_m=tracers, beads_m=beads):
            self.publishers_by_topic[topic].publish(data)
        self.frames += 1

    def _set_duration(self, duration: float) -> None:
        try:
            steps = steps_in(duration, self.params.dt, name="duration") if duration else 0
        except ParameterError as err:
            raise ValueError(str(err)) from None
        self.duration = duration
        self.end = self.start_step + steps if duration else None

    def _set_rtf(self, rtf: float) -> None:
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
    """Console script and ``ros2 run filament_lab_sim sim_node``."""
    return rosnode.run("sim_node", SimNode, args)


if __name__ == "__main__":
    sys.exit(main())
