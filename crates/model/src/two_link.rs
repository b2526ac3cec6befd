//! The closed-form model of the paper's two-link robot (`N = 3`), docs/SPEC.md §1.

use crate::dynamics::Dynamics;
use crate::math::sin_cos;
use crate::params::ChainParams;
use crate::{Matrix, Vector};

/// Fixed-size fast path for a base plus two links, using docs/SPEC.md §1's constants `a1…a6`.
///
/// Agrees with [`crate::PlanarChain<3>`] to round-off (tested).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoLinkClosedForm {
    params: ChainParams<3>,
    a: [f64; 6],
}

impl TwoLinkClosedForm {
    /// Precomputes `a1…a6` from the parameters.
    pub fn new(params: ChainParams<3>) -> Self {
        let [m0, m1, m2] = *params.masses();
        let [i0, i1, i2] = *params.inertias();
        let [l0, l1, _] = *params.lengths();
        let [_, lc1, lc2] = *params.com_offsets();
        let m = m0 + m1 + m2;
        let a = [
            i0 + m0 * (m1 + m2) * l0 * l0 / m,
            i1 + (m0 * m1 * lc1 * lc1 + m0 * m2 * l1 * l1 + m1 * m2 * (l1 - lc1) * (l1 - lc1)) / m,
            i2 + (m0 + m1) * m2 * lc2 * lc2 / m,
            m0 * l0 * (m1 * lc1 + m2 * l1) / m,
            m0 * m2 * l0 * lc2 / m,
            m2 * lc2 * (m0 * l1 + m1 * (l1 - lc1)) / m,
        ];
        Self { params, a }
    }

    /// The physical parameters.
    pub fn params(&self) -> &ChainParams<3> {
        &self.params
    }

    /// The constants `[a1, …, a6]` of docs/SPEC.md §1 (kg·m²).
    pub fn constants(&self) -> &[f64; 6] {
        &self.a
    }

    fn fill_mass(&self, c1: f64, c2: f64, c12: f64, d: &mut Matrix<3>) {
        let [a1, a2, a3, a4, a5, a6] = self.a;
        let d00 = a1 + a2 + a3 + 2.0 * (a4 * c1 + a5 * c12 + a6 * c2);
        let d01 = a2 + a3 + a4 * c1 + a5 * c12 + 2.0 * a6 * c2;
        let d02 = a3 + a5 * c12 + a6 * c2;
        let d11 = a2 + a3 + 2.0 * a6 * c2;
        let d12 = a3 + a6 * c2;
        *d = Matrix::<3>::new(d00, d01, d02, d01, d11, d12, d02, d12, a3);
    }

    fn fill_coriolis(&self, s1: f64, s2: f64, s12: f64, qd: &Vector<3>, h: &mut Matrix<3>) {
        let [_, _, _, a4, a5, a6] = self.a;
        let (qd0, qd1, qd2) = (qd[0], qd[1], qd[2]);
        let big_a = a4 * s1 + a5 * s12;
        let big_b = a5 * s12 + a6 * s2;
        let c = a6 * s2;
        *h = Matrix::<3>::new(
            -big_a * qd1 - big_b * qd2,
            -big_a * (qd0 + qd1) - big_b * qd2,
            -big_b * (qd0 + qd1 + qd2),
            big_a * qd0 - c * qd2,
            -c * qd2,
            -c * (qd0 + qd1 + qd2),
            big_b * qd0 + c * qd1,
            c * (qd0 + qd1),
            0.0,
        );
    }
}

/// `(sin, cos)` of `q1`, `q2` and `q1 + q2`: two `sin_cos` calls, the third pair by the angle
/// addition formulas (round-off level, like `sin_cos(q1 + q2)` itself, whose argument is rounded).
#[inline]
fn joint_trig(q: &Vector<3>) -> [(f64, f64); 3] {
    let (s1, c1) = sin_cos(q[1]);
    let (s2, c2) = sin_cos(q[2]);
    [(s1, c1), (s2, c2), (s1 * c2 + c1 * s2, c1 * c2 - s1 * s2)]
}

impl Dynamics<3> for TwoLinkClosedForm {
    // All three entry points use the same `joint_trig`, so that the separate matrices equal the
    // fused ones bit for bit (tested). Alone, three `cos` (or `sin`) calls would be ~10% cheaper.
    fn mass_matrix(&mut self, q: &Vector<3>, d: &mut Matrix<3>) {
        let [(_, c1), (_, c2), (_, c12)] = joint_trig(q);
        self.fill_mass(c1, c2, c12, d);
    }

    fn coriolis_matrix(&mut self, q: &Vector<3>, qdot: &Vector<3>, h: &mut Matrix<3>) {
        let [(s1, _), (s2, _), (s12, _)] = joint_trig(q);
        self.fill_coriolis(s1, s2, s12, qdot, h);
    }

    fn mass_and_coriolis(
        &mut self, q: &Vector<3>, qdot: &Vector<3>, d: &mut Matrix<3>, h: &mut Matrix<3>,
    ) {
        let [(s1, c1), (s2, c2), (s12, c12)] = joint_trig(q);
        self.fill_mass(c1, c2, c12, d);
        self.fill_coriolis(s1, s2, s12, qdot, h);
    }
}
