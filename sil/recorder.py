"""The recorder node: subscribes raw to every topic of the table and writes one MCAP bag.

Runs inside the `sil` process on its own rclpy context (the run's domain), spun in a thread.
Messages are stored as received (serialized CDR, no re-encoding), stamped with their header
time (sim time), so the bag content does not depend on delivery timing.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from typing import Any, Protocol

from membrane_sil import rosnode
from membrane_sil.topics import RECORDED, RECORDER
from sil.bag import BagWriter, clock_cdr, header_stamp_ns


class LiveSink(Protocol):
    """Where recorded messages also go, serialized as received (sil.live_view.LiveView)."""

    def forward(self, topic: str, raw: bytes) -> None: ...


class Recorder:
    def __init__(
        self,
        writer: BagWriter | None,
        domain_id: int,
        truth_decimation: int = 1,
        live: LiveSink | None = None,
    ) -> None:
        import rclpy
        from membrane_sil_interfaces.msg import AcsStatus, NodeReady
        from rclpy.serialization import deserialize_message

        self.writer = writer
        self.live = live
        self.truth_decimation = max(1, int(truth_decimation))
        self._deserialize = deserialize_message
        self._status_cls = AcsStatus
        self._diag_cls = rosnode.msg_class("diagnostic_msgs/msg/DiagnosticArray")
        self.context = rclpy.Context()
        rclpy.init(
            context=self.context, domain_id=domain_id, signal_handler_options=rosnode.SignalHandlerOptions.NO
        )
        self.node = rclpy.create_node(RECORDER, context=self.context)
        self.executor = rosnode.make_executor(self.context)
        self.executor.add_node(self.node)
        self.lock = threading.Lock()
        self.clock_ns = 0
        self._status_raw: bytes | None = None  # the newest /acs/status, deserialised when asked for
        self._status: tuple[bytes, Any] | None = None
        self.sim_diagnostics: dict[str, str] = {}
        self.sim_final = threading.Event()
        self.received = {t.name: 0 for t in RECORDED}
        self._truth_seen = 0
        self.first_state_monotonic: float | None = None  # wall clock (time.monotonic) of the first state
        self.error: str = ""
        # /clock is written from the truth's stamps (topics.Topic.recorded_from), not taken
        self._derived = {
            source: [t.name for t in RECORDED if t.recorded_from == source]
            for source in {t.recorded_from for t in RECORDED if t.recorded_from}
        }
        for topic in RECORDED:
            if topic.recorded_from:
                continue
            self.node.create_subscription(
                rosnode.msg_class(topic.msgtype),
                topic.name,
                self._raw_callback(topic.name),
                rosnode.qos_for(topic),
                raw=True,
            )
        ready = self.node.create_publisher(NodeReady, rosnode.READY_TOPIC, rosnode.READY_QOS)
        msg = NodeReady()
        msg.node_name = RECORDER
        ready.publish(msg)
        self._thread = threading.Thread(target=self._spin, name="recorder", daemon=True)
        self._thread.start()

    def _raw_callback(self, name: str) -> Callable[[bytes], None]:
        return lambda raw: self._on_raw(name, raw)

    def _spin(self) -> None:
        try:
            while self.context.ok():
                self.executor.spin_once(timeout_sec=0.05)
        except Exception as e:  # context shut down under us at exit, or a real fault
            if self.context.ok():
                self.error = f"recorder: {e}"

    def _on_raw(self, name: str, raw: bytes) -> None:
        with self.lock:
            self._store(name, raw)
            for derived in self._derived.get(name, ()):  # after the source, as published before
                self._store(derived, clock_cdr(header_stamp_ns(raw)))

    def _store(self, name: str, raw: bytes) -> None:
        self.received[name] += 1
        if name == "/truth/state":
            if not self._truth_seen:
                self.first_state_monotonic = time.monotonic()
            self._truth_seen += 1
            if (self._truth_seen - 1) % self.truth_decimation:
                return
        if self.writer is not None and not self.writer.closed:
            self.writer.write_raw(name, raw)
        if self.live is not None:
            self.live.forward(name, raw)
        if name == "/clock":
            self.clock_ns = header_stamp_ns(raw)
        elif name == "/acs/status":
            self._status_raw = raw
        elif name == "/sim/diagnostics":
            msg = self._deserialize(raw, self._diag_cls)
            for st in msg.status:
                if st.name == "sim_node":
                    self.sim_diagnostics = {kv.key: kv.value for kv in st.values}
            if self.sim_diagnostics.get("final") == "true":
                self.sim_final.set()

    @property
    def status(self) -> Any:
        """The newest /acs/status (None before the first): deserialised here, when the progress line or
        the summary asks, not for every message on the recorder's thread."""
        with self.lock:
            raw = self._status_raw
        if raw is None:
            return None
        if self._status is None or self._status[0] is not raw:
            self._status = (raw, self._deserialize(raw, self._status_cls))
        return self._status[1]

    def acs_output_complete(self, command_per_state: bool) -> bool:
        """The ACS's answers to the last states are in: (if `command_per_state`) one /acs/actuator_cmd
        per /truth/state, and one /acs/status and /acs/attitude_estimate per command. sim_node publishes
        its final diagnostics right after the last state, without waiting for that state's command, so
        they can arrive before the ACS's last outputs (different writers): the runner waits for this
        before it stops the graph."""
        with self.lock:
            n = self.received["/acs/actuator_cmd"]
            if command_per_state and n < self.received["/truth/state"]:
                return False
            return self.received["/acs/status"] >= n and self.received["/acs/attitude_estimate"] >= n

    def step_complete(self, step: int, command_per_state: bool) -> bool:
        """The states of steps 0..step-1 and the ACS's answers to them are in (a process fault lands
        before `step`: sil/process_faults.py)."""
        with self.lock:
            if self.received["/truth/state"] < step:
                return False
        return self.acs_output_complete(command_per_state)

    def close(self) -> None:
        import rclpy

        rclpy.try_shutdown(context=self.context)
        self._thread.join(timeout=5.0)
        with self.lock:
            if self.writer is not None:
                self.writer.close()
