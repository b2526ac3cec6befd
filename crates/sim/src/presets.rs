//! The paper's study (docs/SPEC.md §6) as ready-made [`Scenario`]s, plus an open-loop run, and
//! four runs of the shipped 7-joint satellite arm (docs/SPEC.md §7.7, §7.9).
//!
//! Every planar preset uses the paper's robot and reference, `T = 20 s`, `dt = Tc = 1e-4 s`, RK4,
//! `record.every = 10`, `delta = 1e-3 rad` and the default window (`[5 s, T]` for 20 s runs)
//! unless stated. Each serializes to TOML that [`Scenario::from_toml_str`] reads back equal, so
//! the CLI can print a preset as a file that `run` accepts unchanged.
//!
//! Case 2 is one scenario with three entries that override the initial state
//! (`[[controllers]] initial = { q = 1.5 }`), so its three runs share every other setting and
//! land side by side in one result directory.

use crate::disturbance::DisturbanceTerm;
use crate::hardware::{ActuatorFault, ActuatorSpec, NoiseSpec, SensorSpec};
use crate::scenario::{
    ControllerEntry, InitialState, MetricsSpec, NominalSpec, ReferenceSpec, RobotSpec, Scenario,
    SimSpec,
};
use crate::spatial::{BaseMode, SpatialRobot};
use crate::task::{
    BaseAttitudeSource, DEFAULT_RATE_MARGIN, DampingSpec, NullSpace, TargetSpec, TaskCoordinates,
    TaskSpec,
};
use crate::trajectory::{Sinusoid, SinusoidSum, Trajectory};
use crate::values::NumberOrList;
use spacearm_control::{
    BoundaryKind, BoundaryLayer, ComputedTorquePdConfig, ControllerConfig, Harmonic, HosmcConfig,
    NftsmcConfig, NftsmcDoConfig, NftsmcRbfConfig, NftsmcWnnConfig, NonsingularTsmcConfig,
    OpenLoopConfig, PerCoordinate, TorqueSignal,
};

/// A preset's name and one-line description.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PresetInfo {
    /// Name, as passed to [`preset`].
    pub name: &'static str,
    /// One line on what it reproduces.
    pub description: &'static str,
}

/// Every preset, in the paper's order.
pub const PRESETS: [PresetInfo; 12] = [
    PresetInfo {
        name: "case1",
        description: "Case 1 (Figs. 4-5, Table 2): no uncertainty, no disturbance; NFTSMC vs TSMC",
    },
    PresetInfo {
        name: "case1-hosmc",
        description: "Case 1 (Fig. 6, Table 3): NFTSMC's constant-plus-proportional reaching law vs HOSMC",
    },
    PresetInfo {
        name: "case1-params",
        description: "Case 1 (Fig. 3): NFTSMC with the paper's parameters vs g2 = 1.3/1.9, N = 5/50, b1 = b2 = 0.5/2",
    },
    PresetInfo {
        name: "case2",
        description: "Case 2 (Figs. 7-8): NFTSMC from q(0) = 1.5, 2 and 2.5 rad in every coordinate",
    },
    PresetInfo {
        name: "case3",
        description: "Case 3 (Figs. 9-13, Tables 4, 7, 8): kappa = 0.8 and tau_d; NFTSMC vs NFTSMC-WNN",
    },
    PresetInfo {
        name: "case4",
        description: "Case 4 (Figs. 14-16, Tables 6-8): kappa = 0.8 and tau_d; NFTSMC-WNN vs NFTSMC-RBF vs NFTSMC-DO",
    },
    PresetInfo {
        name: "case3-robust",
        description: "Case 3 on realistic hardware: torque limits, encoder quantization, sensor noise, a 2-period delay, a 2 ms actuator lag and a 50 % loss of joint 1 from 10 s; NFTSMC vs NFTSMC-WNN vs NFTSMC-RBF vs NFTSMC-DO",
    },
    PresetInfo {
        name: "open-loop",
        description: "Open loop, 10 s: tau = [3 sin 1.3t, 2 cos 0.7t, 0.5 - 1.5 sin 2.1t] N·m from q(0) = [0.3, 0.5, -0.4]",
    },
    PresetInfo {
        name: "spatial-open-loop",
        description: "The shipped 7-joint satellite arm, free floating, 10 s of smooth joint torques: the base turns and drifts by reaction",
    },
    PresetInfo {
        name: "spatial-case3",
        description: "The 7-joint free-floating satellite arm tracking a joint trajectory with kappa = 0.8 and a disturbance; NFTSMC vs NFTSMC-WNN vs NFTSMC-DO",
    },
    PresetInfo {
        name: "spatial-reach",
        description: "The 7-joint free-floating satellite arm bringing its tool frame 0.39 m and 30 degrees to a fixed target in 8 s with a disturbance and a nominal model 10 % off per body; NFTSMC-WNN, NFTSMC and computed-torque PD through the resolved-rate layer, and NFTSMC-WNN in task space",
    },
    PresetInfo {
        name: "spatial-capture",
        description: "The reach of spatial-reach, by a servicer whose base drifts at 1 deg/s, to a grasp frame on a client that drifts at 5 mm/s and tumbles at 2 deg/s, approached in 10 s and matched in pose and twist to 20 s; NFTSMC-WNN, NFTSMC and computed-torque PD through the resolved-rate layer, and NFTSMC-WNN in task space",
    },
];

/// The preset of this name, or `None`.
pub fn preset(name: &str) -> Option<Scenario> {
    Some(match name {
        "case1" => case1(),
        "case1-hosmc" => case1_hosmc(),
        "case1-params" => case1_params(),
        "case2" => case2(),
        "case3" => case3(),
        "case4" => case4(),
        "case3-robust" => case3_robust(),
        "open-loop" => open_loop(),
        "spatial-open-loop" => spatial_open_loop(),
        "spatial-case3" => spatial_case3(),
        "spatial-reach" => spatial_reach(),
        "spatial-capture" => spatial_capture(),
        _ => return None,
    })
}

/// Every preset as `(info, scenario)`.
pub fn all() -> Vec<(PresetInfo, Scenario)> {
    PRESETS
        .iter()
        .map(|info| {
            (
                *info,
                preset(info.name).expect("every listed preset exists"),
            )
        })
        .collect()
}

fn base(name: &str) -> Scenario {
    let info = PRESETS
        .iter()
        .find(|p| p.name == name)
        .expect("a listed preset");
    Scenario {
        name: name.to_string(),
        description: info.description.to_string(),
        ..Scenario::default()
    }
}

fn entry(label: &str, config: ControllerConfig) -> ControllerEntry {
    ControllerEntry::new(label, config)
}

fn nftsmc() -> ControllerConfig {
    ControllerConfig::Nftsmc(NftsmcConfig::default())
}

fn with_uncertainty(mut s: Scenario) -> Scenario {
    s.nominal = NominalSpec::Scaled { kappa: 0.8 };
    s.disturbance = vec![DisturbanceTerm::Paper];
    s
}

/// Case 1: NFTSMC vs Case 1's TSMC (the nonsingular TSMC, docs/SPEC.md §3).
pub fn case1() -> Scenario {
    let mut s = base("case1");
    s.controllers = vec![
        entry("NFTSMC", nftsmc()),
        entry(
            "TSMC",
            ControllerConfig::NonsingularTsmc(NonsingularTsmcConfig::default()),
        ),
    ];
    s
}

/// Case 1, Fig. 6: NFTSMC vs HOSMC.
pub fn case1_hosmc() -> Scenario {
    let mut s = base("case1-hosmc");
    s.controllers = vec![
        entry("NFTSMC", nftsmc()),
        entry("HOSMC", ControllerConfig::Hosmc(HosmcConfig::default())),
    ];
    s
}

/// Case 1, Fig. 3: one parameter changed at a time (docs/SPEC.md §6 choice).
pub fn case1_params() -> Scenario {
    let mut s = base("case1-params");
    let variant = |f: &dyn Fn(&mut NftsmcConfig)| {
        let mut c = NftsmcConfig::default();
        f(&mut c);
        ControllerConfig::Nftsmc(c)
    };
    s.controllers = vec![
        entry("paper", nftsmc()),
        entry("g2=1.3", variant(&|c| c.surface.g2 = 1.3)),
        entry("g2=1.9", variant(&|c| c.surface.g2 = 1.9)),
        entry(
            "N=5",
            variant(&|c| c.reaching.n_gain = PerCoordinate::splat(5.0)),
        ),
        entry(
            "N=50",
            variant(&|c| c.reaching.n_gain = PerCoordinate::splat(50.0)),
        ),
        entry(
            "b1=b2=0.5",
            variant(&|c| {
                c.surface.b1 = 0.5;
                c.surface.b2 = 0.5;
            }),
        ),
        entry(
            "b1=b2=2",
            variant(&|c| {
                c.surface.b1 = 2.0;
                c.surface.b2 = 2.0;
            }),
        ),
    ];
    s
}

/// Case 2: NFTSMC from three initial states, as three entries with `initial` overrides.
pub fn case2() -> Scenario {
    let mut s = base("case2");
    s.controllers = [1.5, 2.0, 2.5]
        .iter()
        .map(|&q| ControllerEntry {
            initial: Some(InitialState::uniform(q)),
            ..ControllerEntry::new(format!("q0={q}"), nftsmc())
        })
        .collect();
    s
}

/// Case 3: `kappa = 0.8`, `tau_d`; NFTSMC vs NFTSMC-WNN.
pub fn case3() -> Scenario {
    let mut s = with_uncertainty(base("case3"));
    s.controllers = vec![
        entry("NFTSMC", nftsmc()),
        entry(
            "NFTSMC-WNN",
            ControllerConfig::NftsmcWnn(NftsmcWnnConfig::default()),
        ),
    ];
    s
}

/// Case 4: as Case 3; NFTSMC-WNN vs NFTSMC-RBF vs NFTSMC-DO.
pub fn case4() -> Scenario {
    let mut s = with_uncertainty(base("case4"));
    s.controllers = vec![
        entry(
            "NFTSMC-WNN",
            ControllerConfig::NftsmcWnn(NftsmcWnnConfig::default()),
        ),
        entry(
            "NFTSMC-RBF",
            ControllerConfig::NftsmcRbf(NftsmcRbfConfig::default()),
        ),
        entry(
            "NFTSMC-DO",
            ControllerConfig::NftsmcDo(NftsmcDoConfig::default()),
        ),
    ];
    s
}

/// Actuator ratings of `case3-robust` (N·m; base, shoulder, elbow): about three times the
/// torque Case 3 needs once it tracks (mean |tau| over 3–20 s is about 45, 20 and 9 N·m) and a
/// tenth of the 2000 N·m its sign-switching reaching phase asks for at the start, so the
/// limits shape the reaching phase and leave steady-state authority, as a sized motor would.
pub const ROBUST_TORQUE_LIMIT: [f64; 3] = [150.0, 80.0, 40.0];

/// Case 3 (`kappa = 0.8`, the paper's disturbance) on hardware a space-robotics engineer would
/// recognise, comparing NFTSMC, NFTSMC-WNN, NFTSMC-RBF and NFTSMC-DO (docs/SPEC.md §4.1):
/// - **torque limits** [`ROBUST_TORQUE_LIMIT`] in the plant's actuators (`sim.torque_limit`) and
///   in every controller (its command is clipped to the same rating, so the observer and the
///   networks see the torque that is applied, and the networks' anti-windup,
///   `freeze_when_saturated`, docs/SPEC.md §3.4, holds their weights while a joint saturates);
/// - **encoders** of 17 bits per turn (`q_quantum = 4.8e-5 rad`, 2π/2^17) with white noise of
///   `2e-5 rad` (under half a count: electrical noise and interpolation error);
/// - **rate sensors** (tachometers) with white noise of `1e-3 rad/s`;
/// - a **delay of 2 control periods** (0.2 ms at 10 kHz: one period to sample and one to move
///   the measurement over the joint bus);
/// - a **first-order actuator lag** of 2 ms (a motor driver's current loop of about 80 Hz);
/// - a **loss of effectiveness** of the shoulder (coordinate 1) to 50 % from `t = 10 s`, after
///   every controller has converged (a failed winding phase or a degraded harmonic drive).
///
/// Seeds are fixed, so the preset is deterministic; `examples/sweep-robust.toml` draws them,
/// the noise levels, the delay, the fault and the nominal model's parameter errors.
pub fn case3_robust() -> Scenario {
    let mut s = with_uncertainty(base("case3-robust"));
    let limit = || NumberOrList::List(ROBUST_TORQUE_LIMIT.to_vec());
    s.sim.torque_limit = Some(limit());
    s.sensor = SensorSpec {
        q_noise: Some(NoiseSpec {
            std: NumberOrList::Number(2e-5),
            seed: 1,
            bandwidth: None,
            components: None,
        }),
        qdot_noise: Some(NoiseSpec {
            std: NumberOrList::Number(1e-3),
            seed: 2,
            bandwidth: None,
            components: None,
        }),
        q_quantum: Some(NumberOrList::Number(4.8e-5)),
        delay: 2,
        ..SensorSpec::default()
    };
    s.actuator = ActuatorSpec {
        lag: Some(NumberOrList::Number(0.002)),
        faults: vec![ActuatorFault::Loss {
            coordinate: 1,
            time: 10.0,
            factor: 0.5,
        }],
        ..ActuatorSpec::default()
    };
    let rating = PerCoordinate::from_slice(&ROBUST_TORQUE_LIMIT);
    let mut wnn = NftsmcWnnConfig::default();
    wnn.wnn.freeze_when_saturated = true;
    wnn.torque_limit = rating;
    let mut rbf = NftsmcRbfConfig::default();
    rbf.rbf.freeze_when_saturated = true;
    rbf.torque_limit = rating;
    s.controllers = vec![
        entry(
            "NFTSMC",
            ControllerConfig::Nftsmc(NftsmcConfig {
                torque_limit: rating,
                ..NftsmcConfig::default()
            }),
        ),
        entry("NFTSMC-WNN", ControllerConfig::NftsmcWnn(wnn)),
        entry("NFTSMC-RBF", ControllerConfig::NftsmcRbf(rbf)),
        entry(
            "NFTSMC-DO",
            ControllerConfig::NftsmcDo(NftsmcDoConfig {
                torque_limit: rating,
                ..NftsmcDoConfig::default()
            }),
        ),
    ];
    s
}

/// Open loop: the paper's robot driven by smooth torques, no feedback, no disturbance.
pub fn open_loop() -> Scenario {
    let mut s = base("open-loop");
    s.initial = InitialState {
        q: NumberOrList::List(vec![0.3, 0.5, -0.4]),
        qdot: NumberOrList::Number(0.0),
        ..InitialState::default()
    };
    s.sim = SimSpec {
        duration: 10.0,
        ..SimSpec::default()
    };
    s.controllers = vec![entry(
        "open-loop",
        ControllerConfig::OpenLoop(OpenLoopConfig::new(&[
            TorqueSignal::new(0.0, &[Harmonic::sin(3.0, 1.3)]),
            TorqueSignal::new(0.0, &[Harmonic::cos(2.0, 0.7)]),
            TorqueSignal::new(0.5, &[Harmonic::sin(-1.5, 2.1)]),
        ])),
    )];
    s
}

/// The shipped 7-joint arm on a 500 kg satellite, free floating (docs/SPEC.md §7.7), at
/// `dt = Tc = 1 ms`: its slowest link modes are far slower than the paper's robot's, and RK4 at
/// 1 ms agrees with 0.1 ms to better than 1e-9 rad here.
fn spatial_base(name: &str) -> Scenario {
    let mut s = base(name);
    s.robot = RobotSpec::shipped("satellite-7dof", BaseMode::FreeFloating);
    s.sim = SimSpec {
        duration: 10.0,
        dt: 1e-3,
        control_period: 1e-3,
        ..SimSpec::default()
    };
    s.metrics = MetricsSpec {
        delta: 1e-3,
        window: Some([5.0, 10.0]),
    };
    s
}

/// The disturbance of the spatial presets: two sinusoids per joint, amplitudes (N·m) following
/// each joint's own inertia (the roll joints turn thin links about their axes), so that every
/// joint sees a few tenths of a rad/s², as the paper's robot does.
fn spatial_disturbance() -> DisturbanceTerm {
    let amplitudes = [2.0, 2.0, 0.03, 1.0, 0.02, 0.2, 0.003];
    DisturbanceTerm::Sinusoids {
        coordinates: amplitudes
            .iter()
            .enumerate()
            .map(|(k, &a)| {
                let k = k as f64;
                SinusoidSum::new(
                    0.0,
                    vec![
                        Sinusoid::sin(a, 1.0 + 0.1 * k),
                        Sinusoid::cos(0.5 * a, 2.0 + 0.2 * k),
                    ],
                )
            })
            .collect(),
    }
}

/// The joints (rad) the task presets start from, at rest.
const TASK_START: [f64; 7] = [0.2, 0.4, 0.2, 1.0, 0.2, 0.3, -0.2];

/// An end-effector task on the 7-joint satellite arm, free floating: the tool frame starts at
/// the pose of the joints [`TASK_START`], `(0.2, 0.4, 0.2, 1.0, 0.2, 0.3, -0.2)` rad, (2.3981, 0.7674, -1.7887) m,
/// and goes 0.39 m (by (-0.2, 0.3, 0.15) m) and 30° (about its own (1, 1, 0)/√2 axis) to a fixed
/// target in 8 s, then holds it to 14 s. Three controllers track the joint reference of the
/// resolved-rate layer (docs/SPEC.md §7.9) and a fourth, NFTSMC-WNN, follows the task in task
/// space, all under the spatial disturbance and a nominal model
/// whose masses and inertias are off by 10 % with signs alternating per body (a uniform scale
/// would leave `J*` unchanged).
pub fn spatial_reach() -> Scenario {
    let mut s = spatial_base("spatial-reach");
    s.sim.duration = 14.0;
    s.metrics.window = Some([10.0, 14.0]);
    let errors: Vec<f64> = (0..8)
        .map(|i| if i % 2 == 0 { 0.1 } else { -0.1 })
        .collect();
    s.nominal = NominalSpec::Perturbed {
        mass_error: NumberOrList::List(errors.clone()),
        inertia_error: NumberOrList::List(errors.iter().map(|e| -e).collect()),
        length_error: NumberOrList::Number(0.0),
    };
    s.disturbance = vec![spatial_disturbance()];
    let q0 = TASK_START;
    // The layer makes the joint reference; this one (the initial joints) is not used.
    s.reference = ReferenceSpec::Custom {
        coordinates: q0
            .iter()
            .map(|&q| Trajectory::Sinusoids(wave(q, 0.0, 0.0)))
            .collect(),
    };
    s.initial = InitialState {
        q: NumberOrList::List(q0.to_vec()),
        qdot: NumberOrList::Number(0.0),
        ..InitialState::default()
    };
    s.task = Some(TaskSpec {
        frame: "tool".into(),
        target: Some(TargetSpec {
            position: [2.1981, 1.0674, -1.6387],
            rotation_vector: Some([0.0777, -2.6472, -0.1112]),
            quaternion: None,
            velocity: None,
            angular_velocity: None,
            centre: None,
        }),
        duration: Some(8.0),
        waypoints: None,
        coordinates: TaskCoordinates::Pose,
        gain: 5.0,
        centring: 0.5,
        damping: DampingSpec::default(),
        base_attitude: BaseAttitudeSource::Measured,
        null_space: NullSpace::Centring,
        keep_rate_limits: true,
        rate_margin: DEFAULT_RATE_MARGIN,
    });
    // The arm's actuators deliver the URDF's effort limits, and every controller knows it (its
    // command is clipped to them, and the network's weights are held while a joint saturates,
    // docs/SPEC.md §3.4), as in `case3-robust`.
    let efforts = shipped_efforts("satellite-7dof");
    s.sim.torque_limit = Some(NumberOrList::List(efforts.clone()));
    let rating = PerCoordinate::from_slice(&efforts);
    let mut wnn = NftsmcWnnConfig::default();
    wnn.wnn.initial_weights = PerCoordinate::splat(0.1);
    wnn.wnn.freeze_when_saturated = true;
    wnn.torque_limit = rating;
    let mut task_wnn = wnn;
    task_wnn.reaching.boundary = BoundaryLayer {
        kind: BoundaryKind::Sat,
        phi: 1e-3,
    };
    s.controllers = vec![
        entry("NFTSMC-WNN", ControllerConfig::NftsmcWnn(wnn)),
        entry(
            "NFTSMC",
            ControllerConfig::Nftsmc(NftsmcConfig {
                torque_limit: rating,
                ..NftsmcConfig::default()
            }),
        ),
        entry(
            "PD",
            ControllerConfig::ComputedTorquePd(ComputedTorquePdConfig::default()),
        ),
        // The same NFTSMC-WNN on the task error itself, through the operational-space inertia
        // of the nominal model (docs/SPEC.md §7.9), its torque clipped to the same limits, with
        // a boundary layer of 1 mm (1 mrad) on its switching term.
        entry(
            "NFTSMC-WNN (task space)",
            ControllerConfig::NftsmcWnn(task_wnn),
        )
        .task_space(),
    ];
    s
}

/// The effort limits (N·m) of a shipped robot's joints, in coordinate order.
///
/// # Panics
/// If the robot is not shipped or a joint has no effort limit (the presets' robots are built in
/// and have them: a test of the presets would fail first).
fn shipped_efforts(name: &str) -> Vec<f64> {
    let robot = SpatialRobot::shipped(name, BaseMode::FreeFloating, "robot")
        .expect("a shipped robot loads");
    robot
        .robot()
        .coordinate_limits()
        .iter()
        .map(|l| {
            l.effort
                .expect("the shipped arm's joints have effort limits")
        })
        .collect()
}

/// Capturing a tumbling client (docs/SPEC.md §7.9): the reach of [`spatial_reach`] to a grasp
/// frame that is the same target at `t = 0` but sits on a client whose centre, 0.5 m from the
/// grasp frame, drifts towards the servicer at 5 mm/s while the client tumbles at 2 deg/s about a
/// tilted axis. The approach takes 10 s; from then on the tool frame matches the grasp frame's pose
/// and twist, to 20 s. The servicer drifts: its joints start at rest, its base turning at
/// [`CAPTURE_BASE_RATE`] ([`base_rate_momentum`], docs/SPEC.md §7.9). The loop runs at 5 kHz (`dt = Tc = 0.2 ms`,
/// one row per 10 ms): the joint rates' ripple at the control rate sets the relative twist, which
/// at 1 kHz is about 2 mm/s and 2 mrad/s (docs/SPEC.md §7.9).
pub fn spatial_capture() -> Scenario {
    let mut s = Scenario {
        name: "spatial-capture".into(),
        description: base("spatial-capture").description,
        ..spatial_reach()
    };
    s.sim.duration = 20.0;
    s.sim.dt = 2e-4;
    s.sim.control_period = 2e-4;
    s.record.every = 50;
    s.metrics.window = Some([15.0, 20.0]);
    s.initial.h0 = Some(base_rate_momentum(&TASK_START, CAPTURE_BASE_RATE).to_vec());
    let task = s.task.as_mut().expect("spatial-reach has a task");
    let rate = 2f64.to_radians();
    let axis = [0.3, -0.2, 1.0];
    let norm = axis.iter().map(|a: &f64| a * a).sum::<f64>().sqrt();
    task.duration = Some(10.0);
    let target = task.target.as_mut().expect("spatial-reach has a target");
    target.angular_velocity = Some(axis.map(|a| rate * a / norm));
    target.velocity = Some([-0.0037, -0.0018, 0.0027]);
    let p = target.position;
    target.centre = Some([p[0] + 0.3, p[1] + 0.4, p[2]]);
    s
}

/// The base rate of the drifting servicer of `spatial-capture` at the start (rad/s, world axes:
/// the base starts aligned with the world): 1 deg/s about x. About z the arm's path to the
/// grasp frame passes where the shoulder's two roll joints nearly line up, and the joint-space
/// laws behind the layer lose their lightest joints there (docs/SPEC.md §7.9 gives the runs).
pub const CAPTURE_BASE_RATE: [f64; 3] = [core::f64::consts::PI / 180.0, 0.0, 0.0];

/// The angular momentum (kg·m²/s, world axes) that turns the shipped 7-joint arm's base at `w`
/// (rad/s, world axes, the base aligned with the world) with the joints at rest at `q0`:
/// `h0 = I_c(q0) w`, `I_c` the whole system's rotational inertia about its centre of mass with
/// the joints locked (with the joints at rest the system turns as one body about its fixed
/// centre of mass, docs/SPEC.md §7.7). `spatial-capture` starts from
/// `base_rate_momentum(q0, CAPTURE_BASE_RATE)`.
pub fn base_rate_momentum(q0: &[f64], w: [f64; 3]) -> [f64; 3] {
    use spacearm_model::spatial::{SpatialData, Vec3, composite_inertias, kinematics};
    let robot = SpatialRobot::shipped("satellite-7dof", BaseMode::FreeFloating, "robot")
        .expect("the shipped arm loads");
    let model = robot.model();
    let mut data = Box::new(SpatialData::new());
    kinematics(model, &mut data, q0);
    composite_inertias(model, &mut data);
    let h = data.system_inertia().inertia_about_com() * Vec3::from(w);
    [h.x, h.y, h.z]
}

/// `offset + amplitude sin(omega t)`, or a constant when `amplitude` is 0.
fn wave(offset: f64, amplitude: f64, omega: f64) -> SinusoidSum {
    let terms = if amplitude == 0.0 {
        Vec::new()
    } else {
        vec![Sinusoid::sin(amplitude, omega)]
    };
    SinusoidSum::new(offset, terms)
}

/// Open loop on the 7-joint satellite arm: smooth joint torques (up to 1.5 N·m, less on the light
/// wrist and roll joints) from a bent
/// configuration at rest; the record shows the base's reaction (attitude, drift) and the
/// end effector's path. The reference is the starting configuration, so the errors are the
/// joints' excursions from it.
pub fn spatial_open_loop() -> Scenario {
    let mut s = spatial_base("spatial-open-loop");
    s.initial = InitialState {
        q: NumberOrList::List(vec![0.0, 0.6, 0.0, 1.2, 0.0, 0.5, 0.0]),
        qdot: NumberOrList::Number(0.0),
        ..InitialState::default()
    };
    s.reference = ReferenceSpec::Custom {
        coordinates: [0.0, 0.6, 0.0, 1.2, 0.0, 0.5, 0.0]
            .map(|value| Trajectory::Constant { value })
            .to_vec(),
    };
    let torques: Vec<TorqueSignal> = [
        (1.0, 0.8),
        (1.5, 0.5),
        (0.01, 1.1),
        (0.8, 0.7),
        (0.006, 1.3),
        (0.1, 0.9),
        (0.001, 1.7),
    ]
    .iter()
    .map(|&(a, w)| TorqueSignal::new(0.0, &[Harmonic::sin(a, w)]))
    .collect();
    s.controllers = vec![entry(
        "open-loop",
        ControllerConfig::OpenLoop(OpenLoopConfig::new(&torques)),
    )];
    s
}

/// Case 3 on the 7-joint free-floating satellite arm: the controllers' model is `kappa = 0.8`
/// times the exact reduced model (docs/SPEC.md §7.3), a sinusoidal disturbance acts on every
/// joint, and the joints track slow sinusoids about a working configuration from a
/// start 0.2 rad away. NFTSMC vs NFTSMC-WNN vs NFTSMC-DO with the paper's gains.
pub fn spatial_case3() -> Scenario {
    let mut s = spatial_base("spatial-case3");
    s.nominal = NominalSpec::Scaled { kappa: 0.8 };
    s.disturbance = vec![spatial_disturbance()];
    s.reference = ReferenceSpec::Custom {
        coordinates: [
            wave(0.0, 0.3, 0.5),
            wave(0.6, 0.2, 0.4),
            wave(0.0, 0.2, 0.3),
            wave(1.2, -0.2, 0.5),
            wave(0.0, 0.0, 0.0),
            wave(0.5, 0.2, 0.6),
            wave(0.0, 0.0, 0.0),
        ]
        .into_iter()
        .map(Trajectory::Sinusoids)
        .collect(),
    };
    s.initial = InitialState {
        q: NumberOrList::List(vec![0.2, 0.4, 0.2, 1.0, 0.2, 0.3, -0.2]),
        qdot: NumberOrList::Number(0.0),
        ..InitialState::default()
    };
    // The paper's initial weights are one per coordinate of its robot; here every joint's
    // network starts from the smallest of them.
    let mut wnn = NftsmcWnnConfig::default();
    wnn.wnn.initial_weights = PerCoordinate::splat(0.1);
    s.controllers = vec![
        entry("NFTSMC", nftsmc()),
        entry("NFTSMC-WNN", ControllerConfig::NftsmcWnn(wnn)),
        entry(
            "NFTSMC-DO",
            ControllerConfig::NftsmcDo(NftsmcDoConfig::default()),
        ),
    ];
    s
}
