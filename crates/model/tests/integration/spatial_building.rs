//! Building a spatial model: what `rigid_inertia` and `SpatialModel::add_body` accept and
//! refuse, and that a body keeps the placement and joint it was given (checked through the
//! kinematics of a one-joint model, by hand).

use spacearm_model::spatial::{
    JointKind, Mat3, Pose, SpatialData, SpatialError, SpatialModel, Vec3, kinematics, rigid_inertia,
};

fn base() -> SpatialModel {
    SpatialModel::new(rigid_inertia(100.0, Vec3::zeros(), Mat3::identity() * 10.0).unwrap())
}

fn ball() -> spacearm_model::spatial::SpatialInertia {
    rigid_inertia(1.0, Vec3::zeros(), Mat3::identity() * 0.1).unwrap()
}

#[test]
fn a_body_keeps_its_placement_and_joint() {
    let mut model = base();
    let placement = Pose::new(Mat3::identity(), Vec3::new(0.2, -0.3, 0.5));
    let axis = Vec3::new(2.0, 0.0, 0.0); // normalised to x
    model
        .add_body(0, placement, JointKind::Prismatic, axis, 0, ball())
        .unwrap();
    let model = model.finish().unwrap();
    let mut data = SpatialData::new();
    kinematics(&model, &mut data, &[0.25]);
    let pose = data.body_pose(1);
    assert!((pose.translation - Vec3::new(0.45, -0.3, 0.5)).amax() <= 1e-15);
    assert_eq!(pose.rotation, Mat3::identity());
}

#[test]
fn add_body_refuses_bad_coordinates_axes_and_placements() {
    let mut model = base();
    let z = Vec3::z();
    model
        .add_body(0, Pose::IDENTITY, JointKind::Revolute, z, 0, ball())
        .unwrap();
    // The same coordinate twice.
    let err = model
        .add_body(0, Pose::IDENTITY, JointKind::Revolute, z, 0, ball())
        .unwrap_err();
    assert!(
        matches!(err, SpatialError::BadCoordinate { coordinate: 0 }),
        "{err:?}"
    );
    // A zero or non-finite axis.
    for axis in [
        Vec3::zeros(),
        Vec3::new(f64::NAN, 0.0, 1.0),
        Vec3::new(1e-13, 0.0, 0.0),
    ] {
        let err = model
            .add_body(0, Pose::IDENTITY, JointKind::Revolute, axis, 1, ball())
            .unwrap_err();
        assert!(
            matches!(err, SpatialError::ZeroAxis { .. }),
            "{axis}: {err:?}"
        );
    }
    // A non-finite placement, in the rotation alone or in the translation alone.
    let mut rotation = Mat3::identity();
    rotation[(1, 2)] = f64::INFINITY;
    for placement in [
        Pose::new(rotation, Vec3::zeros()),
        Pose::new(Mat3::identity(), Vec3::new(0.0, f64::NAN, 0.0)),
    ] {
        let err = model
            .add_body(0, placement, JointKind::Revolute, z, 1, ball())
            .unwrap_err();
        assert!(matches!(err, SpatialError::NonFinite), "{err:?}");
    }
    // Nothing refused was added.
    assert_eq!(model.body_count(), 2);
}

#[test]
fn rigid_inertia_keeps_the_tensor_and_checks_it_with_relative_tolerances() {
    // Kept as given (symmetrised, not rescaled): the inertia about the CoM comes back.
    let tensor = Mat3::new(3.0, 0.2, 0.0, 0.2, 2.0, 0.1, 0.0, 0.1, 4.0);
    let body = rigid_inertia(2.0, Vec3::new(0.1, 0.0, -0.2), tensor).unwrap();
    assert!((body.inertia_about_com() - tensor).amax() <= 1e-14);
    // A large tensor asymmetric by 1e-10 absolute (1e-13 of its scale) passes.
    let mut big = Mat3::identity() * 1000.0;
    big[(0, 1)] = 1e-10;
    assert!(rigid_inertia(5.0, Vec3::zeros(), big).is_ok());
    // An ideal lamina (I3 = I1 + I2) passes; one 1e-6 beyond the triangle inequality does not.
    let lamina = Mat3::from_diagonal(&Vec3::new(1.0, 2.0, 3.0));
    assert!(rigid_inertia(1.0, Vec3::zeros(), lamina).is_ok());
    let beyond = Mat3::from_diagonal(&Vec3::new(1.0, 2.0, 3.0 + 1e-6));
    let err = rigid_inertia(1.0, Vec3::zeros(), beyond).unwrap_err();
    assert!(
        matches!(err, SpatialError::NonPhysicalInertia { rule, .. } if rule.contains("triangle")),
        "{err:?}"
    );
}

#[test]
fn the_tree_reports_its_bodies_coordinates_leaves_frames_and_merged_inertia() {
    // base 0 -> body 1 (coordinate 1) -> body 2 (coordinate 0); base 0 -> body 3 (coordinate 2).
    let mut model = base();
    let z = Vec3::z();
    let at = |x: f64| Pose::new(Mat3::identity(), Vec3::new(x, 0.0, 0.0));
    assert_eq!(
        model.add_body(0, at(1.0), JointKind::Revolute, z, 1, ball()),
        Ok(1)
    );
    assert_eq!(
        model.add_body(1, at(1.0), JointKind::Revolute, z, 0, ball()),
        Ok(2)
    );
    assert_eq!(
        model.add_body(0, at(-1.0), JointKind::Revolute, z, 2, ball()),
        Ok(3)
    );
    assert_eq!(model.body_count(), 4);
    let parents: Vec<usize> = model.bodies()[1..].iter().map(|b| b.parent).collect();
    assert_eq!(parents, [0, 1, 0]);
    assert_eq!(
        model.bodies()[3].placement.translation,
        Vec3::new(-1.0, 0.0, 0.0)
    );
    assert_eq!([0, 1, 2].map(|k| model.body_of_coordinate(k)), [2, 1, 3]);
    assert_eq!(model.leaves(), 0b1100);
    // Frames are numbered in order and refused on a body that does not exist.
    assert_eq!(model.add_frame(2, at(0.5)), Ok(0));
    assert_eq!(model.add_frame(3, at(0.2)), Ok(1));
    let bodies: Vec<usize> = model.frames().iter().map(|f| f.body).collect();
    assert_eq!(bodies, [2, 3]);
    assert!(matches!(
        model.add_frame(4, Pose::IDENTITY),
        Err(SpatialError::UnknownParent { parent: 4 })
    ));
    // A 2 kg ball merged into body 3 at 0.5 m along its x: mass and CoM move accordingly.
    let before = model.total_mass();
    let extra = rigid_inertia(2.0, Vec3::zeros(), Mat3::identity() * 0.1).unwrap();
    model.add_fixed_inertia(3, &at(0.5), &extra).unwrap();
    assert_eq!(model.total_mass(), before + 2.0);
    let merged = model.bodies()[3].inertia;
    assert_eq!(merged.mass, 3.0);
    assert!((merged.com() - Vec3::new(1.0 / 3.0, 0.0, 0.0)).amax() <= 1e-15);
    assert!(matches!(
        model.add_fixed_inertia(4, &at(0.5), &extra),
        Err(SpatialError::UnknownParent { parent: 4 })
    ));
}

#[test]
fn tolerances_scale_with_the_tensor_and_a_massless_link_cannot_be_factored() {
    use spacearm_model::ModelError;
    use spacearm_model::spatial::{SpatialInertia, crba, factorize};
    // A heavy lamina 1e-10 kg·m² beyond the triangle inequality (3e-14 of its trace): within
    // the 1e-12 relative tolerance, so it passes.
    let lamina = Mat3::from_diagonal(&Vec3::new(1000.0, 2000.0, 3000.0 + 1e-10));
    assert!(rigid_inertia(50.0, Vec3::zeros(), lamina).is_ok());
    // A link with no inertia at all makes the system's inertia matrix singular: the Cholesky
    // factorisation refuses its zero pivot instead of dividing by it.
    let mut model = base();
    model
        .add_body(
            0,
            Pose::IDENTITY,
            JointKind::Revolute,
            Vec3::z(),
            0,
            SpatialInertia::ZERO,
        )
        .unwrap();
    let model = model.finish().unwrap();
    let mut data = SpatialData::new();
    kinematics(&model, &mut data, &[0.3]);
    crba(&model, &mut data);
    assert!(matches!(
        factorize(&model, &mut data),
        Err(ModelError::NotPositiveDefinite)
    ));
}
