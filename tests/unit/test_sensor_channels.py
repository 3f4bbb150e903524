"""The sensor-channel table (membrane_sil/sensor_channels.py): one row per sensor of the suite, its topic
as in topics.py, sample -> message -> flight-software input preserving the values, byte-identical
messages and identical inputs to the per-sensor conversions it replaced, and the estimator order the
flight software actually processes."""

from __future__ import annotations

import importlib
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

from acs_node.estimation.estimator import AttitudeEstimator
from acs_node.flight_software import FlightSoftware, SensorFrame
from acs_node.inputs import sensor_frame
from membrane_sil import params as P
from membrane_sil import topics
from membrane_sil.sensor_channels import BY_SENSOR, BY_TOPIC, CHANNELS, ESTIMATOR_CHANNELS, SensorChannel
from membrane_sil.star_tracker_status import is_explained
from sensors_node.models import SensorSuite
from sensors_node.models.suite import MODEL_CLASSES, SENSORS
from tests.conftest import ROOT
from tests.sensors.conftest import default_params, truth

# one worker computes the module fixture once (make test: --dist loadgroup)
pytestmark = pytest.mark.xdist_group("sensor_channels_frames")

# the flight software's order of equal stamps before the table (acs_node/flight_software.py `_ORDER`)
LEGACY_ORDER = {"gyro": 0, "star_tracker": 1, "magnetometer": 2, "gps": 3, "sun_sensor": 4}
SUN = [np.sin(np.radians(40.0)), 0.0, np.cos(np.radians(40.0))]


def message_class(msgtype: str) -> Any:
    pkg, kind, name = msgtype.split("/")
    return getattr(importlib.import_module(f"{pkg}.{kind}"), name)


def message(channel: SensorChannel, time_ns: int, value: dict[str, Any]) -> Any:
    """What sensors_node publishes (its adapter: stamp, frame id, then the row)."""
    msg = message_class(channel.msgtype)()
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(time_ns, 1_000_000_000)
    msg.header.frame_id = channel.frame_id
    channel.to_message(value, msg)
    return msg


@pytest.fixture(scope="module")
def measurements() -> list[Any]:
    """Every sensor's measurements over 60 s of a spinning, sunlit, commanded spacecraft."""
    suite = SensorSuite(default_params(), 5)
    out: list[Any] = []
    for k in range(600):
        out += suite.sample(truth(k * 0.1, w=[0.001, -0.002, 0.1], sun=SUN, mtq=[10.0 * np.sin(k), 0.0, 0.0]))
    assert {m.sensor for m in out} == set(SENSORS)
    return out


def test_every_sensor_of_the_suite_has_exactly_one_row() -> None:
    names = [c.sensor for c in CHANNELS]
    assert sorted(names) == sorted(SENSORS) == sorted(MODEL_CLASSES)
    assert len(set(names)) == len(names)
    assert len(BY_SENSOR) == len(BY_TOPIC) == len(CHANNELS)


def test_every_row_is_a_sensor_topic_of_topics_py_with_its_msgtype() -> None:
    for c in CHANNELS:
        topic = topics.BY_NAME[c.topic]
        assert c.msgtype == topic.msgtype, c.sensor
        assert topic.publisher == topics.SENSORS and topic.on_demand and not topic.subscribers
    assert sorted(BY_TOPIC) == sorted(topics.SENSOR_TOPICS)


def test_every_row_is_a_list_of_its_msgtype_in_the_sensor_frame() -> None:
    from membrane_sil_interfaces.msg import SensorFrame as SensorFrameMsg

    fields = SensorFrameMsg.get_fields_and_field_types()
    rows = {c.sensor: c.msgtype.replace("/msg/", "/") for c in CHANNELS}
    assert {k: v for k, v in fields.items() if k not in ("header", "step")} == {
        sensor: f"sequence<{msgtype}>" for sensor, msgtype in rows.items()
    }
    frame_topic = topics.BY_NAME[topics.SENSOR_FRAME_TOPIC]
    assert frame_topic.publisher == topics.SENSORS
    assert set(frame_topic.subscribers) == {topics.ACS, topics.RECORDER}


def frame_message(items: list[tuple[SensorChannel, Any]], time_ns: int = 0, step: int = 0) -> Any:
    """A /sensors/frame message holding `items` (channel, element message), as sensors_node sends it."""
    from membrane_sil_interfaces.msg import SensorFrame as SensorFrameMsg

    msg = SensorFrameMsg(step=step)
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(time_ns, 1_000_000_000)
    for c, element in items:
        getattr(msg, c.sensor).append(element)
    return msg


def _explained(v: dict[str, Any]) -> bool:
    return not v["valid"] and is_explained(int(v["status"]))


# what the flight software must read back from each sensor's message (the model's value dict, unchanged)
EXPECTED: dict[str, Callable[[dict[str, Any]], tuple[Any, ...]]] = {
    "gyro": lambda v: (v["angular_velocity"],),
    "star_tracker": lambda v: (v["orientation"], bool(v["valid"]), v["sigma"], _explained(v)),
    "magnetometer": lambda v: (v["field"],),
    "gps": lambda v: (v["position"], v["velocity"], bool(v["fix"])),
    "membrane_camera": lambda v: (
        np.asarray(v["indices"]),
        np.asarray(v["displacement"]).reshape(-1, 3),
        bool(v["valid"]),
    ),
    "sun_sensor": lambda v: (v["direction"], bool(v["valid"])),
    "mtq_telemetry": lambda v: (v["dipole"],),
    "loop_telemetry": lambda v: (v["current"],),
}
NEWER_THAN_THE_TABLE = {"loop_telemetry"}  # rows added after the table: no legacy conversion


def test_round_trip_sample_message_input_preserves_the_values(measurements: list[Any]) -> None:
    assert sorted(EXPECTED) == sorted(BY_SENSOR)
    for m in measurements:
        c = BY_SENSOR[m.sensor]
        frame = sensor_frame(frame_message([(c, message(c, m.time_ns, m.value))], m.time_ns))
        assert (frame.time_ns, frame.step) == (m.time_ns, 0)
        [(t, *got)] = frame.samples[c.sensor]
        want = EXPECTED[c.sensor](m.value)
        assert t == m.time_ns
        assert len(got) == len(want), c.sensor
        for g, w in zip(got, want, strict=True):
            assert np.array_equal(np.asarray(g), np.asarray(w)), (c.sensor, g, w)


# -- the per-sensor conversions the table replaced (sensors_node/node.py `_to_msg`, acs_node/inputs.py
# `_append`), kept here as the reference for bit-identity -------------------------------------------
def _vec(v: Any, a: Any) -> None:
    v.x, v.y, v.z = float(a[0]), float(a[1]), float(a[2])


def _v(m: Any) -> np.ndarray:
    return np.array([m.x, m.y, m.z], dtype=float)


def legacy_to_msg(sensor: str, msg: Any, v: dict[str, Any]) -> None:
    if sensor == "gyro":
        msg.header.frame_id = "body"
        _vec(msg.angular_velocity, v["angular_velocity"])
        msg.angular_velocity_covariance = [
            v["variance"],
            0.0,
            0.0,
            0.0,
            v["variance"],
            0.0,
            0.0,
            0.0,
            v["variance"],
        ]
        msg.orientation_covariance[0] = -1.0
        msg.linear_acceleration_covariance[0] = -1.0
    elif sensor == "star_tracker":
        msg.header.frame_id = "eci"
        msg.orientation.x, msg.orientation.y, msg.orientation.z, msg.orientation.w = (
            float(c) for c in v["orientation"]
        )
        msg.valid = bool(v["valid"])
        msg.status = int(v["status"])
        _vec(msg.sigma, v["sigma"])
    elif sensor == "magnetometer":
        msg.header.frame_id = "body"
        _vec(msg.magnetic_field, v["field"])
        msg.magnetic_field_covariance = [
            v["variance"],
            0.0,
            0.0,
            0.0,
            v["variance"],
            0.0,
            0.0,
            0.0,
            v["variance"],
        ]
    elif sensor == "gps":
        msg.header.frame_id = "eci"
        msg.fix_status = msg.FIX if v["fix"] else msg.NO_FIX
        _vec(msg.position, v["position"])
        _vec(msg.velocity, v["velocity"])
        msg.position_sigma_m = float(v["position_sigma_m"])
        msg.velocity_sigma_mps = float(v["velocity_sigma_mps"])
    elif sensor == "mtq_telemetry":
        msg.header.frame_id = "body"
        _vec(msg.vector, v["dipole"])
    elif sensor == "sun_sensor":
        msg.header.frame_id = "body"
        _vec(msg.sun_direction_body, v["direction"])
        msg.valid = bool(v["valid"])
    elif sensor == "membrane_camera":
        msg.header.frame_id = "body"
        msg.valid = bool(v["valid"])
        msg.particle_indices = [int(i) for i in v["indices"]]
        msg.edge_displacement_body = [float(x) for x in np.ravel(v["displacement"])]


def legacy_input(sensor: str, m: Any) -> tuple[Any, ...]:
    if sensor == "gyro":
        return (_v(m.angular_velocity),)
    if sensor == "star_tracker":
        o = m.orientation
        q = np.array([o.x, o.y, o.z, o.w], dtype=float)
        return (q, bool(m.valid), _v(m.sigma), bool(not m.valid and is_explained(int(m.status))))
    if sensor == "magnetometer":
        return (_v(m.magnetic_field),)
    if sensor == "gps":
        return (_v(m.position), _v(m.velocity), int(m.fix_status) == 1)
    if sensor == "membrane_camera":
        d = np.asarray(m.edge_displacement_body, dtype=float).reshape(-1, 3)
        return (np.asarray(m.particle_indices, dtype=int), d, bool(m.valid))
    if sensor == "mtq_telemetry":
        return (_v(m.vector),)
    return (_v(m.sun_direction_body), bool(m.valid))


def test_messages_and_inputs_identical_to_the_conversions_replaced(measurements: list[Any]) -> None:
    for m in measurements:
        if m.sensor in NEWER_THAN_THE_TABLE:
            continue
        c = BY_SENSOR[m.sensor]
        new = message(c, m.time_ns, m.value)
        old = message_class(c.msgtype)()
        old.header.stamp.sec, old.header.stamp.nanosec = divmod(m.time_ns, 1_000_000_000)
        legacy_to_msg(m.sensor, old, m.value)
        # field by field (rclpy message equality): the serialised bytes also hold CDR padding, which
        # Fast-CDR leaves uninitialised, so a byte comparison differs at random in the padding
        assert new == old, m.sensor
        got, want = c.from_message(new), legacy_input(m.sensor, old)
        assert len(got) == len(want)
        for g, w in zip(got, want, strict=True):
            assert type(g) is type(w)
            assert np.array_equal(g, w) and np.asarray(g).dtype == np.asarray(w).dtype


def test_gps_fix_constants_are_the_message_constants() -> None:
    from membrane_sil.sensor_channels import GPS_FIX, GPS_NO_FIX

    cls = message_class(BY_SENSOR["gps"].msgtype)
    assert (cls.FIX, cls.NO_FIX) == (GPS_FIX, GPS_NO_FIX)


# -- order -------------------------------------------------------------------------------------------
def test_estimator_ranks_are_the_flight_softwares_order_before_the_table() -> None:
    assert {c.sensor: c.estimator_rank for c in ESTIMATOR_CHANNELS} == LEGACY_ORDER
    assert [c.sensor for c in ESTIMATOR_CHANNELS] == sorted(LEGACY_ORDER, key=LEGACY_ORDER.__getitem__)
    for c in ESTIMATOR_CHANNELS:  # one estimator method per fed sensor, named after it
        assert callable(getattr(AttitudeEstimator, c.sensor)), c.sensor


class Recorder:
    """Stands in for the estimator: records the calls `_feed` makes."""

    def __init__(self) -> None:
        self.calls: list[tuple[str, int, Any]] = []

    def __getattr__(self, kind: str) -> Callable[..., None]:
        return lambda t, *args: self.calls.append((kind, t, args[0]))


def test_the_flight_software_processes_the_table_order(measurements: list[Any]) -> None:
    acs = P.load_ros_params(ROOT / "acs_node" / "params" / "acs.yaml", "acs_node")
    fs = FlightSoftware(acs, 0.1)
    rec = Recorder()
    fs.estimator = rec  # type: ignore[assignment]
    frame = SensorFrame(time_ns=0, step=0)
    first = {}
    for m in measurements:
        first.setdefault(m.sensor, m)
    # two samples per sensor at each of two stamps, added in reverse table order: stamp first, then rank,
    # then arrival
    for t in (200, 100):
        for c in reversed(CHANNELS):
            for _ in range(2):
                frame.add(c.sensor, t, c.from_message(message(c, t, first[c.sensor].value)))
    fs._feed(frame)
    order = [(kind, t) for kind, t, _ in rec.calls]
    want = [
        (s, t)
        for t in (100, 200)
        for s in sorted(LEGACY_ORDER, key=LEGACY_ORDER.__getitem__)
        for _ in range(2)
    ]
    assert order == want
    # arrival order kept among equal (stamp, rank): the two gyro samples are distinct objects, in order
    gyro = [args for kind, t, args in rec.calls if kind == "gyro" and t == 100]
    assert gyro[0] is frame.samples["gyro"][2][1] and gyro[1] is frame.samples["gyro"][3][1]
    # the magnetometer reaches the estimator without our own field
    mag = [args for kind, _, args in rec.calls if kind == "magnetometer"]
    assert np.array_equal(mag[0], frame.samples["magnetometer"][2][1] - fs._own_field())
