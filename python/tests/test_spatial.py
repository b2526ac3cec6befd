"""Spatial robots from Python: the spatial presets, a URDF scenario file, the base columns."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import spacearm

REPO = Path(__file__).resolve().parents[2]
SHORT = {"sim.duration": 1.0, "metrics.window": [0.5, 1.0]}


def test_spatial_case3_records_the_base_and_the_end_effector():
    results = spacearm.run("spatial-case3", set=SHORT)
    assert list(results) == ["NFTSMC", "NFTSMC-WNN", "NFTSMC-DO"]
    run = results["NFTSMC-DO"]
    assert run.q.shape[1] == 7
    quaternion = np.column_stack([run.columns[c] for c in ("base_qw", "base_qx", "base_qy", "base_qz")])
    assert np.allclose(np.linalg.norm(quaternion, axis=1), 1.0, rtol=0, atol=1e-12)
    # The arm's motion turns the base (free floating: nothing else acts on it).
    assert np.abs(quaternion[:, 1:]).max() > 1e-3
    # At zero momentum the momentum columns are zero to round-off.
    for c in ("p_x", "p_y", "p_z", "L_x", "L_y", "L_z"):
        assert np.abs(run.columns[c]).max() < 1e-10
    assert {"ee0_x", "ee0_y", "ee0_z"} <= set(run.columns)


def test_a_urdf_scenario_file_runs_as_the_preset():
    from_file = spacearm.run(REPO / "examples" / "spatial-arm.toml", set=SHORT)
    from_preset = spacearm.run("spatial-case3", set=SHORT)
    for label in from_preset:
        assert np.array_equal(from_file[label].q, from_preset[label].q)
        assert np.array_equal(from_file[label].columns["base_qz"], from_preset[label].columns["base_qz"])


def test_attitude_controlled_adds_three_coordinates():
    scenario = spacearm.scenario("spatial-open-loop")
    scenario["robot"]["base"] = "attitude-controlled"
    scenario["initial"]["q"] = [0.0, 0.0, 0.0] + scenario["initial"]["q"]
    scenario["reference"]["coordinates"] = [{"kind": "constant", "value": 0.0}] * 3 + scenario["reference"]["coordinates"]
    scenario["controllers"][0]["torque"] = [{}] * 3 + scenario["controllers"][0]["torque"]
    scenario["sim"]["duration"] = 1.0
    scenario["metrics"]["window"] = [0.5, 1.0]
    run = spacearm.run(scenario)["open-loop"]
    assert run.q.shape[1] == 10
    # No base torque: the angular momentum stays zero, so this is the free-floating motion.
    free = spacearm.run("spatial-open-loop", set=SHORT)["open-loop"]
    assert np.allclose(run.q[:, 3:], free.q, rtol=0, atol=1e-9)


def _rotation(quaternion):
    w, x, y, z = quaternion
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def test_frame_pose_and_generalized_jacobian_agree_with_a_recorded_run():
    # An open-loop run of the 7-joint arm recorded at every 1 ms sample (smooth torques, so the
    # motion has no jumps a central difference would blur): the recorded tool position (ee0) is
    # the model's frame pose of the recorded joints and base pose, and the tool's velocity
    # (central differences of the frame pose, base motion included) is J* qdot, which holds at
    # zero momentum; without the base's reaction (the base held still) it would not be.
    results = spacearm.run(
        "spatial-open-loop",
        set={"sim.duration": 0.5, "metrics.window": [0.2, 0.5], "record.every": 1},
    )
    run = results["open-loop"]
    model = spacearm.model("spatial-open-loop")
    cols = run.columns
    base_q = np.column_stack([cols[c] for c in ("base_qw", "base_qx", "base_qy", "base_qz")])
    base_p = np.column_stack([cols[c] for c in ("base_x", "base_y", "base_z")])

    def pose(k, base=None):
        b = k if base is None else base
        return model.frame_pose(run.q[k], "tool", base_orientation=base_q[b], base_position=base_p[b])

    h = run.t[1] - run.t[0]
    for k in (200, 300, 400):
        p, quaternion = pose(k)
        recorded = np.array([cols["ee0_x"][k], cols["ee0_y"][k], cols["ee0_z"][k]])
        assert np.abs(p - recorded).max() < 1e-12
        assert abs(np.linalg.norm(quaternion) - 1.0) < 1e-12
        (p_plus, q_plus), (p_minus, q_minus) = pose(k + 1), pose(k - 1)
        j = model.generalized_jacobian(run.q[k], "tool", base_orientation=base_q[k])
        assert j.shape == (6, 7)
        twist = j @ run.qdot[k]
        v = (p_plus - p_minus) / (2 * h)
        # The angular velocity from R(t+h) R(t-h)^T, small-angle: the skew part over 2h.
        d = _rotation(q_plus) @ _rotation(q_minus).T
        w = np.array([d[2, 1] - d[1, 2], d[0, 2] - d[2, 0], d[1, 0] - d[0, 1]]) / (4 * h)
        speed = np.abs(twist).max()
        assert speed > 1e-3
        assert np.abs(v - twist[:3]).max() < 1e-4 * speed, (k, v, twist[:3])
        assert np.abs(w - twist[3:]).max() < 1e-4 * speed, (k, w, twist[3:])
        # The base's reaction matters: the frame velocity with the base held where it is at
        # sample k differs from the true one by far more than the tolerance above.
        held = (pose(k + 1, base=k)[0] - pose(k - 1, base=k)[0]) / (2 * h)
        assert np.abs(held - v).max() > 0.1 * speed


def test_frames_are_refused_clearly():
    planar = spacearm.model("case3")
    with pytest.raises(ValueError, match="spatial free-floating robot"):
        planar.frame_pose([0.0, 0.0, 0.0], "tool")
    arm = spacearm.model("spatial-reach")
    q = np.zeros(7)
    with pytest.raises(ValueError, match='link "no_such_link"'):
        arm.generalized_jacobian(q, "no_such_link")
    with pytest.raises(ValueError, match="base_orientation"):
        arm.frame_pose(q, "tool", base_orientation=[1.0, 1.0, 0.0, 0.0])


def test_a_task_runs_columns_are_arrays_and_its_task_metrics_are_reachable():
    results = spacearm.run("spatial-reach", set=SHORT)
    assert list(results) == ["NFTSMC-WNN", "NFTSMC", "PD", "NFTSMC-WNN (task space)"]
    run = results["NFTSMC"]
    names = [f"task_{a}" for a in ("x", "y", "z", "rx", "ry", "rz")]
    names += [f"task_d_{a}" for a in ("x", "y", "z", "rx", "ry", "rz")]
    names += ["task_ex", "task_ey", "task_ez", "task_erx", "task_ery", "task_erz"]
    names += ["task_sigma_min", "task_clock"]
    for name in names:
        assert isinstance(run.columns[name], np.ndarray) and run.columns[name].shape == run.t.shape
    # The recorded error is the frame's position against the reference's.
    p = np.column_stack([run.columns[f"task_{a}"] for a in "xyz"])
    p_d = np.column_stack([run.columns[f"task_d_{a}"] for a in "xyz"])
    e_p = np.column_stack([run.columns[f"task_e{a}"] for a in "xyz"])
    assert np.abs(p - p_d - e_p).max() < 1e-14
    # The task metrics, one value per run under summary.csv's names; the final errors are
    # those of the last recorded sample, and sigma_min is the least of the recorded values
    # (docs/SPEC.md §7.9).
    metrics = run.task_metrics
    assert list(metrics) == spacearm.TASK_METRICS
    e_o = np.column_stack([run.columns[f"task_er{a}"] for a in "xyz"])
    assert metrics["task_position_error"] == pytest.approx(np.linalg.norm(e_p[-1]), rel=1e-14)
    assert metrics["task_orientation_error"] == pytest.approx(np.linalg.norm(e_o[-1]), rel=1e-14)
    assert 0.0 < metrics["task_sigma_min"] == run.columns["task_sigma_min"].min()
    assert metrics["task_relative_speed"] is not None and metrics["base_attitude_excursion"] > 0.0
    # The recorded sigma_min: the smallest singular value of the plant's J* at the recorded
    # joints and base attitude.
    model = spacearm.model("spatial-reach")
    base_q = np.column_stack([run.columns[c] for c in ("base_qw", "base_qx", "base_qy", "base_qz")])
    for k in (0, len(run.t) // 2, len(run.t) - 1):
        j = model.generalized_jacobian(run.q[k], "tool", base_orientation=base_q[k])
        sigma = np.linalg.svd(j, compute_uv=False).min()
        assert run.columns["task_sigma_min"][k] == pytest.approx(sigma, rel=1e-12)
    # The summary's rows carry them, as summary.csv's do; a scenario without a task has none.
    rows = [r for r in results.summary() if r["label"] == "NFTSMC"]
    assert len(rows) == 7 and all(r[m] == metrics[m] for r in rows for m in spacearm.TASK_METRICS)
    joint_space = spacearm.run("spatial-case3", set=SHORT)
    assert all(r.task_metrics is None for r in joint_space.values())
    assert "task_position_error" not in joint_space.summary()[0]
    assert "task_x" not in joint_space["NFTSMC"].columns


def test_a_dict_with_an_initial_momentum_drifts_and_keeps_it():
    # docs/SPEC.md §7.7: `initial.h0` is the system's angular momentum (world axes, about the
    # centre of mass); the recorded L_* columns keep it and the linear momentum stays zero.
    scenario = spacearm.scenario("spatial-open-loop")
    h0 = [1.5, -4.0, 30.0]
    scenario["initial"]["h0"] = h0
    scenario["sim"]["duration"] = 1.0
    scenario["metrics"]["window"] = [0.5, 1.0]
    run = spacearm.run(scenario)["open-loop"]
    momentum = np.column_stack([run.columns[c] for c in ("L_x", "L_y", "L_z")])
    assert np.abs(momentum - np.array(h0)).max() < 1e-10 * np.linalg.norm(h0)
    for c in ("p_x", "p_y", "p_z"):
        assert np.abs(run.columns[c]).max() < 1e-10 * np.linalg.norm(h0)
    # The base turns by the drift (the same torques at zero momentum turn it far less).
    still = spacearm.run("spatial-open-loop", set=SHORT)["open-loop"]
    assert abs(run.columns["base_qz"][-1]) > 10 * abs(still.columns["base_qz"][-1])
    # A wrong length is refused with the key path.
    scenario["initial"]["h0"] = [1.0, 2.0]
    with pytest.raises(spacearm.ScenarioError, match="initial.h0"):
        spacearm.run(scenario)
