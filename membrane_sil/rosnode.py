"""Thin rclpy plumbing shared by the four node adapters and the recorder.

Endpoints come from `membrane_sil.topics`; every process gets localhost-only discovery;
signals set a stop flag that the node's own spin loop checks (rclpy's own handlers can
swallow the interrupt inside a manual spin loop: the KeyboardInterrupt can be lost in
`Future.__del__`).
"""

from __future__ import annotations

import contextlib
import importlib
import os
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator
from typing import Any, NoReturn

from membrane_sil import simtime
from membrane_sil.params import unflatten
from membrane_sil.ros_env import ensure_localhost_discovery
from membrane_sil.topics import BY_NAME, READY_TOPIC, TOPICS, Topic, expected_publishers, expected_subscribers

ensure_localhost_discovery()

import rclpy  # noqa: E402  (after the environment is set)
from rclpy.executors import SingleThreadedExecutor  # noqa: E402
from rclpy.node import Node  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy  # noqa: E402
from rclpy.signals import SignalHandlerOptions  # noqa: E402

LOCKSTEP_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_ALL,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.VOLATILE,
)
EVENT_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=1000,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.VOLATILE,
)
READY_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=20,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.TRANSIENT_LOCAL,
)


def msg_class(msgtype: str) -> Any:
    """'sensor_msgs/msg/Imu' -> the rclpy message class."""
    pkg, kind, name = msgtype.split("/")
    return getattr(importlib.import_module(f"{pkg}.{kind}"), name)


def qos_for(topic: Topic) -> QoSProfile:
    if topic.latched:
        return READY_QOS
    if topic.late_joiner_depth:
        return QoSProfile(
            history=HistoryPolicy.KEEP_LAST,
            depth=topic.late_joiner_depth,
            reliability=ReliabilityPolicy.RELIABLE,
            durability=DurabilityPolicy.TRANSIENT_LOCAL,
        )
    return LOCKSTEP_QOS if topic.lockstep else EVENT_QOS


class StopFlag:
    """Set by SIGINT/SIGTERM; checked by the spin loops."""

    def __init__(self) -> None:
        self.stop = False
        self.signal: int | None = None
        self._immediate = False

    def __call__(self, signum: int, _frame: Any) -> None:
        self.stop = True
        self.signal = signum
        if self._immediate:
            # not an exception: one raised here can land inside rclpy (e.g. create_subscription),
            # leave the node half-registered and make destroy_node fail (seen under load)
            exit_process(0)

    @contextlib.contextmanager
    def exit_on_signal(self) -> Iterator[None]:
        """While a node builds its core (plant equilibrium and compilation take seconds under load),
        a signal ends the process at once with status 0: nothing has been produced that could be lost
        (no DDS teardown either: the peers drop the participant at its lease expiry)."""
        if self.stop:
            raise SystemExit(0)
        self._immediate = True
        try:
            yield
        finally:
            self._immediate = False

    def install(self) -> StopFlag:
        signal.signal(signal.SIGINT, self)
        signal.signal(signal.SIGTERM, self)
        return self


def init(argv: list[str] | None = None) -> tuple[StopFlag, list[str]]:
    """rclpy.init with our own signal handling; returns the flag and the non-ROS arguments."""
    args = list(sys.argv if argv is None else argv)
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    from membrane_sil import early_signals

    flag = StopFlag().install()
    if early_signals.received:  # a signal came while the process was still importing
        flag.stop, flag.signal = True, early_signals.received[0]
    return flag, rclpy.utilities.remove_ros_args(args)


EXECUTOR_ENV = "MEMBRANE_SIL_EXECUTOR"


def make_executor(context: Any = None) -> Any:
    """The executor every node uses: rclpy's EventsExecutor (Jazzy >= 7.1.4, `rclpy.experimental`).
    Measured with `sil bench graph --duration 200` on the same machine state: 12.3x real time against
    8.6x with SingleThreadedExecutor (recorder CPU 7.9 -> 2.9 s, ground 3.5 -> 1.4 s, sensors 5.9 ->
    3.9 s, acs 8.6 -> 6.1 s). MEMBRANE_SIL_EXECUTOR=single selects the SingleThreadedExecutor.
    The project uses no timers (the EventsExecutor's known one-shot-timer issue, ros2/rclcpp#2803,
    does not apply); lockstep and service calls are tested with both."""
    import os

    choice = os.environ.get(EXECUTOR_ENV, "events")
    if choice not in ("events", "single"):
        raise ValueError(f"{EXECUTOR_ENV}={choice!r}: expected 'events' or 'single'")
    if choice == "events":
        from rclpy.experimental import EventsExecutor

        return EventsExecutor(context=context)
    return SingleThreadedExecutor(context=context) if context is not None else SingleThreadedExecutor()


def sim_time_override() -> list[Parameter]:
    return [Parameter("use_sim_time", Parameter.Type.BOOL, True)]


def make_node(name: str, use_sim_time: bool = True) -> Node:
    return Node(
        name,
        parameter_overrides=sim_time_override() if use_sim_time else [],
        automatically_declare_parameters_from_overrides=True,
    )


def node_parameters(node: Node) -> dict[str, Any]:
    """All parameters given to the node (from --params-file), as the nested dict the cores take."""
    flat = {name: p.value for name, p in node._parameters.items() if name != "use_sim_time"}
    return unflatten(flat)


def stamp(msg_header: Any, t_ns: int) -> None:
    msg_header.stamp.sec, msg_header.stamp.nanosec = simtime.split_ns(t_ns)


def stamp_ns(msg_header: Any) -> int:
    return simtime.join_ns(msg_header.stamp.sec, msg_header.stamp.nanosec)


class Endpoints:
    """The publishers of one node, created from the topic table (and, for `matched`, its subscriptions)."""

    def __init__(self, node: Node, names: list[str] | tuple[str, ...]) -> None:
        self.node = node
        self.pubs: dict[str, Any] = {}
        for name in names:
            topic = BY_NAME[name]
            self.pubs[name] = node.create_publisher(msg_class(topic.msgtype), name, qos_for(topic))

    def matched(self, active_nodes: list[str] | tuple[str, ...]) -> list[str]:
        """The node's endpoints still missing their peers (empty when all matched): publishers short of
        expected subscribers, and subscriptions (made with `subscribe`) short of expected publishers.
        Both sides: discovery is asymmetric, and a reader that has not matched a writer the writer
        already sees drops that writer's first samples (a node that announces itself ready too early
        would miss step 0)."""
        missing = []
        for name, pub in self.pubs.items():
            need = expected_subscribers(BY_NAME[name], active_nodes)
            if pub.get_subscription_count() < need:
                missing.append(f"{name} ({pub.get_subscription_count()}/{need})")
        for name, sub in _SUBSCRIPTIONS.get(id(self.node), []):
            need = expected_publishers(BY_NAME[name], active_nodes)
            if sub.get_publisher_count() < need:
                missing.append(f"{name} ({sub.get_publisher_count()}/{need} publishers)")
        return missing


def foreign_publishers(node: Node, active_nodes: list[str] | tuple[str, ...]) -> list[str]:
    """Graph topics with more publishers than this graph has: another graph (or a replay) shares the
    domain and would corrupt the run. Extra subscribers are welcome (a `ros2 topic echo`, Foxglove, a
    second recorder): they read, and lockstep does not wait for them."""
    extra = []
    for topic in TOPICS:
        have, need = node.count_publishers(topic.name), expected_publishers(topic, active_nodes)
        if have > need:
            extra.append(f"{topic.name} ({have} publishers, expected {need})")
    return extra


# Telemetry consumers (ground) must never back-pressure the control loop: best effort, bounded.
TELEMETRY_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=100,
    reliability=ReliabilityPolicy.BEST_EFFORT,
    durability=DurabilityPolicy.VOLATILE,
)


_SUBSCRIPTIONS: dict[int, list[tuple[str, Any]]] = {}  # id(node) -> its graph subscriptions (matched())


def subscribe(
    node: Node, name: str, callback: Callable[[Any], None], qos: QoSProfile | None = None, raw: bool = False
) -> Any:
    """A graph subscription (counted by `Endpoints.matched`); raw: the callback gets the CDR bytes."""
    topic = BY_NAME[name]
    sub = node.create_subscription(msg_class(topic.msgtype), name, callback, qos or qos_for(topic), raw=raw)
    _SUBSCRIPTIONS.setdefault(id(node), []).append((name, sub))
    return sub


def ready_publisher(node: Node) -> Any:
    from membrane_sil_interfaces.msg import NodeReady

    return node.create_publisher(NodeReady, READY_TOPIC, READY_QOS)


def announce_ready(node: Node, pub: Any) -> None:
    from membrane_sil_interfaces.msg import NodeReady

    msg = NodeReady()
    msg.node_name = node.get_name()
    pub.publish(msg)
    node.get_logger().info(f"ready {since_process_start():.2f} s after the process started")


def since_process_start() -> float:
    from membrane_sil.early_signals import PROCESS_START_MONOTONIC

    return time.monotonic() - PROCESS_START_MONOTONIC


def wait_until(
    executor: SingleThreadedExecutor,
    stop: StopFlag,
    predicate: Callable[[], bool],
    timeout_s: float,
    poll_s: float = 0.01,
) -> bool:
    """Spin until `predicate()` (True), the timeout or a stop signal (False)."""
    deadline = time.monotonic() + timeout_s
    while not stop.stop:
        if predicate():
            return True
        if time.monotonic() > deadline:
            return False
        executor.spin_once(timeout_sec=poll_s)
    return False


def spin_until_stopped(executor: SingleThreadedExecutor, stop: StopFlag, poll_s: float = 0.1) -> None:
    while not stop.stop and rclpy.ok():
        executor.spin_once(timeout_sec=poll_s)


TEARDOWN_WATCHDOG_S = 10.0


def _teardown_stuck(rc: int) -> None:
    sys.stderr.write(
        f"DDS teardown did not finish within {TEARDOWN_WATCHDOG_S:.0f} s (Fast DDS participant "
        "destruction racing the peers' departure); the node's work is done, exiting with its status\n"
    )
    exit_process(rc)


def shutdown(node: Node | None, rc: int = 0) -> None:
    """Destroy the node and the context. Fast DDS 2.14 can deadlock in participant destruction when
    every peer leaves at the same instant (seen once in ~150 simultaneous SIGTERMs: the main thread
    spinning in DomainParticipant::set_listener, a receive thread blocked in onWriterDiscovery); a
    watchdog then ends the process with `rc` instead of hanging until SIGKILL."""
    watchdog = threading.Timer(TEARDOWN_WATCHDOG_S, _teardown_stuck, args=(rc,))
    watchdog.daemon = True
    watchdog.start()
    try:
        if node is not None:
            node.destroy_node()
    finally:
        rclpy.try_shutdown()
        watchdog.cancel()


def exit_process(rc: int) -> NoReturn:
    """End a node process once rclpy is shut down, skipping interpreter finalisation: the native
    libraries' static destructors (Fast DDS factory, its threads) intermittently crash at exit when
    the peers leave at the same time (SIGSEGV after faulthandler is gone, ~1 in 25 simultaneous
    SIGTERMs of a 4-node graph under load). Everything the node owns is closed before this."""
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(Exception):
            stream.flush()
    os._exit(rc)


def process_main(name: str, main: Callable[[], int]) -> NoReturn:
    """`python -m <node>`: run main() (profiled when asked) and exit with its status via exit_process;
    a SystemExit (a signal during construction) ends the same way."""
    from membrane_sil.profiling import run_main

    try:
        rc = run_main(name, main)
    except SystemExit as e:
        rc = e.code if isinstance(e.code, int) else (0 if e.code is None else 1)
    exit_process(rc)


OK, WARN, ERROR = 0, 1, 2  # diagnostic_msgs/DiagnosticStatus levels


class DiagnosticsPublisher:
    """/diagnostics (diagnostic_msgs/DiagnosticArray) of one node, about once per sim second and at
    once when a status level changes (so a fault is seen when it happens, not up to a second later)."""

    def __init__(self, pub: Any, period_ns: int = 1_000_000_000) -> None:
        from diagnostic_msgs.msg import DiagnosticArray

        self.pub, self.period_ns = pub, period_ns
        self._msg_cls = DiagnosticArray
        self._next_ns: int | None = None
        self._levels: tuple[int, ...] = ()

    def maybe_publish(
        self,
        t_ns: int,
        levels: tuple[int, ...],
        statuses: Callable[[], list[tuple[str, int, str, dict[str, Any]]]],
    ) -> None:
        """`levels`: the statuses' levels now (cheap); `statuses`: (name, level, message, values) per
        status, built only when a message is due."""
        if self._next_ns is not None and t_ns < self._next_ns and levels == self._levels:
            return
        self._levels = levels
        self.publish(t_ns, statuses())

    def publish(self, t_ns: int, items: list[tuple[str, int, str, dict[str, Any]]]) -> None:
        from diagnostic_msgs.msg import DiagnosticStatus, KeyValue

        msg = self._msg_cls()
        stamp(msg.header, t_ns)
        for name, level, message, values in items:
            st = DiagnosticStatus()
            st.name, st.level, st.message = name, bytes([level]), message
            st.values = [KeyValue(key=str(k), value=str(v)) for k, v in values.items()]
            msg.status.append(st)
        self.pub.publish(msg)
        self._next_ns = (t_ns // self.period_ns + 1) * self.period_ns
