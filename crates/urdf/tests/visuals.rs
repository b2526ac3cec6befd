//! `<visual>` shapes: read with their origins, kept on the model body their link belongs to in
//! that body's frame (a link merged by a fixed joint keeps its visuals, moved by the joint's
//! placement), and refused with a message naming the link, the attribute and what was expected.
use spacearm_model::spatial::{Pose, Vec3};
use spacearm_urdf::{Geometry, Robot};

const INERTIAL: &str = r#"<inertial><mass value="2"/>
    <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.25"/></inertial>"#;

fn robot(links: &str) -> Result<Robot, String> {
    Robot::from_urdf_str(&format!(
        r#"<robot name="v">{links}
        <joint name="j1" type="revolute"><origin xyz="1 0 0" rpy="0 0 1.5707963267948966"/>
          <parent link="base"/><child link="arm"/><axis xyz="0 0 1"/></joint>
        <joint name="tool_mount" type="fixed"><origin xyz="0.5 0 0" rpy="0 1.5707963267948966 0"/>
          <parent link="arm"/><child link="tool"/></joint></robot>"#
    ))
    .map_err(|e| e.to_string())
}

fn close(a: &Vec3, b: [f64; 3]) -> bool {
    (a - Vec3::from(b)).norm() < 1e-12
}

#[test]
fn visuals_are_kept_in_their_body_frames() {
    let r = robot(&format!(
        r#"<link name="base">{INERTIAL}<visual><geometry><box size="1 2 3"/></geometry></visual>
             <visual name="panel"><origin xyz="0 0 2"/><material name="m"/>
               <geometry><mesh filename="package://x/panel.stl" scale="2 2 2"/></geometry></visual></link>
           <link name="arm">{INERTIAL}<visual><origin xyz="0.25 0 0" rpy="0 1.5707963267948966 0"/>
               <geometry><cylinder radius="0.05" length="0.5"/></geometry></visual></link>
           <link name="tool"><visual><origin xyz="0 0 0.1"/>
               <geometry><sphere radius="0.02"/></geometry></visual></link>"#
    ))
    .unwrap();
    assert_eq!(r.bodies.len(), 2, "base and arm; the tool is merged");
    let base = &r.bodies[0].visuals;
    assert_eq!(base.len(), 2);
    assert_eq!(
        base[0].geometry,
        Geometry::Box {
            size: [1.0, 2.0, 3.0]
        }
    );
    assert_eq!(base[0].pose, Pose::IDENTITY);
    assert_eq!(
        base[1].geometry,
        Geometry::Mesh {
            filename: "package://x/panel.stl".into(),
            scale: Some([2.0; 3])
        }
    );
    assert!(close(&base[1].pose.translation, [0.0, 0.0, 2.0]));
    let arm = &r.bodies[1].visuals;
    assert_eq!(
        arm.len(),
        2,
        "the arm's cylinder and the merged tool's sphere"
    );
    assert_eq!(arm[0].link, "arm");
    assert_eq!(
        arm[0].geometry,
        Geometry::Cylinder {
            radius: 0.05,
            length: 0.5
        }
    );
    assert!(close(&arm[0].pose.translation, [0.25, 0.0, 0.0]));
    // The cylinder's axis (its frame's z) lies along the arm's x after the pitch of pi/2.
    assert!(close(&(arm[0].pose.rotation * Vec3::z()), [1.0, 0.0, 0.0]));
    // The tool frame sits at x = 0.5 pitched by pi/2: its z (where the sphere is offset) is
    // the arm's x, so the sphere is at x = 0.6 in the arm's frame.
    assert_eq!(arm[1].link, "tool");
    assert_eq!(arm[1].geometry, Geometry::Sphere { radius: 0.02 });
    assert!(close(&arm[1].pose.translation, [0.6, 0.0, 0.0]));
}

#[test]
fn bad_visuals_are_refused_with_the_link_and_value() {
    let with_arm = |base_visual: &str| {
        robot(&format!(
            r#"<link name="base">{INERTIAL}{base_visual}</link><link name="arm">{INERTIAL}</link>
               <link name="tool"/>"#
        ))
    };
    assert!(with_arm("").unwrap().bodies[0].visuals.is_empty());
    let e = with_arm(r#"<visual><geometry><sphere radius="-1"/></geometry></visual>"#).unwrap_err();
    assert!(
        e.contains("link 'base'")
            && e.contains("radius")
            && e.contains("-1")
            && e.contains("positive"),
        "{e}"
    );
    let e = with_arm(r#"<visual><geometry><box size="1 2"/></geometry></visual>"#).unwrap_err();
    assert!(
        e.contains("size") && e.contains("1 2") && e.contains("three numbers"),
        "{e}"
    );
    let e = with_arm(r#"<visual><origin xyz="0 0 1"/></visual>"#).unwrap_err();
    assert!(e.contains("link 'base'") && e.contains("<geometry>"), "{e}");
    let e = with_arm(
        r#"<visual><geometry><sphere radius="1"/><box size="1 1 1"/></geometry></visual>"#,
    )
    .unwrap_err();
    assert!(e.contains("geometry"), "{e}");
    let e =
        with_arm(r#"<visual><geometry><cylinder radius="1"/></geometry></visual>"#).unwrap_err();
    assert!(e.contains("length"), "{e}");
}
