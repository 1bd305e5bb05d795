"""What every filament-lab node shares: QoS profiles, message classes by name, and ``main``.

The one module of ``bags`` besides the recorder and replay nodes that imports rclpy; the
science modules never do. QoS follows the contract: sensor-data (best effort, shallow) for
the high-rate topics on the subscribing side, reliable publishers (which best-effort and
reliable subscribers both match), transient-local depth 1 for /arena.
"""

from __future__ import annotations

import difflib
import importlib
import os
import sys
import time
from collections.abc import Callable, Sequence
from typing import Any

import rclpy
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import (
    DurabilityPolicy,
    HistoryPolicy,
    QoSPolicyKind,
    QoSProfile,
    ReliabilityPolicy,
    qos_profile_sensor_data,
)
from rclpy.signals import SignalHandlerOptions

from .contract import ARENA_TOPIC
from .errors import FilamentLabError
from .nodestart import stop_flag
from .params import Param


def reliable_qos(depth: int) -> QoSProfile:
    """Reliable, volatile, keep the last ``depth`` messages."""
    return QoSProfile(depth=depth, reliability=ReliabilityPolicy.RELIABLE,
                      history=HistoryPolicy.KEEP_LAST)


#: /arena: latched, so a late subscriber still gets the experiment description.
LATCHED = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL,
                     reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)
#: Publishers of frames: reliable, so both sensor-data and reliable subscribers match.
FRAMES_OUT = reliable_qos(10)
#: Subscribers of frames by default: sensor data (best effort, depth 5).
FRAMES_IN = qos_profile_sensor_data


def frames_in(*, reliable: bool, depth: int = 10) -> QoSProfile:
    """Subscriber QoS for /chain and /tracers: sensor data, or reliable (nothing dropped)."""
    return reliable_qos(depth) if reliable else FRAMES_IN


#: The QoS policies an incompatibility event names, as attributes of a QoSProfile.
_POLICIES = {QoSPolicyKind.RELIABILITY: "reliability", QoSPolicyKind.DURABILITY: "durability",
             QoSPolicyKind.DEADLINE: "deadline", QoSPolicyKind.LIVELINESS: "liveliness"}


def qos_mismatch_line(node: Node, topic: str, requested: QoSProfile,
                      hint: str = "") -> SubscriptionEventCallbacks:
    """Event callbacks for a subscription to ``topic``: a publisher with incompatible QoS gets
    one error line (once per policy) naming the topic, what the publishers offer and what this
    subscription requests, instead of rcl's generic warning."""
    logged: set[int] = set()

    def on_incompatible(info: Any) -> None:
        kind = QoSPolicyKind(info.last_policy_kind)
        if kind in logged:
            return
        logged.add(kind)
        attr = _POLICIES.get(kind, kind.name.lower())
        wanted = getattr(requested, attr, None)
        offered = {getattr(p.qos_profile, attr, None) for p in
                   node.get_publishers_info_by_topic(topic)} - {wanted}

        def name(value: Any) -> str:
            return str(getattr(value, "name", value))

        node.get_logger().error(
            f"{topic}: a publisher offers {attr} {', '.join(sorted(map(name, offered))) or '?'}"
            f" where this subscription requests {name(wanted)}; its messages cannot arrive"
            + (f" ({hint})" if hint else ""))

    return SubscriptionEventCallbacks(incompatible_qos=on_incompatible)


def quiet() -> SubscriptionEventCallbacks:
    """Event callbacks that say nothing (a subscription whose mismatch a second one covers)."""
    return SubscriptionEventCallbacks(incompatible_qos=lambda info: None)


def message_class(msgtype: str) -> Any:
    """The rclpy message class of ``pkg/msg/Name``.

    Raises:
        FilamentLabError: The type's Python package is not installed.
    """
    package, _, name = msgtype.replace("/msg/", "/").partition("/")
    try:
        return getattr(importlib.import_module(f"{package}.msg"), name)
    except (ImportError, AttributeError):
        raise FilamentLabError(f"message type {msgtype} is not installed") from None


class FilamentNode(Node):
    """The base of every filament-lab node: what :func:`run` drives.

    A node declares its parameters as one table of :class:`filament_lab_bags.params.Param` rows; the
    constructor refuses overrides it does not know (with the nearest name), checks each start
    value with the row's own check, and declares each with its descriptor, so that
    ``ros2 param describe`` gives its description, unit, range and read-only. The checked
    start values are in ``param``. ``ros2 param set`` goes through the same check; a live row
    is applied by the setter :meth:`live_setters` names, every other row is read-only.
    """

    #: Set by a node that ends by itself (the simulation's duration, the end of a bag).
    done: bool = False
    #: Parameters ``ros2 param set`` and ``-p`` refuse, even rclpy's own, with the reason.
    fixed_parameters: dict[str, str] = {}

    def __init__(self, name: str,
                 table: Sequence[Param] | Callable[[dict[str, Any]], Sequence[Param]]) -> None:
        """``table`` may be a function of the values given (``-p``), for a node whose
        defaults depend on one of them (sim_node's preset)."""
        super().__init__(name)
        if callable(table):
            table = table({k: v.value for k, v in self._parameter_overrides.items()})
        self.parameter_table = {p.name: p for p in table}
        self.param = declare(self, table)

    def live_setters(self) -> dict[str, Callable[[Any], None]]:
        """The setters of the live rows, by name; each takes the checked value (and may raise
        ValueError to refuse it for a reason the table cannot know)."""
        return {}

    def finish(self, *, interrupted: bool) -> None:
        """Runs when the spin ends by itself or is interrupted (before :meth:`close`)."""

    def close(self) -> None:
        """Runs last in every case (a bag to close, a camera to release)."""


def declare(node: Node, table: Sequence[Param]) -> dict[str, Any]:
    """Refuse overrides the table does not name, check every start value, then declare each
    parameter with its descriptor; the checked values by name.

    Raises:
        ValueError: One line: the unknown name and the nearest one, or the first bad value.
    """
    refuse_undeclared(node, also=[p.name for p in table])
    overrides = node._parameter_overrides  # rclpy keeps no public view of it
    values = {p.name: p.check(p.default if p.name not in overrides
                              else overrides[p.name].value) for p in table}
    for p in table:
        node.declare_parameter(p.name, p.ros_default(), p.descriptor())
    return values


def run(name: str, factory: Callable[[], FilamentNode], args: list[str] | None = None) -> int:
    """Initialise rclpy, spin the node ``factory`` builds on an executor, and shut down cleanly.

    The node's work runs in its timers, so its parameter and other services answer while it
    publishes. A node that ends by itself sets ``done``; its ``finish()`` then runs, and its
    ``close()`` runs last in every case. SIGINT and SIGTERM stop the spin within 0.1 s;
    further signals during the shutdown are ignored, so a Ctrl-C that ``ros2 launch`` forwards
    on top of the terminal's leaves no traceback and exit status 0. Parameter overrides the
    node does not declare (``-p kapa:=3``), bad parameters and other failures give one line on
    stderr and exit status 2 (``FILAMENT_LAB_DEBUG=1`` shows the traceback instead).
    """
    stop = stop_flag()  # installed before the imports by filament_lab_bags.nodestart, else now
    node: FilamentNode | None = None
    status = 0
    try:
        try:
            rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
        except Exception as err:  # noqa: BLE001 - rcl rejects malformed --ros-args
            text = str(err).split(", at ")[0]
            if type(err).__name__ == "UnknownROSArgsError":
                text = f"unknown --ros-args arguments {text}"
            raise ValueError(text) from None
        refuse_other_arguments(name, args)
        node = factory()
        refuse_fixed_overrides(node)
        live = node.live_setters()
        table = node.parameter_table
        wanted = {p.name for p in table.values() if p.live}
        if set(live) != wanted:
            raise RuntimeError(f"{name}: live rows {sorted(wanted)} but setters {sorted(live)}")
        node.add_pre_set_parameters_callback(_checked(node, table, node.fixed_parameters))
        node.add_on_set_parameters_callback(_on_set(live))
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        while not stop.requested and rclpy.ok() and not node.done:
            executor.spin_once(timeout_sec=0.1)
        node.finish(interrupted=stop.requested or not rclpy.ok())
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except (ValueError, FilamentLabError, OSError) as err:
        print(f"{name}: error: {err}", file=sys.stderr)
        status = 2
    except Exception as err:
        if os.environ.get("FILAMENT_LAB_DEBUG"):
            raise
        print(f"{name}: error: {_in_words(err)}", file=sys.stderr)
        status = 2
    finally:
        stop.ignore_further()
        if node is not None:
            node.close()
            node.destroy_node()
        rclpy.try_shutdown()
    return status


def refuse_undeclared(node: Node, *, also: Sequence[str] = ()) -> None:
    """Refuse parameter overrides (``-p``, ``--params-file``) that the node does not declare
    (those declared, and the names in ``also`` it is about to declare).

    rclpy drops them silently, so ``-p kapa:=3.0`` would run with the default κ.

    Raises:
        ValueError: One line naming the unknown parameter and the nearest declared one.
    """
    declared = sorted({*node._parameters, *also})  # rclpy keeps no public view of either dict
    unknown = sorted(name for name in node._parameter_overrides
                     if name not in declared and not name.startswith("qos_overrides."))
    if unknown:
        raise ValueError(_no_such(node, unknown[0], declared))


def _no_such(node: Node, name: str, declared: Sequence[str]) -> str:
    near = difflib.get_close_matches(name, declared, n=1, cutoff=0.5)
    hint = f"did you mean '{near[0]}'?" if near else "it declares " + ", ".join(declared)
    return f"{node.get_name()} has no parameter '{name}'; {hint}"


def refuse_other_arguments(name: str, args: list[str] | None) -> None:
    """Refuse command-line arguments outside ``--ros-args`` (``sim_node --kappa 3``): rclpy
    ignores them, so the node would run with its defaults.

    Raises:
        ValueError: One line naming them, with the form that sets a parameter.
    """
    from rclpy.utilities import remove_ros_args

    rest = remove_ros_args(args=sys.argv if args is None else args)[1:]
    if rest:
        raise ValueError(f"unknown argument(s) {' '.join(rest)}: a node's parameters go after "
                         f"--ros-args, e.g. {name} --ros-args -p kappa:=3.0")


def refuse_fixed_overrides(node: FilamentNode) -> None:
    """Refuse at start what ``fixed_parameters`` refuses at run time (``-p use_sim_time:=true``
    on a node that publishes /clock): a start-up override would otherwise be taken silently.

    Raises:
        ValueError: One line with the parameter and the reason.
    """
    for name, reason in node.fixed_parameters.items():
        given = node._parameter_overrides.get(name)  # rclpy keeps no public view of it
        if given is not None and name == "use_sim_time" and given.value is True:
            raise ValueError(f"use_sim_time:=true is refused: {reason}")


def _checked(node: Node, table: dict[str, Param],
             fixed: dict[str, str]) -> Callable[[list[Any]], list[Any]]:
    """A pre-set-parameters callback (it runs before rclpy's own checks): an undeclared name
    is refused with the nearest declared one, a row read at start-up with that reason, a bad
    value with its row's message; a good one goes on converted (an int for a float). rclpy's
    own refusals read "undeclared parameter(s): []" or "Trying to set a read-only parameter"."""
    from rclpy.exceptions import ParameterNotDeclaredException
    from rclpy.parameter import Parameter

    class Refused(ParameterNotDeclaredException):
        """rclpy's parameter service answers this exception class with its text."""

        def __init__(self, text: str) -> None:
            Exception.__init__(self, text)
            self.text = text

        def __str__(self) -> str:
            return self.text

    live = sorted(name for name, p in table.items() if p.live)

    def callback(params: list[Any]) -> list[Any]:
        out = []
        for param in params:
            if param.name in fixed:
                raise Refused(fixed[param.name])
            if param.name not in node._parameters:
                raise Refused(_no_such(node, param.name, sorted(node._parameters)))
            row = table.get(param.name)
            if row is None:  # rclpy's own (use_sim_time)
                out.append(param)
                continue
            if not row.live:
                raise Refused(f"{param.name} is read at start-up; restart the node to change it"
                              + (f" (settable now: {', '.join(live)})" if live else ""))
            try:
                value = row.check(param.value)
            except ValueError as err:
                raise Refused(str(err)) from None
            out.append(Parameter(param.name, value=value))
        return out

    return callback


#: For the nodes that publish /clock (``fixed_parameters``).
CLOCK_SOURCE = {"use_sim_time": "this node publishes /clock; it does not follow one"}


def steady() -> Any:
    """A steady clock for the timers of nodes that publish /clock (they never follow one)."""
    from rclpy.clock import Clock, ClockType

    return Clock(clock_type=ClockType.STEADY_TIME)


def _on_set(live: dict[str, Callable[[Any], None]]) -> Callable[[list[Any]], Any]:
    """An on-set-parameters callback: a live row's value (checked by :func:`_checked`) goes
    to its setter, which raises ValueError to refuse it for a reason of its own."""
    from rcl_interfaces.msg import SetParametersResult

    def callback(params: list[Any]) -> SetParametersResult:
        for param in params:
            setter = live.get(param.name)
            if setter is None:
                continue
            try:
                setter(param.value)
            except (TypeError, ValueError) as err:
                return SetParametersResult(successful=False, reason=str(err))
        return SetParametersResult(successful=True)

    return callback


def from_bag_qos(topic: str, offered: list[Any], *, depth: int = 10) -> QoSProfile:
    """A publisher profile for replaying ``topic`` recorded with ``offered`` (rosbags Qos list):
    transient-local if it was offered so, reliable otherwise (matches every subscriber). A bag
    that records no QoS (rosbags without it, the mcap library's ROS 2 writer, older rosbag2)
    gets the contract's: /arena latched, everything else reliable."""
    if not offered:
        return LATCHED if topic == ARENA_TOPIC else reliable_qos(depth)
    latched = any(q.durability.value == DurabilityPolicy.TRANSIENT_LOCAL.value for q in offered)
    return LATCHED if latched else reliable_qos(depth)


def topic_names(names: Sequence[str]) -> set[str]:
    """The topics a ``topics`` parameter names, each with its leading ``/`` (empty names
    dropped; an empty set: every topic)."""
    return {t if t.startswith("/") else "/" + t for t in names if t}


class SubscriberGate:
    """A non-blocking wait, polled from a timer, for publishers to have ``count`` subscribers,
    so that a recorder or an analysis started beside a source misses nothing.

    Each publisher is waited for once: the first time it is polled, until the count is reached
    (then ``settle_s`` more, for the subscribers' side of the match and for a recorder to find
    the analysis topics of the subscriber it waits for) or ``timeout_s`` has passed
    (with one warning). A publisher that appears later (a replayed bag whose channels come one
    by one) is waited for when it first comes.
    """

    def __init__(self, node: Node, count: int, *, timeout_s: float,
                 settle_s: float = 1.0) -> None:
        self.node, self.count = node, count
        self.timeout_s, self.settle_s = timeout_s, settle_s
        self._ready: set[int] = set()
        self._waiting_since: float | None = None
        self._matched_at: float | None = None

    def poll(self, publishers: list[Any]) -> bool:
        """Whether every publisher in ``publishers`` has been waited for."""
        pending = [p for p in publishers if id(p) not in self._ready]
        if self.count <= 0 or not pending:
            return True
        now = time.monotonic()
        self._waiting_since = self._waiting_since or now
        if self._matched_at is None and all(p.get_subscription_count() >= self.count
                                            for p in pending):
            self._matched_at = now
        if self._matched_at is not None:
            done = now - self._matched_at >= self.settle_s
        elif now - self._waiting_since > self.timeout_s:
            self.node.get_logger().warning(f"fewer than {self.count} subscribers after "
                                           f"{self.timeout_s} s; starting anyway")
            done = True
        else:
            done = False
        if done:
            self._ready.update(id(p) for p in pending)
            self._waiting_since = self._matched_at = None
        return done


def drain(node: Node, publishers: list[Any], *, timeout_s: float = 2.0) -> None:
    """Before exiting, let reliable subscribers acknowledge what was published (unless the
    node is shutting down)."""
    from rclpy.duration import Duration

    if node.context.ok():
        for pub in publishers:
            pub.wait_for_all_acked(Duration(nanoseconds=int(timeout_s * 1e9)))


#: rclpy's parameter types in a user's words.
_TYPE_WORDS = {"BOOL": "true or false", "INTEGER": "a whole number", "DOUBLE": "a number",
               "STRING": "text", "BOOL_ARRAY": "a list of true/false",
               "INTEGER_ARRAY": "a list of whole numbers", "DOUBLE_ARRAY": "a list of numbers",
               "STRING_ARRAY": "a list of texts"}


def _in_words(err: Exception) -> str:
    """An unexpected error as one line: rclpy's parameter of the wrong type said as this
    project says it (``parameter loop must be true or false, got 2``), others with their
    class."""
    import re

    found = re.match(r"Trying to set parameter '(.+?)' to '(.*?)' of type '\w+', expecting type "
                     r"'(?:Type\.)?(\w+)'", str(err))
    if type(err).__name__ == "InvalidParameterTypeException" and found:
        name, value, want = found.groups()
        return f"parameter {name} must be {_TYPE_WORDS.get(want, want.lower())}, got {value}"
    return f"{type(err).__name__}: {err}"
