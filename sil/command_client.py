"""`sil cmd`: send one mode command to a running graph through ground_node and wait for the ACS's
acknowledgement."""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

from membrane_sil import rosnode
from membrane_sil.commands import ModeRequest
from membrane_sil.topics import BY_NAME, SEND_COMMAND_SERVICE


class CommandError(RuntimeError):
    """No graph to talk to, or no answer in time."""


@dataclass
class CommandResult:
    sent: bool
    reason: str
    command_id: int
    ack: Any = None  # the ACS's ModeAck (None if ground rejected it)


def send_command(req: ModeRequest, domain_id: int | None, timeout_s: float = 10.0) -> CommandResult:
    import rclpy
    from membrane_sil_interfaces.msg import ModeAck
    from membrane_sil_interfaces.srv import SendModeCommand

    context = rclpy.Context()
    rclpy.init(context=context, domain_id=domain_id, signal_handler_options=rosnode.SignalHandlerOptions.NO)
    node = rclpy.create_node("sil_cmd", context=context)
    executor = rosnode.SingleThreadedExecutor(context=context)
    executor.add_node(node)
    acks: list[Any] = []
    try:
        sub = node.create_subscription(
            ModeAck, "/acs/mode_ack", acks.append, rosnode.qos_for(BY_NAME["/acs/mode_ack"])
        )
        client = node.create_client(SendModeCommand, SEND_COMMAND_SERVICE)
        deadline = time.monotonic() + timeout_s
        while not client.service_is_ready() or sub.get_publisher_count() == 0:  # ground up, ACS acks reach us
            if time.monotonic() > deadline:
                raise CommandError(
                    f"no running graph answered in ROS domain {domain_id} within {timeout_s:g} s "
                    f"({SEND_COMMAND_SERVICE} {'found' if client.service_is_ready() else 'not found'})"
                )
            executor.spin_once(timeout_sec=0.05)
        request = SendModeCommand.Request()
        request.mode, request.target_frame = req.mode, req.target_frame
        d = request.target_direction
        d.x, d.y, d.z = req.target_direction
        request.target_latitude_deg = req.target_latitude_deg
        request.target_longitude_deg = req.target_longitude_deg
        request.target_altitude_m = req.target_altitude_m
        request.execute_at_s = req.execute_at_s
        future = client.call_async(request)
        executor.spin_until_future_complete(future, timeout_sec=max(0.1, deadline - time.monotonic()))
        if not future.done():
            raise CommandError(f"ground_node did not answer within {timeout_s:g} s")
        response = future.result()
        result = CommandResult(bool(response.sent), str(response.reason), int(response.command_id))
        if not result.sent:
            return result
        while time.monotonic() < deadline:
            for a in acks:
                if a.command_id == result.command_id:
                    result.ack = a
                    return result
            executor.spin_once(timeout_sec=0.05)
        raise CommandError(f"command {result.command_id} sent, but no acknowledgement within {timeout_s:g} s")
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=context)
