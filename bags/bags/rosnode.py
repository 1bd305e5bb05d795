"""What every filament-lab node shares: QoS profiles, message classes by name, and ``main``.

The one module of ``bags`` besides the recorder and replay nodes that imports rclpy; the
science modules never do. QoS follows the contract: sensor-data (best effort, shallow) for
the high-rate topics on the subscribing side, reliable publishers (which best-effort and
reliable subscribers both match), transient-local depth 1 for /arena.
"""

from __future__ import annotations

import importlib
import os
import sys
import time
from collections.abc import Callable
from typing import Any

import rclpy
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import (
    DurabilityPolicy,
    HistoryPolicy,
    QoSProfile,
    ReliabilityPolicy,
    qos_profile_sensor_data,
)

from .errors import FilamentLabError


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
#: A parameter that takes any type (``-p kappa:=1``, an int, for a float); the node converts.
DYNAMIC = ParameterDescriptor(dynamic_typing=True)


def frames_in(*, reliable: bool, depth: int = 10) -> QoSProfile:
    """Subscriber QoS for /chain and /tracers: sensor data, or reliable (nothing dropped)."""
    return reliable_qos(depth) if reliable else FRAMES_IN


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


def run(name: str, factory: Callable[[], Node], args: list[str] | None = None) -> int:
    """Initialise rclpy, spin the node ``factory`` builds, and shut down cleanly.

    SIGINT and SIGTERM (rclpy's handlers) end the spin; the node's ``close()`` (if it has one)
    runs before the node is destroyed. Bad parameters and other failures give one line on
    stderr and exit status 2 (``FILAMENT_LAB_DEBUG=1`` shows the traceback instead).
    """
    node = None
    status = 0
    try:
        try:
            rclpy.init(args=args)
        except Exception as err:  # noqa: BLE001 - rcl rejects malformed --ros-args
            raise ValueError(str(err).split(", at ")[0]) from None
        node = factory()
        spin = getattr(node, "spin", None)
        if spin is not None:
            spin()
        else:
            rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except (ValueError, FilamentLabError, OSError) as err:
        print(f"{name}: error: {err}", file=sys.stderr)
        status = 2
    except Exception as err:  # noqa: BLE001 - rclpy's own (parameter types …): still one line
        if os.environ.get("FILAMENT_LAB_DEBUG"):
            raise
        print(f"{name}: error: {type(err).__name__}: {err}", file=sys.stderr)
        status = 2
    finally:
        if node is not None:
            close = getattr(node, "close", None)
            if close is not None:
                close()
            node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
    return status


def from_bag_qos(offered: list[Any], *, depth: int = 10) -> QoSProfile:
    """A publisher profile for replaying a topic recorded with ``offered`` (rosbags Qos list):
    transient-local if it was offered so, reliable otherwise (matches every subscriber)."""
    latched = any(q.durability.value == DurabilityPolicy.TRANSIENT_LOCAL.value for q in offered)
    return LATCHED if latched else reliable_qos(depth)


def topic_set(node: Node, name: str) -> set[str]:
    """Declare a string-array parameter of topic names with no default; the names given,
    each with a leading ``/`` (an empty set when none)."""
    from rclpy.exceptions import ParameterUninitializedException
    from rclpy.parameter import Parameter

    node.declare_parameter(name, Parameter.Type.STRING_ARRAY)
    try:
        names = [str(v) for v in node.get_parameter(name).value or [] if v]
    except ParameterUninitializedException:
        return set()
    return {t if t.startswith("/") else "/" + t for t in names}


def wait_for_subscribers(node: Node, publishers: list[Any], count: int, *,
                         timeout_s: float) -> None:
    """Block until every publisher has ``count`` subscribers, then a short settle (for the
    subscribers' side of the match); after ``timeout_s`` log a warning and go on."""
    if count <= 0:
        return
    deadline = time.monotonic() + timeout_s
    while node.context.ok() and any(p.get_subscription_count() < count for p in publishers):
        if time.monotonic() > deadline:
            node.get_logger().warning(f"fewer than {count} subscribers after {timeout_s} s; "
                                      "starting anyway")
            return
        time.sleep(0.05)
    time.sleep(0.3)


def sleep_until(node: Node, due: float) -> bool:
    """Sleep until ``time.monotonic()`` reaches ``due``, waking to notice a shutdown; returns
    whether the node's context is still up."""
    while (delay := due - time.monotonic()) > 0 and node.context.ok():
        time.sleep(min(delay, 0.1))
    return node.context.ok()


def drain(node: Node, publishers: list[Any], *, timeout_s: float = 2.0) -> None:
    """Before exiting, let reliable subscribers acknowledge what was published (unless the
    node is shutting down)."""
    from rclpy.duration import Duration

    if node.context.ok():
        for pub in publishers:
            pub.wait_for_all_acked(Duration(nanoseconds=int(timeout_s * 1e9)))


def number(node: Node, name: str, default: float) -> float:
    """Declare a float parameter that also takes an integer (``-p rate:=2``); its value."""
    value = node.declare_parameter(name, float(default), DYNAMIC).value
    try:
        return float(value)
    except (TypeError, ValueError):
        raise ValueError(f"parameter {name} must be a number, got {value!r}") from None
