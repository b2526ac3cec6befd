//! The one place the robot size is dispatched. The size of a planar robot is known only when its
//! file is read, but the plant, the controllers and the step loop are generic over `N` (fixed-size,
//! allocation-free). A [`CheckedScenario`] therefore holds its parts already built for its size
//! ([`Built`]), one variant per supported size, and [`CheckedScenario::visit`] hands them to a
//! [`SizeVisitor`] with `N` as a constant. Supported sizes are 2 to 8 bodies (a base and 1 to 7
//! links: the controllers' per-coordinate capacity, [`spacearm_control::MAX_COORDINATES`]);
//! `N = 3` uses the paper's closed form, every other size the general chain.

use super::check::{CheckedController, CheckedScenario, CheckedSim, config_error, settings_error};
use super::robot::{NominalParams, RobotParams, param_error};
use crate::disturbance::DisturbanceModel;
use crate::integrator::State;
use crate::plant::{DisturbedPlant, ModelFromParams};
use crate::runner::SimSettings;
use crate::values::{InvalidValue, to_vector};
use spacearm_control::AnyController;
use spacearm_model::{PlanarChain, ScaledModel, TwoLinkClosedForm};

/// A controller entry built for `N` coordinates, with its initial state.
#[derive(Clone, Debug, PartialEq)]
pub struct BuiltController<const N: usize> {
    /// The controller, in its initial state.
    pub controller: AnyController<N>,
    /// The run's initial state (rad, rad/s).
    pub initial: State<N>,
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
    /// One per `[[controllers]]` entry.
    pub controllers: Vec<BuiltController<N>>,
}

/// Work that needs the robot size as a constant: running a controller, evaluating the model.
/// [`CheckedScenario::visit`] calls [`visit`](Self::visit) with the scenario's built parts.
pub trait SizeVisitor {
    /// What the work returns.
    type Output;
    /// Does the work for a scenario of `N` coordinates whose models are `M`.
    fn visit<const N: usize, M: ModelFromParams<N> + Sync>(
        self, scenario: &CheckedScenario, built: &Built<N, M>,
    ) -> Self::Output;
}

/// The checked, size-free parts the sized build reads.
pub(super) struct Parts<'a> {
    pub robot: &'a RobotParams,
    pub nominal: &'a NominalParams,
    pub disturbance: &'a DisturbanceModel,
    pub sim: &'a CheckedSim,
    pub controllers: &'a [CheckedController],
}

fn build<const N: usize, M: ModelFromParams<N>>(
    parts: &Parts<'_>,
) -> Result<Built<N, M>, InvalidValue> {
    let plant = DisturbedPlant {
        model: M::from_params(
            parts
                .robot
                .chain::<N>()
                .map_err(|e| param_error("robot", e))?,
        ),
        disturbance: parts.disturbance.clone(),
    };
    let nominal = ScaledModel {
        model: M::from_params(
            parts
                .nominal
                .params
                .chain::<N>()
                .map_err(|e| param_error("nominal", e))?,
        ),
        kappa: parts.nominal.kappa,
    };
    let sim = parts.sim;
    let mut settings =
        SimSettings::<N>::new(sim.duration, sim.dt, sim.control_period, sim.integrator)
            .map_err(settings_error)?;
    settings.q_bound = sim.q_bound.as_deref().map(to_vector::<N>);
    settings.qdot_bound = sim.qdot_bound.as_deref().map(to_vector::<N>);
    settings.torque_limit = sim.torque_limit.as_deref().map(to_vector::<N>);
    let controllers = parts
        .controllers
        .iter()
        .enumerate()
        .map(|(i, entry)| {
            Ok(BuiltController {
                controller: AnyController::<N>::new(&entry.controller)
                    .map_err(|e| config_error(i, e))?,
                initial: State::new(to_vector::<N>(&entry.q0), to_vector::<N>(&entry.qdot0)),
            })
        })
        .collect::<Result<_, InvalidValue>>()?;
    Ok(Built {
        plant,
        nominal,
        settings,
        controllers,
    })
}

/// Declares the supported sizes once: the enum of built scenarios, its build and its dispatch.
macro_rules! supported_sizes {
    ($(($n:literal, $variant:ident, $model:ty)),* $(,)?) => {
        /// A scenario's parts built for its size, one variant per supported size.
        #[derive(Clone, Debug, PartialEq)]
        #[allow(clippy::large_enum_variant)] // one per scenario; the models are fixed-size
        pub(crate) enum SizedScenario {
            $(
                #[doc = concat!("A robot of ", stringify!($n), " bodies.")]
                $variant(Built<$n, $model>),
            )*
        }

        /// Every supported robot size (bodies, which is also the number of coordinates).
        pub const SUPPORTED_SIZES: &[usize] = &[$($n),*];

        impl SizedScenario {
            /// Builds the parts for a robot of `n` bodies.
            pub(super) fn build(n: usize, parts: &Parts<'_>) -> Result<Self, InvalidValue> {
                match n {
                    $( $n => Ok(SizedScenario::$variant(build::<$n, $model>(parts)?)), )*
                    _ => Err(InvalidValue::new(
                        "robot.masses",
                        format!("{n} bodies"),
                        format!("one of {SUPPORTED_SIZES:?} bodies"),
                    )),
                }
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

supported_sizes!(
    (2, Bodies2, PlanarChain<2>),
    (3, Bodies3, TwoLinkClosedForm),
    (4, Bodies4, PlanarChain<4>),
    (5, Bodies5, PlanarChain<5>),
    (6, Bodies6, PlanarChain<6>),
    (7, Bodies7, PlanarChain<7>),
    (8, Bodies8, PlanarChain<8>),
);
