//! The C functions called from Rust as a C program calls them: a replay of a run gives its
//! torques bit for bit without allocating, and bad input is an error code with a message.
#![allow(unsafe_code)] // calls the C functions
#![allow(missing_docs)]

use spacearm_ffi::*;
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
