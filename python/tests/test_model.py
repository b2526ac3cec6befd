"""spacearm.model: the plant and the nominal model on numpy arrays."""

from __future__ import annotations

import numpy as np
import pytest

import spacearm

Q = np.array([0.3, -1.2, 0.7])
QDOT = np.array([0.5, -0.3, 1.1])
TAU = np.array([3.0, -1.0, 0.5])


def test_mass_matrix_is_symmetric_positive_definite():
    plant = spacearm.model("case3")
    assert plant.n == 3 and not plant.nominal
    d = plant.mass_matrix(Q)
    assert d.shape == (3, 3)
    assert np.array_equal(d, d.T)
    assert np.all(np.linalg.eigvalsh(d) > 0)


def test_forward_dynamics_solves_the_equation_of_motion():
    plant = spacearm.model("case3")
    qddot = plant.forward_dynamics(Q, QDOT, TAU)
    d, h = plant.mass_and_coriolis(Q, QDOT)
    assert np.array_equal(d, plant.mass_matrix(Q))
    assert np.array_equal(h, plant.coriolis_matrix(Q, QDOT))
    assert np.allclose(d @ qddot + h @ QDOT, TAU, rtol=0, atol=1e-12)
    # Lists work as well as arrays.
    assert np.array_equal(plant.forward_dynamics(list(Q), list(QDOT), list(TAU)), qddot)


def test_nominal_model_is_kappa_times_the_plant_in_case3():
    plant = spacearm.model("case3")
    nominal = spacearm.model("case3", nominal=True)
    assert nominal.nominal and nominal.kappa == 0.8
    assert np.allclose(nominal.mass_matrix(Q), 0.8 * plant.mass_matrix(Q), rtol=1e-15, atol=0)
    exact = spacearm.model("case3", set={"nominal.kappa": 1.0}, nominal=True)
    assert np.array_equal(exact.mass_matrix(Q), plant.mass_matrix(Q))


def test_any_size():
    s = {
        "name": "chain5",
        "robot": {
            "masses": [40.0, 4.0, 3.0, 2.0, 1.0],
            "inertias": [16.67, 1.5, 1.5, 0.8, 0.3],
            "lengths": [1.0, 1.0, 1.0, 0.8, 0.5],
            "com_offsets": [0.0, 0.5, 0.5, 0.4, 0.25],
        },
        "reference": {
            "kind": "custom",
            "coordinates": [
                {"kind": "exponentials", "constant": 0.1 * i, "terms": [{"c": -0.3, "lambda": 1.0}]}
                for i in range(5)
            ],
        },
        "initial": {"q": 0.5},
        "sim": {"duration": 0.1},
        "controllers": [{"kind": "computed_torque_pd"}],
    }
    m = spacearm.model(s)
    assert m.n == 5
    assert m.mass_matrix(np.zeros(5)).shape == (5, 5)
    run = next(iter(spacearm.run(s).values()))
    assert run.q.shape[1] == 5


def test_wrong_lengths_and_bad_states():
    plant = spacearm.model("case3")
    with pytest.raises(ValueError, match="3 values"):
        plant.mass_matrix([0.0, 1.0])
    with pytest.raises(ValueError, match="not finite|non-finite"):
        plant.forward_dynamics([np.nan, 0, 0], QDOT, TAU)
