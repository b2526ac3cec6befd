//! The corpus of refused URDFs: one small file per class of refusal, each an edit of one valid
//! robot, and the message it must give: the line, the element (link or joint) and, for a value,
//! the attribute and the value as written. Every class the fuzzer (`tests/fuzz.rs`) produces is
//! here.

use spacearm_urdf::{JointLimit, ReadLimits, Robot};

/// A valid two-body robot; its line numbers are those the cases refer to.
const VALID: &str = r#"<?xml version="1.0"?>
<robot name="r">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="10"/>
      <inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="arm">
    <inertial>
      <origin xyz="0.5 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.1" iyy="0.2" izz="0.25" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <origin xyz="1 0 0" rpy="0 0 0"/>
    <parent link="base"/>
    <child link="arm"/>
    <axis xyz="0 0 1"/>
  </joint>
</robot>
"#;

const ARM_INERTIA: &str = r#"<inertia ixx="0.1" iyy="0.2" izz="0.25" ixy="0" ixz="0" iyz="0"/>"#;
const JOINT_END: &str = "    <axis xyz=\"0 0 1\"/>\n  </joint>\n";

/// `VALID` with `from` replaced by `to` (exactly once).
fn edit(from: &str, to: &str) -> String {
    assert_eq!(VALID.matches(from).count(), 1, "{from}");
    VALID.replacen(from, to, 1)
}

/// The message for `text`, which must be refused.
fn refused(text: &str) -> String {
    match Robot::read_str(text, &ReadLimits::default()) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn the_valid_robot_loads() {
    let r = Robot::read_str(VALID, &ReadLimits::default()).unwrap();
    assert_eq!(r.coordinates, ["shoulder"]);
    assert_eq!(r.model.total_mass(), 12.0);
    assert_eq!(r.coordinate_limits(), [JointLimit::default()]);
}

/// How each `<limit>` reads: what is given, URDF's defaults for the rest, and the placeholders
/// exporters write for "no limit".
#[test]
fn joint_limits_are_read_with_their_defaults() {
    let with = |kind: &str, attributes: &str| {
        let text = VALID
            .replacen(r#"type="revolute""#, &format!(r#"type="{kind}""#), 1)
            .replacen(
                r#"<axis xyz="0 0 1"/>"#,
                &format!("<axis xyz=\"0 0 1\"/>\n    <limit {attributes}/>"),
                1,
            );
        let robot = Robot::read_str(&text, &ReadLimits::default()).unwrap();
        assert_eq!(robot.joints[0].limit, robot.coordinate_limits()[0]);
        robot.coordinate_limits()[0]
    };
    let full = r#"lower="-1.5" upper="2" effort="30" velocity="0.4""#;
    assert_eq!(
        with("revolute", full),
        JointLimit {
            position: Some((-1.5, 2.0)),
            velocity: Some(0.4),
            effort: Some(30.0),
        }
    );
    assert_eq!(with("prismatic", full).position, Some((-1.5, 2.0)));
    // A continuous joint has no range; its rate and effort limits hold.
    let continuous = with("continuous", full);
    assert_eq!(
        (continuous.position, continuous.velocity),
        (None, Some(0.4))
    );
    // URDF's default 0 for the missing bound.
    assert_eq!(with("revolute", r#"upper="1""#).position, Some((0.0, 1.0)));
    assert_eq!(
        with("revolute", r#"lower="-1""#).position,
        Some((-1.0, 0.0))
    );
    // Exporters' placeholders: `0 0` and zero rate and effort are no limits.
    let none = with("revolute", r#"lower="0" upper="0" effort="0" velocity="0""#);
    assert_eq!(none, JointLimit::default());
    assert!(!none.is_some());
    // A fixed joint's limit is not read (nor checked), as its axis is not.
    let fixed = VALID.replacen(
        r#"<axis xyz="0 0 1"/>"#,
        "<axis xyz=\"0 0 1\"/>\n    <limit lower=\"9\" upper=\"-9\"/>",
        1,
    );
    let fixed = fixed.replacen(r#"type="revolute""#, r#"type="fixed""#, 1);
    let robot = Robot::read_str(&fixed, &ReadLimits::default()).unwrap();
    assert_eq!(robot.joints[0].limit, JointLimit::default());
    // The description shows them.
    let robot = Robot::read_str(
        &VALID.replacen(
            r#"<axis xyz="0 0 1"/>"#,
            &format!("<axis xyz=\"0 0 1\"/>\n    <limit {full}/>"),
            1,
        ),
        &ReadLimits::default(),
    )
    .unwrap();
    assert!(
        robot.describe().contains(
            "q[0] shoulder (rad), limits [-1.5, 2] rad, |rate| <= 0.4 rad/s, |effort| <= 30 N·m"
        ),
        "{}",
        robot.describe()
    );
}

/// (what it is, the edited file, the line the message starts with, what it must contain).
fn corpus() -> Vec<(&'static str, String, usize, Vec<&'static str>)> {
    let mass = |v: &str| edit(r#"<mass value="2"/>"#, &format!(r#"<mass value="{v}"/>"#));
    let arm_inertia = |a: &str| edit(ARM_INERTIA, &format!("<inertia {a}/>"));
    let joint_origin = |a: &str| {
        edit(
            r#"<origin xyz="1 0 0" rpy="0 0 0"/>"#,
            &format!("<origin {a}/>"),
        )
    };
    let axis = |a: &str| edit(r#"<axis xyz="0 0 1"/>"#, &format!("<axis {a}/>"));
    // A `<limit>` on line 22, after the axis.
    let limit = |a: &str| {
        edit(
            r#"<axis xyz="0 0 1"/>"#,
            &format!("<axis xyz=\"0 0 1\"/>\n    <limit {a}/>"),
        )
    };
    let mut cases = vec![
        (
            "a mass that is not a number",
            mass("four"),
            13,
            vec![
                "link 'arm'",
                r#"<mass value="four">"#,
                "expected a mass in [1e-9, 1e9] kg",
            ],
        ),
        (
            "an empty mass",
            mass(""),
            13,
            vec!["link 'arm'", r#"<mass value="">"#],
        ),
        (
            "two numbers for a mass",
            mass("1 2"),
            13,
            vec!["link 'arm'", r#"<mass value="1 2">"#],
        ),
        (
            "a negative mass",
            mass("-1"),
            13,
            vec!["link 'arm'", r#"<mass value="-1">"#],
        ),
        (
            "a zero mass with a tensor",
            mass("0"),
            13,
            vec!["link 'arm'", r#"<mass value="0">"#],
        ),
        (
            "a mass past the range",
            mass("1e10"),
            13,
            vec!["link 'arm'", r#"<mass value="1e10">"#],
        ),
        (
            "a subnormal mass",
            mass("5e-324"),
            13,
            vec!["link 'arm'", r#"<mass value="5e-324">"#],
        ),
        (
            "a NaN mass",
            mass("NaN"),
            13,
            vec!["link 'arm'", r#"<mass value="NaN">"#],
        ),
        (
            "an infinite mass",
            mass("inf"),
            13,
            vec!["link 'arm'", r#"<mass value="inf">"#],
        ),
        (
            "a mass without value",
            edit(r#"<mass value="2"/>"#, "<mass/>"),
            13,
            vec!["link 'arm'", "<mass> has no attribute 'value'"],
        ),
        (
            "a moment past the range",
            arm_inertia(r#"ixx="1e308" iyy="1.5" izz="1.5" ixy="0" ixz="0" iyz="0""#),
            14,
            vec![
                "link 'arm'",
                r#"<inertia ixx="1e308">"#,
                "a moment of inertia in [1e-24, 1e24]",
            ],
        ),
        (
            "a subnormal moment",
            arm_inertia(r#"ixx="1e-320" iyy="1" izz="1" ixy="0" ixz="0" iyz="0""#),
            14,
            vec!["link 'arm'", r#"<inertia ixx="1e-320">"#],
        ),
        (
            "a product past the range",
            arm_inertia(r#"ixx="1" iyy="1" izz="1" ixy="-1e25" ixz="0" iyz="0""#),
            14,
            vec![
                "link 'arm'",
                r#"<inertia ixy="-1e25">"#,
                "a product of inertia of magnitude at most 1e24",
            ],
        ),
        (
            "a moment that is not a number",
            arm_inertia(r#"ixx="0.1" iyy="x" izz="0.25" ixy="0" ixz="0" iyz="0""#),
            14,
            vec!["link 'arm'", r#"<inertia iyy="x">"#],
        ),
        (
            "a missing product",
            arm_inertia(r#"ixx="0.1" iyy="0.2" izz="0.25" ixy="0" ixz="0""#),
            14,
            vec!["link 'arm'", "<inertia> has no attribute 'iyz'"],
        ),
        (
            "the triangle inequality broken",
            arm_inertia(r#"ixx="1e20" iyy="1.5" izz="1.5" ixy="0" ixz="0" iyz="0""#),
            14,
            vec!["link 'arm'", r#"ixx="1e20""#, "is not I1 + I2 >= I3"],
        ),
        (
            "not positive definite",
            arm_inertia(r#"ixx="1" iyy="1" izz="1" ixy="2" ixz="0" iyz="0""#),
            14,
            vec!["link 'arm'", r#"ixy="2""#, "is not positive definite"],
        ),
        (
            "an inertial without mass",
            edit("      <mass value=\"2\"/>\n", ""),
            11,
            vec!["link 'arm'", "<inertial> has no <mass>"],
        ),
        (
            "an inertial without tensor",
            edit(&format!("      {ARM_INERTIA}\n"), ""),
            11,
            vec!["link 'arm'", "<inertial> has no <inertia>"],
        ),
        (
            "two masses",
            mass("2\"/><mass value=\"3"),
            13,
            vec!["link 'arm'", "a second <mass> (the first is on line 13)"],
        ),
        (
            "two inertials",
            edit(
                "    </inertial>\n  </link>\n  <joint",
                "    </inertial>\n    <inertial/>\n  </link>\n  <joint",
            ),
            16,
            vec![
                "link 'arm'",
                "a second <inertial> (the first is on line 11)",
            ],
        ),
        (
            "a centre of mass past the range",
            edit(r#"<origin xyz="0.5 0 0"/>"#, r#"<origin xyz="0.5 0 2e6"/>"#),
            12,
            vec![
                "link 'arm'",
                r#"<origin xyz="0.5 0 2e6">"#,
                "each of magnitude at most 1e6 m",
            ],
        ),
        (
            "a placement of two numbers",
            joint_origin(r#"xyz="1 0""#),
            18,
            vec!["joint 'shoulder'", r#"<origin xyz="1 0">"#, "three numbers"],
        ),
        (
            "a placement with a word",
            joint_origin(r#"xyz="1 zero 0""#),
            18,
            vec!["joint 'shoulder'", r#"<origin xyz="1 zero 0">"#],
        ),
        (
            "a placement past the range",
            joint_origin(r#"xyz="1e300 0 0""#),
            18,
            vec!["joint 'shoulder'", r#"<origin xyz="1e300 0 0">"#],
        ),
        (
            "an angle that is not finite",
            joint_origin(r#"rpy="0 inf 0""#),
            18,
            vec![
                "joint 'shoulder'",
                r#"<origin rpy="0 inf 0">"#,
                "finite angles",
            ],
        ),
        (
            "a zero axis",
            axis(r#"xyz="0 0 0""#),
            21,
            vec!["joint 'shoulder'", r#"<axis xyz="0 0 0">"#, "not all zero"],
        ),
        (
            "an axis of two numbers",
            axis(r#"xyz="0 1""#),
            21,
            vec!["joint 'shoulder'", r#"<axis xyz="0 1">"#],
        ),
        (
            "an axis that is not finite",
            axis(r#"xyz="0 0 nan""#),
            21,
            vec!["joint 'shoulder'", r#"<axis xyz="0 0 nan">"#],
        ),
        (
            "an axis without xyz",
            axis(""),
            21,
            vec!["joint 'shoulder'", "<axis> has no attribute 'xyz'"],
        ),
        (
            "two axes",
            edit(
                JOINT_END,
                "    <axis xyz=\"0 0 1\"/>\n    <axis xyz=\"0 1 0\"/>\n  </joint>\n",
            ),
            22,
            vec![
                "joint 'shoulder'",
                "a second <axis> (the first is on line 21)",
            ],
        ),
        (
            "a floating joint",
            edit(r#"type="revolute""#, r#"type="floating""#),
            17,
            vec![
                "joint 'shoulder'",
                r#"<joint type="floating">"#,
                "only the base floats",
            ],
        ),
        (
            "an unknown joint type",
            edit(r#"type="revolute""#, r#"type="hinge""#),
            17,
            vec!["joint 'shoulder'", r#"<joint type="hinge">"#],
        ),
        (
            "a joint without type",
            edit(r#" type="revolute""#, ""),
            17,
            vec!["joint 'shoulder'", "<joint> has no attribute 'type'"],
        ),
        (
            "a joint without name",
            edit(r#"<joint name="shoulder""#, "<joint"),
            17,
            vec!["<joint> has no attribute 'name'"],
        ),
        (
            "a link without name",
            edit(r#"<link name="arm">"#, "<link>"),
            10,
            vec!["<link> has no attribute 'name'"],
        ),
        (
            "an empty link name",
            edit(r#"<link name="arm">"#, r#"<link name=" ">"#),
            10,
            vec![r#"<link name=" ">"#, "the name of the link"],
        ),
        (
            "a robot without name",
            edit(r#"<robot name="r">"#, "<robot>"),
            2,
            vec!["<robot> has no attribute 'name'"],
        ),
        (
            "an unknown URDF version",
            edit(r#"<robot name="r">"#, r#"<robot name="r" version="2.0">"#),
            2,
            vec!["robot 'r'", r#"<robot version="2.0">"#],
        ),
        (
            "both rpy and quat_xyzw",
            edit(r#"<robot name="r">"#, r#"<robot name="r" version="1.1">"#).replacen(
                r#"rpy="0 0 0"/>
    <parent"#,
                r#"rpy="0 0 0" quat_xyzw="0 0 0 1"/>
    <parent"#,
                1,
            ),
            18,
            vec![
                "joint 'shoulder'",
                r#"<origin quat_xyzw="0 0 0 1">"#,
                "not both",
            ],
        ),
        (
            "a zero quaternion",
            edit(r#"<robot name="r">"#, r#"<robot name="r" version="1.1">"#).replacen(
                r#"<origin xyz="1 0 0" rpy="0 0 0"/>"#,
                r#"<origin quat_xyzw="0 0 0 0"/>"#,
                1,
            ),
            18,
            vec!["joint 'shoulder'", r#"<origin quat_xyzw="0 0 0 0">"#],
        ),
        (
            "a joint without parent",
            edit("    <parent link=\"base\"/>\n", ""),
            17,
            vec!["joint 'shoulder'", "<joint> has no <parent>"],
        ),
        (
            "a joint without child",
            edit("    <child link=\"arm\"/>\n", ""),
            17,
            vec!["joint 'shoulder'", "<joint> has no <child>"],
        ),
        (
            "a parent that is no link",
            edit(r#"<parent link="base"/>"#, r#"<parent link="bus"/>"#),
            19,
            vec!["joint 'shoulder'", "parent link 'bus'"],
        ),
        (
            "a child that is no link",
            edit(r#"<child link="arm"/>"#, r#"<child link="hand"/>"#),
            20,
            vec!["joint 'shoulder'", "child link 'hand'"],
        ),
        (
            "a mimic joint",
            edit(
                JOINT_END,
                "    <axis xyz=\"0 0 1\"/>\n    <mimic joint=\"elbow\"/>\n  </joint>\n",
            ),
            22,
            vec!["joint 'shoulder'", "mimics joint 'elbow'"],
        ),
        (
            "two links of one name",
            edit(r#"<link name="arm">"#, r#"<link name="base">"#),
            10,
            vec!["two links are named 'base' (the first is on line 3)"],
        ),
        (
            "two joints of one name",
            edit(
                "</robot>",
                "  <joint name=\"shoulder\" type=\"fixed\"><parent link=\"arm\"/><child link=\"base\"/></joint>\n</robot>",
            ),
            23,
            vec!["two joints are named 'shoulder' (the first is on line 17)"],
        ),
        (
            "a moving link without inertial",
            edit(
                "    <inertial>\n      <origin xyz=\"0.5 0 0\"/>",
                "    <inertial_not>\n      <origin xyz=\"0.5 0 0\"/>",
            )
            .replacen(
                "    </inertial>\n  </link>\n  <joint",
                "    </inertial_not>\n  </link>\n  <joint",
                1,
            ),
            10,
            vec![
                "link 'arm'",
                "no <inertial>",
                "child of revolute joint 'shoulder'",
            ],
        ),
        (
            "a massless base",
            edit("<mass value=\"10\"/>", "<mass value=\"0\"/>").replacen(
                r#"ixx="1" iyy="1" izz="1""#,
                r#"ixx="0" iyy="0" izz="0""#,
                1,
            ),
            3,
            vec!["link 'base'", "no <inertial>", "the base"],
        ),
        (
            "several roots",
            edit(
                "  <joint name=\"shoulder\"",
                "  <link name=\"spare\"/>\n  <joint name=\"shoulder\"",
            ),
            17,
            vec!["links 'base' (line 3) and 'spare' both have no parent joint"],
        ),
        (
            "a closed loop",
            edit(
                "</robot>",
                "  <joint name=\"back\" type=\"fixed\"><parent link=\"arm\"/><child link=\"base\"/></joint>\n</robot>",
            ),
            17,
            vec![
                "every link is some joint's child",
                "joint 'shoulder'",
                "closed loop",
            ],
        ),
        (
            "a loop beside the tree",
            edit(
                "</robot>",
                "  <link name=\"a\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>\n  <link name=\"b\"/>\n  <joint name=\"ab\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/></joint>\n  <joint name=\"ba\" type=\"revolute\"><parent link=\"b\"/><child link=\"a\"/></joint>\n</robot>",
            ),
            23,
            vec!["links [\"a\", \"b\"] are not connected to the base 'base'"],
        ),
        (
            "a link with two parents",
            edit(
                "</robot>",
                "  <joint name=\"again\" type=\"revolute\"><parent link=\"base\"/><child link=\"arm\"/></joint>\n</robot>",
            ),
            23,
            vec!["link 'arm' is the child of joint 'shoulder' (line 17) and of joint 'again'"],
        ),
        (
            "a mismatched end of the robot",
            edit("  </link>\n  <joint", "  <joint"),
            22,
            vec!["link 'arm': not well-formed XML", "</robot>"],
        ),
        (
            "an unclosed robot",
            edit("</robot>\n", ""),
            2,
            vec!["not well-formed XML: <robot> is not closed before the end"],
        ),
        (
            "a mismatched end tag",
            edit(
                "    </inertial>\n  </link>\n  <joint",
                "    </inertia>\n  </link>\n  <joint",
            ),
            15,
            vec!["link 'arm': not well-formed XML"],
        ),
        (
            "an unknown entity",
            mass("&two;"),
            13,
            vec!["link 'arm': not well-formed XML", "attribute 'value'"],
        ),
        (
            "a repeated attribute",
            edit(r#"<mass value="2"/>"#, r#"<mass value="2" value="3"/>"#),
            13,
            vec![
                "link 'arm': not well-formed XML",
                "<mass>: attribute 'value' is given twice",
            ],
        ),
        (
            "a document that is not a robot",
            VALID
                .replacen("<robot name=\"r\">", "<sdf name=\"r\">", 1)
                .replacen("</robot>", "</sdf>", 1),
            2,
            vec!["<sdf> at the top level", "expected a URDF document"],
        ),
        (
            "text after the robot",
            format!("{VALID}trailing words"),
            24,
            vec!["text outside <robot>"],
        ),
        (
            "a second top-level element",
            format!("{VALID}<robot name=\"again\"/>"),
            24,
            vec!["<robot> at the top level"],
        ),
        (
            "an empty robot",
            "<robot name=\"r\">\n</robot>".into(),
            1,
            vec!["robot 'r' has no <link>"],
        ),
        ("an empty document", String::new(), 1, vec!["no element"]),
        (
            "a limit that is not a number",
            limit(r#"lower="low" upper="1""#),
            22,
            vec![
                "joint 'shoulder'",
                r#"<limit lower="low">"#,
                "a finite number (rad or m)",
            ],
        ),
        (
            "an upper limit below the lower",
            limit(r#"lower="1" upper="-1""#),
            22,
            vec![
                "joint 'shoulder'",
                r#"<limit upper="-1">"#,
                "at least lower = 1",
            ],
        ),
        (
            "a lower limit above the default upper",
            limit(r#"lower="0.5""#),
            22,
            vec![
                "joint 'shoulder'",
                r#"<limit lower="0.5">"#,
                "upper is not given",
            ],
        ),
        (
            "a negative velocity limit",
            limit(r#"velocity="-0.2""#),
            22,
            vec![
                "joint 'shoulder'",
                r#"<limit velocity="-0.2">"#,
                "at least 0 (rad/s or m/s",
            ],
        ),
        (
            "an effort limit that is not finite",
            limit(r#"effort="inf""#),
            22,
            vec![
                "joint 'shoulder'",
                r#"<limit effort="inf">"#,
                "at least 0 (N·m or N",
            ],
        ),
        (
            "a repeated limit",
            limit("effort=\"1\"/>\n    <limit effort=\"2\""),
            23,
            vec![
                "joint 'shoulder'",
                "a second <limit> (the first is on line 22)",
            ],
        ),
    ];
    // Sizes past the model's: 17 movable joints, 33 links.
    let mut chain = String::from("<robot name=\"chain\">\n");
    for i in 0..=17 {
        chain += &format!(
            "<link name=\"l{i}\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>\n"
        );
    }
    for i in 1..=17 {
        chain += &format!(
            "<joint name=\"j{i}\" type=\"revolute\"><parent link=\"l{}\"/><child link=\"l{i}\"/></joint>\n",
            i - 1
        );
    }
    chain += "</robot>\n";
    cases.push((
        "17 movable joints",
        chain,
        36,
        vec!["joint 'j17' is movable joint number 17", "at most 16"],
    ));
    let mut frames = String::from("<robot name=\"frames\">\n");
    for i in 0..33 {
        frames += &format!("<link name=\"f{i}\"/>\n");
    }
    frames += "</robot>\n";
    cases.push((
        "33 links",
        frames,
        34,
        vec!["link 'f32' is the robot's link number 33", "at most 32"],
    ));
    cases
}

#[test]
fn every_refused_class_names_its_line_element_attribute_and_value() {
    for (class, text, line, needles) in corpus() {
        let message = refused(&text);
        let prefix = format!("line {line}: ");
        assert!(
            message.starts_with(&prefix),
            "{class}: {message:?} does not start with {prefix:?}"
        );
        for n in needles {
            assert!(message.contains(n), "{class}: {message:?} lacks {n:?}");
        }
    }
}

#[test]
fn limits_refuse_with_the_size_or_depth_the_limit_and_how_to_raise_it() {
    let small = ReadLimits {
        max_bytes: 100,
        ..ReadLimits::default()
    };
    let e = Robot::read_str(VALID, &small).unwrap_err().to_string();
    assert!(
        e.contains(&format!("the URDF text is {} bytes", VALID.len())),
        "{e}"
    );
    assert!(
        e.contains("at most 100 bytes") && e.contains("SPACEARM_URDF_MAX_BYTES"),
        "{e}"
    );
    // A file: refused from its size, before it is read.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("r.urdf");
    std::fs::write(&path, VALID).unwrap();
    let e = Robot::read_file(&path, &small).unwrap_err().to_string();
    assert!(
        e.contains("r.urdf is") && e.contains("at most 100 bytes"),
        "{e}"
    );
    // A stream is read only up to the limit.
    let e = Robot::read_file("/dev/zero", &small)
        .unwrap_err()
        .to_string();
    assert!(e.contains("/dev/zero is more than 100 bytes"), "{e}");
    // Depth: <robot> is 1, so <link><inertial><mass> is 4.
    let shallow = ReadLimits {
        max_depth: 3,
        ..ReadLimits::default()
    };
    let e = Robot::read_str(VALID, &shallow).unwrap_err().to_string();
    assert!(
        e.starts_with("line 5: <origin> is nested 4 elements deep"),
        "{e}"
    );
    assert!(
        e.contains("at most 3") && e.contains("SPACEARM_URDF_MAX_DEPTH"),
        "{e}"
    );
    let exactly = ReadLimits {
        max_depth: 4,
        ..ReadLimits::default()
    };
    assert!(Robot::read_str(VALID, &exactly).is_ok());
    // Not UTF-8: the line of the first bad byte.
    let mut bytes = VALID.as_bytes().to_vec();
    let at = VALID.find("arm").unwrap();
    bytes[at] = 0xff;
    std::fs::write(&path, &bytes).unwrap();
    let e = Robot::from_file(&path).unwrap_err().to_string();
    assert!(
        e.starts_with("line 10: not well-formed XML: the text is not UTF-8"),
        "{e}"
    );
}

/// `VALID` with `depth` levels of an unknown element nested in the arm's link (the whole file
/// then nests `depth + 2` deep).
fn nested(depth: usize) -> String {
    let open = "<extension>".repeat(depth);
    let close = "</extension>".repeat(depth);
    edit(
        "  </link>\n  <joint",
        &format!("  {open}{close}</link>\n  <joint"),
    )
}

#[test]
fn deep_nesting_gets_the_same_answer_on_any_stack() {
    let limits = ReadLimits::default();
    // At the limit: accepted; one level more: refused, naming the limit.
    assert!(Robot::read_str(&nested(limits.max_depth - 2), &limits).is_ok());
    let e = Robot::read_str(&nested(limits.max_depth - 1), &limits)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("line 16: <extension> is nested 501 elements deep"),
        "{e}"
    );
    // With the limit raised far past it, 200,000 levels on a thread of 512 KiB of stack, a
    // quarter of a worker thread's 2 MiB (a recursive reader needs 200,000 frames): the reader
    // does not recurse, so the stack does not grow with the nesting.
    let deep = nested(200_000);
    let raised = ReadLimits {
        max_depth: 1_000_000,
        max_bytes: 1 << 30,
    };
    let loaded = std::thread::Builder::new()
        .stack_size(512 << 10)
        .spawn(move || Robot::read_str(&deep, &raised).map(|r| r.coordinates))
        .unwrap()
        .join()
        .expect("no stack overflow");
    assert_eq!(loaded.unwrap(), ["shoulder"]);
}

/// A text of about `bytes` made of `unit` repeated, inside a robot.
fn filled(unit: &str, bytes: usize) -> String {
    format!(
        "<robot name=\"r\">{}</robot>",
        unit.repeat(bytes / unit.len())
    )
}

#[test]
fn a_file_at_the_size_limit_is_read_in_linear_time() {
    // Hostile shapes at the default limit of 4 MiB, each read in well under a second (a
    // quadratic step, such as comparing each attribute with every other, takes minutes).
    let limits = ReadLimits::default();
    let size = limits.max_bytes as usize - 100;
    let mut attributes = String::from("<x");
    let mut i = 0;
    while attributes.len() < size {
        attributes += &format!(" a{i}=\"\"");
        i += 1;
    }
    let shapes = [
        format!("<robot name=\"r\">{attributes}/></robot>"),
        // Joints whose origins give rpy before xyz (lines asked for backwards within a tag).
        filled(
            "<joint name=\"j\" type=\"fixed\"><origin rpy=\"0 0 0\"\nxyz=\"1 0 0\"/></joint>\n",
            size,
        ),
        filled("<a>\n</a>", size),
        filled("<!-- comment -->\n", size),
    ];
    for text in shapes {
        assert!(text.len() as u64 <= limits.max_bytes);
        let started = std::time::Instant::now();
        let outcome = Robot::read_str(&text, &limits);
        let took = started.elapsed();
        assert!(outcome.is_err());
        assert!(took.as_secs_f64() < 5.0, "{took:?}: {}", &text[..60]);
    }
    // Repeated attributes are still refused, with the attribute named.
    let e = Robot::read_str(
        &edit(r#"<mass value="2"/>"#, r#"<mass value="2" value="3"/>"#),
        &limits,
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("<mass>: attribute 'value' is given twice"),
        "{e}"
    );
}
