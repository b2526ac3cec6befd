//! Reference trajectories with analytic first and second derivatives (docs/SPEC.md §2).
//!
//! One [`Trajectory`] per coordinate; a [`Reference`] holds one per coordinate and evaluates
//! `q_d`, `qdot_d`, `qddot_d` without allocating. The default is the paper's trajectory
//! ([`Reference::paper`]).

use crate::error::InputError;
use crate::numbers::echo_number;
use crate::values::finite;
use serde::{Deserialize, Serialize};
use spacearm_model::Vector;
use spacearm_model::math::{exp, sin_cos};

/// A value with its first and second time derivatives: `(x, xdot, xddot)`.
pub type Jet = (f64, f64, f64);

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// One harmonic `sin * sin(omega t) + cos * cos(omega t)`.
///
/// In TOML: `{ omega = 1.3, sin = 3.0 }` is `3 sin(1.3 t)`; `{ omega = 0.7, cos = 2.0 }` is
/// `2 cos(0.7 t)`. Any phase is a combination of the two coefficients.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sinusoid {
    /// Angular frequency `omega` (rad/s).
    pub omega: f64,
    /// Coefficient of `sin(omega t)` (units of the signal).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub sin: f64,
    /// Coefficient of `cos(omega t)` (units of the signal).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub cos: f64,
}

impl Sinusoid {
    /// `a sin(omega t)`.
    pub fn sin(amplitude: f64, omega: f64) -> Self {
        Self {
            omega,
            sin: amplitude,
            cos: 0.0,
        }
    }

    /// `a cos(omega t)`.
    pub fn cos(amplitude: f64, omega: f64) -> Self {
        Self {
            omega,
            sin: 0.0,
            cos: amplitude,
        }
    }

    #[inline]
    fn jet(&self, t: f64) -> Jet {
        let (s, c) = sin_cos(self.omega * t);
        let w = self.omega;
        let x = self.sin * s + self.cos * c;
        let xd = w * (self.sin * c - self.cos * s);
        (x, xd, -w * w * x)
    }

    fn validate(&self, path: &str) -> Result<(), InputError> {
        finite(self.omega, &format!("{path}.omega"))?;
        finite(self.sin, &format!("{path}.sin"))?;
        finite(self.cos, &format!("{path}.cos"))?;
        Ok(())
    }
}

/// A constant plus a sum of harmonics: `offset + sum_k (a_k sin(w_k t) + b_k cos(w_k t))`.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SinusoidSum {
    /// Constant part (units of the signal).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub offset: f64,
    /// The harmonics.
    #[serde(default)]
    pub terms: Vec<Sinusoid>,
}

impl SinusoidSum {
    /// A sum with the given offset and terms.
    pub fn new(offset: f64, terms: Vec<Sinusoid>) -> Self {
        Self { offset, terms }
    }

    /// The value at `t` (s).
    #[inline]
    pub fn value(&self, t: f64) -> f64 {
        self.offset
            + self
                .terms
                .iter()
                .map(|h| {
                    let (s, c) = sin_cos(h.omega * t);
                    h.sin * s + h.cos * c
                })
                .sum::<f64>()
    }

    /// Value and first two derivatives at `t` (s).
    pub fn jet(&self, t: f64) -> Jet {
        let mut out = (self.offset, 0.0, 0.0);
        for h in &self.terms {
            let (x, xd, xdd) = h.jet(t);
            out.0 += x;
            out.1 += xd;
            out.2 += xdd;
        }
        out
    }

    /// Checks every number is finite; `path` names this sum for errors.
    pub fn validate(&self, path: &str) -> Result<(), InputError> {
        finite(self.offset, &format!("{path}.offset"))?;
        for (k, h) in self.terms.iter().enumerate() {
            h.validate(&format!("{path}.terms[{k}]"))?;
        }
        Ok(())
    }
}

/// One decaying exponential `c e^(-lambda t)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExpTerm {
    /// Coefficient `c` (rad).
    pub c: f64,
    /// Rate `lambda` (1/s); positive decays.
    pub lambda: f64,
}

/// One segment of a [`Trajectory::Piecewise`]: from `start` (s) on, `trajectory` evaluated at the
/// local time `t - start`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Piece {
    /// Time the segment begins (s); the first piece starts at 0, starts strictly increase.
    pub start: f64,
    /// The segment's trajectory, in local time `t - start`.
    pub trajectory: Trajectory,
}

/// A scalar reference trajectory with analytic derivatives (rad, rad/s, rad/s²).
///
/// TOML forms (`kind` selects the variant):
///
/// ```toml
/// { kind = "constant", value = 0.5 }
/// { kind = "exponentials", constant = 1.25, terms = [{ c = -1.4, lambda = 1.0 }, { c = 0.35, lambda = 4.0 }] }
/// { kind = "sinusoids", offset = 0.1, terms = [{ omega = 1.0, sin = 0.2 }] }
/// { kind = "polynomial", coefficients = [0.0, 0.0, 0.3, -0.1] }   # 0.3 t^2 - 0.1 t^3
/// { kind = "piecewise", pieces = [{ start = 0.0, trajectory = { kind = "constant", value = 0.0 } }, ...] }
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Trajectory {
    /// `q_d(t) = value`.
    Constant {
        /// The constant (rad).
        value: f64,
    },
    /// `q_d(t) = constant + sum_k c_k e^(-lambda_k t)` (the paper's form, docs/SPEC.md §2).
    Exponentials {
        /// The constant part (rad): the limit for positive rates.
        constant: f64,
        /// The exponential terms.
        #[serde(default)]
        terms: Vec<ExpTerm>,
    },
    /// `q_d(t) = offset + sum_k (a_k sin(w_k t) + b_k cos(w_k t))`.
    Sinusoids(SinusoidSum),
    /// `q_d(t) = sum_k coefficients[k] t^k`.
    Polynomial {
        /// Coefficients in increasing powers of t (rad/s^k).
        coefficients: Vec<f64>,
    },
    /// Segments, each from its `start` time on, each in its own local time.
    Piecewise {
        /// The segments, in increasing `start` order; the first starts at 0.
        pieces: Vec<Piece>,
    },
}

/// `e^x` values already computed for one evaluation of a [`Reference`], keyed by their argument:
/// coordinates that decay at the same rates (the paper's three share `e^-t` and `e^-4t`) then
/// pay for each exponential once. A pure memo, so every value is the one `exp` would give.
#[derive(Clone, Copy, Debug, Default)]
struct ExpMemo {
    args: [f64; ExpMemo::CAPACITY],
    values: [f64; ExpMemo::CAPACITY],
    len: usize,
}

impl ExpMemo {
    /// Distinct arguments remembered; later ones are computed every time.
    const CAPACITY: usize = 4;

    #[inline]
    fn exp(&mut self, x: f64) -> f64 {
        if let Some(k) = self.args[..self.len].iter().position(|&a| a == x) {
            return self.values[k];
        }
        let value = exp(x);
        if self.len < Self::CAPACITY {
            self.args[self.len] = x;
            self.values[self.len] = value;
            self.len += 1;
        }
        value
    }
}

impl Trajectory {
    /// Value, first and second derivative at time `t` (s). Allocation-free.
    pub fn jet(&self, t: f64) -> Jet {
        self.jet_with(t, &mut ExpMemo::default())
    }

    /// [`Trajectory::jet`], taking exponentials from (and adding them to) `memo`.
    fn jet_with(&self, t: f64, memo: &mut ExpMemo) -> Jet {
        match self {
            Trajectory::Constant { value } => (*value, 0.0, 0.0),
            Trajectory::Exponentials { constant, terms } => {
                let mut out = (*constant, 0.0, 0.0);
                for term in terms {
                    let x = term.c * memo.exp(-term.lambda * t);
                    out.0 += x;
                    out.1 -= term.lambda * x;
                    out.2 += term.lambda * term.lambda * x;
                }
                out
            }
            Trajectory::Sinusoids(sum) => sum.jet(t),
            Trajectory::Polynomial { coefficients } => {
                // Horner for p, p', p'' together.
                let (mut p, mut dp, mut ddp) = (0.0, 0.0, 0.0);
                for &c in coefficients.iter().rev() {
                    ddp = ddp * t + 2.0 * dp;
                    dp = dp * t + p;
                    p = p * t + c;
                }
                (p, dp, ddp)
            }
            Trajectory::Piecewise { pieces } => {
                let index = pieces
                    .iter()
                    .rposition(|piece| piece.start <= t)
                    .unwrap_or(0);
                match pieces.get(index) {
                    Some(piece) => piece.trajectory.jet_with(t - piece.start, memo),
                    None => (0.0, 0.0, 0.0),
                }
            }
        }
    }

    /// Checks the trajectory: finite numbers, piecewise starts at 0 and strictly increasing.
    pub fn validate(&self, path: &str) -> Result<(), InputError> {
        match self {
            Trajectory::Constant { value } => {
                finite(*value, &format!("{path}.value"))?;
            }
            Trajectory::Exponentials { constant, terms } => {
                finite(*constant, &format!("{path}.constant"))?;
                for (k, term) in terms.iter().enumerate() {
                    finite(term.c, &format!("{path}.terms[{k}].c"))?;
                    finite(term.lambda, &format!("{path}.terms[{k}].lambda"))?;
                }
            }
            Trajectory::Sinusoids(sum) => sum.validate(path)?,
            Trajectory::Polynomial { coefficients } => {
                for (k, &c) in coefficients.iter().enumerate() {
                    finite(c, &format!("{path}.coefficients[{k}]"))?;
                }
            }
            Trajectory::Piecewise { pieces } => {
                if pieces.is_empty() {
                    return Err(InputError::invalid(
                        format!("{path}.pieces"),
                        "[]",
                        "at least one piece",
                    ));
                }
                let mut previous = f64::NEG_INFINITY;
                for (k, piece) in pieces.iter().enumerate() {
                    let at = format!("{path}.pieces[{k}]");
                    finite(piece.start, &format!("{at}.start"))?;
                    if k == 0 && piece.start != 0.0 {
                        return Err(InputError::invalid(
                            format!("{at}.start"),
                            echo_number(piece.start),
                            "0 (the first piece starts the run)",
                        ));
                    }
                    if piece.start <= previous {
                        return Err(InputError::invalid(
                            format!("{at}.start"),
                            echo_number(piece.start),
                            format!("a start after the previous piece's ({previous})"),
                        ));
                    }
                    previous = piece.start;
                    piece.trajectory.validate(&format!("{at}.trajectory"))?;
                }
            }
        }
        Ok(())
    }

    /// `constant + sum c_k e^(-lambda_k t)` from `(c, lambda)` pairs.
    pub fn exponentials(constant: f64, terms: &[(f64, f64)]) -> Self {
        Trajectory::Exponentials {
            constant,
            terms: terms
                .iter()
                .map(|&(c, lambda)| ExpTerm { c, lambda })
                .collect(),
        }
    }
}

/// Something that gives the reference `q_d`, `qdot_d`, `qddot_d` at any time.
pub trait ReferenceSignal<const N: usize> {
    /// Writes the reference at `t` (s) into the three buffers (rad, rad/s, rad/s²).
    fn evaluate(
        &self, t: f64, q_d: &mut Vector<N>, qdot_d: &mut Vector<N>, qddot_d: &mut Vector<N>,
    );
}

/// One trajectory per coordinate. Evaluation writes only the first `N` coordinates and never
/// allocates; a `Reference` built by scenario validation has exactly `N` entries.
#[derive(Clone, Debug, PartialEq)]
pub struct Reference {
    coordinates: Vec<Trajectory>,
}

impl Reference {
    /// A reference from one trajectory per coordinate (base first).
    pub fn new(coordinates: Vec<Trajectory>) -> Self {
        Self { coordinates }
    }

    /// The trajectories, base first.
    pub fn coordinates(&self) -> &[Trajectory] {
        &self.coordinates
    }

    /// The paper's trajectory in its default, literal reading (docs/SPEC.md §2, [`PaperReading`]).
    pub fn paper() -> Self {
        Self::new(paper_trajectories(PaperReading::default()))
    }
}

/// Which reading of the paper's desired trajectory: its extracted text lost minus signs, and two
/// readings restore them differently (docs/SPEC.md §2). `q_d0 = 5/4 - 7/5 e^-t + 7/20 e^-4t` in both.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PaperReading {
    /// The default: restores only the signs the text visibly lost,
    /// `q_d1 = 27/20 + e^-t + 1/4 e^-4t`, `q_d2 = 11/20 + e^-t - 1/4 e^-4t`, so
    /// `qdot_d(0) = [0, -2, 0]`. With the exact model each coordinate's closed loop is decoupled,
    /// and this reading orders Case 1's NFTSMC convergence times as the paper's Table 2 does.
    #[default]
    Literal,
    /// The earlier reading that zeroes every initial reference velocity:
    /// `q_d1 = 27/20 - e^-t + 1/4 e^-4t`, `q_d2 = -11/20 + e^-t - 1/4 e^-4t`.
    ZeroVelocity,
}

impl PaperReading {
    /// Both readings, the default first.
    pub const ALL: [PaperReading; 2] = [PaperReading::Literal, PaperReading::ZeroVelocity];

    /// The name in scenario files (`reference.reading`).
    pub const fn name(self) -> &'static str {
        match self {
            PaperReading::Literal => "literal",
            PaperReading::ZeroVelocity => "zero_velocity",
        }
    }
}

/// The paper's three trajectories under `reading` (see [`PaperReading`]).
pub fn paper_trajectories(reading: PaperReading) -> Vec<Trajectory> {
    let base = Trajectory::exponentials(5.0 / 4.0, &[(-7.0 / 5.0, 1.0), (7.0 / 20.0, 4.0)]);
    match reading {
        PaperReading::Literal => vec![
            base,
            Trajectory::exponentials(27.0 / 20.0, &[(1.0, 1.0), (1.0 / 4.0, 4.0)]),
            Trajectory::exponentials(11.0 / 20.0, &[(1.0, 1.0), (-1.0 / 4.0, 4.0)]),
        ],
        PaperReading::ZeroVelocity => vec![
            base,
            Trajectory::exponentials(27.0 / 20.0, &[(-1.0, 1.0), (1.0 / 4.0, 4.0)]),
            Trajectory::exponentials(-11.0 / 20.0, &[(1.0, 1.0), (-1.0 / 4.0, 4.0)]),
        ],
    }
}

impl<const N: usize> ReferenceSignal<N> for Reference {
    fn evaluate(
        &self, t: f64, q_d: &mut Vector<N>, qdot_d: &mut Vector<N>, qddot_d: &mut Vector<N>,
    ) {
        let mut memo = ExpMemo::default();
        for (i, trajectory) in self.coordinates.iter().take(N).enumerate() {
            let (x, xd, xdd) = trajectory.jet_with(t, &mut memo);
            q_d[i] = x;
            qdot_d[i] = xd;
            qddot_d[i] = xdd;
        }
    }
}

impl<const N: usize, F: Fn(f64) -> [Jet; N]> ReferenceSignal<N> for F {
    fn evaluate(
        &self, t: f64, q_d: &mut Vector<N>, qdot_d: &mut Vector<N>, qddot_d: &mut Vector<N>,
    ) {
        for (i, (x, xd, xdd)) in self(t).into_iter().enumerate() {
            q_d[i] = x;
            qdot_d[i] = xd;
            qddot_d[i] = xdd;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Central differences of the value and the first derivative agree with the analytic ones.
    fn check_derivatives(tr: &Trajectory, t: f64) {
        let h = 1e-5;
        let (x, xd, xdd) = tr.jet(t);
        let (xp, xdp, _) = tr.jet(t + h);
        let (xm, xdm, _) = tr.jet(t - h);
        let scale = 1.0 + x.abs() + xd.abs() + xdd.abs();
        assert!(
            ((xp - xm) / (2.0 * h) - xd).abs() < 1e-7 * scale,
            "{tr:?} at {t}"
        );
        assert!(
            ((xdp - xdm) / (2.0 * h) - xdd).abs() < 1e-7 * scale,
            "{tr:?} at {t}"
        );
    }

    #[test]
    fn paper_readings_start_where_spec_says() {
        // docs/SPEC.md §2: q_d(0) = [0.2, 2.6, 1.3], qdot_d(0) = [0, -2, 0] (literal); the zero-velocity
        // reading starts at [0.2, 0.6, 0.2] at rest.
        for (reading, q0, qd0) in [
            (PaperReading::Literal, [0.2, 2.6, 1.3], [0.0, -2.0, 0.0]),
            (PaperReading::ZeroVelocity, [0.2, 0.6, 0.2], [0.0, 0.0, 0.0]),
        ] {
            let r = Reference::new(paper_trajectories(reading));
            let (mut q, mut qd, mut qdd) = (Vector::<3>::zeros(), Vector::zeros(), Vector::zeros());
            r.evaluate(0.0, &mut q, &mut qd, &mut qdd);
            for i in 0..3 {
                assert!(
                    (q[i] - q0[i]).abs() < 1e-15,
                    "{reading:?} q_d{i}(0) = {}",
                    q[i]
                );
                assert!(
                    (qd[i] - qd0[i]).abs() < 1e-15,
                    "{reading:?} qdot_d{i}(0) = {}",
                    qd[i]
                );
            }
        }
        let r = Reference::paper();
        for tr in r.coordinates() {
            for t in [0.3, 1.0, 4.0] {
                check_derivatives(tr, t);
            }
        }
    }

    #[test]
    fn shared_exponentials_give_the_per_coordinate_jets_bit_for_bit() {
        // Six distinct rates (more than the memo holds), repeated across coordinates, and a
        // piecewise coordinate whose local time differs from the others'.
        let rates =
            |k: f64| Trajectory::exponentials(0.1 * k, &[(1.0, 1.0), (-0.5, 4.0), (0.25, 0.5 * k)]);
        let coordinates = vec![
            rates(1.0),
            rates(2.0),
            rates(3.0),
            Trajectory::Piecewise {
                pieces: vec![
                    Piece {
                        start: 0.0,
                        trajectory: rates(4.0),
                    },
                    Piece {
                        start: 0.7,
                        trajectory: rates(1.0),
                    },
                ],
            },
            rates(6.0),
        ];
        let reference = Reference::new(coordinates.clone());
        let (mut q, mut qd, mut qdd) = (Vector::<5>::zeros(), Vector::zeros(), Vector::zeros());
        for t in [0.0, 0.3, 0.7, 1.25, 19.9999] {
            reference.evaluate(t, &mut q, &mut qd, &mut qdd);
            for (i, tr) in coordinates.iter().enumerate() {
                assert_eq!(
                    (q[i], qd[i], qdd[i]),
                    tr.jet(t),
                    "coordinate {i} at t = {t}"
                );
            }
        }
        // And the memo itself: repeated arguments hit, new ones beyond capacity still compute.
        let mut memo = ExpMemo::default();
        for x in [-1.0, -4.0, -1.0, -0.5, -2.0, -3.0, -7.0, -4.0, -7.0] {
            assert_eq!(memo.exp(x), f64::exp(x));
        }
        assert_eq!(memo.len, ExpMemo::CAPACITY);
    }

    #[test]
    fn every_kind_has_consistent_derivatives() {
        let kinds = [
            Trajectory::Constant { value: 0.3 },
            Trajectory::Sinusoids(SinusoidSum::new(
                0.2,
                vec![Sinusoid::sin(0.5, 1.3), Sinusoid::cos(-0.2, 2.0)],
            )),
            Trajectory::Polynomial {
                coefficients: vec![0.1, -0.2, 0.3, -0.05],
            },
            Trajectory::Piecewise {
                pieces: vec![
                    Piece {
                        start: 0.0,
                        trajectory: Trajectory::Constant { value: 1.0 },
                    },
                    Piece {
                        start: 2.0,
                        trajectory: Trajectory::Polynomial {
                            coefficients: vec![1.0, 0.0, 0.5],
                        },
                    },
                ],
            },
        ];
        for tr in &kinds {
            tr.validate("reference").unwrap();
            for t in [0.5, 1.7, 3.1] {
                check_derivatives(tr, t);
            }
        }
        // Piecewise evaluates each piece in local time.
        let (x, xd, xdd) = kinds[3].jet(3.0);
        assert_eq!((x, xd, xdd), (1.5, 1.0, 1.0));
    }

    #[test]
    fn piecewise_rules_are_checked() {
        let bad = Trajectory::Piecewise {
            pieces: vec![
                Piece {
                    start: 0.0,
                    trajectory: Trajectory::Constant { value: 1.0 },
                },
                Piece {
                    start: 0.0,
                    trajectory: Trajectory::Constant { value: 2.0 },
                },
            ],
        };
        let err = bad.validate("reference.coordinates[1]").unwrap_err();
        assert_eq!(err.path, "reference.coordinates[1].pieces[1].start");
    }

    #[test]
    fn every_kind_has_its_value_by_hand() {
        // 0.5 sin(2t) - 0.2 cos(2t) + 0.1 at t = 0.25: its jet, and the plain value.
        let sum = SinusoidSum::new(0.1, vec![Sinusoid::sin(0.5, 2.0), Sinusoid::cos(-0.2, 2.0)]);
        let (s, c) = (0.5f64.sin(), 0.5f64.cos());
        let (x, xd, xdd) = sum.jet(0.25);
        assert!((x - (0.1 + 0.5 * s - 0.2 * c)).abs() < 1e-15);
        assert!((xd - 2.0 * (0.5 * c + 0.2 * s)).abs() < 1e-15);
        assert!((xdd + 4.0 * (0.5 * s - 0.2 * c)).abs() < 1e-15);
        assert!((sum.value(0.25) - x).abs() < 1e-15);
        // 2 - 3 e^(-0.5 t) at t = 2: value, rate 1.5 e^(-1), acceleration -0.75 e^(-1).
        let e = (-1.0f64).exp();
        let (x, xd, xdd) = Trajectory::exponentials(2.0, &[(-3.0, 0.5)]).jet(2.0);
        assert!((x - (2.0 - 3.0 * e)).abs() < 1e-15);
        assert!((xd - 1.5 * e).abs() < 1e-15);
        assert!((xdd + 0.75 * e).abs() < 1e-15);
        // 1 - 2t + 3t^3 at t = 2: 21, p' = -2 + 9t^2 = 34, p'' = 18t = 36.
        let cubic = Trajectory::Polynomial {
            coefficients: vec![1.0, -2.0, 0.0, 3.0],
        };
        assert_eq!(cubic.jet(2.0), (21.0, 34.0, 36.0));
        assert_eq!(
            Trajectory::Constant { value: -0.4 }.jet(9.0),
            (-0.4, 0.0, 0.0)
        );
    }

    #[test]
    fn a_piece_starts_at_its_own_start_and_the_first_covers_earlier_times() {
        let ramp = |slope: f64| Trajectory::Polynomial {
            coefficients: vec![0.0, slope],
        };
        let pieces = Trajectory::Piecewise {
            pieces: vec![
                Piece {
                    start: 0.0,
                    trajectory: ramp(1.0),
                },
                Piece {
                    start: 1.0,
                    trajectory: ramp(-2.0),
                },
            ],
        };
        assert_eq!(pieces.jet(1.0), (0.0, -2.0, 0.0));
        assert_eq!(pieces.jet(1.5), (-1.0, -2.0, 0.0));
        assert_eq!(pieces.jet(0.5), (0.5, 1.0, 0.0));
        assert_eq!(pieces.jet(-0.5), (-0.5, 1.0, 0.0));
    }

    #[test]
    fn validation_names_the_key_of_every_bad_number() {
        let nan = f64::NAN;
        let sinusoid = |omega, sin, cos| {
            Trajectory::Sinusoids(SinusoidSum::new(0.0, vec![Sinusoid { omega, sin, cos }]))
        };
        let piece = |start: f64, trajectory| Piece { start, trajectory };
        let constant = |value| Trajectory::Constant { value };
        for (trajectory, path) in [
            (constant(nan), "r.value"),
            (Trajectory::exponentials(nan, &[]), "r.constant"),
            (
                Trajectory::exponentials(0.0, &[(1.0, 1.0), (f64::INFINITY, 1.0)]),
                "r.terms[1].c",
            ),
            (
                Trajectory::exponentials(0.0, &[(1.0, nan)]),
                "r.terms[0].lambda",
            ),
            (
                Trajectory::Sinusoids(SinusoidSum::new(nan, vec![])),
                "r.offset",
            ),
            (sinusoid(nan, 1.0, 1.0), "r.terms[0].omega"),
            (sinusoid(1.0, nan, 1.0), "r.terms[0].sin"),
            (sinusoid(1.0, 1.0, nan), "r.terms[0].cos"),
            (
                Trajectory::Polynomial {
                    coefficients: vec![0.0, 1.0, nan],
                },
                "r.coefficients[2]",
            ),
            (Trajectory::Piecewise { pieces: vec![] }, "r.pieces"),
            (
                Trajectory::Piecewise {
                    pieces: vec![piece(0.5, constant(1.0))],
                },
                "r.pieces[0].start",
            ),
            (
                Trajectory::Piecewise {
                    pieces: vec![piece(0.0, constant(1.0)), piece(nan, constant(1.0))],
                },
                "r.pieces[1].start",
            ),
            (
                Trajectory::Piecewise {
                    pieces: vec![
                        piece(0.0, constant(1.0)),
                        piece(2.0, constant(1.0)),
                        piece(1.0, constant(1.0)),
                    ],
                },
                "r.pieces[2].start",
            ),
            (
                Trajectory::Piecewise {
                    pieces: vec![piece(0.0, constant(1.0)), piece(1.0, constant(nan))],
                },
                "r.pieces[1].trajectory.value",
            ),
        ] {
            let err = trajectory.validate("r").unwrap_err();
            assert_eq!(err.path, path, "{trajectory:?}");
        }
        let err = Trajectory::Piecewise {
            pieces: vec![piece(0.5, constant(1.0))],
        }
        .validate("r")
        .unwrap_err();
        assert_eq!(
            err.expected().unwrap(),
            "0 (the first piece starts the run)"
        );
    }

    #[test]
    fn references_fill_every_coordinate_they_have() {
        // A closure gives its jets as they are; a Reference evaluates its trajectories.
        let closure = |t: f64| [(t, 1.0, 0.0), (2.0 * t, 2.0, 0.0)];
        let (mut q, mut qd, mut qdd) = (Vector::<2>::zeros(), Vector::zeros(), Vector::zeros());
        closure.evaluate(3.0, &mut q, &mut qd, &mut qdd);
        assert_eq!(
            (q, qd, qdd),
            (
                Vector::<2>::new(3.0, 6.0),
                Vector::<2>::new(1.0, 2.0),
                Vector::zeros()
            )
        );
        let reference = Reference::new(vec![
            Trajectory::Constant { value: 0.5 },
            Trajectory::Polynomial {
                coefficients: vec![0.0, 0.0, 1.0],
            },
        ]);
        reference.evaluate(3.0, &mut q, &mut qd, &mut qdd);
        assert_eq!(
            (q, qd, qdd),
            (
                Vector::<2>::new(0.5, 9.0),
                Vector::<2>::new(0.0, 6.0),
                Vector::<2>::new(0.0, 2.0)
            )
        );
        assert_eq!(
            PaperReading::ALL.map(PaperReading::name),
            ["literal", "zero_velocity"]
        );
    }
}
