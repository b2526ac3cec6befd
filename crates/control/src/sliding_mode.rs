//! The sliding-mode controller, composed from a surface, a reaching law, an uncertainty bound, a
//! proportional gain and a disturbance observer (docs/SPEC.md §3; paper eq. 22, 24).
//!
//! ```text
//! e = q - q_d,  edot = qdot - qdot_d,  s = sigma(e, edot)               (surface)
//! v = qddot_d + eq_accel(e, edot) + r(s; rho, N) - Gamma_hat             (acceleration demand)
//! tau = D0(q) v + H0(q, qdot) qdot                                       (N·m)
//! ```
//!
//! With the NFTSM surface and `r = -(rho + eps) sign(s) - N s` this is exactly the paper's law
//!
//! ```text
//! tau = D0 [ qddot_d - (1/(b2 g2)) (1 + b1 g1 |e|^(g1-1)) sig(edot)^(2-g2)
//!            - (rho + eps) sign(s) - N s ] + H0 qdot,
//! ```
//!
//! and with the exact model the closed loop obeys `sdot = b2 g2 |edot|^(g2-1) r` (eq. 24).

use crate::adaptive::StepContext;
use crate::blank::{Blank, Place};
use crate::error::ConfigError;
use crate::estimator::{DisturbanceObserver, GainSource, UncertaintyBound};
use crate::interface::{ControlError, ControlInput, Controller, Signals};
use crate::reaching::ReachingLaw;
use crate::registry::BuildController;
use crate::surface::{Surface, SurfacePowers};
use spacearm_model::math::Exponent;
use spacearm_model::{Dynamics, Matrix, Vector};

/// Checks the period and every input of one sample, then evaluates the nominal model there:
/// `(D0(q), H0(q, qdot) qdot)`, the inertia and the bias, the only forms of the nominal model the
/// laws use (so a spatial model gives its bias by Newton–Euler, [`Dynamics::mass_and_bias`]).
pub(crate) fn checked_nominal<const N: usize>(
    input: &ControlInput<N>, nominal: &mut dyn Dynamics<N>, period: f64,
) -> Result<(Matrix<N>, Vector<N>), ControlError> {
    if !(period.is_finite() && period > 0.0) {
        return Err(ControlError::InvalidPeriod(period));
    }
    if !input.t.is_finite() {
        return Err(ControlError::NonFiniteInput {
            field: "t",
            index: 0,
            value: input.t,
        });
    }
    for (field, v) in [
        ("q", &input.q),
        ("qdot", &input.qdot),
        ("q_d", &input.q_d),
        ("qdot_d", &input.qdot_d),
        ("qddot_d", &input.qddot_d),
    ] {
        if let Some(index) = v.iter().position(|x| !x.is_finite()) {
            return Err(ControlError::NonFiniteInput {
                field,
                index,
                value: v[index],
            });
        }
    }
    let mut d0 = Matrix::<N>::zeros();
    let mut h0_qdot = Vector::<N>::zeros();
    nominal.mass_and_bias(&input.q, &input.qdot, &mut d0, &mut h0_qdot);
    Ok((d0, h0_qdot))
}

/// Checks the torque is finite, then clips it to `limit` (if any); returns which coordinates
/// were clipped.
pub(crate) fn finish_torque<const N: usize>(
    tau: &mut Vector<N>, limit: &Option<[f64; N]>,
) -> Result<[bool; N], ControlError> {
    if let Some(index) = tau.iter().position(|x| !x.is_finite()) {
        return Err(ControlError::NonFiniteOutput {
            field: "tau",
            index,
        });
    }
    let mut clipped = [false; N];
    if let Some(limit) = limit {
        for ((t, &m), c) in tau.iter_mut().zip(limit).zip(clipped.iter_mut()) {
            if t.abs() > m {
                *t = t.clamp(-m, m);
                *c = true;
            }
        }
    }
    Ok(clipped)
}

/// The number of clipped coordinates in a [`finish_torque`] mask.
pub(crate) fn clip_count<const N: usize>(clipped: &[bool; N]) -> u64 {
    clipped.iter().filter(|&&c| c).count() as u64
}

/// The signals of the latest sample (what the torque was computed from).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Latest<const N: usize> {
    s: Vector<N>,
    rho: Vector<N>,
    gain: Vector<N>,
    gamma_hat: Vector<N>,
}

/// A sliding-mode controller composed of a surface `S`, a reaching law `R`, an uncertainty bound
/// `B`, a proportional gain `G` and a disturbance observer `O` (see the module docs for the law).
///
/// Per sample it computes the torque from the current adaptive states, then advances those states
/// by forward Euler over the control period; the torque applied (after the optional per-coordinate
/// limit) is what the observer sees. It never allocates. The named controllers
/// ([`crate::Nftsmc`], [`crate::NftsmcWnn`], …) are aliases of this type.
#[derive(Clone, Debug, PartialEq)]
pub struct SlidingModeController<const N: usize, S, R, B, G, O> {
    surface: S,
    /// The surface's exponents, classified once ([`Surface::powers`]).
    powers: SurfacePowers,
    reaching: R,
    bound: B,
    gain: G,
    observer: O,
    torque_limit: Option<[f64; N]>,
    latest: Option<Latest<N>>,
    singular_guard_hits: u64,
    torque_clips: u64,
}

impl<const N: usize, S, R, B, G, O> Blank for SlidingModeController<N, S, R, B, G, O>
where
    S: Blank,
    R: Blank,
    B: Blank,
    G: Blank,
    O: Blank,
{
    const BLANK: Self = Self {
        surface: S::BLANK,
        powers: [Exponent::ONE; 3],
        reaching: R::BLANK,
        bound: B::BLANK,
        gain: G::BLANK,
        observer: O::BLANK,
        torque_limit: None,
        latest: None,
        singular_guard_hits: 0,
        torque_clips: 0,
    };
}

// Only the surface is needed to compose one (for its powers); `update` needs all the pieces.
impl<const N: usize, S: Surface, R, B, G, O> SlidingModeController<N, S, R, B, G, O> {
    /// Composes a controller from its pieces; `torque_limit[i]` (N·m, positive) bounds `|tau_i|`.
    /// The same composition as building in place, on a blank ([`Blank::BLANK`]).
    pub fn from_parts(
        surface: S, reaching: R, bound: B, gain: G, observer: O, torque_limit: Option<[f64; N]>,
    ) -> Self
    where
        Self: Blank,
    {
        let mut c = Self::BLANK;
        c.compose(surface, reaching, bound, gain, observer, torque_limit);
        c
    }

    /// Composes the controller in place from its pieces, overwriting every field (a fresh
    /// start: no latest signals, zero counts); `bound` is the piece or what builds it in place
    /// ([`Place`], e.g. a network's setup).
    pub(crate) fn compose(
        &mut self, surface: S, reaching: R, bound: impl Place<B>, gain: G, observer: O,
        torque_limit: Option<[f64; N]>,
    ) {
        const { assert!(N >= 1, "a controller needs at least one coordinate") };
        self.powers = surface.powers();
        self.surface = surface;
        self.reaching = reaching;
        bound.place(&mut self.bound);
        self.gain = gain;
        self.observer = observer;
        self.torque_limit = torque_limit;
        self.latest = None;
        self.singular_guard_hits = 0;
        self.torque_clips = 0;
    }

    /// Builds the controller from a configuration whose kind builds this composition, e.g.
    /// `Nftsmc::<3>::from_config(&NftsmcConfig::default())` (see [`BuildController::build`]).
    pub fn from_config<C>(config: &C) -> Result<Self, ConfigError>
    where
        C: BuildController<N, Controller = Self>,
    {
        config.build()
    }

    /// The sliding surface.
    pub fn surface(&self) -> &S {
        &self.surface
    }

    /// The reaching law.
    pub fn reaching(&self) -> &R {
        &self.reaching
    }

    /// The uncertainty bound (e.g. the wavelet network, for its weights).
    pub fn bound(&self) -> &B {
        &self.bound
    }

    /// The proportional gain source.
    pub fn gain(&self) -> &G {
        &self.gain
    }

    /// The disturbance observer.
    pub fn observer(&self) -> &O {
        &self.observer
    }

    /// The per-coordinate torque limits (N·m), if any.
    pub fn torque_limit(&self) -> Option<&[f64; N]> {
        self.torque_limit.as_ref()
    }
}

impl<const N: usize, S, R, B, G, O> SlidingModeController<N, S, R, B, G, O>
where
    S: Surface,
    R: ReachingLaw<N>,
    B: UncertaintyBound<N>,
    G: GainSource<N>,
    O: DisturbanceObserver<N>,
{
    /// [`Controller::update`] for a controller whose output the caller maps onward before it
    /// reaches an actuator (a task-space law: the output is a task force `F` and the torque is
    /// `Jᵀ F` plus a null-space part, docs/SPEC.md §7.9). After the output is computed (and
    /// clipped to the controller's own `torque_limit`, if any), `held(&out)` says whether the
    /// mapped command saturated downstream; if it did, every coordinate counts as saturated
    /// for the adaptive laws of this sample (the anti-windup of docs/SPEC.md §3.4 holds all of
    /// them). An error from `held` leaves the controller as it was. With `held` always `false`
    /// this is [`Controller::update`] exactly.
    pub fn update_held<F>(
        &mut self, input: &ControlInput<N>, nominal: &mut dyn Dynamics<N>, period: f64,
        tau: &mut Vector<N>, held: F,
    ) -> Result<(), ControlError>
    where
        F: FnOnce(&Vector<N>) -> Result<bool, ControlError>,
    {
        let (d0, h0_qdot) = checked_nominal(input, nominal, period)?;

        let e = input.q - input.q_d;
        let edot = input.qdot - input.qdot_d;
        let mut s = Vector::<N>::zeros();
        let mut ds_dedot = Vector::<N>::zeros();
        let mut rho = Vector::<N>::zeros();
        let mut gain = Vector::<N>::zeros();
        let mut gamma_hat = Vector::<N>::zeros();
        let mut v = Vector::<N>::zeros();
        let mut guards = 0;
        for i in 0..N {
            let terms = self.surface.eval_with(&self.powers, e[i], edot[i]);
            guards += u64::from(terms.guarded);
            s[i] = terms.s;
            ds_dedot[i] = terms.ds_dedot;
            rho[i] = self.bound.bound(i, e[i], edot[i], terms.s);
            gain[i] = self.gain.gain(i);
            gamma_hat[i] = self.observer.estimate(i, input.qdot[i]);
            let r = self.reaching.accel(i, terms.s, rho[i], gain[i]);
            v[i] = input.qddot_d[i] + terms.eq_accel + r - gamma_hat[i];
            // Extreme (finite) inputs can overflow a signal even when the torque stays finite:
            // report it rather than record an infinite `s` or `rho`.
            for (field, x) in [("s", s[i]), ("rho_hat", rho[i]), ("observer", gamma_hat[i])] {
                if !x.is_finite() {
                    return Err(ControlError::NonFiniteOutput { field, index: i });
                }
            }
        }
        let mut out = d0 * v + h0_qdot;
        let mut saturated = finish_torque(&mut out, &self.torque_limit)?;
        let own_clips = clip_count(&saturated);
        if held(&out)? {
            saturated = [true; N];
        }

        let ctx = StepContext {
            e: &e,
            edot: &edot,
            s: &s,
            ds_dedot: &ds_dedot,
            qdot: &input.qdot,
            d0: &d0,
            h0_qdot: &h0_qdot,
            tau: &out,
            saturated: &saturated,
            period,
        };
        self.bound.prepare(&ctx)?;
        self.gain.prepare(&ctx)?;
        self.reaching.prepare(&ctx)?;
        self.observer.prepare(&ctx)?;
        self.bound.commit();
        self.gain.commit();
        self.reaching.commit();
        self.observer.commit();

        self.singular_guard_hits += guards;
        self.torque_clips += own_clips;
        self.latest = Some(Latest {
            s,
            rho,
            gain,
            gamma_hat,
        });
        *tau = out;
        Ok(())
    }
}

impl<const N: usize, S, R, B, G, O> Controller<N> for SlidingModeController<N, S, R, B, G, O>
where
    S: Surface,
    R: ReachingLaw<N>,
    B: UncertaintyBound<N>,
    G: GainSource<N>,
    O: DisturbanceObserver<N>,
{
    fn update(
        &mut self, input: &ControlInput<N>, nominal: &mut dyn Dynamics<N>, period: f64,
        tau: &mut Vector<N>,
    ) -> Result<(), ControlError> {
        self.update_held(input, nominal, period, tau, |_| Ok(false))
    }

    fn signals(&self) -> Signals<N> {
        let mut out = Signals {
            singular_guard_hits: self.singular_guard_hits,
            torque_clips: self.torque_clips,
            weight_norm: self.bound.weight_norms(),
            reaching_state: self.reaching.state(),
            ..Signals::default()
        };
        if let Some(l) = &self.latest {
            out.s = Some(l.s);
            out.rho_hat = self.bound.reports().then_some(l.rho);
            out.n_hat = self.gain.reports().then_some(l.gain);
            out.disturbance_estimate = self.observer.reports().then_some(l.gamma_hat);
        }
        out
    }

    fn reset(&mut self) {
        self.reaching.reset();
        self.bound.reset();
        self.gain.reset();
        self.observer.reset();
        self.latest = None;
        self.singular_guard_hits = 0;
        self.torque_clips = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_torque_on_its_limit_is_not_clipped_and_one_past_it_is() {
        let limit = Some([2.0, 2.5, 1.0]);
        let mut tau = Vector::<3>::new(2.0, -3.0, -1.0);
        let clipped = finish_torque(&mut tau, &limit).unwrap();
        assert_eq!(clipped, [false, true, false]);
        assert_eq!(tau, Vector::<3>::new(2.0, -2.5, -1.0));
        assert_eq!(clip_count(&clipped), 1);
        // No limit: nothing clipped; a NaN is refused with its index, the torque untouched.
        let mut tau = Vector::<3>::new(1e9, f64::NAN, 0.0);
        assert_eq!(
            finish_torque(&mut tau, &None),
            Err(ControlError::NonFiniteOutput {
                field: "tau",
                index: 1
            })
        );
        assert_eq!(tau[0], 1e9);
        let mut tau = Vector::<3>::new(1e9, -1e9, 0.0);
        assert_eq!(finish_torque(&mut tau, &None), Ok([false; 3]));
    }
}
