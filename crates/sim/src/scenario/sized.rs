//! The one place the robot size is dispatched. The size of a robot is known only when its file is
//! read, but the plant, the controllers and the step loop are generic over `N` (fixed-size,
//! allocation-free). A [`CheckedScenario`] therefore holds its parts already built for its size
//! ([`Built`]), one variant per supported size, and [`CheckedScenario::visit`] hands them to a
//! [`SizeVisitor`] with `N` as a constant. Supported sizes are 2 to 16 controlled coordinates
//! (the controllers' per-coordinate capacity, [`spacearm_control::MAX_COORDINATES`]). A planar
//! robot of 3 bodies uses the paper's closed form; every other robot is a [`RobotModel`]: the
//! general planar chain or a spatial robot ([`SpatialDynamics`]).

use super::check::{CheckedController, CheckedScenario, CheckedSim};
use super::robot::{CheckedRobot, NominalParams};
use crate::disturbance::DisturbanceModel;
use crate::error::InputError;
use crate::integrator::State;
use crate::plant::DisturbedPlant;
use crate::simulation::SimSettings;
use crate::spatial::SpatialDynamics;
use crate::task_space::TaskSpaceLaw;
use crate::values::to_vector;
use spacearm_control::AnyController;
use spacearm_model::{
    Dynamics, Matrix, ModelError, PlanarChain, ScaledModel, TwoLinkClosedForm, Vector,
};

/// The model of a robot of `N` coordinates other than the paper's closed form: a planar chain
/// or a spatial robot. One `match` per call; each arm is the model's own code.
#[derive(Clone, Debug, PartialEq)]
pub enum RobotModel<const N: usize> {
    /// A planar chain of `N` bodies (docs/SPEC.md §1).
    Chain(PlanarChain<N>),
    /// A spatial robot with `N` controlled coordinates (docs/SPEC.md §7).
    Spatial(SpatialDynamics),
}

impl<const N: usize> Dynamics<N> for RobotModel<N> {
    fn mass_matrix(&mut self, q: &Vector<N>, d: &mut Matrix<N>) {
        match self {
            RobotModel::Chain(m) => m.mass_matrix(q, d),
            RobotModel::Spatial(m) => m.mass_matrix(q, d),
        }
    }
    fn coriolis_matrix(&mut self, q: &Vector<N>, qdot: &Vector<N>, h: &mut Matrix<N>) {
        match self {
            RobotModel::Chain(m) => m.coriolis_matrix(q, qdot, h),
            RobotModel::Spatial(m) => m.coriolis_matrix(q, qdot, h),
        }
    }
    fn mass_and_coriolis(
        &mut self, q: &Vector<N>, qdot: &Vector<N>, d: &mut Matrix<N>, h: &mut Matrix<N>,
    ) {
        match self {
            RobotModel::Chain(m) => m.mass_and_coriolis(q, qdot, d, h),
            RobotModel::Spatial(m) => m.mass_and_coriolis(q, qdot, d, h),
        }
    }
    fn mass_and_bias(
        &mut self, q: &Vector<N>, qdot: &Vector<N>, d: &mut Matrix<N>, b: &mut Vector<N>,
    ) {
        match self {
            RobotModel::Chain(m) => m.mass_and_bias(q, qdot, d, b),
            RobotModel::Spatial(m) => m.mass_and_bias(q, qdot, d, b),
        }
    }
    fn direct_bias(&self) -> bool {
        match self {
            RobotModel::Chain(m) => Dynamics::<N>::direct_bias(m),
            RobotModel::Spatial(m) => Dynamics::<N>::direct_bias(m),
        }
    }
    fn acceleration(
        &mut self, q: &Vector<N>, qdot: &Vector<N>, tau: &Vector<N>, qddot: &mut Vector<N>,
    ) -> Result<(), ModelError> {
        match self {
            RobotModel::Chain(m) => m.acceleration(q, qdot, tau, qddot),
            RobotModel::Spatial(m) => m.acceleration(q, qdot, tau, qddot),
        }
    }
}

/// A model type one variant of the sized scenario holds: which robots it represents, and how
/// it is built from one (`prefix` names the robot in errors: `robot` or `nominal`).
pub(super) trait SizedModel<const N: usize>: Dynamics<N> + Clone + Sized {
    /// Whether this type represents `robot`.
    fn fits(robot: &CheckedRobot) -> bool;
    /// Builds the model of `robot` (one that [`fits`](Self::fits)).
    fn build(robot: &CheckedRobot, prefix: &str) -> Result<Self, InputError>;
}

impl SizedModel<3> for TwoLinkClosedForm {
    fn fits(robot: &CheckedRobot) -> bool {
        matches!(robot, CheckedRobot::Planar(_))
    }
    fn build(robot: &CheckedRobot, prefix: &str) -> Result<Self, InputError> {
        let params = robot.planar().expect("fits a planar robot");
        Ok(TwoLinkClosedForm::new(
            params
                .chain::<3>()
                .map_err(|e| InputError::from_param(prefix, e))?,
        ))
    }
}

impl SizedModel<3> for SpatialDynamics {
    fn fits(robot: &CheckedRobot) -> bool {
        matches!(robot, CheckedRobot::Spatial(_))
    }
    fn build(robot: &CheckedRobot, _prefix: &str) -> Result<Self, InputError> {
        Ok(robot.spatial().expect("fits a spatial robot").dynamics())
    }
}

impl<const N: usize> SizedModel<N> for RobotModel<N> {
    fn fits(_robot: &CheckedRobot) -> bool {
        true
    }
    fn build(robot: &CheckedRobot, prefix: &str) -> Result<Self, InputError> {
        Ok(match robot {
            CheckedRobot::Planar(params) => RobotModel::Chain(PlanarChain::new(
                params
                    .chain::<N>()
                    .map_err(|e| InputError::from_param(prefix, e))?,
            )),
            CheckedRobot::Spatial(robot) => RobotModel::Spatial(robot.dynamics()),
        })
    }
}

/// A controller entry built for `N` coordinates, with its initial state.
#[derive(Clone, Debug, PartialEq)]
pub struct BuiltController<const N: usize> {
    /// The controller, in its initial state.
    pub controller: AnyController<N>,
    /// The run's initial state (rad, rad/s).
    pub initial: State<N>,
    /// With `follow = "task-space"`, the controller's law at the task's size, which the run
    /// applies in place of `controller` (docs/SPEC.md §7.9).
    pub task_space: Option<TaskSpaceLaw<N>>,
}

/// Everything a run of an `N`-coordinate scenario needs, built and checked: the plant (model `M`
/// plus disturbance), the controllers' nominal model, the runner's settings and every controller,
/// in scenario order.
#[derive(Clone, Debug, PartialEq)]
pub struct Built<const N: usize, M> {
    /// The plant the integrator sees.
    pub plant: DisturbedPlant<M, DisturbanceModel>,
    /// The controllers' model (`D0`, `H0`).
    pub nominal: ScaledModel<M>,
    /// Timing, integrator, bounds and actuator limits.
    pub settings: SimSettings<N>,
    /// The scenario's `[initial]` state (rad, rad/s): where a controller that is not one of its
    /// entries starts (a Python controller, say).
    pub initial: State<N>,
    /// One per `[[controllers]]` entry.
    pub controllers: Vec<BuiltController<N>>,
}

/// Work that needs the robot size as a constant: running a controller, evaluating the model.
/// [`CheckedScenario::visit`] calls [`visit`](Self::visit) with the scenario's built parts.
pub trait SizeVisitor {
    /// What the work returns.
    type Output;
    /// Does the work for a scenario of `N` coordinates whose models are `M`.
    fn visit<const N: usize, M: Dynamics<N> + Clone + Sync + 'static>(
        self, scenario: &CheckedScenario, built: &Built<N, M>,
    ) -> Self::Output;
}

/// The checked, size-free parts the sized build reads.
pub(super) struct Parts<'a> {
    pub robot: &'a CheckedRobot,
    pub nominal: &'a NominalParams,
    pub disturbance: &'a DisturbanceModel,
    pub initial: &'a (Vec<f64>, Vec<f64>),
    pub sim: &'a CheckedSim,
    pub controllers: &'a [CheckedController],
}

fn build<const N: usize, M: SizedModel<N>>(parts: &Parts<'_>) -> Result<Built<N, M>, InputError> {
    let plant = DisturbedPlant {
        model: M::build(parts.robot, "robot")?,
        disturbance: parts.disturbance.clone(),
    };
    let nominal = ScaledModel {
        model: M::build(&parts.nominal.robot, "nominal")?,
        kappa: parts.nominal.kappa,
    };
    let sim = parts.sim;
    let mut settings = SimSettings::<N>::from_timing(sim.timing);
    settings.q_bound = sim.q_bound.as_deref().map(to_vector::<N>);
    settings.qdot_bound = sim.qdot_bound.as_deref().map(to_vector::<N>);
    settings.torque_limit = sim.torque_limit.as_deref().map(to_vector::<N>);
    let controllers = parts
        .controllers
        .iter()
        .enumerate()
        .map(|(i, entry)| {
            let at = format!("controllers[{i}]");
            Ok(BuiltController {
                controller: AnyController::<N>::build(&entry.valid)
                    .map_err(|e| InputError::from_config(&at, e))?,
                initial: State::new(to_vector::<N>(&entry.q0), to_vector::<N>(&entry.qdot0)),
                task_space: entry
                    .task_space
                    .map(|coordinates| TaskSpaceLaw::build(&entry.controller, coordinates, &at))
                    .transpose()?,
            })
        })
        .collect::<Result<_, InputError>>()?;
    let (q0, qdot0) = parts.initial;
    Ok(Built {
        plant,
        nominal,
        settings,
        initial: State::new(to_vector::<N>(q0), to_vector::<N>(qdot0)),
        controllers,
    })
}

/// Declares the supported sizes once: the enum of built scenarios, its build, its dispatch and
/// [`SUPPORTED_SIZES`]. A size may have several variants (model types); the first whose model
/// fits the robot is used. Rows are in increasing size.
macro_rules! supported_sizes {
    ($(($n:literal, $variant:ident, $model:ty)),* $(,)?) => {
        /// The size of each row, in order (a size with several model types repeats).
        const ROW_SIZES: [usize; [$($n),*].len()] = [$($n),*];

        /// Every supported number of controlled coordinates (for a planar robot, bodies), in
        /// increasing order: the sizes of the rows below, each once.
        pub const SUPPORTED_SIZES: &[usize] = &distinct::<{ count_distinct(&ROW_SIZES) }>(&ROW_SIZES);

        /// A scenario's parts built for its size, one variant per supported size and model type.
        #[derive(Clone, Debug, PartialEq)]
        #[allow(clippy::large_enum_variant)] // one per scenario; the models are fixed-size
        pub(crate) enum SizedScenario {
            $(
                #[doc = concat!("A robot of ", stringify!($n), " coordinates.")]
                $variant(Built<$n, $model>),
            )*
        }

        impl SizedScenario {
            /// Builds the parts for a robot of `n` coordinates.
            pub(super) fn build(n: usize, parts: &Parts<'_>) -> Result<Self, InputError> {
                $(
                    if n == $n && <$model as SizedModel<$n>>::fits(parts.robot) {
                        return Ok(SizedScenario::$variant(build::<$n, $model>(parts)?));
                    }
                )*
                Err(InputError::invalid(
                    "robot",
                    format!("{n} coordinates"),
                    format!(
                        "{} to {} coordinates",
                        SUPPORTED_SIZES[0],
                        SUPPORTED_SIZES[SUPPORTED_SIZES.len() - 1]
                    ),
                ))
            }

            /// Hands the built parts to `visitor` with the size as a constant.
            pub(super) fn visit<V: SizeVisitor>(
                &self,
                scenario: &CheckedScenario,
                visitor: V,
            ) -> V::Output {
                match self {
                    $( SizedScenario::$variant(built) => visitor.visit(scenario, built), )*
                }
            }
        }
    };
}

/// How many distinct values sorted `sizes` holds.
const fn count_distinct(sizes: &[usize]) -> usize {
    let mut count = 0;
    let mut i = 0;
    while i < sizes.len() {
        if i == 0 || sizes[i] != sizes[i - 1] {
            count += 1;
        }
        i += 1;
    }
    count
}

/// The distinct values of sorted `sizes`, `K` of them ([`count_distinct`]).
const fn distinct<const K: usize>(sizes: &[usize]) -> [usize; K] {
    let mut out = [0; K];
    let (mut i, mut k) = (0, 0);
    while i < sizes.len() {
        if i == 0 || sizes[i] != sizes[i - 1] {
            out[k] = sizes[i];
            k += 1;
        }
        i += 1;
    }
    out
}

supported_sizes!(
    (2, Size2, RobotModel<2>),
    (3, Planar3, TwoLinkClosedForm),
    (3, Spatial3, SpatialDynamics),
    (4, Size4, RobotModel<4>),
    (5, Size5, RobotModel<5>),
    (6, Size6, RobotModel<6>),
    (7, Size7, RobotModel<7>),
    (8, Size8, RobotModel<8>),
    (9, Size9, RobotModel<9>),
    (10, Size10, RobotModel<10>),
    (11, Size11, RobotModel<11>),
    (12, Size12, RobotModel<12>),
    (13, Size13, RobotModel<13>),
    (14, Size14, RobotModel<14>),
    (15, Size15, RobotModel<15>),
    (16, Size16, RobotModel<16>),
);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{MAX_BODIES, MIN_BODIES};
    use crate::spatial::MAX_SPATIAL_COORDINATES;
    use spacearm_control::MAX_COORDINATES;

    #[test]
    fn the_sizes_are_every_size_the_controllers_and_the_models_hold() {
        // Every size from the smallest planar robot to the controllers' capacity, once each, in
        // order, with no gap: a robot that passes the size checks always has a variant.
        let expected: Vec<usize> = (MIN_BODIES..=MAX_COORDINATES).collect();
        assert_eq!(SUPPORTED_SIZES, expected.as_slice());
        assert!(ROW_SIZES.is_sorted(), "{ROW_SIZES:?}");
        // The planar robots' and the spatial robots' limits are the controllers' capacity, and
        // the spatial model holds a free-floating robot of the largest size (one coordinate per
        // joint) with its base.
        assert_eq!(MAX_BODIES, MAX_COORDINATES);
        assert_eq!(MAX_SPATIAL_COORDINATES, MAX_COORDINATES);
        const { assert!(spacearm_model::spatial::MAX_JOINTS >= MAX_COORDINATES) };
        assert_eq!(
            spacearm_model::spatial::MAX_BODIES,
            spacearm_model::spatial::MAX_JOINTS + 1
        );
        assert_eq!(
            (count_distinct(&[2, 3, 3, 4]), distinct::<3>(&[2, 3, 3, 4])),
            (3, [2, 3, 4])
        );
    }
}
