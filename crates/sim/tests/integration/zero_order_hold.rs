//! The torque is held constant within each control period, and the plant is evaluated at the
//! integrator's own stage times (docs/SPEC.md §4).
//!
//! A logging plant and a logging monitor write into one shared event list: after the sample
//! at `t_k`, every stage evaluation until the next sample must use exactly the torque that
//! sample holds, at a time inside `[t_k, t_k + Tc]`.

use crate::common::{TestPd, paper_loop, paper_plant};
use spacearm_control::Vector;
use spacearm_model::ModelError;
use spacearm_sim::disturbance::paper_disturbance;
use spacearm_sim::simulation::MonitorError;
use spacearm_sim::{DisturbedPlant, DopriSettings, Integrator, Monitor, Plant, Sample};
use std::cell::RefCell;

#[derive(Clone, Copy, Debug)]
enum Event {
    Sample { t: f64, tau: Vector<3> },
    Stage { t: f64, tau: Vector<3> },
}

struct LoggingPlant<'a, P> {
    inner: P,
    log: &'a RefCell<Vec<Event>>,
}

impl<P: Plant<3>> Plant<3> for LoggingPlant<'_, P> {
    fn disturbance(&self, t: f64, out: &mut Vector<3>) {
        self.inner.disturbance(t, out);
    }

    fn acceleration_with(
        &mut self, t: f64, q: &Vector<3>, qdot: &Vector<3>, tau: &Vector<3>, tau_d: &Vector<3>,
        qddot: &mut Vector<3>,
    ) -> Result<(), ModelError> {
        // The disturbance handed in must be the plant's at this very stage time.
        let mut expected = Vector::<3>::zeros();
        self.inner.disturbance(t, &mut expected);
        assert_eq!(*tau_d, expected, "disturbance for stage time {t}");
        self.log.borrow_mut().push(Event::Stage { t, tau: *tau });
        self.inner.acceleration_with(t, q, qdot, tau, tau_d, qddot)
    }
}

struct LoggingMonitor<'a> {
    log: &'a RefCell<Vec<Event>>,
}

impl Monitor<3> for LoggingMonitor<'_> {
    fn watch(&mut self, s: &Sample<3>) -> Result<(), MonitorError> {
        self.log
            .borrow_mut()
            .push(Event::Sample { t: s.t, tau: s.tau });
        Ok(())
    }
}

fn check(integrator: Integrator, dt: f64, tc: f64) {
    let log = RefCell::new(Vec::new());
    // The paper's disturbance, so that every stage's disturbance is checked against its time.
    let plant = LoggingPlant {
        inner: DisturbedPlant {
            model: paper_plant().model,
            disturbance: |t: f64| Vector::<3>::from(paper_disturbance(t)),
        },
        log: &log,
    };
    let mut pd = TestPd::new(None);
    let mut sim = paper_loop(plant, &mut pd, 0.5, dt, tc, integrator);
    let mut monitor = LoggingMonitor { log: &log };
    sim.run(&mut [&mut monitor]).unwrap();
    let log = log.into_inner();

    let mut current: Option<(f64, Vector<3>)> = None;
    let (mut samples, mut stages, mut interior) = (0, 0, 0);
    let mut torques = Vec::new();
    for event in &log {
        match *event {
            Event::Sample { t, tau } => {
                samples += 1;
                torques.push(tau);
                current = Some((t, tau));
            }
            Event::Stage { t, tau } => {
                stages += 1;
                let (tk, held) = current.expect("a stage before the first sample");
                assert_eq!(tau, held, "stage at t = {t} after the sample at {tk}");
                assert!(
                    t >= tk && t <= tk + tc * (1.0 + 1e-12),
                    "stage t = {t}, sample {tk}"
                );
                if t > tk && t < tk + tc {
                    interior += 1;
                }
            }
        }
    }
    assert_eq!(samples, 51);
    assert!(stages >= 4 * 50, "{stages} stage evaluations");
    assert!(interior > 0, "stages inside the intervals");
    assert!(
        torques.windows(2).any(|p| p[0] != p[1]),
        "a feedback run changes its torque between samples"
    );
}

#[test]
fn rk4_holds_the_torque_within_each_sample() {
    check(Integrator::Rk4, 2.5e-3, 1e-2);
}

#[test]
fn dopri5_holds_the_torque_within_each_sample() {
    check(Integrator::Dopri5(DopriSettings::default()), 1e-2, 1e-2);
}
