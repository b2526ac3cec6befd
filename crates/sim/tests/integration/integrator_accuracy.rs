//! The integrators converge as they should on a smooth open-loop run (docs/SPEC.md §4).
//!
//! The torque is held over each control period (zero-order hold), but no step ever crosses a
//! sample instant (`Tc` is a whole multiple of `dt`), so on each interval the right-hand side
//! is smooth and RK4's global error must fall as `dt^4`.

use crate::common::{distance, open_loop_final};
use spacearm_sim::{DopriSettings, Integrator};

#[test]
fn rk4_global_error_falls_with_dt_to_the_fourth() {
    let (duration, tc) = (2.0, 0.04);
    let reference = open_loop_final(duration, tc / 256.0, tc, Integrator::Rk4).unwrap();
    let mut points = Vec::new();
    for divisions in [1u32, 2, 4, 8] {
        let dt = tc / divisions as f64;
        let x = open_loop_final(duration, dt, tc, Integrator::Rk4).unwrap();
        let err = distance(&x, &reference);
        points.push((dt.ln(), err.ln()));
    }
    // Least-squares slope of log(error) against log(dt).
    let n = points.len() as f64;
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), &(x, y)| (a + x, b + y));
    let (mx, my) = (sx / n, sy / n);
    let num: f64 = points.iter().map(|&(x, y)| (x - mx) * (y - my)).sum();
    let den: f64 = points.iter().map(|&(x, _)| (x - mx) * (x - mx)).sum();
    let slope = num / den;
    assert!(
        (slope - 4.0).abs() < 0.25,
        "RK4 slope {slope}, points {points:?}"
    );
}

#[test]
fn dopri5_agrees_with_a_fine_rk4_reference_to_its_tolerance() {
    let (duration, tc) = (2.0, 0.04);
    let reference = open_loop_final(duration, tc / 256.0, tc, Integrator::Rk4).unwrap();
    for tol in [1e-6, 1e-9] {
        let settings = DopriSettings {
            rtol: tol,
            atol: tol,
            ..DopriSettings::default()
        };
        let x = open_loop_final(duration, tc, tc, Integrator::Dopri5(settings)).unwrap();
        let err = distance(&x, &reference);
        assert!(err < 20.0 * tol, "tolerance {tol}: error {err}");
    }
}
