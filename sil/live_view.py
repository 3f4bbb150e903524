"""Live view: the graph's topics served over the Foxglove WebSocket protocol (`sil run --foxglove`).

The recorder already receives every recorded topic (`topics.RECORDED`) as serialized CDR; it hands
each message to `LiveView.forward`, which logs the bytes unchanged on a foxglove-sdk channel of that
topic (message encoding "cdr", schema "ros2msg": the message definition with its dependencies, the
same text the bag's MCAP schema records hold). Nothing is deserialised, so the cost per message is a
header-stamp read and one call into the SDK, which queues the bytes per subscribed client and sends
them from its own threads; a client that cannot keep up loses its oldest queued messages (the SDK's
backlog), it never holds up the lockstep. Log time is the message's header stamp (sim time) and the
server's time is /clock, so Foxglove's timeline is sim time.

Only the `socket` module is imported here at module level: `sil run` checks the port before anything
starts without loading foxglove, and the recorder never imports this module.
"""

from __future__ import annotations

import contextlib
import errno
import socket
import threading
from collections import deque
from collections.abc import Sequence
from typing import Any

from membrane_sil.topics import RECORDED, Topic

HOST = "127.0.0.1"  # never another interface: nothing of a run is served off this machine
DEFAULT_PORT = 8765  # Foxglove's default for a WebSocket connection
SUBPROTOCOL = "foxglove.sdk.v1"  # what the SDK's server speaks (foxglove.websocket.v1 renamed)


class LiveViewError(ValueError):
    """A port that cannot be served; the message names the value and why."""


def parse_port(text: str) -> int:
    """The TCP port of `--foxglove PORT`: a whole number 1..65535."""
    try:
        port = int(text.strip(), 10)
    except ValueError:
        raise LiveViewError(f"port {text!r} is not a number (give a TCP port 1-65535)") from None
    if not 1 <= port <= 65535:
        raise LiveViewError(f"port {port} is out of range (give a TCP port 1-65535)")
    return port


def check_port_free(port: int, host: str = HOST) -> None:
    """Raise LiveViewError if `port` on `host` cannot be bound. SO_REUSEADDR as the server sets it,
    so a connection of an earlier run left in TIME_WAIT does not count as in use; a listener does."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            s.bind((host, port))
        except OSError as e:
            if e.errno == errno.EADDRINUSE:
                raise LiveViewError(f"port {port} on {host} is already in use; choose another port") from None
            raise LiveViewError(f"port {port} on {host} cannot be bound: {e.strerror}") from None


def url(port: int) -> str:
    return f"ws://{HOST}:{port}"


class LiveView:
    """A Foxglove WebSocket server on 127.0.0.1:`port` with one channel per topic of `topics`.

    `typestore`: a rosbags typestore that knows every message type of `topics` (sil.bag.make_typestore:
    the schema texts are the bag's). Raises LiveViewError if the port cannot be bound.
    """

    def __init__(
        self, port: int, typestore: Any, topics: Sequence[Topic] = RECORDED, name: str = "membrane_sil"
    ) -> None:
        import foxglove
        from foxglove.websocket import Capability

        from sil.bag import STAMP_OFFSET, header_stamp_ns  # (numpy: not at module level)

        self._stamp = header_stamp_ns
        self._stamp_offsets = {t.name: STAMP_OFFSET.get(t.msgtype, 0) for t in topics}
        self.port = port
        self.url = url(port)
        self.forwarded = 0
        self.errors = 0
        self.last_error = ""
        self._context = foxglove.Context()  # its own: channels of another server never mix in
        self._channels: dict[str, Any] = {}
        for t in topics:
            msgdef, _ = typestore.generate_msgdef(t.msgtype, ros_version=2)
            schema = foxglove.Schema(name=t.msgtype, encoding="ros2msg", data=msgdef.encode())
            self._channels[t.name] = foxglove.Channel(
                t.name, schema=schema, message_encoding="cdr", context=self._context
            )
        # Transient-local topics (published once, or acknowledgements a late reader must see): the
        # newest samples are kept and logged again when a client subscribes, as a ROS reader joining
        # late would receive them. Clients already subscribed see them a second time.
        self._kept: dict[str, deque[tuple[int, bytes]]] = {
            t.name: deque(maxlen=max(1, t.late_joiner_depth))
            for t in topics
            if t.latched or t.late_joiner_depth > 0
        }
        self._kept_lock = threading.Lock()
        try:
            self._server = foxglove.start_server(
                name=name,
                host=HOST,
                port=port,
                capabilities=[Capability.Time],
                server_listener=_listener(self),
                context=self._context,
            )
        except RuntimeError as e:  # FoxgloveError: "Failed to bind port: Address already in use ..."
            for ch in self._channels.values():
                ch.close()
            raise LiveViewError(f"port {port} on {HOST}: cannot start the Foxglove server: {e}") from None

    def forward(self, topic: str, raw: bytes) -> None:
        """Log one serialized message of `topic` (called on the recorder's thread for every message).
        Never raises: a live-view fault must not end the recording; it is counted in `errors`."""
        try:
            stamp = self._stamp(raw, self._stamp_offsets[topic])
            self._channels[topic].log(raw, log_time=stamp)
            self.forwarded += 1
            if topic == "/clock":
                self._server.broadcast_time(stamp)
            kept = self._kept.get(topic)
            if kept is not None:
                with self._kept_lock:
                    kept.append((stamp, raw))
        except Exception as e:
            self.errors += 1
            self.last_error = f"{topic}: {type(e).__name__}: {e}"

    def _replay_kept(self, topic: str) -> None:
        kept = self._kept.get(topic)
        if not kept:
            return
        with self._kept_lock:
            samples = list(kept)
        for stamp, raw in samples:
            self._channels[topic].log(raw, log_time=stamp)

    def close(self) -> None:
        with contextlib.suppress(Exception):
            self._server.stop()


def _listener(view: LiveView) -> Any:
    """The server's callbacks: the SDK's ServerListener (its defaults do nothing) with on_subscribe."""
    from foxglove.websocket import ServerListener

    class Listener(ServerListener):
        def on_subscribe(self, client: Any, channel: Any) -> None:
            view._replay_kept(channel.topic)

    return Listener()
