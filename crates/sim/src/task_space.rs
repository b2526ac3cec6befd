//! Task-space NFTSMC and NFTSMC-WNN (docs/SPEC.md §7.9, "Task-space sliding-mode control"):
//! the control crate's surface, reaching law and wavelet network on the task error, through the
//! operational-space model of the nominal reduced model, and `tau = Jᵀ F` plus a damped
//! null-space torque.
//!
//! The sliding-mode laws run unchanged at the task's size `M` (3 or 6): they see the task error
//! as their coordinates and a [`TaskView`] as their nominal model, which presents the
//! operational-space inertia in the error's coordinates and the bias, so `F = D0 v + b` is the
//! task force that gives the error the acceleration `v` the laws ask for.

use nalgebra::{SMatrix, SVector};
use spacearm_control::{
    BuildController, ControlError, ControlInput, Controller, ControllerConfig, DisturbanceObserver,
    GainSource, Nftsmc, NftsmcWnn, ReachingLaw, Signals, SlidingModeController, Surface,
    UncertaintyBound,
};
use spacearm_model::spatial::chart::right_jacobian;
use spacearm_model::spatial::{
    Damping, FreeFloating, Mat3, ReducedData, Vec3, frame_bias_acceleration,
    smallest_singular_value_below, task_error,
};
use spacearm_model::{Dynamics, Matrix, ModelError, Vector};

use crate::error::InputError;
use crate::spatial::SpatialRobot;
use crate::task::{CheckedTask, TaskCoordinates};
use crate::task_layer::{SharedTaskSample, drift_twist, six};

/// The null-space torque's damping `k_d` (1/s):
/// `tau_0 = -H* (k_d (qdot - qdot_d) + k_c (q - q_d))` towards the resolved-rate layer's joint
/// reference `(q_d, qdot_d)` (docs/SPEC.md §7.9). With [`NULL_SPACE_STIFFNESS`] the joint motion
/// the task leaves free follows that reference critically damped at 10 rad/s.
pub const NULL_SPACE_DAMPING: f64 = 20.0;

/// The null-space torque's stiffness `k_c` (1/s²); see [`NULL_SPACE_DAMPING`].
pub const NULL_SPACE_STIFFNESS: f64 = 100.0;

/// The operational-space model of a task of `M` rows on `N` joints at one state
/// (docs/SPEC.md §7.9): with the frame's twist `xi = J qdot` and `H qddot + c = tau`, a torque
/// `tau = Jᵀ F + (I - Jᵀ J̄ᵀ) tau_0` gives `Λ xidot + μ = F` whatever `tau_0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OperationalSpace<const M: usize, const N: usize> {
    /// `Λ = (J H⁻¹ Jᵀ + λ² I)⁻¹` (kg, kg·m² or mixed).
    pub lambda: SMatrix<f64, M, M>,
    /// Its inverse `J H⁻¹ Jᵀ + λ² I`.
    pub inverse: SMatrix<f64, M, M>,
    /// `μ = Λ (J H⁻¹ c - J̇ qdot)` (N, N·m).
    pub mu: SVector<f64, M>,
    /// The dynamically consistent inverse `J̄ = H⁻¹ Jᵀ Λ` (n × m).
    pub jbar: SMatrix<f64, N, M>,
    /// The damping `λ²` the rule gave (0 while `σ_min(J)` is at least its threshold).
    pub lambda_squared: f64,
}

impl<const M: usize, const N: usize> OperationalSpace<M, N> {
    /// The model for the task Jacobian `j`, the joint-space inertia `h` and bias `c`, and the
    /// product `J̇ qdot`; `Λ⁻¹` is damped by the resolved-rate layer's rule on `σ_min(J)`.
    /// `None` when `h` or the damped `Λ⁻¹` is not positive definite.
    pub fn new(
        j: &SMatrix<f64, M, N>, h: &Matrix<N>, c: &Vector<N>, jdot_qdot: &SVector<f64, M>,
        damping: &Damping,
    ) -> Option<Self> {
        let h_factor = h.cholesky()?;
        let h_inv_jt: SMatrix<f64, N, M> = h_factor.solve(&j.transpose());
        let mut inverse = j * h_inv_jt;
        let sigma_min = smallest_singular_value_below(j, damping.threshold);
        let lambda_squared = sigma_min.map_or(0.0, |s| damping.lambda_squared(s));
        for i in 0..M {
            inverse[(i, i)] += lambda_squared;
        }
        let lambda = inverse.cholesky()?.inverse();
        let mu = lambda * (j * h_factor.solve(c) - jdot_qdot);
        Some(Self {
            lambda,
            inverse,
            mu,
            jbar: h_inv_jt * lambda,
            lambda_squared,
        })
    }

    /// The null-space part `(I - Jᵀ J̄ᵀ) tau_0` of a joint torque `tau_0`: with the undamped
    /// `Λ` it makes no task acceleration (`J H⁻¹ (I - Jᵀ J̄ᵀ) = 0`) and no task force
    /// (`J̄ᵀ (I - Jᵀ J̄ᵀ) = 0`).
    pub fn null_space_torque(&self, j: &SMatrix<f64, M, N>, tau_0: &Vector<N>) -> Vector<N> {
        tau_0 - j.transpose() * (self.jbar.transpose() * tau_0)
    }
}

/// The sliding-mode laws' view of the task at one sample: the operational-space model in the
/// error's coordinates. With the error's rate `edot = T (xi - xi_d)` (`T = I` on position rows,
/// `J_r(e_o)⁻¹ Rᵀ` on orientation rows), `eddot = T (xidot - xidot_d) + Ṫ (xi - xi_d)`, so the
/// force `F = Λ T⁻¹ v + Λ (xidot_d - T⁻¹ Ṫ (xi - xi_d)) + μ` gives `eddot = v`: the view's inertia
/// is `D0 = Λ T⁻¹` and its bias `b` the rest.
///
/// It is a view at one state: every evaluation gives the same values, whatever the coordinates
/// and rates passed (the controller evaluates it at the sample's error state). `Λ T⁻¹` is not
/// symmetric on orientation rows; the laws only multiply by it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskView<const M: usize> {
    /// `D0 = Λ T⁻¹`.
    pub inertia: Matrix<M>,
    /// `D0⁻¹ = T Λ⁻¹`.
    pub inertia_inverse: Matrix<M>,
    /// `b` (N, N·m).
    pub bias: Vector<M>,
}

impl<const M: usize> TaskView<M> {
    /// The view of the operational-space model `os` with the rate map `T` (`t_map`), its
    /// inverse `T⁻¹` (`t_inv`) and the correction `xidot_d - T⁻¹ Ṫ (xi - xi_d)`: `D0 = Λ T⁻¹`,
    /// `D0⁻¹ = T Λ⁻¹`, `b = μ + Λ correction`.
    pub fn new<const N: usize>(
        os: &OperationalSpace<M, N>, t_map: &Matrix<M>, t_inv: &Matrix<M>, correction: &Vector<M>,
    ) -> Self {
        Self {
            inertia: os.lambda * t_inv,
            inertia_inverse: t_map * os.inverse,
            bias: os.mu + os.lambda * correction,
        }
    }
}

impl<const M: usize> Dynamics<M> for TaskView<M> {
    fn mass_matrix(&mut self, _q: &Vector<M>, d: &mut Matrix<M>) {
        *d = self.inertia;
    }

    /// The view has no Christoffel form in the error's coordinates: this is the rank-one matrix
    /// whose product with `qdot` is the bias (zero at rest), the only product the laws take.
    fn coriolis_matrix(&mut self, _q: &Vector<M>, qdot: &Vector<M>, h: &mut Matrix<M>) {
        let n2 = qdot.norm_squared();
        *h = if n2 > 0.0 {
            self.bias * qdot.transpose() / n2
        } else {
            Matrix::<M>::zeros()
        };
    }

    fn mass_and_bias(
        &mut self, _q: &Vector<M>, _qdot: &Vector<M>, d: &mut Matrix<M>, b: &mut Vector<M>,
    ) {
        *d = self.inertia;
        *b = self.bias;
    }

    fn direct_bias(&self) -> bool {
        true
    }

    fn acceleration(
        &mut self, _q: &Vector<M>, _qdot: &Vector<M>, tau: &Vector<M>, qddot: &mut Vector<M>,
    ) -> Result<(), ModelError> {
        let x = self.inertia_inverse * (tau - self.bias);
        if x.iter().any(|v| !v.is_finite()) {
            return Err(ModelError::NotPositiveDefinite);
        }
        *qddot = x;
        Ok(())
    }
}

/// A sliding-mode controller whose output a caller maps onward, with the anti-windup decided
/// there ([`SlidingModeController::update_held`]).
trait HeldLaw<const M: usize>: Controller<M> {
    fn update_mapped(
        &mut self, input: &ControlInput<M>, nominal: &mut dyn Dynamics<M>, period: f64,
        out: &mut Vector<M>, held: &mut dyn FnMut(&Vector<M>) -> Result<bool, ControlError>,
    ) -> Result<(), ControlError>;
}

impl<const M: usize, S, R, B, G, O> HeldLaw<M> for SlidingModeController<M, S, R, B, G, O>
where
    S: Surface,
    R: ReachingLaw<M>,
    B: UncertaintyBound<M>,
    G: GainSource<M>,
    O: DisturbanceObserver<M>,
{
    fn update_mapped(
        &mut self, input: &ControlInput<M>, nominal: &mut dyn Dynamics<M>, period: f64,
        out: &mut Vector<M>, held: &mut dyn FnMut(&Vector<M>) -> Result<bool, ControlError>,
    ) -> Result<(), ControlError> {
        self.update_held(input, nominal, period, out, |f| held(f))
    }
}

/// The entry's sliding-mode controller at the task's size.
#[derive(Clone, Debug, PartialEq)]
enum TaskLaw {
    Nftsmc3(Box<Nftsmc<3>>),
    Nftsmc6(Box<Nftsmc<6>>),
    Wnn3(Box<NftsmcWnn<3>>),
    Wnn6(Box<NftsmcWnn<6>>),
}

impl TaskLaw {
    fn signals(&self) -> u64 {
        match self {
            TaskLaw::Nftsmc3(c) => c.signals().singular_guard_hits,
            TaskLaw::Nftsmc6(c) => c.signals().singular_guard_hits,
            TaskLaw::Wnn3(c) => c.signals().singular_guard_hits,
            TaskLaw::Wnn6(c) => c.signals().singular_guard_hits,
        }
    }

    fn reset(&mut self) {
        match self {
            TaskLaw::Nftsmc3(c) => c.reset(),
            TaskLaw::Nftsmc6(c) => c.reset(),
            TaskLaw::Wnn3(c) => c.reset(),
            TaskLaw::Wnn6(c) => c.reset(),
        }
    }
}

/// A controller entry that follows its task in task space, built for `N` joints at check time:
/// its sliding-mode law at the task's size and its torque limits on the joints.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskSpaceLaw<const N: usize> {
    law: TaskLaw,
    torque_limit: Option<[f64; N]>,
}

impl<const N: usize> TaskSpaceLaw<N> {
    /// Builds the NFTSMC or NFTSMC-WNN of `config` at the size of `coordinates` (3 or 6 rows),
    /// its `torque_limit` resolved for the `N` joints (the law itself has none: the limit
    /// applies to the joint torque). Errors name the key under `at` (`controllers[i]`).
    pub fn build(
        config: &ControllerConfig, coordinates: TaskCoordinates, at: &str,
    ) -> Result<Self, InputError> {
        let from = |e| InputError::from_config(at, e);
        let torque_limit = config
            .torque_limit()
            .map(|l| l.resolve::<N>("", "torque_limit"))
            .transpose()
            .map_err(from)?;
        let pose = coordinates == TaskCoordinates::Pose;
        let law = match config {
            ControllerConfig::Nftsmc(c) => {
                let mut c = *c;
                c.torque_limit = None;
                if pose {
                    TaskLaw::Nftsmc6(Box::new(BuildController::<6>::build(&c).map_err(from)?))
                } else {
                    TaskLaw::Nftsmc3(Box::new(BuildController::<3>::build(&c).map_err(from)?))
                }
            }
            ControllerConfig::NftsmcWnn(c) => {
                let mut c = *c;
                c.torque_limit = None;
                if pose {
                    TaskLaw::Wnn6(Box::new(BuildController::<6>::build(&c).map_err(from)?))
                } else {
                    TaskLaw::Wnn3(Box::new(BuildController::<3>::build(&c).map_err(from)?))
                }
            }
            other => {
                return Err(InputError::invalid(
                    format!("{at}.follow"),
                    "\"task-space\"",
                    format!(
                        "\"resolved-rate\" for kind {:?} (only nftsmc and nftsmc_wnn follow a \
                         task in task space)",
                        other.kind()
                    ),
                ));
            }
        };
        Ok(Self { law, torque_limit })
    }
}

/// One sample's six-row quantities for [`TaskSpaceController::step`], at the measured state.
#[derive(Clone, Copy)]
struct StepInput<'a, const N: usize> {
    torque_limit: &'a Option<[f64; N]>,
    t: f64,
    period: f64,
    /// `J*` (6 × n).
    j6: &'a SMatrix<f64, 6, N>,
    /// The nominal `H*` and bias `c*`.
    h: &'a Matrix<N>,
    c: &'a Vector<N>,
    /// `J̇* qdot` (with the drift term's rate).
    jdot_qdot: &'a SVector<f64, 6>,
    /// The task error and its rate.
    errors: (&'a SVector<f64, 6>, &'a SVector<f64, 6>),
    /// The orientation error's rate map `T` and its inverse.
    maps: (&'a Mat3, &'a Mat3),
    /// `xidot_d - T⁻¹ Ṫ (xi - xi_d)`.
    correction: &'a SVector<f64, 6>,
    /// The null-space pull.
    tau_0: &'a Vector<N>,
    damping: &'a Damping,
}

/// What the controller keeps from its previous sample for its backward differences.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Previous {
    /// The orientation error's rate map `J_r(e_o)⁻¹ Rᵀ`.
    rate_map: Mat3,
    /// The reference twist `xi_d`.
    twist: SVector<f64, 6>,
}

/// The task-space NFTSMC or NFTSMC-WNN of one run (docs/SPEC.md §7.9): at each control sample
/// it reads the resolved-rate layer's measured frame pose, base attitude and clocked reference
/// ([`crate::task_layer::TaskSample`]), forms the task error and its rate from the frame's
/// measured twist `J* qdot` (plus the drift term `J_b H_b⁻¹ h_b` of a drifting base), the
/// operational-space model of its own nominal model
/// ([`OperationalSpace`]), runs its sliding-mode law at the task's size on them ([`TaskView`])
/// and applies `tau = Jᵀ F + (I - Jᵀ J̄ᵀ) tau_0`, clipped to the entry's torque limits, with
/// `tau_0` a damped pull of the joints towards the layer's joint reference (its input's `q_d`,
/// `qdot_d`).
pub struct TaskSpaceController<const N: usize> {
    law: TaskSpaceLaw<N>,
    /// The controller's own (nominal) model: `J*`.
    robot: SpatialRobot,
    workspace: Box<ReducedData>,
    frame: usize,
    damping: Damping,
    sample: SharedTaskSample,
    /// A drifting base's system angular momentum (kg·m²/s, world axes), known to the
    /// controller as the scenario's `[initial] h0`.
    drift: Option<Vec3>,
    previous: Option<Previous>,
    clips: u64,
}

impl<const N: usize> TaskSpaceController<N> {
    /// The controller of `law` for `task` on the nominal robot `nominal`, reading the layer's
    /// samples from `sample`.
    pub fn new(
        law: TaskSpaceLaw<N>, task: &CheckedTask, nominal: &SpatialRobot, sample: SharedTaskSample,
    ) -> Self {
        Self {
            law,
            robot: nominal.clone(),
            workspace: Box::new(ReducedData::new()),
            frame: task.frame,
            damping: task.damping,
            sample,
            drift: None,
            previous: None,
            clips: 0,
        }
    }

    /// The controller of a drifting base whose system angular momentum is `h0` (kg·m²/s, world
    /// axes): the frame's twist is `J* qdot` plus the drift term `J_b H_b⁻¹ h_b` of its own
    /// model (docs/SPEC.md §7.9), as the resolved-rate layer's.
    pub fn set_drift(&mut self, h0: Vec3) {
        self.drift = Some(h0);
    }

    /// The sample's step at the task's size `M`, given the six-row quantities.
    fn step<const M: usize>(
        law: &mut dyn HeldLaw<M>, inputs: &StepInput<'_, N>,
    ) -> Result<(Vector<N>, u64), ControlError> {
        let StepInput {
            torque_limit,
            t,
            period,
            j6,
            h,
            c,
            jdot_qdot: jdot_qdot6,
            errors,
            maps: (rate_map, inverse_map),
            correction: correction6,
            tau_0,
            damping,
        } = *inputs;
        let j: SMatrix<f64, M, N> = j6.fixed_rows::<M>(0).into_owned();
        let jdot_qdot: SVector<f64, M> = jdot_qdot6.fixed_rows::<M>(0).into_owned();
        let os = OperationalSpace::<M, N>::new(&j, h, c, &jdot_qdot, damping)
            .ok_or(ControlError::NominalNotPositiveDefinite)?;
        // T and T⁻¹: identity on position rows, J_r(e_o)⁻¹ Rᵀ and R J_r(e_o) on orientation rows.
        let mut t_map = SMatrix::<f64, M, M>::identity();
        let mut t_inv = SMatrix::<f64, M, M>::identity();
        if M == 6 {
            for r in 0..3 {
                for k in 0..3 {
                    t_map[(3 + r, 3 + k)] = rate_map[(r, k)];
                    t_inv[(3 + r, 3 + k)] = inverse_map[(r, k)];
                }
            }
        }
        let correction: SVector<f64, M> = correction6.fixed_rows::<M>(0).into_owned();
        let mut view = TaskView::<M>::new(&os, &t_map, &t_inv, &correction);
        let input = ControlInput::<M> {
            t,
            q: errors.0.fixed_rows::<M>(0).into_owned(),
            qdot: errors.1.fixed_rows::<M>(0).into_owned(),
            q_d: Vector::<M>::zeros(),
            qdot_d: Vector::<M>::zeros(),
            qddot_d: Vector::<M>::zeros(),
        };
        let null = os.null_space_torque(&j, tau_0);
        let mut tau = Vector::<N>::zeros();
        let mut clips = 0u64;
        let mut force = Vector::<M>::zeros();
        law.update_mapped(&input, &mut view, period, &mut force, &mut |f| {
            let mut out = j.transpose() * f + null;
            if let Some(index) = out.iter().position(|x| !x.is_finite()) {
                return Err(ControlError::NonFiniteOutput {
                    field: "tau",
                    index,
                });
            }
            clips = 0;
            if let Some(limit) = torque_limit {
                for (x, &m) in out.iter_mut().zip(limit) {
                    if x.abs() > m {
                        *x = x.clamp(-m, m);
                        clips += 1;
                    }
                }
            }
            tau = out;
            Ok(clips > 0)
        })?;
        Ok((tau, clips))
    }
}

impl<const N: usize> Controller<N> for TaskSpaceController<N> {
    fn update(
        &mut self, input: &ControlInput<N>, nominal: &mut dyn Dynamics<N>, period: f64,
        tau: &mut Vector<N>,
    ) -> Result<(), ControlError> {
        if !(period.is_finite() && period > 0.0) {
            return Err(ControlError::InvalidPeriod(period));
        }
        for (field, v) in [("q", &input.q), ("qdot", &input.qdot)] {
            if let Some(index) = v.iter().position(|x| !x.is_finite()) {
                return Err(ControlError::NonFiniteInput {
                    field,
                    index,
                    value: v[index],
                });
            }
        }
        // The layer runs before the controller at every control sample.
        let sample = match self.sample.get() {
            Some(s) if s.t == input.t => s,
            _ => {
                return Err(ControlError::NonFiniteInput {
                    field: "task sample",
                    index: 0,
                    value: input.t,
                });
            }
        };
        let (q, qdot) = (&input.q, &input.qdot);
        let (j6, _) =
            FreeFloating::<N, _>::with_workspace(self.robot.model(), &mut *self.workspace)
                .map_err(|_| ControlError::NominalNotPositiveDefinite)?
                .task_jacobians(q, &sample.base_rotation, self.frame)
                .map_err(|_| ControlError::NominalNotPositiveDefinite)?;
        let mut h = Matrix::<N>::zeros();
        let mut c = Vector::<N>::zeros();
        nominal.mass_and_bias(q, qdot, &mut h, &mut c);

        // The task error and its rate, from the frame's measured twist `J* qdot`.
        let reference = &sample.reference;
        let (e_p, e_o) = task_error(&sample.pose, &reference.pose);
        let rotation = sample.pose.rotation;
        let j_r = right_jacobian(&e_o);
        let rate_map = j_r.try_inverse().ok_or(ControlError::NonFiniteOutput {
            field: "orientation error rate",
            index: 0,
        })? * rotation.transpose();
        let inverse_map = rotation * j_r;
        // The drift term from the kinematics at `q` that the Jacobians left in the workspace.
        let drift = match &self.drift {
            Some(h0) => Some(
                drift_twist(
                    self.robot.model(),
                    self.workspace.spatial(),
                    &sample.base_rotation,
                    h0,
                    self.frame,
                )
                .map_err(|_| ControlError::NominalNotPositiveDefinite)?,
            ),
            None => None,
        };
        let mut twist = j6 * qdot;
        if let Some(drift) = &drift {
            twist += drift;
        }
        let (v_d, w_d) = (reference.linear_velocity, reference.angular_velocity);
        let twist_d = six(&v_d, &w_d);
        let slip = twist - twist_d;
        let slip_w = slip.fixed_rows::<3>(3).into_owned();
        let edot_o = rate_map * slip_w;
        let e = six(&e_p, &e_o);
        let edot = SVector::<f64, 6>::from_column_slice(&[
            slip[0], slip[1], slip[2], edot_o.x, edot_o.y, edot_o.z,
        ]);

        // `J̇* qdot` (plus, for a drifting base, the drift term's rate): the frame's acceleration
        // at the measured joint rates with no joint acceleration, on the nominal model from the
        // kinematics the Jacobians left in the workspace.
        let (bias_v, bias_w) = frame_bias_acceleration(
            self.robot.model(),
            self.workspace.spatial(),
            qdot.as_slice(),
            &sample.base_rotation,
            &self.drift.unwrap_or_else(Vec3::zeros),
            self.frame,
        )
        .map_err(|_| ControlError::NominalNotPositiveDefinite)?;
        let jdot_qdot = six(&bias_v, &bias_w);
        // Backward differences over one control period (zero at the first sample): the
        // reference's twist rate `xidot_d` and the rate map's `Ṫ`.
        let correction = match &self.previous {
            None => SVector::<f64, 6>::zeros(),
            Some(p) => {
                let twist_rate = (twist_d - p.twist) / period;
                let map_rate = (rate_map - p.rate_map) / period;
                let turn = inverse_map * (map_rate * slip_w);
                let mut correction = twist_rate;
                for r in 0..3 {
                    correction[3 + r] -= turn[r];
                }
                correction
            }
        };
        // The spare joint motion follows the layer's joint reference, which keeps to the rate
        // limits: the task's own motion, `J̄ xi`, would spend it on the lightest joints.
        let tau_0 = -(h
            * ((qdot - input.qdot_d) * NULL_SPACE_DAMPING
                + (q - input.q_d) * NULL_SPACE_STIFFNESS));

        let step = StepInput {
            torque_limit: &self.law.torque_limit,
            t: input.t,
            period,
            j6: &j6,
            h: &h,
            c: &c,
            jdot_qdot: &jdot_qdot,
            errors: (&e, &edot),
            maps: (&rate_map, &inverse_map),
            correction: &correction,
            tau_0: &tau_0,
            damping: &self.damping,
        };
        // The law's size is the task's ([`TaskSpaceLaw::build`]).
        let (out, clips) = match &mut self.law.law {
            TaskLaw::Nftsmc6(law) => Self::step::<6>(law.as_mut(), &step),
            TaskLaw::Wnn6(law) => Self::step::<6>(law.as_mut(), &step),
            TaskLaw::Nftsmc3(law) => Self::step::<3>(law.as_mut(), &step),
            TaskLaw::Wnn3(law) => Self::step::<3>(law.as_mut(), &step),
        }?;
        self.clips += clips;
        self.previous = Some(Previous {
            rate_map,
            twist: twist_d,
        });
        *tau = out;
        Ok(())
    }

    /// The task-space law's sliding variables, bounds and gains are task coordinates, not joint
    /// ones: only the counts are reported (the torque clips on the joints).
    fn signals(&self) -> Signals<N> {
        Signals {
            singular_guard_hits: self.law.law.signals(),
            torque_clips: self.clips,
            ..Signals::default()
        }
    }

    fn reset(&mut self) {
        self.law.law.reset();
        self.previous = None;
        self.clips = 0;
        self.sample.set(None);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::BaseMode;
    use spacearm_model::spatial::Vec3;

    /// The shipped 7-joint arm's nominal `J*` (tool frame, position and full pose) and `H*`,
    /// `c*` at a generic state.
    fn arm_at() -> (SMatrix<f64, 6, 7>, Matrix<7>, Vector<7>, Vector<7>) {
        let robot = SpatialRobot::shipped("satellite-7dof", BaseMode::FreeFloating, "robot")
            .expect("the shipped arm loads");
        let frame = robot
            .robot()
            .frame("tool")
            .expect("the arm has a tool frame");
        let q = Vector::<7>::from_column_slice(&[0.2, 0.4, 0.2, 1.0, 0.2, 0.3, -0.2]);
        let qdot = Vector::<7>::from_column_slice(&[0.1, -0.2, 0.05, 0.3, -0.1, 0.2, 0.15]);
        let rotation = spacearm_model::spatial::chart::exp_so3(&Vec3::new(0.1, -0.2, 0.3));
        let mut ff = FreeFloating::<7>::new(robot.model()).expect("a free-floating model");
        let j6 = ff
            .generalized_jacobian(&q, &rotation, frame)
            .expect("J* evaluates");
        let mut dynamics = robot.dynamics();
        let (mut h, mut c) = (Matrix::<7>::zeros(), Vector::<7>::zeros());
        Dynamics::<7>::mass_and_bias(&mut dynamics, &q, &qdot, &mut h, &mut c);
        (j6, h, c, qdot)
    }

    const UNDAMPED: Damping = Damping {
        threshold: 0.0,
        max: 0.0,
    };

    #[test]
    fn the_inverse_operational_inertia_is_j_h_inverse_j_transposed() {
        // Independently: H⁻¹ by nalgebra's LU inverse (not the Cholesky solve the model uses),
        // then J H⁻¹ Jᵀ, against the inverse of the computed Λ.
        let (j6, h, c, qdot) = arm_at();
        let h_inv = h.lu().try_inverse().expect("H* is invertible");
        let jdot_qdot = SVector::<f64, 6>::new(0.01, -0.02, 0.03, 0.0, 0.01, -0.01);
        let os = OperationalSpace::<6, 7>::new(&j6, &h, &c, &jdot_qdot, &UNDAMPED).unwrap();
        let expected = j6 * h_inv * j6.transpose();
        let inverse = os.lambda.try_inverse().unwrap();
        let scale = expected.norm();
        assert!(
            (inverse - expected).norm() <= 1e-12 * scale,
            "{:e}",
            (inverse - expected).norm() / scale
        );
        // μ = Λ (J H⁻¹ c - J̇ qdot): the task acceleration of the free motion (tau = 0) is
        // J qddot + J̇ qdot = -Λ⁻¹ μ.
        let free = j6 * (h_inv * (-c)) + jdot_qdot;
        let from_mu = -(expected * os.mu);
        assert!((free - from_mu).norm() <= 1e-10 * free.norm().max(1.0));
        let _ = qdot;
        // Position rows alone: the 3 × 3 block of the same product.
        let j3: SMatrix<f64, 3, 7> = j6.fixed_rows::<3>(0).into_owned();
        let os3 = OperationalSpace::<3, 7>::new(&j3, &h, &c, &SVector::zeros(), &UNDAMPED).unwrap();
        let expected3 = j3 * h_inv * j3.transpose();
        let inverse3 = os3.lambda.try_inverse().unwrap();
        assert!((inverse3 - expected3).norm() <= 1e-12 * expected3.norm());
    }

    #[test]
    fn the_null_space_torque_makes_no_task_force_and_no_task_acceleration() {
        let (j6, h, c, _) = arm_at();
        let os = OperationalSpace::<6, 7>::new(&j6, &h, &c, &SVector::zeros(), &UNDAMPED).unwrap();
        let tau_0 = Vector::<7>::from_column_slice(&[3.0, -1.0, 2.0, 0.5, -4.0, 1.5, 0.7]);
        let null = os.null_space_torque(&j6, &tau_0);
        // J̄ᵀ (I - Jᵀ J̄ᵀ) = J̄ᵀ - Λ J H⁻¹ Jᵀ J̄ᵀ = J̄ᵀ - J̄ᵀ = 0 (Λ J H⁻¹ Jᵀ = I).
        let force = os.jbar.transpose() * null;
        assert!(force.norm() <= 1e-10 * tau_0.norm(), "{force}");
        // Nor does it accelerate the frame: J H⁻¹ (null) = 0.
        let accel = j6 * h.lu().solve(&null).unwrap();
        assert!(accel.norm() <= 1e-10 * tau_0.norm(), "{accel}");
        // It is not zero: the arm has a spare joint, and tau_0 has a part there.
        assert!(null.norm() > 1e-3 * tau_0.norm());
        // The same for a position task (four spare joints).
        let j3: SMatrix<f64, 3, 7> = j6.fixed_rows::<3>(0).into_owned();
        let os3 = OperationalSpace::<3, 7>::new(&j3, &h, &c, &SVector::zeros(), &UNDAMPED).unwrap();
        let null3 = os3.null_space_torque(&j3, &tau_0);
        assert!((os3.jbar.transpose() * null3).norm() <= 1e-10 * tau_0.norm());
    }

    #[test]
    fn a_task_force_from_the_view_gives_the_error_the_asked_acceleration() {
        // F = D0 v + b with the view of the rows' model: the plant's task acceleration is
        // xidot = Λ⁻¹ (F - μ) = T⁻¹ v + correction, for any v.
        let (j6, h, c, _) = arm_at();
        let os = OperationalSpace::<6, 7>::new(&j6, &h, &c, &SVector::zeros(), &UNDAMPED).unwrap();
        let e_o = Vec3::new(0.2, -0.1, 0.05);
        let r = spacearm_model::spatial::chart::exp_so3(&Vec3::new(0.3, 0.2, -0.4));
        let inverse_map = r * right_jacobian(&e_o);
        let rate_map = right_jacobian(&e_o).try_inverse().unwrap() * r.transpose();
        let (mut t_map, mut t_inv) = (Matrix::<6>::identity(), Matrix::<6>::identity());
        t_map.fixed_view_mut::<3, 3>(3, 3).copy_from(&rate_map);
        t_inv.fixed_view_mut::<3, 3>(3, 3).copy_from(&inverse_map);
        let correction = SVector::<f64, 6>::new(0.1, 0.0, -0.2, 0.05, 0.0, 0.3);
        // The view the controller builds at each sample.
        let mut view = TaskView::<6>::new(&os, &t_map, &t_inv, &correction);
        let v = SVector::<f64, 6>::new(1.0, -2.0, 0.5, 0.3, 0.1, -0.7);
        let (mut d, mut b) = (Matrix::<6>::zeros(), Vector::<6>::zeros());
        view.mass_and_bias(&v, &v, &mut d, &mut b);
        let force = d * v + b;
        let xidot = os.lambda.try_inverse().unwrap() * (force - os.mu);
        let expected = t_inv * v + correction;
        assert!((xidot - expected).norm() <= 1e-10 * expected.norm());
        // And the view's own forward dynamics inverts its law.
        let mut back = Vector::<6>::zeros();
        view.acceleration(&v, &v, &force, &mut back).unwrap();
        assert!((back - v).norm() <= 1e-10 * v.norm());
        let mut hm = Matrix::<6>::zeros();
        view.coriolis_matrix(&v, &v, &mut hm);
        assert!((hm * v - b).norm() <= 1e-12 * b.norm());
    }
}
