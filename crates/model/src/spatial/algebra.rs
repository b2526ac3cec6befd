//! Spatial vector algebra (Featherstone, *Rigid Body Dynamics Algorithms*, ch. 2), written for
//! clarity: typed motion and force vectors, rigid poses acting on them, and spatial inertias.
//!
//! Conventions. A spatial vector has an angular and a linear part, both expressed in the
//! coordinates of one frame and taken about (or at) that frame's origin:
//! - [`Motion`] `(ω, v)`: angular velocity `ω` (rad/s) and the velocity `v` (m/s) of the body-fixed
//!   point that is instantaneously at the origin;
//! - [`Force`] `(n, f)`: moment `n` about the origin (N·m) and force `f` (N).
//!
//! A [`Pose`] `(R, p)` places a child frame C in a parent frame P: `R` maps C's coordinates to P's
//! and `p` is C's origin in P's coordinates (this is Pinocchio's `SE3`, and URDF's `<origin>`).
//! Featherstone's Plücker transform from P to C is `ᶜX_P = [Rᵀ 0; -Rᵀ[p]× Rᵀ]`, which
//! [`Pose::inv_act_motion`] applies; [`Pose::act_motion`] applies its inverse `ᴾX_C`, and the
//! force versions apply the dual transforms `ᴾX_C* = ᶜX_Pᵀ` and its inverse.

use core::ops::{Add, AddAssign, Mul, Neg, Sub};

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use crate::math;

/// A 3-vector (m, m/s, rad/s, N, N·m as documented at each use).
pub type Vec3 = Vector3<f64>;
/// A 3 × 3 matrix (rotation, or rotational inertia in kg·m²).
pub type Mat3 = Matrix3<f64>;

/// `[a]×`, the matrix with `[a]× b = a × b`.
#[inline]
pub fn skew(a: &Vec3) -> Mat3 {
    Mat3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// A spatial motion vector (twist): angular velocity and the linear velocity of the point at the
/// frame origin, in one frame's coordinates (rad/s, m/s; or rad/s², m/s² for accelerations).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Motion {
    /// Angular part `ω`.
    pub angular: Vec3,
    /// Linear part `v` (of the body-fixed point at the origin).
    pub linear: Vec3,
}

/// A spatial force vector (wrench): moment about the frame origin and force, in one frame's
/// coordinates (N·m, N; or kg·m²/s, kg·m/s for momenta).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Force {
    /// Angular part: moment `n` about the origin.
    pub angular: Vec3,
    /// Linear part: force `f`.
    pub linear: Vec3,
}

impl Motion {
    /// The zero twist.
    pub const ZERO: Motion = Motion {
        angular: Vec3::new(0.0, 0.0, 0.0),
        linear: Vec3::new(0.0, 0.0, 0.0),
    };

    /// A twist from its angular and linear parts.
    #[inline]
    pub fn new(angular: Vec3, linear: Vec3) -> Self {
        Motion { angular, linear }
    }

    /// The motion cross product `self × m` (`crm(self) m` in Featherstone's notation):
    /// the rate of change of `m` carried along by a frame moving with twist `self`.
    #[inline]
    pub fn cross(&self, m: &Motion) -> Motion {
        Motion {
            angular: self.angular.cross(&m.angular),
            linear: self.angular.cross(&m.linear) + self.linear.cross(&m.angular),
        }
    }

    /// The force cross product `self ×* f` (`crf(self) f = -crm(self)ᵀ f`).
    #[inline]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            angular: self.angular.cross(&f.angular) + self.linear.cross(&f.linear),
            linear: self.angular.cross(&f.linear),
        }
    }

    /// The scalar product with a force: power (W) when `self` is a twist and `f` a wrench.
    #[inline]
    pub fn dot(&self, f: &Force) -> f64 {
        self.angular.dot(&f.angular) + self.linear.dot(&f.linear)
    }

    /// As a 6-vector `[ω; v]` (angular first, Featherstone's order).
    pub fn to_vector(&self) -> Vector6<f64> {
        stacked(&self.angular, &self.linear)
    }
}

/// `[angular; linear]` as one 6-vector.
fn stacked(angular: &Vec3, linear: &Vec3) -> Vector6<f64> {
    Vector6::new(
        angular.x, angular.y, angular.z, linear.x, linear.y, linear.z,
    )
}

impl Force {
    /// The zero wrench.
    pub const ZERO: Force = Force {
        angular: Vec3::new(0.0, 0.0, 0.0),
        linear: Vec3::new(0.0, 0.0, 0.0),
    };

    /// A wrench from its moment and force.
    #[inline]
    pub fn new(angular: Vec3, linear: Vec3) -> Self {
        Force { angular, linear }
    }

    /// As a 6-vector `[n; f]` (angular first).
    pub fn to_vector(&self) -> Vector6<f64> {
        stacked(&self.angular, &self.linear)
    }
}

macro_rules! vector_ops {
    ($t:ident) => {
        impl Add for $t {
            type Output = $t;
            #[inline]
            fn add(self, o: $t) -> $t {
                $t {
                    angular: self.angular + o.angular,
                    linear: self.linear + o.linear,
                }
            }
        }
        impl AddAssign for $t {
            #[inline]
            fn add_assign(&mut self, o: $t) {
                self.angular += o.angular;
                self.linear += o.linear;
            }
        }
        impl Sub for $t {
            type Output = $t;
            #[inline]
            fn sub(self, o: $t) -> $t {
                $t {
                    angular: self.angular - o.angular,
                    linear: self.linear - o.linear,
                }
            }
        }
        impl Neg for $t {
            type Output = $t;
            #[inline]
            fn neg(self) -> $t {
                $t {
                    angular: -self.angular,
                    linear: -self.linear,
                }
            }
        }
        impl Mul<f64> for $t {
            type Output = $t;
            #[inline]
            fn mul(self, s: f64) -> $t {
                $t {
                    angular: self.angular * s,
                    linear: self.linear * s,
                }
            }
        }
    };
}
vector_ops!(Motion);
vector_ops!(Force);

/// A rigid placement of a child frame in a parent frame: rotation `R` (child to parent
/// coordinates) and the child origin `p` in parent coordinates (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// `R`: maps child coordinates to parent coordinates.
    pub rotation: Mat3,
    /// `p`: the child origin in parent coordinates (m).
    pub translation: Vec3,
}

impl Default for Pose {
    fn default() -> Self {
        Pose::IDENTITY
    }
}

impl Pose {
    /// The identity placement.
    pub const IDENTITY: Pose = Pose {
        rotation: Mat3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
        translation: Vec3::new(0.0, 0.0, 0.0),
    };

    /// A placement from its rotation and translation.
    #[inline]
    pub fn new(rotation: Mat3, translation: Vec3) -> Self {
        Pose {
            rotation,
            translation,
        }
    }

    /// URDF's `<origin xyz rpy>`: `R = Rz(yaw) Ry(pitch) Rx(roll)` (fixed axes x, y, z).
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        Pose::new(rotation_rpy(rpy), Vec3::from(xyz))
    }

    /// The composition `self ∘ other`: if `self` places B in A and `other` places C in B, the
    /// result places C in A.
    #[inline]
    pub fn compose(&self, other: &Pose) -> Pose {
        Pose {
            rotation: self.rotation * other.rotation,
            translation: self.translation + self.rotation * other.translation,
        }
    }

    /// The inverse placement (parent in child).
    #[inline]
    pub fn inverse(&self) -> Pose {
        let rt = self.rotation.transpose();
        Pose {
            rotation: rt,
            translation: -(rt * self.translation),
        }
    }

    /// A point given in child coordinates, in parent coordinates (m).
    #[inline]
    pub fn act_point(&self, x: &Vec3) -> Vec3 {
        self.translation + self.rotation * x
    }

    /// A twist in child coordinates, in parent coordinates (`ᴾX_C m`).
    #[inline]
    pub fn act_motion(&self, m: &Motion) -> Motion {
        let w = self.rotation * m.angular;
        Motion {
            angular: w,
            linear: self.rotation * m.linear + self.translation.cross(&w),
        }
    }

    /// A twist in parent coordinates, in child coordinates (`ᶜX_P m`).
    #[inline]
    pub fn inv_act_motion(&self, m: &Motion) -> Motion {
        let rt = self.rotation.transpose();
        Motion {
            angular: rt * m.angular,
            linear: rt * (m.linear - self.translation.cross(&m.angular)),
        }
    }

    /// A wrench in child coordinates, in parent coordinates (`ᴾX_C* f`).
    #[inline]
    pub fn act_force(&self, f: &Force) -> Force {
        let force = self.rotation * f.linear;
        Force {
            angular: self.rotation * f.angular + self.translation.cross(&force),
            linear: force,
        }
    }

    /// A wrench in parent coordinates, in child coordinates (`ᶜX_P* f`).
    #[inline]
    pub fn inv_act_force(&self, f: &Force) -> Force {
        let rt = self.rotation.transpose();
        Force {
            angular: rt * (f.angular - self.translation.cross(&f.linear)),
            linear: rt * f.linear,
        }
    }

    /// Featherstone's 6 × 6 motion transform `ᴾX_C` (angular rows first); for tests and
    /// documentation, the algorithms never form it.
    pub fn motion_matrix(&self) -> Matrix6<f64> {
        let mut x = Matrix6::zeros();
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotation);
        x.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.rotation);
        x.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&(skew(&self.translation) * self.rotation));
        x
    }
}

/// The rotation `exp([a]× θ)` about the unit axis `a` by `θ` (rad), by Rodrigues' formula.
#[inline]
pub fn rotation_about(axis: &Vec3, angle: f64) -> Mat3 {
    let (s, c) = math::sin_cos(angle);
    let k = skew(axis);
    Mat3::identity() + k * s + (k * k) * (1.0 - c)
}

/// URDF's roll-pitch-yaw: `Rz(yaw) Ry(pitch) Rx(roll)` (rad).
pub fn rotation_rpy(rpy: [f64; 3]) -> Mat3 {
    let (sr, cr) = math::sin_cos(rpy[0]);
    let (sp, cp) = math::sin_cos(rpy[1]);
    let (sy, cy) = math::sin_cos(rpy[2]);
    Mat3::new(
        cy * cp,
        cy * sp * sr - sy * cr,
        cy * sp * cr + sy * sr,
        sy * cp,
        sy * sp * sr + cy * cr,
        sy * sp * cr - cy * sr,
        -sp,
        cp * sr,
        cp * cr,
    )
}

/// The spatial inertia of a rigid body about a frame's origin, in that frame's coordinates:
/// mass `m` (kg), first moment `h = m c` (kg·m, `c` the centre of mass) and rotational inertia
/// `I_o` about the origin (kg·m²). As a 6 × 6 matrix (angular first) it is
/// `[I_o [h]×; [h]×ᵀ m·1]`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SpatialInertia {
    /// Mass `m` (kg).
    pub mass: f64,
    /// First moment of mass `h = m c` about the origin (kg·m).
    pub first_moment: Vec3,
    /// Rotational inertia `I_o` about the origin (kg·m²), symmetric.
    pub rotational: Mat3,
}

impl SpatialInertia {
    /// No mass at all.
    pub const ZERO: SpatialInertia = SpatialInertia {
        mass: 0.0,
        first_moment: Vec3::new(0.0, 0.0, 0.0),
        rotational: Mat3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// From mass (kg), centre of mass `c` (m) and the inertia tensor about the centre of mass
    /// (kg·m²), all in this frame's coordinates (parallel-axis theorem:
    /// `I_o = I_c + m (|c|² 1 - c cᵀ)`).
    pub fn from_mass_com_inertia(mass: f64, com: Vec3, inertia_about_com: Mat3) -> Self {
        let cx = skew(&com);
        SpatialInertia {
            mass,
            first_moment: com * mass,
            rotational: inertia_about_com - cx * cx * mass,
        }
    }

    /// The centre of mass `h / m` (m); the origin for a massless inertia.
    pub fn com(&self) -> Vec3 {
        if self.mass > 0.0 {
            self.first_moment / self.mass
        } else {
            Vec3::zeros()
        }
    }

    /// The rotational inertia about the centre of mass (kg·m²).
    pub fn inertia_about_com(&self) -> Mat3 {
        let c = self.com();
        let cx = skew(&c);
        self.rotational + cx * cx * self.mass
    }

    /// The momentum `I V` (kg·m²/s, kg·m/s) of a body moving with twist `V`:
    /// `(I_o ω + h × v, m v - h × ω)`.
    #[inline]
    pub fn mul_motion(&self, m: &Motion) -> Force {
        Force {
            angular: self.rotational * m.angular + self.first_moment.cross(&m.linear),
            linear: m.linear * self.mass - self.first_moment.cross(&m.angular),
        }
    }

    /// This inertia (given in child coordinates) expressed in parent coordinates about the parent
    /// origin: `ᶜX_Pᵀ I ᶜX_P`. With `h' = R h` and `p` the child origin,
    /// `I_o' = R I_o Rᵀ - [h']×[p]× - [p]×[h']× - m [p]×[p]×` and `h'' = h' + m p`.
    #[inline]
    pub fn act(&self, pose: &Pose) -> SpatialInertia {
        let r = &pose.rotation;
        let p = &pose.translation;
        let h = r * self.first_moment;
        let px = skew(p);
        let hx = skew(&h);
        SpatialInertia {
            mass: self.mass,
            first_moment: h + p * self.mass,
            rotational: r * self.rotational * r.transpose()
                - hx * px
                - px * hx
                - px * px * self.mass,
        }
    }

    /// The twist `V` whose momentum is `f`: `I⁻¹ f` by the centre-of-mass split
    /// `ω = I_c⁻¹ (n - c × f)`, `v = f/m + c × ω` (`I_c` the inertia about the CoM `c`), with a
    /// 3 × 3 Cholesky; `None` when `m <= 0` or `I_c` is not positive definite.
    pub fn solve(&self, f: &Force) -> Option<Motion> {
        Some(self.factor()?.solve(f))
    }

    /// The factor [`SpatialInertia::solve`] uses, for solves with several momenta: the centre of
    /// mass and the Cholesky factor of `I_c`; `None` when `m <= 0` or `I_c` is not positive
    /// definite.
    pub fn factor(&self) -> Option<InertiaFactor> {
        if self.mass.is_nan() || self.mass <= 0.0 {
            return None;
        }
        let com = self.first_moment / self.mass;
        Some(InertiaFactor {
            mass: self.mass,
            com,
            cholesky: self.inertia_about_com().cholesky()?,
        })
    }

    /// The 6 × 6 matrix `[I_o [h]×; [h]×ᵀ m·1]` (angular first); for tests.
    pub fn matrix(&self) -> Matrix6<f64> {
        let mut m = Matrix6::zeros();
        let hx = skew(&self.first_moment);
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotational);
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&hx);
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&hx.transpose());
        m.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(Mat3::identity() * self.mass));
        m
    }
}

impl Add for SpatialInertia {
    type Output = SpatialInertia;
    #[inline]
    fn add(self, o: SpatialInertia) -> SpatialInertia {
        SpatialInertia {
            mass: self.mass + o.mass,
            first_moment: self.first_moment + o.first_moment,
            rotational: self.rotational + o.rotational,
        }
    }
}

impl AddAssign for SpatialInertia {
    #[inline]
    fn add_assign(&mut self, o: SpatialInertia) {
        self.mass += o.mass;
        self.first_moment += o.first_moment;
        self.rotational += o.rotational;
    }
}

/// A spatial inertia factored for solves ([`SpatialInertia::factor`]): `I⁻¹ f` by the
/// centre-of-mass split, the 3 × 3 Cholesky factor of `I_c` computed once.
#[derive(Clone, Copy, Debug)]
pub struct InertiaFactor {
    mass: f64,
    com: Vec3,
    cholesky: nalgebra::Cholesky<f64, nalgebra::Const<3>>,
}

impl InertiaFactor {
    /// The twist `V` whose momentum is `f`: `ω = I_c⁻¹ (n - c × f)`, `v = f/m + c × ω`.
    #[inline]
    pub fn solve(&self, f: &Force) -> Motion {
        let c = &self.com;
        let w = self.cholesky.solve(&(f.angular - c.cross(&f.linear)));
        Motion::new(w, f.linear / self.mass + c.cross(&w))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pose() -> Pose {
        Pose::from_xyz_rpy([0.3, -1.2, 0.7], [0.4, -0.9, 2.1])
    }
    fn inertia() -> SpatialInertia {
        let i = Mat3::new(2.0, 0.1, -0.2, 0.1, 1.5, 0.3, -0.2, 0.3, 1.8);
        SpatialInertia::from_mass_com_inertia(3.5, Vec3::new(0.2, -0.1, 0.4), i)
    }

    #[test]
    fn poses_agree_with_featherstone_matrices() {
        let x = pose();
        let m = Motion::new(Vec3::new(0.1, 0.2, -0.3), Vec3::new(1.0, -2.0, 0.5));
        let f = Force::new(Vec3::new(-0.4, 0.8, 0.2), Vec3::new(3.0, 1.0, -1.0));
        let xm = x.motion_matrix();
        let tol = 1e-14;
        assert!((x.act_motion(&m).to_vector() - xm * m.to_vector()).norm() < tol);
        let inv = xm.try_inverse().unwrap();
        assert!((x.inv_act_motion(&m).to_vector() - inv * m.to_vector()).norm() < tol);
        // Force transforms are the duals: ᴾX_C* = ᶜX_Pᵀ = (ᴾX_C)⁻ᵀ.
        assert!((x.act_force(&f).to_vector() - inv.transpose() * f.to_vector()).norm() < tol);
        assert!((x.inv_act_force(&f).to_vector() - xm.transpose() * f.to_vector()).norm() < tol);
        // Power is invariant.
        let p = m.dot(&f);
        assert!((x.act_motion(&m).dot(&x.act_force(&f)) - p).abs() < tol);
        // Composition and inverse.
        let y = x.compose(&x.inverse());
        assert!((y.rotation - Mat3::identity()).norm() < tol && y.translation.norm() < tol);
        // rpy is a rotation.
        assert!((x.rotation * x.rotation.transpose() - Mat3::identity()).norm() < tol);
        assert!((x.rotation.determinant() - 1.0).abs() < tol);
    }

    #[test]
    fn inertia_transform_and_product_agree_with_matrices() {
        let x = pose();
        let i = inertia();
        let m = Motion::new(Vec3::new(0.1, 0.2, -0.3), Vec3::new(1.0, -2.0, 0.5));
        assert!((i.mul_motion(&m).to_vector() - i.matrix() * m.to_vector()).norm() < 1e-13);
        let back = i.solve(&i.mul_motion(&m)).unwrap();
        assert!((back - m).to_vector().norm() < 1e-13);
        // I' = ᶜX_Pᵀ I ᶜX_P with ᶜX_P = (ᴾX_C)⁻¹.
        let cxp = x.motion_matrix().try_inverse().unwrap();
        let expected = cxp.transpose() * i.matrix() * cxp;
        assert!((i.act(&x).matrix() - expected).norm() < 1e-12);
        // And the centre of mass and inertia about it are those of the moved body.
        let moved = i.act(&x);
        assert!((moved.com() - x.act_point(&i.com())).norm() < 1e-14);
        let ic = x.rotation * i.inertia_about_com() * x.rotation.transpose();
        assert!((moved.inertia_about_com() - ic).norm() < 1e-12);
    }

    #[test]
    fn cross_products_are_dual() {
        // crf(v) = -crm(v)ᵀ: (v × m) · f = -m · (v ×* f).
        let v = Motion::new(Vec3::new(0.3, -0.5, 0.2), Vec3::new(0.7, 0.1, -0.4));
        let m = Motion::new(Vec3::new(0.1, 0.2, -0.3), Vec3::new(1.0, -2.0, 0.5));
        let f = Force::new(Vec3::new(-0.4, 0.8, 0.2), Vec3::new(3.0, 1.0, -1.0));
        assert!((v.cross(&m).dot(&f) + m.dot(&v.cross_force(&f))).abs() < 1e-14);
        let r = rotation_about(&Vec3::new(0.0, 0.6, 0.8), 0.7);
        assert!((r * r.transpose() - Mat3::identity()).norm() < 1e-15);
    }
}
