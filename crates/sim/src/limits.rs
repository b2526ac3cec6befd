//! How close a spatial run came to its robot's joint limits (docs/SPEC.md §7.10): the URDF's
//! `<limit>` position ranges, rates and efforts, checked on the true state and the applied
//! torque at every control sample. The limits do not enter the dynamics; a run reports them.

use serde::{Deserialize, Serialize};
use spacearm_urdf::JointLimit;

use crate::simulation::{Monitor, MonitorError, Sample};
use crate::spatial::{BaseMode, SpatialRobot};

/// A run's margins to its joint limits (docs/SPEC.md §7.10). Each field is `None` when no
/// controlled coordinate has that kind of limit.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LimitMetrics {
    /// The smallest distance of a joint to the nearer end of its position range over the run
    /// (rad or m); negative when a joint left its range.
    pub position_margin: Option<f64>,
    /// The largest `|qdot_i| / velocity_i` over the run (1 is at the limit).
    pub peak_rate_ratio: Option<f64>,
    /// The largest `|tau_i| / effort_i` of the applied torque over the run (1 is at the limit).
    pub peak_effort_ratio: Option<f64>,
    /// The time some joint spent outside its position range or over its rate or effort limit
    /// (s): the control periods that began with a limit exceeded.
    pub time_over_limits: f64,
}

/// The limits of each controlled coordinate of `robot`: none for an attitude-controlled base's
/// three chart coordinates, then the joints' `<limit>` in coordinate order. `None` when the
/// robot has no limit at all.
pub fn controlled_limits(robot: &SpatialRobot) -> Option<Vec<JointLimit>> {
    let joints = robot.robot().coordinate_limits();
    if !joints.iter().any(JointLimit::is_some) {
        return None;
    }
    let base = match robot.base() {
        BaseMode::AttitudeControlled => 3,
        BaseMode::FreeFloating => 0,
    };
    Some(
        std::iter::repeat_n(JointLimit::default(), base)
            .chain(joints)
            .collect(),
    )
}

/// Watches a run's joints against their limits ([`LimitMetrics`]).
pub struct LimitMonitor {
    limits: Vec<JointLimit>,
    position_margin: Option<f64>,
    peak_rate_ratio: Option<f64>,
    peak_effort_ratio: Option<f64>,
    /// The control samples before the last at which a limit was exceeded, and the period.
    samples_over: u64,
    period: f64,
}

/// `current` raised to `value` (the first value when there was none).
fn raise(current: &mut Option<f64>, value: f64) {
    *current = Some(current.map_or(value, |c| c.max(value)));
}

impl LimitMonitor {
    /// A monitor of the coordinates' `limits` (one per controlled coordinate).
    pub fn new(limits: Vec<JointLimit>) -> Self {
        Self {
            limits,
            position_margin: None,
            peak_rate_ratio: None,
            peak_effort_ratio: None,
            samples_over: 0,
            period: 0.0,
        }
    }

    /// The margins so far.
    pub fn metrics(&self) -> LimitMetrics {
        LimitMetrics {
            position_margin: self.position_margin,
            peak_rate_ratio: self.peak_rate_ratio,
            peak_effort_ratio: self.peak_effort_ratio,
            time_over_limits: self.samples_over as f64 * self.period,
        }
    }
}

impl<const N: usize> Monitor<N> for LimitMonitor {
    fn needs_signals(&self, _index: u64, _is_final: bool) -> bool {
        false
    }

    fn watch(&mut self, sample: &Sample<N>) -> Result<(), MonitorError> {
        let mut over = false;
        for (i, limit) in self.limits.iter().enumerate().take(N) {
            if let Some((lower, upper)) = limit.position {
                let margin = (sample.q[i] - lower).min(upper - sample.q[i]);
                self.position_margin = Some(self.position_margin.map_or(margin, |m| m.min(margin)));
                over |= margin < 0.0;
            }
            if let Some(v) = limit.velocity {
                let ratio = sample.qdot[i].abs() / v;
                raise(&mut self.peak_rate_ratio, ratio);
                over |= ratio > 1.0;
            }
            if let Some(e) = limit.effort {
                let ratio = sample.tau[i].abs() / e;
                raise(&mut self.peak_effort_ratio, ratio);
                over |= ratio > 1.0;
            }
        }
        self.period = sample.period;
        if over && !sample.is_final {
            self.samples_over += 1;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use spacearm_control::Signals;
    use spacearm_model::Vector;

    fn sample(q: f64, qdot: f64, tau: f64, is_final: bool) -> Sample<2> {
        let v = |x: f64| Vector::<2>::new(x, 0.0);
        Sample {
            index: 0,
            t: 0.0,
            period: 0.01,
            q: v(q),
            qdot: v(qdot),
            attitude: [1.0, 0.0, 0.0, 0.0],
            q_d: v(0.0),
            qdot_d: v(0.0),
            qddot_d: v(0.0),
            e: v(0.0),
            edot: v(0.0),
            tau: v(tau),
            signals: Signals::default(),
            is_final,
        }
    }

    #[test]
    fn margins_ratios_and_time_over_by_hand() {
        let limit = JointLimit {
            position: Some((-1.0, 2.0)),
            velocity: Some(0.5),
            effort: Some(10.0),
        };
        // The second coordinate has no limit: it never counts, whatever its values.
        let mut m = LimitMonitor::new(vec![limit, JointLimit::default()]);
        let mut watch =
            |q, qdot, tau, last| Monitor::<2>::watch(&mut m, &sample(q, qdot, tau, last));
        watch(0.5, 0.1, 1.0, false).unwrap(); // margin 1.5, ratios 0.2 and 0.1
        watch(1.75, -0.4, -8.0, false).unwrap(); // margin 0.25, ratios 0.8 and 0.8
        watch(2.5, 0.2, 1.0, false).unwrap(); // outside: margin -0.5, one period over
        watch(0.0, 0.75, 12.0, true).unwrap(); // the last sample: peaks, but no period after it
        let got = m.metrics();
        assert_eq!(got.position_margin, Some(-0.5));
        assert_eq!(got.peak_rate_ratio, Some(1.5));
        assert_eq!(got.peak_effort_ratio, Some(1.2));
        assert_eq!(got.time_over_limits, 0.01);
    }

    #[test]
    fn a_coordinate_without_limits_reports_none() {
        let mut m = LimitMonitor::new(vec![JointLimit::default(); 2]);
        Monitor::<2>::watch(&mut m, &sample(100.0, 100.0, 100.0, false)).unwrap();
        let got = m.metrics();
        assert_eq!(
            (
                got.position_margin,
                got.peak_rate_ratio,
                got.peak_effort_ratio
            ),
            (None, None, None)
        );
        assert_eq!(got.time_over_limits, 0.0);
    }

    #[test]
    fn the_shipped_arm_has_limits_behind_the_base_chart() {
        let load = |base| SpatialRobot::shipped("satellite-7dof", base, "robot").unwrap();
        let free = controlled_limits(&load(BaseMode::FreeFloating)).unwrap();
        let held = controlled_limits(&load(BaseMode::AttitudeControlled)).unwrap();
        assert_eq!(free.len(), 7);
        assert_eq!(held.len(), 10);
        assert!(held[..3].iter().all(|l| !l.is_some()));
        assert_eq!(&held[3..], &free[..]);
        // examples/robots/satellite-7dof.urdf: every joint within ±6.2832 rad (the file's 2π to
        // five digits), 0.2 rad/s, 200 N·m.
        let bound = "6.2832".parse::<f64>().unwrap();
        assert!(free.iter().all(|l| l.position == Some((-bound, bound))
            && l.velocity == Some(0.2)
            && l.effort == Some(200.0)));
        let paper = SpatialRobot::shipped("paper-2link", BaseMode::FreeFloating, "robot").unwrap();
        assert_eq!(controlled_limits(&paper), None);
    }
}
