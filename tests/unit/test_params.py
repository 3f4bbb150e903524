from membrane_sil.params import load_ros_params, unflatten, write_ros_params


def test_ros_params_roundtrip_with_lists_of_dicts(tmp_path) -> None:
    params = {"a": {"b": 1.5, "names": ["x", "y"]}, "timeline": [{"t": 1.0, "mode": "SAFE"}], "empty": []}
    write_ros_params(tmp_path / "p.yaml", "node", params)
    raw = load_ros_params(tmp_path / "p.yaml", "node")
    assert raw["timeline"].startswith("yaml:")
    flat = {
        "a.b": raw["a"]["b"],
        "a.names": raw["a"]["names"],
        "timeline": raw["timeline"],
        "empty": raw["empty"],
    }
    assert unflatten(flat) == params
