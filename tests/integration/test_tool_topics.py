"""What the graph publishes for tools (docs/frames.md): /tf, the membrane cloud, the Sun and target
poses, /diagnostics from every node; and the truth's membrane only every outputs.membrane_period_s,
without changing anything else."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from membrane_sil import quaternion as Q
from membrane_sil import viz_msgs as viz
from tests.integration.helpers import messages, sil_run, truth_tuple

pytestmark = [pytest.mark.ros, pytest.mark.xdist_group("tool_topics")]  # two runs, once
SETS = ("plant_model=standin", "duration_s=80")  # crosses the t = 70 s MANEUVER command


def _ns(h: object) -> int:
    return h.stamp.sec * 10**9 + h.stamp.nanosec  # type: ignore[attr-defined]


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    from tests.conftest import reserved_domain

    out = {}
    with reserved_domain() as did:
        for name, extra in (("default", ()), ("every_step", ("outputs.membrane_period_s=0",))):
            d = tmp_path_factory.mktemp(name)
            rc, output, s = sil_run(d / "run", int(did), *SETS, *extra)
            assert rc == 0 and s["lockstep_misses"] == 0, output
            out[name] = d / "run" / "bag"
    return out


def test_truth_carries_the_membrane_once_per_second_and_is_otherwise_unchanged(runs: dict[str, Path]) -> None:
    sparse = [m for _, m in messages(runs["default"], "/truth/state")]
    full = [m for _, m in messages(runs["every_step"], "/truth/state")]
    assert len(sparse) == len(full) == 801
    for a, b in zip(sparse, full, strict=True):
        assert a.particle_count == b.particle_count == 221
        if a.step % 10 == 0:  # outputs.membrane_period_s = 1 s
            assert truth_tuple(a) == truth_tuple(b)
        else:
            assert len(a.membrane_positions_body) == 0
            ta, tb = list(truth_tuple(a)), list(truth_tuple(b))
            del ta[8], tb[8]  # the membrane positions
            assert ta == tb
    # the camera saw the same membrane, so the flight software did the same
    cam = [
        [
            tuple(m.edge_displacement_body.tolist())
            for _, frame in messages(r, "/sensors/frame")
            for m in frame.membrane_camera
        ]
        for r in runs.values()
    ]
    assert cam[0] == cam[1] and len(cam[0]) == 80


def test_tf_holds_the_true_and_the_estimated_body_frames(runs: dict[str, Path]) -> None:
    bag = runs["default"]
    truth = {_ns(m.header): m for _, m in messages(bag, "/truth/state")}
    estimates = {_ns(m.header): m for _, m in messages(bag, "/acs/attitude_estimate")}
    frames: dict[str, list[int]] = {"body": [], "body_estimated": []}
    for _, msg in messages(bag, "/tf"):
        (t,) = msg.transforms
        assert t.header.frame_id == "eci"
        r = t.transform.rotation
        q = [r.x, r.y, r.z, r.w]
        source = (
            truth[_ns(t.header)].hub_attitude_eci
            if t.child_frame_id == "body"
            else estimates[_ns(t.header)].orientation
        )
        assert q == [source.x, source.y, source.z, source.w]
        frames[t.child_frame_id].append(_ns(t.header))
    for stamps in frames.values():  # outputs.viz_period_s = 0.5 s
        assert stamps == [k * 500_000_000 for k in range(161)]


def test_the_membrane_cloud_is_the_truth_in_float32_at_one_hertz(runs: dict[str, Path]) -> None:
    bag = runs["default"]
    truth = {_ns(m.header): m for _, m in messages(bag, "/truth/state")}
    clouds = [m for _, m in messages(bag, "/truth/membrane_cloud")]
    assert [_ns(c.header) for c in clouds] == [k * 10**9 for k in range(81)]
    for c in clouds:
        assert c.header.frame_id == "body" and c.width == 221
        want = np.asarray(truth[_ns(c.header)].membrane_positions_body).reshape(-1, 3).astype(np.float32)
        np.testing.assert_array_equal(viz.cloud_points(c.data, c.width), want)


def test_the_poses_point_at_the_sun_and_along_the_commanded_spin_axis(runs: dict[str, Path]) -> None:
    bag = runs["default"]
    truth = {_ns(m.header): m for _, m in messages(bag, "/truth/state")}
    status = {_ns(m.header): m for _, m in messages(bag, "/acs/status")}
    for topic, source, field in (
        ("/truth/sun_pose", truth, "sun_direction_eci"),
        ("/acs/target_pose", status, "target_spin_axis_eci"),
    ):
        poses = [m for _, m in messages(bag, topic)]
        assert len(poses) == 161
        for p in poses:
            v = getattr(source[_ns(p.header)], field)
            d = np.array([v.x, v.y, v.z])
            o = p.pose.orientation
            if np.linalg.norm(d) > 0:
                np.testing.assert_allclose(
                    Q.rotate([o.x, o.y, o.z, o.w], [1, 0, 0]), d / np.linalg.norm(d), atol=1e-12
                )
    targets = [np.linalg.norm([s.target_spin_axis_eci.x, s.target_spin_axis_eci.y]) for s in status.values()]
    assert max(targets) > 0  # MANEUVER from 70 s: a target to show


def test_every_node_reports_on_diagnostics(runs: dict[str, Path]) -> None:
    by_node: dict[str, list[int]] = {}
    for _, msg in messages(runs["default"], "/diagnostics"):
        by_node.setdefault(msg.status[0].name.split("/")[0], []).append(_ns(msg.header))
    assert set(by_node) == {"sim_node", "sensors_node", "acs_node", "ground_node"}
    for node, stamps in by_node.items():
        assert 75 <= len(stamps) <= 90, node  # about once per sim second (and on a level change)
