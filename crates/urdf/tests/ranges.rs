//! The ranges of the numbers a URDF gives the dynamics (`spacearm_urdf::limits::RANGES`): each
//! accepted up to its ends and refused just past them, and every robot built from numbers
//! within them, however mixed (tiny, huge), has a finite inertia matrix, finite bias forces and
//! forward dynamics that are finite or refused, never NaN.

use proptest::prelude::*;
use spacearm_model::spatial::{
    Force, MAX_DOF, Motion, SpatialData, SpatialModel, Vec3, aba, crba,
    free_floating_forward_dynamics, kinematics, rnea,
};
use spacearm_urdf::limits::{LENGTH, MASS, MOMENT, PRODUCT, RANGES};
use spacearm_urdf::{ReadLimits, Robot};

fn load(text: &str) -> Result<Robot, String> {
    Robot::read_str(text, &ReadLimits::default()).map_err(|e| e.to_string())
}

/// A base and one arm on a revolute joint; `mass`, the arm's moments and product, and the
/// joint's placement set as given (text).
fn two_bodies(mass: &str, moment: &str, product: &str, x: &str) -> String {
    format!(
        r#"<robot name="r">
<link name="base"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
<link name="arm"><inertial><mass value="{mass}"/><inertia ixx="{moment}" iyy="{moment}" izz="{moment}" ixy="{product}" ixz="0" iyz="0"/></inertial></link>
<joint name="j" type="revolute"><origin xyz="{x} 0 0"/><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/></joint>
</robot>"#
    )
}

fn next_up(x: f64) -> f64 {
    f64::from_bits(x.to_bits() + 1)
}

fn next_down(x: f64) -> f64 {
    f64::from_bits(x.to_bits() - 1)
}

#[test]
fn each_range_is_accepted_to_its_ends_and_refused_past_them() {
    assert_eq!(RANGES.len(), 4);
    let show = |x: f64| format!("{x:e}");
    // Mass: [1e-9, 1e9] kg.
    for m in [MASS.min, MASS.max, 1.0] {
        load(&two_bodies(&show(m), "1", "0", "1")).unwrap();
    }
    for m in [
        next_down(MASS.min),
        next_up(MASS.max),
        0.0,
        -1.0,
        f64::MIN_POSITIVE,
        5e-324,
    ] {
        let e = load(&two_bodies(&show(m), "1", "0", "1")).unwrap_err();
        assert!(
            e.contains("<mass value=") && e.contains("[1e-9, 1e9] kg"),
            "{e}"
        );
    }
    // Moments: [1e-24, 1e24] kg·m² (an isotropic tensor, physical at every scale).
    for i in [MOMENT.min, MOMENT.max] {
        load(&two_bodies("1", &show(i), "0", "1")).unwrap();
    }
    for i in [next_down(MOMENT.min), next_up(MOMENT.max), 1e-320, 1e308] {
        let e = load(&two_bodies("1", &show(i), "0", "1")).unwrap_err();
        assert!(
            e.contains("<inertia ixx=") && e.contains("[1e-24, 1e24]"),
            "{e}"
        );
    }
    // Products: magnitude at most 1e24 (checked before the tensor: a tensor of 1e24 moments
    // with a product of 4e23 is physical).
    for p in [4e23, -4e23, 0.0, 5e-324] {
        load(&two_bodies("1", &show(MOMENT.max), &show(p), "1")).unwrap();
    }
    for p in [next_up(PRODUCT.max), -next_up(PRODUCT.max), 1e300] {
        let e = load(&two_bodies("1", "1", &show(p), "1")).unwrap_err();
        assert!(
            e.contains("<inertia ixy=") && e.contains("at most 1e24"),
            "{e}"
        );
    }
    // Lengths: magnitude at most 1e6 m.
    for x in [LENGTH.max, -LENGTH.max, 0.0, 5e-324] {
        load(&two_bodies("1", "1", "0", &show(x))).unwrap();
    }
    for x in [next_up(LENGTH.max), -next_up(LENGTH.max), 1e300] {
        let e = load(&two_bodies("1", "1", "0", &show(x))).unwrap_err();
        assert!(
            e.contains("<origin xyz=") && e.contains("at most 1e6 m"),
            "{e}"
        );
    }
}

/// A number in `[lo, hi]` drawn in log space, or one of the ends.
fn magnitude(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        1 => Just(lo),
        1 => Just(hi),
        4 => (lo.log10()..hi.log10()).prop_map(move |e| 10f64.powf(e).clamp(lo, hi)),
    ]
}

/// A signed length in the range, with its ends and zero.
fn length() -> impl Strategy<Value = f64> {
    (
        magnitude(1e-300, LENGTH.max),
        any::<bool>(),
        prop::bool::weighted(0.2),
    )
        .prop_map(|(m, negative, zero)| {
            if zero {
                0.0
            } else if negative {
                -m
            } else {
                m
            }
        })
}

/// One link and the joint to its parent: mass, principal moments (a ratio of at most 1e10
/// between them, within the triangle inequality), inertial and joint placements, joint type,
/// axis.
#[derive(Clone, Debug)]
struct Part {
    parent: usize,
    mass: f64,
    moments: [f64; 3],
    com: [f64; 3],
    rpy: [f64; 3],
    xyz: [f64; 3],
    kind: &'static str,
    axis: [f64; 3],
}

fn part() -> impl Strategy<Value = Part> {
    let moments = (
        magnitude(MOMENT.min, MOMENT.max),
        0.5f64..=1.0,
        0.0f64..=1.0,
    )
        .prop_map(|(a, r, t)| {
            // a >= b >= c >= a - b (the triangle inequality), c at least 1e-10 of a.
            let b = (a * r).max(MOMENT.min);
            let c = ((a - b) + t * (2.0 * b - a)).max(a * 1e-10).max(MOMENT.min);
            [a, b, c]
        });
    let axis = (prop::array::uniform3(-1.0f64..1.0), -300i32..300).prop_map(|(v, e)| {
        let v = if v.iter().all(|&x| x == 0.0) {
            [0.0, 0.0, 1.0]
        } else {
            v
        };
        v.map(|x| x * 10f64.powi(e))
    });
    (
        0usize..64,
        magnitude(MASS.min, MASS.max),
        moments,
        prop::array::uniform3(length()),
        prop::array::uniform3(-1e3f64..1e3),
        prop::array::uniform3(length()),
        prop::sample::select(&["revolute", "continuous", "prismatic", "fixed"][..]),
        axis,
    )
        .prop_map(|(parent, mass, moments, com, rpy, xyz, kind, axis)| Part {
            parent,
            mass,
            moments,
            com,
            rpy,
            xyz,
            kind,
            axis,
        })
}

fn urdf(parts: &[Part]) -> String {
    let v = |x: &[f64; 3]| format!("{:e} {:e} {:e}", x[0], x[1], x[2]);
    let mut s = String::from("<robot name=\"extreme\">\n");
    for (i, p) in parts.iter().enumerate() {
        let [a, b, c] = p.moments;
        s += &format!(
            "<link name=\"l{i}\"><inertial><origin xyz=\"{}\" rpy=\"{}\"/><mass value=\"{:e}\"/>\
             <inertia ixx=\"{a:e}\" iyy=\"{b:e}\" izz=\"{c:e}\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>\n",
            v(&p.com),
            v(&p.rpy),
            p.mass
        );
        if i > 0 {
            s += &format!(
                "<joint name=\"j{i}\" type=\"{}\"><origin xyz=\"{}\"/><parent link=\"l{}\"/>\
                 <child link=\"l{i}\"/><axis xyz=\"{}\"/></joint>\n",
                p.kind,
                v(&p.xyz),
                p.parent % i,
                v(&p.axis)
            );
        }
    }
    s + "</robot>\n"
}

fn finite(x: &[f64]) -> bool {
    x.iter().all(|v| v.is_finite())
}

/// Inertia matrix, bias and both forward dynamics of `model` at one state.
fn check_dynamics(
    model: &SpatialModel, q: &[f64], qdot: &[f64], tau: &[f64],
) -> Result<(), String> {
    let n = model.joint_count();
    let dof = model.dof();
    let mut data = SpatialData::new();
    kinematics(model, &mut data, &q[..n]);
    crba(model, &mut data);
    let h = data.inertia_matrix_local();
    if !(0..dof).all(|i| finite(&h[i][..dof])) {
        return Err("a non-finite inertia matrix".into());
    }
    let twist = Motion::new(Vec3::new(0.1, -0.2, 0.3), Vec3::new(1.0, 0.0, -1.0));
    rnea(model, &mut data, &twist, &qdot[..n], &Motion::ZERO, None);
    if !finite(&data.generalized_forces_local()[..dof]) {
        return Err("non-finite bias forces".into());
    }
    let mut qdd = [0.0; MAX_DOF];
    if let Ok(a0) = aba(
        model,
        &mut data,
        &twist,
        &qdot[..n],
        &tau[..n],
        &Force::ZERO,
        &mut qdd[..n],
    ) {
        if !(finite(&qdd[..n]) && finite(a0.angular.as_slice()) && finite(a0.linear.as_slice())) {
            return Err("aba accepted and gave a non-finite acceleration".into());
        }
    }
    if free_floating_forward_dynamics(
        model,
        &mut data,
        &q[..n],
        &qdot[..n],
        &tau[..n],
        &mut qdd[..n],
    )
    .is_ok()
        && !finite(&qdd[..n])
    {
        return Err(
            "the free-floating dynamics accepted and gave a non-finite acceleration".into(),
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: std::env::var("SPACEARM_RANGE_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(400),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    /// Robots of up to 20 links whose every number is drawn across its whole range, the ends
    /// included, tiny and huge side by side: those the reader accepts (the model still refuses
    /// a tensor whose smallest moment is below 1e-12 of its trace) have finite dynamics.
    #[test]
    fn every_accepted_robot_has_finite_dynamics(
        parts in prop::collection::vec(part(), 2..20),
        q in prop::array::uniform16(-1e3f64..1e3),
        qdot in prop::array::uniform16(-1e3f64..1e3),
        tau in prop::array::uniform16(-1e6f64..1e6),
    ) {
        let text = urdf(&parts);
        match load(&text) {
            Ok(robot) => prop_assert_eq!(check_dynamics(&robot.model, &q, &qdot, &tau), Ok(()), "{}", text),
            // Past 16 movable joints, and the model's own rule on the tensor.
            Err(e) => prop_assert!(e.contains("at most 16") || e.contains("positive definite") || e.contains("I1 + I2"), "{}\n{}", e, text),
        }
    }
}
