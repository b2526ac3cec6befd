//! The attitude of a free-floating base between control samples (docs/SPEC.md §7.7): it is not
//! a function of the joint state (the zero-momentum constraint is non-holonomic), so it is
//! integrated from the joint motion. A drifting base's (a non-zero momentum `h0`) is a state of
//! the plant, integrated with the joints; it is read from the plant's state instead.

use std::cell::RefCell;
use std::rc::Rc;

use spacearm_model::Vector;
use spacearm_model::spatial::{
    Pose, SpatialData, SpatialModel, Vec3, attitude_step, composite_inertias, drifting_base_twist,
    frame_pose_at, kinematics, quaternion_to_rotation, zero_momentum_twist,
};

use crate::simulation::MonitorError;
use crate::spatial::{IDENTITY, centred_base};

/// The previous control sample of a free-floating run: time, joint state and base angular
/// velocity (base frame).
#[derive(Clone, Copy)]
struct Previous<const N: usize> {
    t: f64,
    q: Vector<N>,
    qdot: Vector<N>,
    omega: Vec3,
}

/// The attitude of a free-floating base, integrated from the joint motion at the control samples
/// (docs/SPEC.md §7.7): starts aligned with the world; each [`advance`](Self::advance) steps it by
/// RK4 on `Q̇ = ½ Q ⊗ (0, ω(t))` from the previous sample, with `ω` the zero-momentum base rate
/// of `model` at the joint state interpolated by cubic Hermite interpolation. The recorder runs
/// it on the true state and the plant's model; a task layer on the measured joints and the
/// nominal model.
#[derive(Clone)]
pub(crate) struct FloatingAttitude<const N: usize> {
    data: Box<SpatialData>,
    orientation: [f64; 4],
    previous: Option<Previous<N>>,
    /// Whether `data` holds the kinematics at the latest sample's joints (the last rate that
    /// [`advance`](Self::advance) computes is the one there).
    at_latest: bool,
    /// The system's angular momentum (kg·m²/s, world axes) of a drifting base, whose attitude is
    /// the plant's state, read rather than integrated here.
    drift: Option<Vec3>,
}

impl<const N: usize> FloatingAttitude<N> {
    /// Aligned with the world, before the first sample.
    pub(crate) fn new() -> Self {
        Self {
            data: Box::new(SpatialData::new()),
            orientation: IDENTITY,
            previous: None,
            at_latest: false,
            drift: None,
        }
    }

    /// A drifting base's attitude, with the system's angular momentum `h0` (kg·m²/s, world
    /// axes): [`advance`](Self::advance) takes the plant's attitude at each sample and gives the
    /// base rate the momentum implies there (docs/SPEC.md §7.7).
    pub(crate) fn drifting(h0: Vec3) -> Self {
        Self {
            drift: Some(h0),
            ..Self::new()
        }
    }

    /// The attitude (world from base) at the last sample.
    pub(crate) fn orientation(&self) -> &[f64; 4] {
        &self.orientation
    }

    /// The zero-momentum base angular velocity of a free-floating robot (rad/s, base frame).
    pub(crate) fn rate(
        &mut self, model: &SpatialModel, q: &Vector<N>, qdot: &Vector<N>,
    ) -> Result<Vec3, MonitorError> {
        self.at_latest = false;
        zero_momentum_twist(model, &mut self.data, q.as_slice(), qdot.as_slice())
            .map(|twist| twist.angular)
            .map_err(|e| MonitorError(format!("base motion: the system inertia is singular ({e})")))
    }

    /// The pose (world) of `frame` at the latest sample, if its joints are `q` (the same bits):
    /// the frame on the base at the attitude there, the base placed so that the system centre
    /// of mass stays at `com` (fixed by the first call, with the base at the world origin). The
    /// kinematics are the ones [`advance`](Self::advance) computed there for the base rate, so
    /// this costs only the composite inertias (for the centre of mass) and the frame's
    /// placement; `None` at another joint state, which needs kinematics of its own.
    pub(crate) fn frame_pose(
        &mut self, model: &SpatialModel, q: &Vector<N>, frame: usize, com: &mut Option<Vec3>,
    ) -> Option<Pose> {
        let latest = self.previous.filter(|_| self.at_latest)?;
        if !same_bits(&latest.q, q) {
            return None;
        }
        composite_inertias(model, &mut self.data);
        let base = centred_base(&self.data, &self.orientation, com);
        Some(frame_pose_at(model, &self.data, &base, frame))
    }

    /// Advances the attitude from the previous sample to the joint state `(q, qdot)` at `t`;
    /// returns the base angular velocity there. Advancing again to the sample it is at (the
    /// same time and the same bits of `q` and `qdot`) changes nothing and gives the same rate.
    /// A drifting base's attitude is `plant_attitude`, the plant's state at the sample (else
    /// that argument is not read).
    pub(crate) fn advance(
        &mut self, model: &SpatialModel, t: f64, q: &Vector<N>, qdot: &Vector<N>,
        plant_attitude: &[f64; 4],
    ) -> Result<Vec3, MonitorError> {
        if let Some(p) = self.previous.filter(|p| p.t.to_bits() == t.to_bits()) {
            return if same_bits(&p.q, q) && same_bits(&p.qdot, qdot) {
                Ok(p.omega)
            } else {
                Err(MonitorError(format!(
                    "base motion: two joint states at t = {t} s (the base attitude is shared by \
                     watchers of one plant)"
                )))
            };
        }
        if let Some(h0) = self.drift {
            kinematics(model, &mut self.data, q.as_slice());
            let rotation = quaternion_to_rotation(plant_attitude);
            let omega = drifting_base_twist(model, &mut self.data, &rotation, &h0, qdot.as_slice())
                .map(|twist| twist.angular)
                .map_err(|e| {
                    MonitorError(format!("base motion: the system inertia is singular ({e})"))
                })?;
            self.orientation = *plant_attitude;
            self.at_latest = true;
            self.previous = Some(Previous {
                t,
                q: *q,
                qdot: *qdot,
                omega,
            });
            return Ok(omega);
        }
        // The midpoint's rate first, so that the workspace is left with the kinematics at `q`
        // ([`frame_pose`](Self::frame_pose) reads them).
        let omega_mid = match self.previous {
            Some(p) => {
                let h = t - p.t;
                // Cubic Hermite interpolation of the joint state at the interval's midpoint.
                let q_mid = (p.q + q) * 0.5 + (p.qdot - qdot) * (h / 8.0);
                let qdot_mid = (q - p.q) * (1.5 / h) - (p.qdot + qdot) * 0.25;
                Some((p, h, self.rate(model, &q_mid, &qdot_mid)?))
            }
            None => None,
        };
        let omega1 = self.rate(model, q, qdot)?;
        if let Some((p, h, omega_mid)) = omega_mid {
            self.orientation = attitude_step(&self.orientation, &[p.omega, omega_mid, omega1], h);
        }
        self.at_latest = true;
        self.previous = Some(Previous {
            t,
            q: *q,
            qdot: *qdot,
            omega: omega1,
        });
        Ok(omega1)
    }
}

/// Whether `a` and `b` hold the same bits.
fn same_bits<const N: usize>(a: &Vector<N>, b: &Vector<N>) -> bool {
    a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

/// A free-floating base's attitude on one model, integrated once per control sample for
/// everything in a run that needs it: the plant's is shared by the base-motion recorder, a
/// task's monitor and a task layer reading the base's attitude sensor. Each advances it to the
/// sample it watches; the first to reach a sample does the integration, the others read it. One
/// run, one thread: [`share`](Self::share) hands out the same attitude, while a clone is a copy
/// of its own.
pub(crate) struct SharedAttitude<const N: usize>(Rc<RefCell<(SpatialModel, FloatingAttitude<N>)>>);

impl<const N: usize> SharedAttitude<N> {
    /// The attitude of `model`'s base, aligned with the world before the first sample.
    pub(crate) fn new(model: &SpatialModel) -> Self {
        Self(Rc::new(RefCell::new((
            model.clone(),
            FloatingAttitude::new(),
        ))))
    }

    /// The attitude of `model`'s drifting base, with the system's angular momentum `h0`
    /// (kg·m²/s, world axes; [`FloatingAttitude::drifting`]).
    pub(crate) fn drifting(model: &SpatialModel, h0: Vec3) -> Self {
        Self(Rc::new(RefCell::new((
            model.clone(),
            FloatingAttitude::drifting(h0),
        ))))
    }

    /// [`FloatingAttitude::advance`] to the joint state `(q, qdot)` at `t` (a drifting base's
    /// attitude being the plant's `plant_attitude`): the attitude (world from base) there and the
    /// base angular velocity (base frame).
    pub(crate) fn advance(
        &self, t: f64, q: &Vector<N>, qdot: &Vector<N>, plant_attitude: &[f64; 4],
    ) -> Result<([f64; 4], Vec3), MonitorError> {
        let mut shared = self.0.borrow_mut();
        let (model, attitude) = &mut *shared;
        let omega = attitude.advance(model, t, q, qdot, plant_attitude)?;
        Ok((*attitude.orientation(), omega))
    }

    /// [`FloatingAttitude::frame_pose`] at the latest sample: the pose (world) of `frame` if
    /// that sample's joints are `q`, else `None`.
    pub(crate) fn frame_pose(
        &self, q: &Vector<N>, frame: usize, com: &mut Option<Vec3>,
    ) -> Option<Pose> {
        let mut shared = self.0.borrow_mut();
        let (model, attitude) = &mut *shared;
        attitude.frame_pose(model, q, frame, com)
    }

    /// The same attitude, for another watcher of the same run.
    pub(crate) fn share(&self) -> Self {
        Self(Rc::clone(&self.0))
    }
}

impl<const N: usize> Clone for SharedAttitude<N> {
    fn clone(&self) -> Self {
        Self(Rc::new(RefCell::new(self.0.borrow().clone())))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::{BaseMode, SpatialRobot};

    #[test]
    fn a_shared_attitude_is_integrated_once_per_sample_and_a_clone_is_its_own() {
        let robot =
            SpatialRobot::shipped("satellite-7dof", BaseMode::FreeFloating, "robot").unwrap();
        let model = robot.model();
        let state = |t: f64| {
            let q = Vector::<7>::from_fn(|i, _| 0.1 * i as f64 + 0.3 * t);
            let qdot = Vector::<7>::from_fn(|i, _| 0.3 - 0.05 * i as f64 + t);
            (q, qdot)
        };
        // One watcher alone, and two that both advance to every sample through one share.
        let alone = SharedAttitude::<7>::new(model);
        let first = SharedAttitude::<7>::new(model);
        let second = first.share();
        let mut copy = None;
        for k in 0..4 {
            let t = 0.01 * k as f64;
            let (q, qdot) = state(t);
            let expected = alone.advance(t, &q, &qdot, &IDENTITY).unwrap();
            assert_eq!(first.advance(t, &q, &qdot, &IDENTITY).unwrap(), expected);
            assert_eq!(second.advance(t, &q, &qdot, &IDENTITY).unwrap(), expected);
            if k == 1 {
                copy = Some(first.clone());
            }
        }
        assert_ne!(
            alone
                .advance(0.03, &state(0.03).0, &state(0.03).1, &IDENTITY)
                .unwrap()
                .0,
            IDENTITY
        );
        // The clone taken at the second sample stayed there while the shared one went on.
        let copy = copy.unwrap();
        let (q, qdot) = state(0.02);
        let (from_copy, _) = copy.advance(0.02, &q, &qdot, &IDENTITY).unwrap();
        let mut single = FloatingAttitude::<7>::new();
        for k in 0..3 {
            let t = 0.01 * k as f64;
            let (q, qdot) = state(t);
            single.advance(model, t, &q, &qdot, &IDENTITY).unwrap();
        }
        assert_eq!(from_copy, *single.orientation());
        // The frame pose from the kinematics the integration left: the same bits as kinematics
        // and composite inertias of its own at the sample's joints; none at other joints.
        let tool = robot.robot().frame("tool").unwrap();
        let (q, _) = state(0.03);
        let (mut com, mut own_com) = (None, None);
        let pose = first.frame_pose(&q, tool, &mut com).unwrap();
        let mut data = Box::new(SpatialData::new());
        kinematics(model, &mut data, q.as_slice());
        composite_inertias(model, &mut data);
        let base = centred_base(
            &data,
            &first
                .advance(0.03, &q, &state(0.03).1, &IDENTITY)
                .unwrap()
                .0,
            &mut own_com,
        );
        assert_eq!(pose, frame_pose_at(model, &data, &base, tool));
        let mut other = q;
        other[0] += 1e-12;
        assert_eq!(first.frame_pose(&other, tool, &mut com), None);
        // Another joint state at a time already reached is refused, not integrated over h = 0.
        let (mut q, qdot) = state(0.03);
        q[2] += 1e-9;
        let err = first.advance(0.03, &q, &qdot, &IDENTITY).unwrap_err();
        assert!(
            err.0.contains("two joint states at t = 0.03 s"),
            "{}",
            err.0
        );
    }
}
