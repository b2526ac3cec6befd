//! The 7-joint arm's constants (`src/satellite_7dof.rs`) are what `flight-trace model` writes
//! for `examples/robots/satellite-7dof.urdf` today, and the model built from them is the URDF
//! reader's, bit for bit.

use spacearm_flight_trace::ModelSpec;
use spacearm_flight_trace::host::generate::model_source;
use spacearm_flight_trace::satellite_7dof::SATELLITE_7DOF;
use spacearm_model::spatial::{Mat3, Pose, SpatialInertia, SpatialModel, Vec3};
use spacearm_urdf::Robot;

const URDF: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../examples/robots/satellite-7dof.urdf"
);

fn robot() -> Robot {
    Robot::from_file(URDF).expect("the shipped arm loads")
}

fn bits_vec(v: &Vec3) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn bits_mat(m: &Mat3) -> Vec<u64> {
    m.iter().map(|x| x.to_bits()).collect()
}

fn bits_pose(p: &Pose) -> Vec<u64> {
    [bits_mat(&p.rotation), bits_vec(&p.translation)].concat()
}

fn bits_inertia(i: &SpatialInertia) -> Vec<u64> {
    [
        vec![i.mass.to_bits()],
        bits_vec(&i.first_moment),
        bits_mat(&i.rotational),
    ]
    .concat()
}

/// Every number of a model's public description as bits (PartialEq treats -0.0 as 0.0).
fn bits(m: &SpatialModel) -> Vec<u64> {
    let mut out = vec![
        m.total_mass().to_bits(),
        m.body_count() as u64,
        m.frames().len() as u64,
    ];
    for b in m.bodies() {
        out.extend([b.parent as u64, b.coordinate as u64, b.joint.kind as u64]);
        out.extend(bits_pose(&b.placement));
        out.extend(bits_vec(&b.joint.axis));
        out.extend(bits_inertia(&b.inertia));
    }
    for f in m.frames() {
        out.push(f.body as u64);
        out.extend(bits_pose(&f.placement));
    }
    out
}

#[test]
fn the_committed_constants_are_the_generated_ones() {
    let committed = include_str!("../src/satellite_7dof.rs");
    let generated = model_source(
        &robot().model,
        "SATELLITE_7DOF",
        "The shipped robot `examples/robots/satellite-7dof.urdf`",
        "flight-trace model examples/robots/satellite-7dof.urdf",
    );
    assert!(
        committed == generated,
        "src/satellite_7dof.rs is out of date: regenerate it with\n  cargo run -p \
         spacearm-flight-trace -- model examples/robots/satellite-7dof.urdf > \
         crates/flight-trace/src/satellite_7dof.rs"
    );
}

#[test]
fn the_constants_rebuild_the_urdf_model_bit_for_bit() {
    let urdf = robot().model;
    let rebuilt = SATELLITE_7DOF
        .build()
        .expect("the constants build a valid model");
    assert_eq!(rebuilt.joint_count(), 7);
    // All fields, the model crate's private cached forms included.
    assert_eq!(rebuilt, urdf);
    // And every public number bit for bit (signed zeros too).
    assert_eq!(bits(&rebuilt), bits(&urdf));
}

#[test]
fn a_changed_constant_is_caught() {
    // The comparison above can fail: one body's mass off by one ulp.
    let urdf = robot().model;
    let mut bodies = SATELLITE_7DOF.bodies.to_vec();
    bodies[3].inertia.mass = f64::from_bits(bodies[3].inertia.mass.to_bits() + 1);
    let changed = ModelSpec {
        bodies: Box::leak(bodies.into_boxed_slice()),
        ..SATELLITE_7DOF
    };
    let model = changed.build().unwrap();
    assert_ne!(model, urdf);
    assert_ne!(bits(&model), bits(&urdf));
}
