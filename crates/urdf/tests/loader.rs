//! The loader: the shipped robots load with the expected structure, every rejected construct
//! gives a typed error whose message names the element, the value and what was expected, and the
//! loaded inertias are the ones the file states.
use spacearm_model::spatial::{JointKind, Vec3};
use spacearm_urdf::{Robot, UrdfError, UrdfJointType};

fn robots_dir() -> String {
    format!("{}/../../examples/robots", env!("CARGO_MANIFEST_DIR"))
}

const GOOD_INERTIAL: &str = r#"<inertial><origin xyz="0.1 0 0" rpy="0 0 0"/><mass value="2"/>
    <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.25"/></inertial>"#;

fn link(name: &str) -> String {
    format!(r#"<link name="{name}">{GOOD_INERTIAL}</link>"#)
}

fn joint(name: &str, kind: &str, parent: &str, child: &str, extra: &str) -> String {
    format!(
        r#"<joint name="{name}" type="{kind}"><origin xyz="0.5 0 0" rpy="0 0 0"/>
        <parent link="{parent}"/><child link="{child}"/>{extra}</joint>"#
    )
}

fn robot(body: &str) -> Result<Robot, UrdfError> {
    Robot::from_urdf_str(&format!(
        r#"<?xml version="1.0"?><robot name="t">{body}</robot>"#
    ))
}

fn err(body: &str) -> String {
    match robot(body) {
        Ok(_) => panic!("accepted: {body}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn shipped_robots_load() {
    let dir = robots_dir();
    let paper = Robot::from_file(format!("{dir}/paper-2link.urdf")).unwrap();
    assert_eq!(paper.coordinates, ["joint1", "joint2"]);
    assert_eq!(paper.model.total_mass(), 47.0);
    assert_eq!(paper.leaf_links(), ["tip"]);
    let seven = Robot::from_file(format!("{dir}/satellite-7dof.urdf")).unwrap();
    assert_eq!(seven.model.joint_count(), 7);
    assert_eq!(seven.model.body_count(), 8);
    assert!(seven.bodies[7].merged.contains(&"gripper".to_string()));
    let dual = Robot::from_file(format!("{dir}/satellite-dual-arm.urdf")).unwrap();
    assert_eq!(dual.model.joint_count(), 13);
    assert_eq!(dual.coordinates[0], "a_shoulder_roll");
    assert_eq!(dual.coordinates[7], "b_shoulder_yaw");
    assert_eq!(dual.bodies[0].merged, ["antenna"]);
    assert!((dual.model.total_mass() - 643.0).abs() < 1e-12);
    let text = dual.describe();
    for needle in [
        "total mass: 643",
        "b_shoulder_yaw",
        "revolute",
        "q[12] b_wrist_yaw",
        "a_tool",
        "merged: antenna",
    ] {
        assert!(text.contains(needle), "describe() lacks {needle}:\n{text}");
    }
    println!("{text}");
}

#[test]
fn coordinates_follow_the_file_order_even_when_it_is_not_the_tree_order() {
    // The distal joint is written first: it still gets q[0], its body is built after its parent.
    let body = format!(
        "{}{}{}{}{}",
        link("base"),
        link("a"),
        link("b"),
        joint("distal", "revolute", "a", "b", r#"<axis xyz="0 1 0"/>"#),
        joint(
            "proximal",
            "prismatic",
            "base",
            "a",
            r#"<axis xyz="0 0 2"/>"#
        ),
    );
    let r = robot(&body).unwrap();
    assert_eq!(r.coordinates, ["distal", "proximal"]);
    let bodies = r.model.bodies();
    assert_eq!(bodies[1].coordinate, 1);
    assert_eq!(bodies[1].joint.kind, JointKind::Prismatic);
    assert_eq!(bodies[1].joint.axis, Vec3::z(), "axis normalised");
    assert_eq!(bodies[2].coordinate, 0);
    assert_eq!(r.joints[1].kind, UrdfJointType::Prismatic);
}

#[test]
fn inertial_frames_and_fixed_joints_are_honoured() {
    // A link whose inertial frame is offset and turned by 90° about z, fixed to the base at
    // (0.5, 0, 0) turned by 90° about x: its CoM and tensor must land in the base frame.
    let body = format!(
        r#"<link name="base"><inertial><mass value="10"/>
        <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
        <link name="box"><inertial><origin xyz="0 0.2 0" rpy="0 0 1.5707963267948966"/><mass value="2"/>
        <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.25"/></inertial></link>
        {}"#,
        r#"<joint name="mount" type="fixed"><origin xyz="0.5 0 0" rpy="1.5707963267948966 0 0"/>
        <parent link="base"/><child link="box"/></joint>"#
    );
    let r = robot(&body).unwrap();
    assert_eq!(r.model.joint_count(), 0);
    let base = r.model.bodies()[0].inertia;
    assert!((base.mass - 12.0).abs() < 1e-15);
    // The box CoM: (0.5, 0, 0) + Rx(90°) (0, 0.2, 0) = (0.5, 0, 0.2).
    let com = base.first_moment / base.mass;
    assert!((com - Vec3::new(0.5, 0.0, 0.2) * (2.0 / 12.0)).norm() < 1e-15);
    // Its tensor about its CoM: principal (0.1, 0.2, 0.25) turned by Rz(90°), then Rx(90°):
    // about base x: 0.2, y: 0.25, z: 0.1.
    let mut box_only = base;
    box_only.mass -= 10.0;
    box_only.rotational -= nalgebra::Matrix3::identity();
    let ic = box_only.inertia_about_com();
    let expected = nalgebra::Matrix3::from_diagonal(&Vec3::new(0.2, 0.25, 0.1));
    assert!((ic - expected).norm() < 1e-12, "{ic}");
}

#[test]
fn errors_name_the_element_the_value_and_what_was_expected() {
    let base = link("base");
    let arm = link("arm");
    let cases: Vec<(String, Vec<&str>)> = vec![
        ("".into(), vec!["no <link>"]),
        (format!("{base}{base}"), vec!["two links are named 'base'"]),
        (
            format!(
                "{base}{arm}{}",
                joint("j", "revolute", "base", "nowhere", "")
            ),
            vec!["joint 'j'", "child link 'nowhere'"],
        ),
        (
            format!(
                "{base}{arm}{}{}",
                joint("j1", "revolute", "base", "arm", ""),
                joint("j2", "revolute", "base", "arm", "")
            ),
            vec![
                "link 'arm'",
                "joint 'j1'",
                "joint 'j2'",
                "one parent",
                "closed loops",
            ],
        ),
        (
            format!(
                "{base}{arm}{}{}",
                joint("j1", "revolute", "base", "arm", ""),
                joint("j2", "revolute", "arm", "base", "")
            ),
            vec!["closed loop", "exactly one root link"],
        ),
        (
            format!("{base}{arm}"),
            vec!["links 'base' (line 1) and 'arm'", "exactly one root"],
        ),
        (
            format!(
                "{base}{arm}{}{}{}",
                link("c"),
                joint("j1", "revolute", "arm", "c", ""),
                joint("j2", "revolute", "c", "arm", "")
            ),
            vec![
                "not connected to the base 'base'",
                "\"arm\"",
                "\"c\"",
                "closed loop",
            ],
        ),
        (
            format!("{base}{arm}{}", joint("j", "floating", "base", "arm", "")),
            vec![
                "joint 'j'",
                "<joint type=\"floating\">",
                "expected revolute, continuous, prismatic or fixed",
            ],
        ),
        (
            format!("{base}{arm}{}", joint("j", "planar", "base", "arm", "")),
            vec!["joint 'j'", "<joint type=\"planar\">"],
        ),
        (
            format!(
                "{base}{arm}{}",
                joint("j", "revolute", "base", "arm", r#"<axis xyz="0 0 0"/>"#)
            ),
            vec!["joint 'j'", "<axis xyz=\"0 0 0\">", "not all zero"],
        ),
        (
            format!(
                "{base}<link name=\"arm\"/>{}",
                joint("j", "revolute", "base", "arm", "")
            ),
            vec![
                "link 'arm'",
                "no <inertial>",
                "child of revolute joint 'j'",
                "positive mass",
            ],
        ),
        (
            format!(
                "<link name=\"base\"/>{arm}{}",
                joint("j", "revolute", "base", "arm", "")
            ),
            vec!["link 'base'", "no <inertial>", "the base"],
        ),
        (
            format!(
                r#"{base}<link name="arm"><inertial><mass value="-1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>{}"#,
                joint("j", "revolute", "base", "arm", "")
            ),
            vec![
                "link 'arm'",
                "<mass value=\"-1\">",
                "a mass in [1e-9, 1e9] kg",
            ],
        ),
        (
            format!(
                r#"{base}<link name="arm"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.5"/></inertial></link>{}"#,
                joint("j", "revolute", "base", "arm", "")
            ),
            vec![
                "link 'arm'",
                "izz=\"0.5\"",
                "I1 + I2 >= I3",
                "principal moments",
            ],
        ),
        (
            format!(
                r#"{base}<link name="arm"><inertial><mass value="1"/><inertia ixx="1" ixy="2" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>{}"#,
                joint("j", "revolute", "base", "arm", "")
            ),
            vec!["link 'arm'", "ixy=\"2\"", "positive definite"],
        ),
        (
            format!(
                r#"{base}<link name="tool"><inertial><mass value="0"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>{}"#,
                joint("j", "fixed", "base", "tool", "")
            ),
            vec!["link 'tool'", "<mass value=\"0\">"],
        ),
        (
            format!(
                "{base}{arm}{}",
                joint("j", "revolute", "base", "arm", r#"<mimic joint="k"/>"#)
            ),
            vec!["joint 'j'", "mimics joint 'k'"],
        ),
    ];
    for (body, needles) in cases {
        let message = err(&body);
        for n in needles {
            assert!(message.contains(n), "message {message:?} lacks {n:?}");
        }
    }
}

#[test]
fn sizes_beyond_the_fixed_maximum_are_rejected() {
    // 17 movable joints in a chain: one more than MAX_JOINTS = 16.
    let mut body = link("l0");
    for i in 1..=17 {
        body += &link(&format!("l{i}"));
        body += &joint(
            &format!("j{i}"),
            "revolute",
            &format!("l{}", i - 1),
            &format!("l{i}"),
            r#"<axis xyz="0 0 1"/>"#,
        );
    }
    let message = err(&body);
    assert!(
        message.contains("joint 'j17'") && message.contains("at most 16"),
        "{message}"
    );
    // 33 links on fixed joints: more links than MAX_FRAMES = 32.
    let mut body = link("l0");
    for i in 1..=32 {
        body += &link(&format!("l{i}"));
        body += &joint(&format!("j{i}"), "fixed", "l0", &format!("l{i}"), "");
    }
    let message = err(&body);
    assert!(
        message.contains("link 'l32' is the robot's link number 33")
            && message.contains("at most 32"),
        "{message}"
    );
}

#[test]
fn unreadable_and_malformed_files_are_errors() {
    let e = Robot::from_file("/nonexistent/robot.urdf")
        .unwrap_err()
        .to_string();
    assert!(e.contains("/nonexistent/robot.urdf"), "{e}");
    let e = Robot::from_urdf_str("<robot name=\"r\">\n<link")
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("line 2: not well-formed XML"), "{e}");
}
