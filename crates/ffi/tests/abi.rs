//! The C functions called from Rust as a C program calls them: a replay of a run gives its
//! torques bit for bit without allocating, and bad input is an error code with a message.
#![allow(unsafe_code)] // calls the C functions
#![allow(missing_docs)]

use spacearm_ffi::*;
use spacearm_model::ChainParams;
use spacearm_sim::spatial::{BaseMode, SpatialRobot};
use spacearm_sim::{presets, run_scenario};
use std::alloc::{GlobalAlloc, Layout, System};
use std::ffi::{CStr, CString};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// Counts allocations made while `COUNTING` is on (on any thread: the tests of this file run
/// one at a time through `LOCK`).
struct Counting;
static COUNTING: AtomicBool = AtomicBool::new(false);
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);
static LOCK: std::sync::Mutex<()> = std::sync::Mutex::new(());

// SAFETY: forwards to the system allocator.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.load(Ordering::SeqCst) {
            ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        }
        // SAFETY: the caller's contract.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: the caller's contract.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

fn last_error() -> String {
    // SAFETY: the thread's last error is a C string.
    unsafe { CStr::from_ptr(spacearm_last_error()) }
        .to_string_lossy()
        .into_owned()
}

#[test]
fn a_replay_of_a_run_gives_its_torques_bit_for_bit_without_allocating() {
    let _guard = LOCK.lock().unwrap();
    for (mut scenario, label) in [
        (presets::case3(), "NFTSMC-WNN"),
        (presets::spatial_case3(), "NFTSMC"),
    ] {
        scenario.sim.duration = 0.2;
        scenario.metrics.window = Some([0.0, 0.2]);
        scenario.record.every = 1;
        let checked = scenario.validate().unwrap();
        let run = run_scenario(&checked);
        let series = &run.run(label).unwrap().series;
        let text = CString::new(checked.file()).unwrap();
        let label_c = CString::new(label).unwrap();
        // SAFETY: valid strings.
        let c = unsafe { spacearm_controller_from_scenario(text.as_ptr(), label_c.as_ptr()) };
        assert!(!c.is_null(), "{}", last_error());
        // SAFETY: a live handle.
        let n = unsafe { spacearm_controller_coordinates(c) };
        assert_eq!(n, checked.n());
        let col = |name: String| series.column(&name).unwrap();
        let t = series.column("t").unwrap();
        let (q, qdot, tau): (Vec<_>, Vec<_>, Vec<_>) = (
            (0..n).map(|i| col(format!("q{i}"))).collect(),
            (0..n).map(|i| col(format!("qdot{i}"))).collect(),
            (0..n).map(|i| col(format!("tau{i}"))).collect(),
        );
        let mut buffers = [[0.0; SPACEARM_MAX_COORDINATES]; 6];
        ALLOCATIONS.store(0, Ordering::SeqCst);
        COUNTING.store(true, Ordering::SeqCst);
        let mut differ = 0;
        for k in 0..t.len() - 1 {
            let [qk, qdotk, q_d, qdot_d, qddot_d, out] = &mut buffers;
            for i in 0..n {
                qk[i] = q[i][k];
                qdotk[i] = qdot[i][k];
            }
            // SAFETY: a live handle and arrays of at least `n` values.
            let status = unsafe {
                spacearm_controller_reference(
                    c,
                    t[k],
                    q_d.as_mut_ptr(),
                    qdot_d.as_mut_ptr(),
                    qddot_d.as_mut_ptr(),
                );
                spacearm_controller_update(
                    c,
                    t[k],
                    qk.as_ptr(),
                    qdotk.as_ptr(),
                    q_d.as_ptr(),
                    qdot_d.as_ptr(),
                    qddot_d.as_ptr(),
                    out.as_mut_ptr(),
                )
            };
            assert_eq!(status, SPACEARM_OK);
            differ += (0..n)
                .filter(|&i| out[i].to_bits() != tau[i][k].to_bits())
                .count();
        }
        COUNTING.store(false, Ordering::SeqCst);
        assert_eq!(differ, 0, "{label}: torques that differ from the run's");
        assert_eq!(
            ALLOCATIONS.load(Ordering::SeqCst),
            0,
            "{label}: allocations in update"
        );
        // Reset: the first sample's torque again.
        let [qk, qdotk, q_d, qdot_d, qddot_d, out] = &mut buffers;
        for i in 0..n {
            qk[i] = q[i][0];
            qdotk[i] = qdot[i][0];
        }
        // SAFETY: as above.
        unsafe {
            assert_eq!(spacearm_controller_reset(c), SPACEARM_OK);
            spacearm_controller_reference(
                c,
                0.0,
                q_d.as_mut_ptr(),
                qdot_d.as_mut_ptr(),
                qddot_d.as_mut_ptr(),
            );
            spacearm_controller_update(
                c,
                0.0,
                qk.as_ptr(),
                qdotk.as_ptr(),
                q_d.as_ptr(),
                qdot_d.as_ptr(),
                qddot_d.as_ptr(),
                out.as_mut_ptr(),
            );
            spacearm_controller_free(c);
        }
        assert_eq!(out[0].to_bits(), tau[0][0].to_bits());
    }
}

#[test]
fn bad_input_is_an_error_code_with_a_message() {
    let _guard = LOCK.lock().unwrap();
    let text = CString::new(presets::case3().to_toml_string().unwrap()).unwrap();
    // SAFETY: valid strings, null pointers where the functions accept them.
    unsafe {
        let c = spacearm_controller_from_scenario(text.as_ptr(), c"PID".as_ptr());
        assert!(c.is_null());
        assert!(
            last_error().contains(
                r#"label "PID": the scenario's controllers are ["NFTSMC", "NFTSMC-WNN"]"#
            ),
            "{}",
            last_error()
        );
        let c = spacearm_controller_from_scenario(c"[sim]\nduration = -1".as_ptr(), c"x".as_ptr());
        assert!(c.is_null());
        assert!(last_error().contains("sim.duration"), "{}", last_error());
        // A task scenario's joint reference comes from the measured state, which a controller
        // created from its text does not hold.
        let reach = CString::new(presets::spatial_reach().to_toml_string().unwrap()).unwrap();
        let c = spacearm_controller_from_scenario(reach.as_ptr(), c"NFTSMC-WNN".as_ptr());
        assert!(c.is_null());
        assert!(
            last_error().contains("end-effector task"),
            "{}",
            last_error()
        );
        assert!(spacearm_controller_from_scenario(std::ptr::null(), c"x".as_ptr()).is_null());
        assert_eq!(last_error(), "scenario_toml is null");
        let c = spacearm_controller_from_scenario(text.as_ptr(), c"NFTSMC".as_ptr());
        assert!(!c.is_null());
        let mut x = [0.0; 3];
        x[1] = f64::NAN;
        let z = [0.0; 3];
        let mut out = [7.0; 3];
        let status = spacearm_controller_update(
            c,
            0.0,
            x.as_ptr(),
            z.as_ptr(),
            z.as_ptr(),
            z.as_ptr(),
            z.as_ptr(),
            out.as_mut_ptr(),
        );
        assert_eq!(status, SPACEARM_ERROR_INPUT);
        assert_eq!(last_error(), "q[1] = NaN is not finite");
        assert_eq!(out, [7.0; 3], "tau unchanged");
        let status = spacearm_controller_update(
            c,
            0.0,
            std::ptr::null(),
            z.as_ptr(),
            z.as_ptr(),
            z.as_ptr(),
            z.as_ptr(),
            out.as_mut_ptr(),
        );
        assert_eq!(status, SPACEARM_ERROR_INPUT);
        assert_eq!(last_error(), "q is null");
        assert_eq!(
            spacearm_controller_reset(std::ptr::null_mut()),
            SPACEARM_ERROR_INPUT
        );
        assert_eq!(spacearm_controller_coordinates(std::ptr::null()), 0);
        spacearm_controller_free(c);
        spacearm_controller_free(std::ptr::null_mut());
    }
}

// ---- Controllers from parameter structs ----

const M: usize = SPACEARM_MAX_COORDINATES;
const SIGN: SpacearmBoundary = SpacearmBoundary {
    kind: SPACEARM_BOUNDARY_SIGN,
    phi: 0.0,
};
const PAPER_SURFACE: SpacearmNftsm = SpacearmNftsm {
    b1: 1.0,
    b2: 1.0,
    g1: 2.0,
    g2: 5.0 / 3.0,
};
const PAPER_BOUND: SpacearmStateBound = SpacearmStateBound {
    a0: 1.0,
    a1: 2.2,
    a2: 2.8,
};

/// `n` entries `v`, the rest NaN (never read).
fn per(n: usize, v: f64) -> [f64; M] {
    std::array::from_fn(|i| if i < n { v } else { f64::NAN })
}

/// The nominal model `kappa D` of the paper's planar robot (Case 3's).
fn planar_model(kappa: f64) -> SpacearmModel {
    let satellite =
        SpatialRobot::shipped("satellite-7dof", BaseMode::FreeFloating, "robot").unwrap();
    SpacearmModel {
        kind: SPACEARM_MODEL_PLANAR,
        kappa,
        planar: SpacearmPlanarChain::from_params(&ChainParams::paper()),
        // Not read for a planar model.
        spatial: SpacearmSpatialTree::from_model(satellite.model(), SPACEARM_BASE_FREE_FLOATING),
    }
}

/// The nominal model `kappa D` of the shipped 7-joint satellite arm, free floating
/// (spatial-case3's).
fn spatial_model(kappa: f64) -> SpacearmModel {
    let satellite =
        SpatialRobot::shipped("satellite-7dof", BaseMode::FreeFloating, "robot").unwrap();
    SpacearmModel {
        kind: SPACEARM_MODEL_SPATIAL,
        kappa,
        planar: SpacearmPlanarChain::from_params(&ChainParams::paper()),
        spatial: SpacearmSpatialTree::from_model(satellite.model(), SPACEARM_BASE_FREE_FLOATING),
    }
}

/// Case 3's NFTSMC-WNN (docs/SPEC.md §3, Table 5).
fn case3_wnn() -> SpacearmNftsmcWnnParams {
    let mut initial_weights = per(3, 0.0);
    initial_weights[..3].copy_from_slice(&[0.1, 0.2, 0.5]);
    SpacearmNftsmcWnnParams {
        n: 3,
        surface: PAPER_SURFACE,
        reaching: SpacearmReaching {
            eps: 0.5,
            boundary: SIGN,
        },
        wnn: SpacearmNetwork {
            levels: 3,
            centres: [-1.0, 0.0, 1.0, f64::NAN, f64::NAN],
            dilation: 2.0,
            learning_rate: 0.01,
            initial_weights,
            leakage: 0.0,
            weight_min: f64::NEG_INFINITY,
            weight_max: f64::INFINITY,
            n_hat_initial: per(3, 20.0),
            n_learning_rate: 0.01,
            n_leakage: 0.0,
            n_hat_min: f64::NEG_INFINITY,
            n_hat_max: f64::INFINITY,
            rho_min: f64::NEG_INFINITY,
            freeze_when_saturated: 0,
        },
        torque_limit: per(3, f64::INFINITY),
    }
}

/// The paper's model-based NFTSMC for `n` coordinates.
fn paper_nftsmc(n: usize) -> SpacearmNftsmcParams {
    SpacearmNftsmcParams {
        n,
        surface: PAPER_SURFACE,
        reaching: SpacearmProportionalReaching {
            eps: 0.5,
            n_gain: per(n, 20.0),
            boundary: SIGN,
        },
        bound: PAPER_BOUND,
        torque_limit: per(n, f64::INFINITY),
    }
}

/// spatial-case3's NFTSMC-DO.
fn spatial_case3_do() -> SpacearmNftsmcDoParams {
    SpacearmNftsmcDoParams {
        n: 7,
        surface: PAPER_SURFACE,
        reaching: SpacearmProportionalReaching {
            eps: 0.5,
            n_gain: per(7, 20.0),
            boundary: SIGN,
        },
        observer: SpacearmObserver { gain: per(7, 50.0) },
        torque_limit: per(7, f64::INFINITY),
    }
}

/// A handle from structs: `init` called on a fresh storage, counting its allocations.
fn typed(
    init: impl FnOnce(*mut SpacearmStorage) -> *mut SpacearmController,
) -> (
    Box<std::mem::MaybeUninit<SpacearmStorage>>,
    *mut SpacearmController,
    usize,
) {
    let mut storage = Box::<SpacearmStorage>::new_uninit();
    ALLOCATIONS.store(0, Ordering::SeqCst);
    COUNTING.store(true, Ordering::SeqCst);
    let c = init(storage.as_mut_ptr());
    COUNTING.store(false, Ordering::SeqCst);
    (storage, c, ALLOCATIONS.load(Ordering::SeqCst))
}

#[test]
fn structs_give_the_scenarios_torques_bit_for_bit_without_allocating() {
    let _guard = LOCK.lock().unwrap();
    type Init = Box<dyn Fn(*mut SpacearmStorage) -> *mut SpacearmController>;
    let cases: [(_, &str, f64, Init); 3] = [
        (presets::case3(), "NFTSMC-WNN", 0.1, {
            let (p, m) = (case3_wnn(), planar_model(0.8));
            Box::new(move |s| unsafe { spacearm_controller_init_nftsmc_wnn(s, &p, &m, 1e-4) })
        }),
        (presets::spatial_case3(), "NFTSMC", 1.0, {
            let (p, m) = (paper_nftsmc(7), spatial_model(0.8));
            Box::new(move |s| unsafe { spacearm_controller_init_nftsmc(s, &p, &m, 1e-3) })
        }),
        (presets::spatial_case3(), "NFTSMC-DO", 1.0, {
            let (p, m) = (spatial_case3_do(), spatial_model(0.8));
            Box::new(move |s| unsafe { spacearm_controller_init_nftsmc_do(s, &p, &m, 1e-3) })
        }),
    ];
    for (mut scenario, label, duration, init) in cases {
        scenario.sim.duration = duration;
        scenario.metrics.window = Some([0.0, duration]);
        scenario.record.every = 1;
        let checked = scenario.validate().unwrap();
        let run = run_scenario(&checked);
        let series = &run.run(label).unwrap().series;
        let text = CString::new(checked.file()).unwrap();
        let label_c = CString::new(label).unwrap();
        // SAFETY: valid strings.
        let from_text =
            unsafe { spacearm_controller_from_scenario(text.as_ptr(), label_c.as_ptr()) };
        assert!(!from_text.is_null(), "{}", last_error());
        let (_storage, c, at_creation) = typed(init);
        assert!(!c.is_null(), "{label}: {}", last_error());
        assert_eq!(at_creation, 0, "{label}: allocations at creation");
        let n = checked.n();
        // SAFETY: live handles.
        unsafe {
            assert_eq!(spacearm_controller_coordinates(c), n);
            assert_eq!(
                spacearm_controller_period(c),
                spacearm_controller_period(from_text)
            );
        }
        let col = |name: String| series.column(&name).unwrap();
        let t = series.column("t").unwrap();
        let (q, qdot): (Vec<_>, Vec<_>) = (
            (0..n).map(|i| col(format!("q{i}"))).collect(),
            (0..n).map(|i| col(format!("qdot{i}"))).collect(),
        );
        let tau_run: Vec<_> = (0..n).map(|i| col(format!("tau{i}"))).collect();
        let mut b = [[0.0; M]; 7];
        let (mut differ, mut from_run, mut allocations) = (0, 0, 0);
        let samples = t.len() - 1;
        assert!(samples >= 1000, "{label}: {samples} samples");
        for k in 0..samples {
            let [qk, qdotk, q_d, qdot_d, qddot_d, out, expected] = &mut b;
            for i in 0..n {
                qk[i] = q[i][k];
                qdotk[i] = qdot[i][k];
            }
            // SAFETY: live handles and arrays of at least `n` values.
            unsafe {
                spacearm_controller_reference(
                    from_text,
                    t[k],
                    q_d.as_mut_ptr(),
                    qdot_d.as_mut_ptr(),
                    qddot_d.as_mut_ptr(),
                );
                let status = spacearm_controller_update(
                    from_text,
                    t[k],
                    qk.as_ptr(),
                    qdotk.as_ptr(),
                    q_d.as_ptr(),
                    qdot_d.as_ptr(),
                    qddot_d.as_ptr(),
                    expected.as_mut_ptr(),
                );
                assert_eq!(status, SPACEARM_OK);
                ALLOCATIONS.store(0, Ordering::SeqCst);
                COUNTING.store(true, Ordering::SeqCst);
                let status = spacearm_controller_update(
                    c,
                    t[k],
                    qk.as_ptr(),
                    qdotk.as_ptr(),
                    q_d.as_ptr(),
                    qdot_d.as_ptr(),
                    qddot_d.as_ptr(),
                    out.as_mut_ptr(),
                );
                COUNTING.store(false, Ordering::SeqCst);
                allocations += ALLOCATIONS.load(Ordering::SeqCst);
                assert_eq!(status, SPACEARM_OK, "{}", last_error());
            }
            differ += (0..n)
                .filter(|&i| out[i].to_bits() != expected[i].to_bits())
                .count();
            from_run += (0..n)
                .filter(|&i| out[i].to_bits() != tau_run[i][k].to_bits())
                .count();
        }
        assert_eq!(
            differ, 0,
            "{label}: torques that differ from the scenario's controller"
        );
        assert_eq!(from_run, 0, "{label}: torques that differ from the run's");
        assert_eq!(allocations, 0, "{label}: allocations in update");
        // A handle from structs has no reference; it resets to its first torque; it ends without
        // freeing its storage.
        let [qk, qdotk, q_d, qdot_d, qddot_d, out, _] = &mut b;
        for i in 0..n {
            qk[i] = q[i][0];
            qdotk[i] = qdot[i][0];
        }
        // SAFETY: as above.
        unsafe {
            let status = spacearm_controller_reference(
                c,
                0.0,
                q_d.as_mut_ptr(),
                qdot_d.as_mut_ptr(),
                qddot_d.as_mut_ptr(),
            );
            assert_eq!(status, SPACEARM_ERROR_INPUT);
            assert!(last_error().contains("no reference"), "{}", last_error());
            spacearm_controller_reference(
                from_text,
                0.0,
                q_d.as_mut_ptr(),
                qdot_d.as_mut_ptr(),
                qddot_d.as_mut_ptr(),
            );
            assert_eq!(spacearm_controller_reset(c), SPACEARM_OK);
            spacearm_controller_update(
                c,
                0.0,
                qk.as_ptr(),
                qdotk.as_ptr(),
                q_d.as_ptr(),
                qdot_d.as_ptr(),
                qddot_d.as_ptr(),
                out.as_mut_ptr(),
            );
            spacearm_controller_free(c);
            spacearm_controller_free(from_text);
        }
        assert_eq!(
            out[0].to_bits(),
            tau_run[0][0].to_bits(),
            "{label}: after reset"
        );
    }
}

/// `init` of a handle in a fresh storage: null and the last error, or panics on success.
fn refused(init: impl FnOnce(*mut SpacearmStorage) -> *mut SpacearmController) -> String {
    let mut storage = Box::<SpacearmStorage>::new_uninit();
    let c = init(storage.as_mut_ptr());
    assert!(c.is_null(), "accepted");
    last_error()
}

#[test]
fn each_refused_field_is_named_with_its_value_and_what_was_expected() {
    let _guard = LOCK.lock().unwrap();
    let planar = planar_model(0.8);
    let spatial = spatial_model(0.8);
    let wnn = |edit: &dyn Fn(&mut SpacearmNftsmcWnnParams, &mut SpacearmModel)| {
        let (mut p, mut m) = (case3_wnn(), planar);
        edit(&mut p, &mut m);
        // SAFETY: valid structs.
        refused(|s| unsafe { spacearm_controller_init_nftsmc_wnn(s, &p, &m, 1e-4) })
    };
    let nftsmc = |edit: &dyn Fn(&mut SpacearmNftsmcParams, &mut SpacearmModel)| {
        let (mut p, mut m) = (paper_nftsmc(7), spatial);
        edit(&mut p, &mut m);
        // SAFETY: valid structs.
        refused(|s| unsafe { spacearm_controller_init_nftsmc(s, &p, &m, 1e-3) })
    };
    let cases: Vec<(String, &str)> = vec![
        // NaN, in a controller's field and in a model's.
        (
            wnn(&|p, _| p.wnn.dilation = f64::NAN),
            "`nftsmc_wnn.wnn.dilation` = NaN: expected a finite number",
        ),
        (
            nftsmc(&|p, _| p.reaching.n_gain[2] = f64::NAN),
            "`nftsmc.reaching.n_gain[2]` = NaN: expected a finite number",
        ),
        (
            wnn(&|_, m| m.planar.masses[1] = f64::NAN),
            "model.planar.masses[1] = NaN: expected a finite number",
        ),
        (
            nftsmc(&|_, m| m.spatial.bodies[3].translation[1] = f64::NAN),
            "`model.spatial.bodies[3].translation`: a pose or centre of mass is not finite",
        ),
        // Out of range.
        (
            wnn(&|p, _| p.surface.g2 = 2.5),
            "`nftsmc_wnn.surface.g2` = 2.5: expected in (1, 2)",
        ),
        (
            wnn(&|p, _| p.wnn.initial_weights[1] = f64::INFINITY),
            "`nftsmc_wnn.wnn.initial_weights[1]` = inf: expected a finite number",
        ),
        (
            nftsmc(&|p, _| {
                p.torque_limit = per(7, 100.0);
                p.torque_limit[4] = -1.0;
            }),
            "`nftsmc.torque_limit[4]` = -1: expected positive",
        ),
        (
            nftsmc(&|p, _| p.torque_limit[4] = 100.0),
            "`nftsmc.torque_limit[0]` = inf: expected a finite number",
        ),
        (
            wnn(&|_, m| m.kappa = 0.0),
            "`model.kappa` = 0: expected a positive number",
        ),
        (
            wnn(&|_, m| m.planar.com_offsets[2] = 1.5),
            "model.planar.com_offsets[2] = 1.5: expected a value in [0, L_i]",
        ),
        (
            nftsmc(&|_, m| m.spatial.bodies[3].inertia.mass = -1.0),
            "`model.spatial.bodies[3].inertia`: mass -1 kg: expected a finite positive mass",
        ),
        (
            nftsmc(&|_, m| m.spatial.base.rotational[0] = 1e-3),
            "`model.spatial.base`: inertia breaks `positive definite` (smallest principal value -6.7",
        ),
        // Counts: n = 0, n > max, n not the model's, and the model's own counts.
        (
            wnn(&|p, _| p.n = 0),
            "`nftsmc_wnn.n` = 0: expected the model's 3 coordinates",
        ),
        (
            wnn(&|p, _| p.n = 17),
            "`nftsmc_wnn.n` = 17: expected the model's 3 coordinates",
        ),
        (
            wnn(&|_, m| m.planar.n = 17),
            "`model.planar.n` = 17: expected 2 to 16 bodies",
        ),
        (
            nftsmc(&|_, m| m.spatial.joints = 0),
            "`model.spatial.joints` = 0: expected 1 to 16",
        ),
        (
            nftsmc(&|_, m| m.spatial.joints = usize::MAX),
            "`model.spatial.joints` = 18446744073709551615: expected 1 to 16",
        ),
        (
            wnn(&|p, _| p.wnn.levels = 6),
            "`nftsmc_wnn.wnn.levels` = 6: expected 1 to 5 centre levels",
        ),
        (
            wnn(&|p, _| p.wnn.centres[2] = -2.0),
            "`nftsmc_wnn.wnn.centres[2]` = -2: expected strictly increasing values",
        ),
        // Bodies: parent, axis, coordinate, joint kind, rotation.
        (
            nftsmc(&|_, m| m.spatial.bodies[2].parent = 3),
            "`model.spatial.bodies[2].parent`: no body 3 to attach to",
        ),
        (
            nftsmc(&|_, m| m.spatial.bodies[0].axis = [0.0; 3]),
            "`model.spatial.bodies[0].axis`: joint axis has length 0: expected a non-zero vector",
        ),
        (
            nftsmc(&|_, m| m.spatial.bodies[4].coordinate = 1),
            "`model.spatial.bodies[4].coordinate`: coordinate 1 is out of range or already used",
        ),
        (
            nftsmc(&|_, m| m.spatial.bodies[1].kind = 2),
            "`model.spatial.bodies[1].kind`: 2: expected 0 (revolute) or 1 (prismatic)",
        ),
        (
            nftsmc(&|_, m| m.spatial.bodies[1].rotation[0] = 2.0),
            "`model.spatial.bodies[1].rotation`: |RᵀR - 1| = 3e0",
        ),
        // Choices.
        (
            wnn(&|p, _| p.reaching.boundary.kind = 3),
            "`nftsmc_wnn.reaching.boundary.kind` = 3: expected 0 (sign), 1 (sat) or 2 (tanh)",
        ),
        (
            wnn(&|_, m| m.kind = 2),
            "`model.kind` = 2: expected 0 (planar) or 1 (spatial)",
        ),
        (
            nftsmc(&|_, m| m.spatial.base_mode = 9),
            "`model.spatial.base_mode` = 9: expected 0 (free-floating) or 1 (attitude-controlled)",
        ),
        (
            wnn(&|p, _| p.wnn.freeze_when_saturated = 2),
            "`nftsmc_wnn.wnn.freeze_when_saturated` = 2: expected 0 (off) or 1 (on)",
        ),
    ];
    for (message, expected) in &cases {
        assert!(message.contains(expected), "{message:?} lacks {expected:?}");
    }
    // The period and null pointers.
    let (p, m) = (case3_wnn(), planar);
    // SAFETY: valid structs or null pointers, which the functions accept.
    unsafe {
        let message = refused(|s| spacearm_controller_init_nftsmc_wnn(s, &p, &m, f64::NAN));
        assert_eq!(message, "`period` = NaN: expected a positive number (s)");
        let message =
            refused(|s| spacearm_controller_init_nftsmc_wnn(s, std::ptr::null(), &m, 1e-4));
        assert_eq!(message, "params is null");
        let message =
            refused(|s| spacearm_controller_init_nftsmc_wnn(s, &p, std::ptr::null(), 1e-4));
        assert_eq!(message, "model is null");
        let c = spacearm_controller_init_nftsmc_wnn(std::ptr::null_mut(), &p, &m, 1e-4);
        assert!(c.is_null());
        assert_eq!(last_error(), "storage is null");
    }
}

#[test]
fn no_bit_pattern_in_the_structs_panics() {
    let _guard = LOCK.lock().unwrap();
    // Every bit pattern is a valid value of these structs (numbers and arrays of numbers): fill
    // them with random bytes, some entries with a good struct's, and require an answer that is a
    // handle or an input error, never a caught panic.
    let mut state = 0x9e37_79b9_7f4a_7c15_u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    let good = (paper_nftsmc(7), spatial_model(0.8));
    let (mut accepted, mut refused) = (0, 0);
    for round in 0..2000 {
        let (mut p, mut m) = good;
        // SAFETY: the structs hold only f64, u32 and usize (padding included, any byte is
        // valid); the writes stay inside them.
        unsafe {
            let bytes = |ptr: *mut u8, len: usize, next: &mut dyn FnMut() -> u64| {
                for _ in 0..(1 + next() % 4) {
                    let at = (next() as usize) % len;
                    *ptr.add(at) = next() as u8;
                }
            };
            if round % 2 == 0 {
                bytes((&raw mut p).cast(), size_of_val(&p), &mut next);
            } else {
                bytes((&raw mut m).cast(), size_of_val(&m), &mut next);
            }
        }
        let mut storage = Box::<SpacearmStorage>::new_uninit();
        // SAFETY: valid structs.
        let c = unsafe { spacearm_controller_init_nftsmc(storage.as_mut_ptr(), &p, &m, 1e-3) };
        if c.is_null() {
            refused += 1;
            assert!(
                !last_error().starts_with("internal error"),
                "{}",
                last_error()
            );
        } else {
            accepted += 1;
            // SAFETY: a live handle.
            unsafe { spacearm_controller_free(c) };
        }
    }
    // Both answers occur: the test reaches the checks and the builds.
    assert!(
        accepted > 100 && refused > 100,
        "{accepted} accepted, {refused} refused"
    );
}

/// The stack (bytes) the largest creation from structs is given: 2 MiB, Rust's default for a
/// thread. It needed between 1.19 and 1.31 MiB in the test build (found by running this test
/// with `SPACEARM_CREATION_STACK=BYTES`; 1.19 MiB overflows).
const CREATION_STACK: usize = 2 << 20;

#[test]
fn the_largest_handle_is_built_on_a_bounded_stack() {
    let _guard = LOCK.lock().unwrap();
    // A network controller on 16 coordinates, the largest kind at the largest size, built on a
    // thread whose stack is CREATION_STACK (an overflow aborts the test run), then one update.
    let n = 16;
    let stack = std::env::var("SPACEARM_CREATION_STACK")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(CREATION_STACK);
    let mut chain = SpacearmPlanarChain::from_params(&ChainParams::paper());
    chain.n = n;
    for i in 0..n {
        chain.masses[i] = 4.0;
        chain.inertias[i] = 1.5;
        chain.lengths[i] = 1.0;
        chain.com_offsets[i] = if i == 0 { 0.0 } else { 0.5 };
    }
    let mut model = planar_model(0.8);
    model.planar = chain;
    let mut params = case3_wnn();
    params.n = n;
    params.wnn.initial_weights = per(n, 0.1);
    params.wnn.n_hat_initial = per(n, 20.0);
    params.torque_limit = per(n, f64::INFINITY);
    let mut storage = Box::<SpacearmStorage>::new_uninit();
    let address = storage.as_mut_ptr() as usize;
    let built = std::thread::Builder::new()
        .stack_size(stack)
        .spawn(move || {
            // SAFETY: valid structs and a storage owned by the caller, not used meanwhile.
            let c = unsafe {
                spacearm_controller_init_nftsmc_wnn(address as *mut _, &params, &model, 1e-4)
            };
            (c as usize, last_error())
        })
        .unwrap()
        .join()
        .unwrap();
    assert_ne!(built.0, 0, "{}", built.1);
    let c = built.0 as *mut SpacearmController;
    let (x, mut tau) = ([0.1; M], [f64::NAN; M]);
    // SAFETY: a live handle, arrays of `n` values.
    unsafe {
        assert_eq!(spacearm_controller_coordinates(c), n);
        let status = spacearm_controller_update(
            c,
            0.0,
            x.as_ptr(),
            x.as_ptr(),
            x.as_ptr(),
            x.as_ptr(),
            x.as_ptr(),
            tau.as_mut_ptr(),
        );
        assert_eq!(status, SPACEARM_OK, "{}", last_error());
        spacearm_controller_free(c);
    }
    assert!(tau[..n].iter().all(|v| v.is_finite()));
    drop(storage);
}
