//! A counting global allocator proves that `Controller::update` (and `signals`, `reset`) never
//! touch the heap, for every controller, including error paths.
//!
//! Only allocations made on the test's own thread while counting is switched on are counted, so
//! the harness's threads cannot interfere.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use spacearm_control::{
    AnyController, ControlInput, Controller, ControllerConfig, Harmonic, OpenLoopConfig,
    TorqueSignal,
};
use spacearm_model::{ChainParams, ScaledModel, TwoLinkClosedForm, Vector};

struct Counting;

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    /// This thread's count: tests run on several threads at once and must not see each other's.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn note() {
    if COUNTING.with(|c| c.get()) {
        ALLOCATIONS.with(|n| n.set(n.get() + 1));
    }
}

#[allow(unsafe_code)] // a global allocator is unsafe by definition; this one only counts
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note();
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note();
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Counts heap allocations made by `f` on this thread.
fn allocations_in(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(Cell::get);
    COUNTING.with(|c| c.set(true));
    f();
    COUNTING.with(|c| c.set(false));
    ALLOCATIONS.with(Cell::get) - before
}

#[test]
fn the_counter_counts_this_threads_allocations() {
    assert_eq!(
        allocations_in(|| drop(std::hint::black_box(vec![1u8; 8]))),
        1
    );
    let boxes = allocations_in(|| {
        for k in 0..3 {
            drop(std::hint::black_box(Box::new(k)));
        }
    });
    assert_eq!(boxes, 3);
    assert_eq!(allocations_in(|| ()), 0);
}

/// docs/SPEC.md §2's first sample: `q = [2, 2, 2]` at rest, `q_d = [0.2, 0.6, 0.2]`.
fn first_sample() -> ControlInput<3> {
    ControlInput {
        t: 0.0,
        q: Vector::<3>::new(2.0, 2.0, 2.0),
        qdot: Vector::zeros(),
        q_d: Vector::<3>::new(0.2, 0.6, 0.2),
        qdot_d: Vector::zeros(),
        qddot_d: Vector::zeros(),
    }
}

#[test]
fn control_update_never_allocates() {
    // The counter works.
    assert_eq!(
        allocations_in(|| drop(std::hint::black_box(vec![1u8; 16]))),
        1
    );

    let mut nominal = ScaledModel {
        model: TwoLinkClosedForm::new(ChainParams::paper()),
        kappa: 0.8,
    };
    let limited = {
        let mut c = ControllerConfig::default_for("nftsmc_do").unwrap();
        if let ControllerConfig::NftsmcDo(ref mut c) = c {
            c.torque_limit = Some(50.0.into());
        }
        c
    };
    let configs = ControllerConfig::feedback_kinds()
        .map(|k| ControllerConfig::default_for(k).unwrap())
        .chain([limited]);
    for config in configs {
        let mut controller = AnyController::<3>::new(&config).unwrap();
        let mut tau = Vector::<3>::zeros();
        let mut input = first_sample();
        let n = allocations_in(|| {
            for k in 0..2000 {
                input.t = k as f64 * 1e-4;
                input.qdot = Vector::<3>::new(0.3, -0.2, 0.1) * input.t.sin();
                controller
                    .update(&input, &mut nominal, 1e-4, &mut tau)
                    .unwrap();
                std::hint::black_box(controller.signals());
            }
            // Error paths do not allocate either.
            let mut bad = input;
            bad.qdot[1] = f64::NAN;
            assert!(
                controller
                    .update(&bad, &mut nominal, 1e-4, &mut tau)
                    .is_err()
            );
            assert!(
                controller
                    .update(&input, &mut nominal, 0.0, &mut tau)
                    .is_err()
            );
            controller.reset();
        });
        assert_eq!(n, 0, "{} allocated {n} times", config.kind());
    }
}

#[test]
fn open_loop_update_never_allocates() {
    let mut nominal = TwoLinkClosedForm::new(ChainParams::paper());
    let signal = TorqueSignal::new(
        0.5,
        &[Harmonic::sin(3.0, 1.3); spacearm_control::MAX_HARMONICS],
    );
    let config = ControllerConfig::OpenLoop(OpenLoopConfig::new(&[signal; 3]));
    let mut controller = AnyController::<3>::new(&config).unwrap();
    let mut tau = Vector::<3>::zeros();
    let mut input = first_sample();
    let n = allocations_in(|| {
        for k in 0..2000 {
            input.t = k as f64 * 1e-4;
            controller
                .update(&input, &mut nominal, 1e-4, &mut tau)
                .unwrap();
            std::hint::black_box(controller.signals());
        }
        let mut bad = input;
        bad.t = f64::NAN;
        assert!(
            controller
                .update(&bad, &mut nominal, 1e-4, &mut tau)
                .is_err()
        );
        controller.reset();
    });
    assert_eq!(n, 0, "open loop allocated {n} times");
}
