"""Spatial robots from Python: the spatial presets, a URDF scenario file, the base columns."""

from __future__ import annotations

from pathlib import Path

import numpy as np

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
