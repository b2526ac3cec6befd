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
