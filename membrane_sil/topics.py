"""Every topic of the graph in one place (PX4-style): name, type, publisher, subscribers.

Nodes create their endpoints from this table; the start-up handshake uses it to know how
many subscribers each publisher must have matched before the first lockstep step, and the
recorder records every topic it lists the recorder as a reader of, and those it derives (`RECORDED`).
"""

from __future__ import annotations

from dataclasses import dataclass

RECORDER = "recorder"
SIM, SENSORS, ACS, GROUND = "sim_node", "sensors_node", "acs_node", "ground_node"
GRAPH_NODES: tuple[str, ...] = (SIM, SENSORS, ACS, GROUND)


@dataclass(frozen=True)
class Topic:
    name: str
    msgtype: str  # 'pkg/msg/Name'
    publisher: str
    subscribers: tuple[str, ...]
    lockstep: bool = True  # on the per-step path: reliable, keep-all (False: reliable, keep-last 1000)
    latched: bool = False  # published once, transient local (late joiners get it)
    late_joiner_depth: int = 0  # > 0: transient local, the last N samples reach a reader that joins later
    also_published_by: tuple[str, ...] = ()  # further publishers of a shared topic (/tf, /diagnostics)
    on_demand: bool = False  # published only while some reader is matched (a tool's topic)
    # the recorder writes this topic into the bag from another topic's header stamps instead of taking
    # it (/clock from /truth/state: the same bytes, one publish and one take fewer per step)
    recorded_from: str = ""

    @property
    def publishers(self) -> tuple[str, ...]:
        return (self.publisher, *self.also_published_by)


TOPICS: tuple[Topic, ...] = (
    # The graph's clock, for tools (use_sim_time): no node takes it, a subscription costs a callback per
    # step. sensors_node and acs_node stamp everything from the step's truth/sensor stamps; ground_node
    # knows on-board time from the telemetry it receives (/acs/status), as a ground segment does.
    # sim_node publishes it only while a reader is matched; the bag's /clock is the truth's stamps
    # (docs/architecture.md, "Speed").
    Topic(
        "/clock",
        "rosgraph_msgs/msg/Clock",
        SIM,
        (),
        lockstep=False,
        on_demand=True,
        recorded_from="/truth/state",
    ),
    Topic("/truth/state", "membrane_sil_interfaces/msg/TruthState", SIM, (SENSORS, RECORDER)),
    Topic(
        "/truth/membrane_reference",
        "membrane_sil_interfaces/msg/MembraneReference",
        SIM,
        (RECORDER,),
        lockstep=False,
        latched=True,
    ),
    Topic("/sim/diagnostics", "diagnostic_msgs/msg/DiagnosticArray", SIM, (RECORDER,)),
    # The step's measurements, all in one message (SensorFrame.msg): acs_node's only input per step.
    Topic("/sensors/frame", "membrane_sil_interfaces/msg/SensorFrame", SENSORS, (ACS, RECORDER)),
    # Each unit on its standard topic, for tools: published only while a reader is matched (off the
    # lockstep path, not recorded: the bag holds the same messages in /sensors/frame).
    *(
        Topic(name, msgtype, SENSORS, (), lockstep=False, on_demand=True)
        for name, msgtype in (
            ("/sensors/imu", "sensor_msgs/msg/Imu"),
            ("/sensors/star_tracker", "membrane_sil_interfaces/msg/StarTrackerAttitude"),
            ("/sensors/magnetometer", "sensor_msgs/msg/MagneticField"),
            ("/sensors/gps", "membrane_sil_interfaces/msg/GpsSolution"),
            ("/sensors/membrane_camera", "membrane_sil_interfaces/msg/MembraneCameraObservation"),
            ("/sensors/sun", "membrane_sil_interfaces/msg/SunSensor"),
            ("/sensors/mtq_telemetry", "geometry_msgs/msg/Vector3Stamped"),
            ("/sensors/loop_telemetry", "membrane_sil_interfaces/msg/LoopCurrentTelemetry"),
        )
    ),
    Topic("/acs/actuator_cmd", "membrane_sil_interfaces/msg/ActuatorCommand", ACS, (SIM, RECORDER)),
    Topic("/acs/attitude_estimate", "membrane_sil_interfaces/msg/AttitudeEstimate", ACS, (RECORDER,)),
    Topic("/acs/status", "membrane_sil_interfaces/msg/AcsStatus", ACS, (GROUND, RECORDER)),
    # transient local: `sil cmd` joins a running graph, and its reader seeing the ACS writer does not mean
    # the writer has matched the reader yet (discovery is asymmetric); a volatile ack would be lost
    Topic(
        "/acs/mode_ack", "membrane_sil_interfaces/msg/ModeAck", ACS, (GROUND, RECORDER), late_joiner_depth=100
    ),
    Topic("/ground/mode_cmd", "membrane_sil_interfaces/msg/ModeCommand", GROUND, (ACS, RECORDER)),
    # For tools (docs/frames.md): off the lockstep path, at the scenario's `outputs` periods. /tf holds
    # eci -> body (truth, sim_node) and eci -> body_estimated (acs_node); the poses' x axis is the
    # direction they show.
    Topic("/tf", "tf2_msgs/msg/TFMessage", SIM, (RECORDER,), lockstep=False, also_published_by=(ACS,)),
    Topic("/truth/membrane_cloud", "sensor_msgs/msg/PointCloud2", SIM, (RECORDER,), lockstep=False),
    Topic("/truth/sun_pose", "geometry_msgs/msg/PoseStamped", SIM, (RECORDER,), lockstep=False),
    Topic("/acs/target_pose", "geometry_msgs/msg/PoseStamped", ACS, (RECORDER,), lockstep=False),
    Topic(
        "/diagnostics",
        "diagnostic_msgs/msg/DiagnosticArray",
        SIM,
        (RECORDER,),
        lockstep=False,
        also_published_by=(SENSORS, ACS, GROUND),
    ),
)

BY_NAME: dict[str, Topic] = {t.name: t for t in TOPICS}
# what the bag holds: every topic the recorder takes, and those it writes from another's stamps
RECORDED: tuple[Topic, ...] = tuple(t for t in TOPICS if RECORDER in t.subscribers or t.recorded_from)

READY_TOPIC = "/sil/ready"
SEND_COMMAND_SERVICE = "/ground/send_command"  # membrane_sil_interfaces/srv/SendModeCommand
READY_MSGTYPE = "membrane_sil_interfaces/msg/NodeReady"

SENSOR_FRAME_TOPIC = "/sensors/frame"
# each sensor's own topic (for tools; the graph itself exchanges /sensors/frame)
SENSOR_TOPICS: tuple[str, ...] = tuple(t.name for t in TOPICS if t.publisher == SENSORS and t.on_demand)


def published_by(node: str) -> tuple[Topic, ...]:
    return tuple(t for t in TOPICS if node in t.publishers)


def subscribed_by(node: str) -> tuple[Topic, ...]:
    return tuple(t for t in TOPICS if node in t.subscribers)


def expected_publishers(topic: Topic, active_nodes: tuple[str, ...] | list[str]) -> int:
    """Publishers `topic` has when the graph is made of `active_nodes` (more: a foreign graph)."""
    return sum(1 for n in topic.publishers if n in active_nodes)


def expected_subscribers(topic: Topic, active_nodes: tuple[str, ...] | list[str]) -> int:
    """Subscribers `topic` must have matched when the graph is made of `active_nodes`."""
    return sum(1 for n in topic.subscribers if n in active_nodes)
