//! The reference path of an end-effector task (docs/SPEC.md §7.9, "Reference" and "Timed
//! waypoints"): minimum-jerk segments from the frame's start pose through each waypoint at its
//! time, rest to rest, holding the last; a single target is one segment, moving or not.

use spacearm_model::spatial::{
    ClockedReference, MinimumJerk, Pose, TargetMotion, TaskReference, Vec3,
};

/// A pose (world) the frame passes through at `time` (s, from the run's start).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Waypoint {
    /// When (s).
    pub time: f64,
    /// Where (world).
    pub pose: Pose,
}

/// One minimum-jerk segment, from `begin` (s) on the path's clock.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Segment {
    begin: f64,
    end: f64,
    path: MinimumJerk,
}

/// The path of a task: segment `k` runs from waypoint `k - 1` (the start pose for `k = 0`) at
/// its time to waypoint `k` at its, by [`MinimumJerk`] on the segment's own clock
/// `c - t_(k-1)`, so each starts and ends at rest; from the last waypoint's time on, its pose at
/// rest (a moving single target: the target, with its twist). One waypoint at `T` is the
/// minimum-jerk path of duration `T` itself, bit for bit.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskPath {
    start: Pose,
    segments: Vec<Segment>,
}

impl TaskPath {
    /// The path from `start` through `waypoints` (times positive and strictly increasing, as
    /// the scenario check makes them); the single target of one waypoint moves by `motion`,
    /// which must be still for more. No waypoint: the start pose held.
    pub fn new(start: Pose, waypoints: &[Waypoint], motion: TargetMotion) -> Self {
        let mut segments = Vec::with_capacity(waypoints.len());
        let (mut from, mut begin) = (start, 0.0);
        for w in waypoints {
            let path = MinimumJerk::to_moving(from, w.pose, motion, w.time - begin);
            segments.push(Segment {
                begin,
                end: w.time,
                path,
            });
            (from, begin) = (w.pose, w.time);
        }
        Self { start, segments }
    }

    /// The start pose.
    pub fn start(&self) -> &Pose {
        &self.start
    }

    /// The last waypoint's pose (the target's at `t = 0` if it moves), or the start pose.
    pub fn target(&self) -> &Pose {
        self.segments
            .last()
            .map_or(&self.start, |s| s.path.target())
    }

    /// The reference at time `t` (s) with the path's clock at `clock` (s): that of the segment
    /// the clock is in, on the segment's own clock ([`MinimumJerk::at_clock`]).
    pub fn at_clock(&self, t: f64, clock: f64) -> ClockedReference {
        let k = self.segments.partition_point(|s| s.end <= clock);
        match self.segments.get(k).or(self.segments.last()) {
            Some(segment) => segment.path.at_clock(t, clock - segment.begin),
            None => ClockedReference {
                reference: TaskReference {
                    pose: self.start,
                    linear_velocity: Vec3::zeros(),
                    angular_velocity: Vec3::zeros(),
                },
                progress_linear: Vec3::zeros(),
                progress_angular: Vec3::zeros(),
            },
        }
    }

    /// The reference's acceleration (world: linear, m/s², then angular, rad/s²) at time `t` (s)
    /// with the path's clock at `clock` running at the constant `rate`: that of the segment the
    /// clock is in ([`MinimumJerk::acceleration_at_clock`]); zero with no waypoint.
    pub fn acceleration_at_clock(&self, t: f64, clock: f64, rate: f64) -> (Vec3, Vec3) {
        let k = self.segments.partition_point(|s| s.end <= clock);
        match self.segments.get(k).or(self.segments.last()) {
            Some(segment) => segment
                .path
                .acceleration_at_clock(t, clock - segment.begin, rate),
            None => (Vec3::zeros(), Vec3::zeros()),
        }
    }

    /// The desired pose and twist at time `t` (s) on the run's clock.
    pub fn at(&self, t: f64) -> TaskReference {
        self.at_clock(t, t).reference
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use spacearm_model::spatial::chart::exp_so3;
    use spacearm_model::spatial::task_error;

    fn pose(r: [f64; 3], p: [f64; 3]) -> Pose {
        Pose::new(exp_so3(&Vec3::from(r)), Vec3::from(p))
    }

    #[test]
    fn one_waypoint_is_the_minimum_jerk_path_bit_for_bit() {
        let start = pose([0.1, -0.2, 0.3], [1.0, 0.5, -0.2]);
        let target = pose([0.4, 0.1, -0.3], [0.8, 0.9, 0.1]);
        let motion = TargetMotion {
            velocity: Vec3::new(0.01, 0.0, -0.02),
            angular_velocity: Vec3::new(0.0, 0.03, 0.01),
            centre: Vec3::new(1.0, 1.0, 0.0),
        };
        for motion in [TargetMotion::STILL, motion] {
            let single = MinimumJerk::to_moving(start, target, motion, 6.0);
            let path = TaskPath::new(
                start,
                &[Waypoint {
                    time: 6.0,
                    pose: target,
                }],
                motion,
            );
            for k in 0..=90 {
                let t = 0.1 * k as f64;
                assert_eq!(
                    path.at_clock(t, 0.9 * t),
                    single.at_clock(t, 0.9 * t),
                    "{t}"
                );
            }
        }
    }

    #[test]
    fn the_path_is_at_each_waypoint_at_its_time_and_at_rest_there() {
        let start = pose([0.0, 0.0, 0.0], [0.0, 0.0, 0.0]);
        let waypoints = [
            Waypoint {
                time: 2.0,
                pose: pose([0.3, 0.0, 0.0], [0.2, 0.0, 0.0]),
            },
            Waypoint {
                time: 5.0,
                pose: pose([0.3, 0.4, 0.0], [0.2, -0.1, 0.3]),
            },
        ];
        let path = TaskPath::new(start, &waypoints, TargetMotion::STILL);
        for w in &waypoints {
            let r = path.at(w.time);
            let (e_p, e_o) = task_error(&r.pose, &w.pose);
            assert!(e_p.norm() < 1e-15 && e_o.norm() < 1e-15, "{e_p} {e_o}");
            assert_eq!(r.linear_velocity, Vec3::zeros());
            assert_eq!(r.angular_velocity, Vec3::zeros());
        }
        // Held after the last, and the start before the first.
        assert_eq!(path.at(9.0).pose, waypoints[1].pose);
        assert_eq!(path.at(0.0).pose, start);
        assert_eq!(path.target(), &waypoints[1].pose);
        // No waypoint: the start held.
        let still = TaskPath::new(start, &[], TargetMotion::STILL);
        assert_eq!(still.at(1.0).pose, start);
    }
}
