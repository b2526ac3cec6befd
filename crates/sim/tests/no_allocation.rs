//! The sampled-data loop allocates nothing per step: with a recorder, the metrics monitor and
//! the paper's proposed controller, a run of 4000 samples makes exactly as many heap
//! allocations as a run of 400 (the recorder's columns are allocated once, at the first sample).
#![allow(unsafe_code)] // a counting global allocator needs `unsafe impl GlobalAlloc`

use spacearm_control::{AnyController, ControllerConfig, Vector};
use spacearm_model::{ChainParams, ScaledModel, TwoLinkClosedForm};
use spacearm_sim::disturbance::DisturbanceModel;
use spacearm_sim::{
    DisturbanceTerm, DisturbedPlant, Integrator, MetricSettings, MetricsMonitor, Recorder,
    Reference, SimSettings, Simulation, State,
};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    /// Allocations made by this thread (the test harness's other threads do not count).
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

fn count() {
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

fn allocations() -> u64 {
    ALLOCATIONS.with(Cell::get)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made by a Case 3-like run of `duration` seconds, setup excluded.
fn allocations_during_run(duration: f64, integrator: Integrator) -> u64 {
    let model = TwoLinkClosedForm::new(ChainParams::paper());
    let disturbance = DisturbanceModel::compile(&[DisturbanceTerm::Paper], 3, "d").unwrap();
    let mut plant = DisturbedPlant { model, disturbance };
    let mut nominal = ScaledModel { model, kappa: 0.8 };
    let mut controller = AnyController::<3>::new(&ControllerConfig::default()).unwrap();
    let reference = Reference::paper();
    let settings = SimSettings::new(duration, 1e-4, 1e-4, integrator).unwrap();
    let initial = State::new(Vector::<3>::new(2.0, 2.0, 2.0), Vector::zeros());
    let mut recorder = Recorder::new(10, settings.periods());
    let mut metrics = MetricsMonitor::<3>::new(MetricSettings::for_duration(duration));
    let mut sim = Simulation::new(
        &mut plant,
        &mut nominal,
        &mut controller,
        &reference,
        initial,
        settings,
    );
    let before = allocations();
    sim.run(&mut [&mut recorder, &mut metrics]).unwrap();
    let after = allocations();
    assert!(recorder.series().len() > 10);
    after - before
}

#[test]
fn the_loop_allocates_nothing_per_step() {
    for integrator in [Integrator::Rk4, Integrator::Dopri5(Default::default())] {
        let short = allocations_during_run(0.04, integrator);
        let long = allocations_during_run(0.4, integrator);
        assert_eq!(
            short, long,
            "{integrator:?}: allocations grow with the run length"
        );
        // Once per run, at the first sample: the column names and one Vec per column (34
        // columns for NFTSMC-WNN on three coordinates).
        assert!(short <= 3 * 34, "{integrator:?}: {short} allocations");
    }
}
