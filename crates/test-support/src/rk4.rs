//! A reference classic fourth-order Runge–Kutta step, written out here independently of the
//! simulator's integrator (`spacearm_sim::integrator`) so that tests can check that one against
//! it: `k1 = f(t, x)`, `k2 = f(t + h/2, x + h/2 k1)`, `k3 = f(t + h/2, x + h/2 k2)`,
//! `k4 = f(t + h, x + h k3)`, `x + h/6 (k1 + 2 k2 + 2 k3 + k4)`.

use core::ops::{Add, Mul};
use nalgebra::SVector;
use spacearm_model::{Dynamics, Vector, forward_dynamics};

/// One classic RK4 step of size `h` of `xdot = f(t, x)` from `(t, x)`.
pub fn rk4<X>(mut f: impl FnMut(f64, &X) -> X, t: f64, h: f64, x: &X) -> X
where
    X: Copy + Add<Output = X> + Mul<f64, Output = X>,
{
    let half = 0.5 * h;
    let k1 = f(t, x);
    let k2 = f(t + half, &(*x + k1 * half));
    let k3 = f(t + half, &(*x + k2 * half));
    let k4 = f(t + h, &(*x + k3 * h));
    *x + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0)
}

/// A point `(q, qdot)` of a second-order system's phase space, for [`rk4`].
#[derive(Clone, Copy, Debug)]
struct Phase<const S: usize>(SVector<f64, S>, SVector<f64, S>);

impl<const S: usize> Add for Phase<S> {
    type Output = Self;
    fn add(self, other: Self) -> Self {
        Phase(self.0 + other.0, self.1 + other.1)
    }
}

impl<const S: usize> Mul<f64> for Phase<S> {
    type Output = Self;
    fn mul(self, c: f64) -> Self {
        Phase(self.0 * c, self.1 * c)
    }
}

/// One classic RK4 step of size `h` of the second-order system `qddot = accel(t, q, qdot)`, in
/// place: [`rk4`] on `(q, qdot)`.
pub fn rk4_second_order<const S: usize>(
    mut accel: impl FnMut(f64, &SVector<f64, S>, &SVector<f64, S>) -> SVector<f64, S>, t: f64,
    h: f64, q: &mut SVector<f64, S>, qdot: &mut SVector<f64, S>,
) {
    let rate = |t: f64, x: &Phase<S>| Phase(x.1, accel(t, &x.0, &x.1));
    let Phase(q_next, qdot_next) = rk4(rate, t, h, &Phase(*q, *qdot));
    (*q, *qdot) = (q_next, qdot_next);
}

/// One RK4 step of size `h` of `D(q) qddot + H(q, qdot) qdot = tau` with `tau` held, in place
/// (the model's [`forward_dynamics`] at every stage; panics where it fails).
pub fn rk4_held<const N: usize>(
    model: &mut impl Dynamics<N>, q: &mut Vector<N>, qdot: &mut Vector<N>, tau: &Vector<N>, h: f64,
) {
    let accel = |_t: f64, q: &Vector<N>, v: &Vector<N>| {
        let mut a = Vector::<N>::zeros();
        forward_dynamics(&mut *model, q, v, tau, &mut a).expect("forward dynamics");
        a
    };
    rk4_second_order(accel, 0.0, h, q, qdot);
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    #[test]
    fn one_step_is_the_fourth_order_taylor_polynomial_of_an_exponential() {
        // xdot = x: one step multiplies by 1 + h + h²/2 + h³/6 + h⁴/24 exactly (up to rounding).
        let h = 0.1;
        let x = rk4(|_, x: &Vector2<f64>| *x, 0.0, h, &Vector2::new(1.0, -2.0));
        let taylor = 1.0 + h + h * h / 2.0 + h.powi(3) / 6.0 + h.powi(4) / 24.0;
        assert!((x[0] - taylor).abs() < 1e-15 && (x[1] + 2.0 * taylor).abs() < 1e-15);
    }

    #[test]
    fn it_is_simpsons_rule_on_a_quadrature() {
        // xdot = f(t): RK4 is Simpson's rule, exact for cubics.
        let f = |t: f64| Vector2::new(3.0 * t * t, 4.0 * t * t * t);
        let x = rk4(|t, _: &Vector2<f64>| f(t), 1.0, 0.5, &Vector2::zeros());
        let exact = Vector2::new(1.5f64.powi(3) - 1.0, 1.5f64.powi(4) - 1.0);
        assert!((x - exact).amax() < 1e-14, "{x} against {exact}");
    }

    #[test]
    fn the_global_error_of_an_oscillator_falls_with_the_fourth_power_of_the_step() {
        // qddot = -q from (1, 0): q(t) = cos t. Halving h divides the error at t = 1 by about 16.
        let error = |steps: u32| {
            let h = 1.0 / f64::from(steps);
            let (mut q, mut v) = (SVector::<f64, 1>::new(1.0), SVector::<f64, 1>::new(0.0));
            for k in 0..steps {
                rk4_second_order(|_, q, _| -q, f64::from(k) * h, h, &mut q, &mut v);
            }
            (q[0] - 1f64.cos()).abs()
        };
        let ratio = error(20) / error(40);
        assert!((14.0..18.0).contains(&ratio), "ratio {ratio}");
    }
}
