//! The full floating system's entry points and their inputs: a state whose joint count differs
//! from the model's is a programming error (a panic that names both counts), and a non-finite
//! state is refused with the index and value of the first bad entry, before any dynamics run.

use crate::spatial_support::paper_model;
use nalgebra::SVector;
use spacearm_model::ModelError;
use spacearm_model::spatial::{Efforts, FloatingState, SpatialData, forward_dynamics_full};

#[test]
#[should_panic(expected = "state has 3 joint coordinates, the model 2")]
fn a_state_of_another_size_is_a_programming_error() {
    let model = paper_model();
    let state = FloatingState::<3>::at_rest(SVector::zeros());
    let _ = forward_dynamics_full(
        &model,
        &mut SpatialData::new(),
        &state,
        &Efforts::joints(SVector::zeros()),
    );
}

#[test]
fn a_non_finite_state_is_refused_with_its_index() {
    let model = paper_model();
    let efforts = Efforts::joints(SVector::<f64, 2>::from([0.5, -0.2]));
    let mut state = FloatingState::<2>::at_rest(SVector::<f64, 2>::from([0.3, -0.4]));
    assert!(forward_dynamics_full(&model, &mut SpatialData::new(), &state, &efforts).is_ok());
    // Order: position (0-2), orientation (3-6), q (7-8), linear (9-11) and angular velocity
    // (12-14), qdot (15-16).
    state.linear_velocity[1] = f64::NAN;
    let err = forward_dynamics_full(&model, &mut SpatialData::new(), &state, &efforts).unwrap_err();
    assert!(
        matches!(err, ModelError::NonFiniteInput { index: 10, value } if value.is_nan()),
        "{err:?}"
    );
    state.linear_velocity[1] = 0.0;
    state.qdot[1] = f64::INFINITY;
    let err = forward_dynamics_full(&model, &mut SpatialData::new(), &state, &efforts).unwrap_err();
    assert!(
        matches!(err, ModelError::NonFiniteInput { index: 16, value } if value == f64::INFINITY),
        "{err:?}"
    );
}
