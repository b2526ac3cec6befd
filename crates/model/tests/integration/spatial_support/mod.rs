//! Helpers of the spatial tests: random physical trees from a seed, the paper's robot built by
//! hand and central differences. Not every test uses all.
#![allow(dead_code)]

use nalgebra::SVector;
use spacearm_model::spatial::{
    JointKind, Mat3, Pose, SpatialModel, Vec3, algebra::rotation_rpy, rigid_inertia,
};
use spacearm_model::{Dynamics, Matrix, Vector};

/// A small deterministic generator (SplitMix64) so a failing seed reproduces exactly.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed ^ 0x9E37_79B9_7F4A_7C15)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }
    pub fn vec3(&mut self, lo: f64, hi: f64) -> Vec3 {
        Vec3::new(
            self.uniform(lo, hi),
            self.uniform(lo, hi),
            self.uniform(lo, hi),
        )
    }
    pub fn index(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
}

/// A physical inertia about the CoM: principal moments from three positive "half-extents"
/// (`I1 = m (b² + c²)`, … of a box-like mass distribution, so the triangle inequality holds),
/// turned by a random rotation.
pub fn random_inertia_tensor(rng: &mut Rng, mass: f64) -> Mat3 {
    let e = rng.vec3(0.05, 0.6);
    let (a2, b2, c2) = (e.x * e.x, e.y * e.y, e.z * e.z);
    let d = Mat3::from_diagonal(&Vec3::new(b2 + c2, a2 + c2, a2 + b2)) * (mass / 3.0);
    let r = rotation_rpy([
        rng.uniform(-3.0, 3.0),
        rng.uniform(-1.5, 1.5),
        rng.uniform(-3.0, 3.0),
    ]);
    r * d * r.transpose()
}

/// A random tree with `n` joints: a heavy base, each body hung from a random earlier one at a
/// random placement, random axes (one in four prismatic when `prismatic`), random full inertias
/// with offset centres of mass, and coordinates numbered in a random order. One frame per leaf
/// (at an offset on that body), plus the base frame.
pub fn random_model(seed: u64, n: usize, prismatic: bool) -> SpatialModel {
    let mut rng = Rng::new(seed);
    let base_mass = rng.uniform(50.0, 500.0);
    let base_i = random_inertia_tensor(&mut rng, base_mass);
    let base = rigid_inertia(base_mass, rng.vec3(-0.2, 0.2), base_i).unwrap();
    let mut model = SpatialModel::new(base);
    // A random permutation of the coordinates.
    let mut order: Vec<usize> = (0..n).collect();
    for i in (1..n).rev() {
        let j = rng.index(i + 1);
        order.swap(i, j);
    }
    for (i, &coordinate) in order.iter().enumerate() {
        let parent = rng.index(i + 1);
        let placement = Pose::new(
            rotation_rpy([
                rng.uniform(-3.0, 3.0),
                rng.uniform(-1.5, 1.5),
                rng.uniform(-3.0, 3.0),
            ]),
            rng.vec3(-0.8, 0.8),
        );
        let kind = if prismatic && rng.index(4) == 0 {
            JointKind::Prismatic
        } else {
            JointKind::Revolute
        };
        let mass = rng.uniform(1.0, 20.0);
        let inertia = random_inertia_tensor(&mut rng, mass);
        let inertia = rigid_inertia(mass, rng.vec3(-0.4, 0.4), inertia).unwrap();
        let axis = rng.vec3(-1.0, 1.0);
        model
            .add_body(parent, placement, kind, axis, coordinate, inertia)
            .unwrap();
    }
    let leaves = model.leaves();
    model.add_frame(0, Pose::IDENTITY).unwrap();
    for b in 0..model.body_count() {
        if leaves >> b & 1 == 1 {
            model
                .add_frame(b, Pose::new(Mat3::identity(), rng.vec3(-0.5, 0.5)))
                .unwrap();
        }
    }
    model.finish().unwrap()
}

/// docs/SPEC.md §1's paper robot built by hand in 3D: masses [40, 4, 3] kg, inertias [16.67, 1.5, 1.5]
/// kg·m² about z through each CoM (and physical x, y moments that planar motion never uses),
/// joint 1 at L0 = 1 m on the base x axis, links of 1 m with their CoM at 0.5 m, all axes z.
pub fn paper_model() -> SpatialModel {
    let base = rigid_inertia(
        40.0,
        Vec3::zeros(),
        Mat3::from_diagonal(&Vec3::new(16.67, 16.67, 16.67)),
    )
    .unwrap();
    let link = |m: f64| {
        rigid_inertia(
            m,
            Vec3::new(0.5, 0.0, 0.0),
            Mat3::from_diagonal(&Vec3::new(0.2, 1.5, 1.5)),
        )
        .unwrap()
    };
    let mut model = SpatialModel::new(base);
    let z = Vec3::z();
    let at = |x: f64| Pose::new(Mat3::identity(), Vec3::new(x, 0.0, 0.0));
    model
        .add_body(0, at(1.0), JointKind::Revolute, z, 0, link(4.0))
        .unwrap();
    model
        .add_body(1, at(1.0), JointKind::Revolute, z, 1, link(3.0))
        .unwrap();
    model.add_frame(2, at(1.0)).unwrap();
    model.finish().unwrap()
}

/// Random vector with entries in [lo, hi).
pub fn random_vector<const N: usize>(rng: &mut Rng, lo: f64, hi: f64) -> SVector<f64, N> {
    SVector::<f64, N>::from_fn(|_, _| rng.uniform(lo, hi))
}

/// `dD/dt` along `qdot` by central differences of step `h`.
pub fn mass_rate<const N: usize, M: Dynamics<N>>(
    model: &mut M, q: &Vector<N>, qdot: &Vector<N>, h: f64,
) -> Matrix<N> {
    let mut dp = Matrix::<N>::zeros();
    let mut dm = Matrix::<N>::zeros();
    model.mass_matrix(&(q + qdot * h), &mut dp);
    model.mass_matrix(&(q - qdot * h), &mut dm);
    (dp - dm) / (2.0 * h)
}

/// The Christoffel matrix by central differences of `D` (step `h`).
pub fn christoffel_fd<const N: usize, M: Dynamics<N>>(
    model: &mut M, q: &Vector<N>, qdot: &Vector<N>, h: f64,
) -> Matrix<N> {
    let mut dd = [Matrix::<N>::zeros(); N];
    for (i, d) in dd.iter_mut().enumerate() {
        let mut e = Vector::<N>::zeros();
        e[i] = h;
        let mut dp = Matrix::<N>::zeros();
        let mut dm = Matrix::<N>::zeros();
        model.mass_matrix(&(q + e), &mut dp);
        model.mass_matrix(&(q - e), &mut dm);
        *d = (dp - dm) / (2.0 * h);
    }
    Matrix::<N>::from_fn(|k, j| {
        (0..N)
            .map(|i| 0.5 * (dd[i][(k, j)] + dd[j][(k, i)] - dd[k][(i, j)]) * qdot[i])
            .sum()
    })
}
