from membrane_sil.ros_env import graph_environment


def test_graph_processes_are_localhost_only_and_single_threaded_blas() -> None:
    env = graph_environment(42, base={"OPENBLAS_NUM_THREADS": "8", "ROS_LOCALHOST_ONLY": "1"})
    assert env["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST" and "ROS_LOCALHOST_ONLY" not in env
    assert env["ROS_DOMAIN_ID"] == "42"
    # bit-identical truth whatever the CPU placement (the thread count changes LAPACK's sums)
    assert env["OPENBLAS_NUM_THREADS"] == env["OMP_NUM_THREADS"] == env["MKL_NUM_THREADS"] == "1"
