//! A structure-aware fuzzer for the URDF reader (proptest on the stable toolchain; cargo-fuzz
//! needs a nightly compiler). It builds URDF trees, valid robots with a chosen share of hostile
//! parts: numbers (huge, tiny, subnormal, NaN, infinite, words, several in one), names (empty,
//! duplicated, long, entities, links that do not exist, a joint's own child as parent, so
//! loops and several roots), joint types, missing and repeated elements, ignored elements nested
//! from 0 to 20,000 deep (the limit is 500), more links and joints than the model holds; then
//! it cuts, splices and corrupts the text. Properties: nothing panics, aborts or overflows a
//! stack; every refusal starts with a line of the text (or names the input and its size) and
//! stays short; every robot accepted is within the model's sizes with a finite inertia matrix.
//!
//! 2,000 cases by default (CI), from a fixed seed; the long run, which prints the inputs, the
//! time, the refusals by class and the peak memory (`SPACEARM_FUZZ_SEED=N` draws other cases):
//! `SPACEARM_FUZZ_CASES=1000000 cargo test --release -p spacearm-urdf --test fuzz -- --nocapture`.

use std::collections::BTreeMap;
use std::sync::Mutex;
use std::time::Instant;

use proptest::prelude::*;
use spacearm_model::spatial::{SpatialData, crba, kinematics};
use spacearm_test_support::fuzz::{self, peak_kb};
use spacearm_urdf::{ReadLimits, Robot};

fn cases() -> u32 {
    fuzz::cases(2000)
}

/// A value of an attribute: a good one, a hostile one, and a roll that picks between them
/// against the case's hostility.
#[derive(Clone, Debug)]
struct V {
    good: String,
    bad: String,
    roll: u8,
}

impl V {
    fn pick(&self, hostility: u8) -> &str {
        if self.roll < hostility {
            &self.bad
        } else {
            &self.good
        }
    }
}

const BAD_NUMBERS: &[&str] = &[
    "",
    " ",
    "four",
    "1 2",
    "1e",
    "0x10",
    "+",
    "-",
    ".",
    "NaN",
    "nan",
    "inf",
    "-inf",
    "infinity",
    "1e309",
    "-1e309",
    "1e308",
    "-1e308",
    "5e-324",
    "1e-320",
    "2.2250738585072014e-308",
    "0",
    "-0",
    "-1",
    "1e10",
    "1e25",
    "1e-25",
    "1e7",
    "-1e7",
    "1e24",
    "1e-24",
    "1e9",
    "1e-9",
    "&amp;",
    "&bad;",
    "&#0;",
    "&#x110000;",
    "&#49;",
    "${pi}",
    "1,5",
    "１",
    "\u{0}",
    "1 2 3 4",
];
const BAD_NAMES: &[&str] = &[
    "", " ", "base", "l0", "l1", "l2", "nowhere", "&amp;", "&bad;", "<", "\"", "l1 ", "L1",
];
const TYPES: &[&str] = &[
    "revolute",
    "continuous",
    "prismatic",
    "fixed",
    "floating",
    "planar",
    "spherical",
    "",
    "Revolute",
    "hinge",
    "fixed ",
];
const SPLICES: &[&str] = &[
    "<",
    ">",
    "&",
    "\"",
    "'",
    "</link>",
    "<link name=\"x\">",
    "</joint>",
    "<robot name=\"q\">",
    "</robot>",
    "<!--",
    "-->",
    "<![CDATA[",
    "]]>",
    "<?xml version=\"1.0\"?>",
    "<!DOCTYPE r [<!ENTITY e \"x\">]>",
    "\u{feff}",
    "\u{0}",
    "\n",
    "&#x10FFFF;",
];

fn number(good: impl Strategy<Value = f64>) -> impl Strategy<Value = V> {
    let bad = prop_oneof![
        3 => prop::sample::select(BAD_NUMBERS).prop_map(String::from),
        1 => any::<f64>().prop_map(|x| format!("{x:e}")),
        1 => any::<f64>().prop_map(|x| x.to_string()),
        1 => (1usize..20_000).prop_map(|n| "9".repeat(n)),
    ];
    (good, bad, any::<u8>()).prop_map(|(g, bad, roll)| V {
        good: format!("{g:e}"),
        bad,
        roll,
    })
}

fn vector(n: usize, good: impl Strategy<Value = f64> + Clone) -> impl Strategy<Value = V> {
    let goods = prop::collection::vec(good, n);
    let bad = prop_oneof![
        prop::collection::vec(prop::sample::select(BAD_NUMBERS), 0..6).prop_map(|v| v.join(" ")),
        prop::collection::vec(any::<f64>(), 0..6).prop_map(|v| v
            .iter()
            .map(|x| format!("{x:e}"))
            .collect::<Vec<_>>()
            .join(" ")),
    ];
    (goods, bad, any::<u8>()).prop_map(|(g, bad, roll)| V {
        good: g
            .iter()
            .map(|x| format!("{x:e}"))
            .collect::<Vec<_>>()
            .join(" "),
        bad,
        roll,
    })
}

/// A name: the good one is given by the caller (an index into the links or joints).
fn name() -> impl Strategy<Value = (String, u8)> {
    (
        prop_oneof![
            4 => prop::sample::select(BAD_NAMES).prop_map(String::from),
            1 => (1usize..5000).prop_map(|n| "n".repeat(n)),
        ],
        any::<u8>(),
    )
}

/// Ignored elements nested `depth` deep, with an attribute.
#[derive(Clone, Debug)]
struct Junk {
    tag: &'static str,
    depth: usize,
    attribute: &'static str,
    roll: u8,
}

fn junk() -> impl Strategy<Value = Option<Junk>> {
    let depth = prop_oneof![
        20 => 0usize..6,
        3 => 490usize..510,
        1 => 510usize..20_000,
    ];
    let tag = prop::sample::select(
        &[
            "visual",
            "gazebo",
            "x",
            "xacro:macro",
            "limit",
            "inertial",
            "link",
            "a-b.c",
        ][..],
    );
    let attribute = prop::sample::select(BAD_NUMBERS);
    prop::option::weighted(
        0.3,
        (tag, depth, attribute, any::<u8>()).prop_map(|(tag, depth, attribute, roll)| Junk {
            tag,
            depth,
            attribute,
            roll,
        }),
    )
}

/// One link and (from the second on) the joint to its parent.
#[derive(Clone, Debug)]
struct Part {
    link_name: (String, u8),
    inertial: u8,
    mass: V,
    moments: (f64, f64, f64),
    inertia: [V; 3],
    com: V,
    rpy: V,
    parent: usize,
    joint_name: (String, u8),
    kind: (usize, u8),
    origin: V,
    axis: V,
    shape: u8,
    junk: Option<Junk>,
}

fn part() -> impl Strategy<Value = Part> {
    let moments = (1e-3f64..1e3, 0.5f64..1.0, 0.0f64..1.0)
        .prop_map(|(a, r, t)| (a, a * r, (a - a * r) + t * (2.0 * a * r - a) + a * 1e-6));
    (
        (name(), any::<u8>(), number(1e-3f64..1e3), moments),
        [
            number(0.0f64..1.0),
            number(0.0f64..1.0),
            number(0.0f64..1.0),
        ],
        (
            vector(3, -1.0f64..1.0),
            vector(3, -3.2f64..3.2),
            any::<usize>(),
            name(),
        ),
        (
            (0usize..TYPES.len(), any::<u8>()),
            vector(3, -2.0f64..2.0),
            vector(3, -1.0f64..1.0),
        ),
        (any::<u8>(), junk()),
    )
        .prop_map(
            |(
                (link_name, inertial, mass, moments),
                inertia,
                (com, rpy, parent, joint_name),
                (kind, origin, axis),
                (shape, junk),
            )| Part {
                link_name,
                inertial,
                mass,
                moments,
                inertia,
                com,
                rpy,
                parent,
                joint_name,
                kind,
                origin,
                axis,
                shape,
                junk,
            },
        )
}

/// How the text is damaged after it is written.
#[derive(Clone, Debug)]
enum Damage {
    Truncate(usize),
    Splice(usize, &'static str),
    Delete(usize, usize),
    Repeat(usize, usize),
}

fn damage() -> impl Strategy<Value = Damage> {
    prop_oneof![
        (any::<usize>()).prop_map(Damage::Truncate),
        (any::<usize>(), prop::sample::select(SPLICES)).prop_map(|(at, s)| Damage::Splice(at, s)),
        (any::<usize>(), 1usize..200).prop_map(|(at, n)| Damage::Delete(at, n)),
        (any::<usize>(), 1usize..2000).prop_map(|(at, n)| Damage::Repeat(at, n)),
    ]
}

#[derive(Clone, Debug)]
struct Case {
    hostility: u8,
    robot_name: bool,
    version: u8,
    parts: Vec<Part>,
    damage: Vec<Damage>,
}

fn case() -> impl Strategy<Value = Case> {
    (
        prop::sample::select(&[0u8, 0, 2, 8, 32, 128, 255][..]),
        prop::bool::weighted(0.98),
        any::<u8>(),
        prop_oneof![6 => prop::collection::vec(part(), 1..12), 1 => prop::collection::vec(part(), 0..40)],
        prop_oneof![3 => Just(Vec::new()), 1 => prop::collection::vec(damage(), 1..4)],
    )
        .prop_map(|(hostility, robot_name, version, parts, damage)| Case { hostility, robot_name, version, parts, damage })
}

/// Rolls below `h` pick the hostile choice.
fn hostile(roll: u8, h: u8) -> bool {
    roll < h
}

fn render(c: &Case) -> String {
    let h = c.hostility;
    let mut s = String::from("<?xml version=\"1.0\"?>\n<robot");
    if c.robot_name {
        s += " name=\"fuzz\"";
    }
    match c.version % 32 {
        0 => s += " version=\"1.1\"",
        1 => s += " version=\"2.0\"",
        2 => s += " version=\"x\"",
        _ => {}
    }
    s += ">\n";
    for (i, p) in c.parts.iter().enumerate() {
        let pick_name = |(bad, roll): &(String, u8), good: String| {
            if hostile(*roll, h) { bad.clone() } else { good }
        };
        let link = pick_name(&p.link_name, format!("l{i}"));
        s += &format!("  <link name=\"{link}\">\n");
        // A good link on a fixed joint may be a frame without inertial.
        let fixed = i > 0 && !hostile(p.kind.1, h) && p.kind.0 % 4 == 3;
        let massless = if hostile(p.inertial, h) {
            p.inertial % 4 == 0
        } else {
            fixed && p.inertial % 2 == 0
        };
        if !massless {
            let (a, b, cc) = p.moments;
            let moment = |k: usize, good: f64| {
                if hostile(p.inertia[k].roll, h) {
                    p.inertia[k].bad.clone()
                } else {
                    format!("{good:e}")
                }
            };
            s += &format!(
                "    <inertial>\n      <origin xyz=\"{}\" rpy=\"{}\"/>\n      <mass value=\"{}\"/>\n      \
                 <inertia ixx=\"{}\" iyy=\"{}\" izz=\"{}\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/>\n    </inertial>\n",
                p.com.pick(h),
                p.rpy.pick(h),
                p.mass.pick(h),
                moment(0, a),
                moment(1, b),
                moment(2, cc)
            );
        }
        if let Some(j) = &p.junk {
            // A good part has shallow extensions that are not URDF elements.
            let (tag, depth, value) = if hostile(j.roll, h) {
                (j.tag, j.depth, j.attribute)
            } else {
                ("gazebo", j.depth % 6, "1")
            };
            let open = format!("<{tag} a=\"{value}\">").repeat(depth);
            let close = format!("</{tag}>").repeat(depth);
            s += &format!("    {open}{close}\n");
        }
        s += "  </link>\n";
        // A hostile part may have no joint (several roots).
        if i > 0 && !(hostile(p.shape, h) && p.shape % 13 == 3) {
            let joint = pick_name(&p.joint_name, format!("j{i}"));
            let kind = if hostile(p.kind.1, h) {
                TYPES[p.kind.0]
            } else {
                TYPES[p.kind.0 % 4]
            };
            let parent = if hostile(p.shape, h) {
                // A joint's own child, a later link or one that does not exist: loops, unknown
                // links.
                format!("l{}", p.parent % (c.parts.len() + 2))
            } else {
                format!("l{}", p.parent % i)
            };
            s += &format!("  <joint name=\"{joint}\" type=\"{kind}\">\n");
            if !(hostile(p.shape, h) && p.shape % 5 == 0) {
                s += &format!("    <origin xyz=\"{}\"/>\n", p.origin.pick(h));
            }
            if !(hostile(p.shape, h) && p.shape % 7 == 1) {
                s += &format!("    <parent link=\"{parent}\"/>\n");
            }
            // A hostile child may be the base or an earlier link: no root, two parents.
            let child = if hostile(p.shape, h) && p.shape % 3 == 0 {
                format!("l{}", p.parent % (i + 1))
            } else {
                format!("l{i}")
            };
            s += &format!(
                "    <child link=\"{child}\"/>\n    <axis xyz=\"{}\"/>\n",
                p.axis.pick(h)
            );
            if hostile(p.shape, h) && p.shape % 11 == 2 {
                s += "    <mimic joint=\"j1\"/>\n";
            }
            s += "  </joint>\n";
        }
    }
    s += "</robot>\n";
    let mut bytes = s.into_bytes();
    for d in &c.damage {
        let len = bytes.len();
        if len == 0 {
            break;
        }
        match *d {
            Damage::Truncate(at) => bytes.truncate(at % len),
            Damage::Splice(at, text) => {
                let at = at % len;
                bytes.splice(at..at, text.bytes());
            }
            Damage::Delete(at, n) => {
                let at = at % len;
                bytes.drain(at..(at + n).min(len));
            }
            Damage::Repeat(at, n) => {
                let at = at % len;
                let piece = bytes[at..(at + 64).min(len)].repeat(n);
                bytes.splice(at..at, piece);
            }
        }
    }
    // Damage may split a character: what cannot be text is a UTF-8 error of the file reader.
    String::from_utf8_lossy(&bytes).into_owned()
}

/// The class of a refusal: its message without the line, names and values.
fn class(message: &str) -> String {
    let m = message.strip_prefix("line ").map_or(message, |rest| {
        rest.split_once(": ").map_or(rest, |(_, m)| m)
    });
    let mut out = String::new();
    let mut quoted = None;
    for ch in m.chars() {
        match (quoted, ch) {
            (None, '\'' | '"') => {
                quoted = Some(ch);
                out.push('_');
            }
            (Some(q), c) if c == q => quoted = None,
            (Some(_), _) => {}
            (None, c) if c.is_ascii_digit() => {
                if !out.ends_with('#') {
                    out.push('#');
                }
            }
            (None, c) => out.push(c),
        }
        if out.len() >= 70 {
            break;
        }
    }
    out
}

fn check(text: &str, tally: &Mutex<BTreeMap<String, u64>>) -> Result<(), TestCaseError> {
    let limits = ReadLimits::default();
    let outcome = Robot::read_str(text, &limits);
    let key = match &outcome {
        Ok(robot) => {
            prop_assert!(robot.model.joint_count() <= 16 && robot.links.len() <= 32);
            let mut names = robot.links.clone();
            names.sort();
            names.dedup();
            prop_assert_eq!(
                names.len(),
                robot.links.len(),
                "duplicate link names accepted"
            );
            let mut joints: Vec<&String> = robot.joints.iter().map(|j| &j.name).collect();
            joints.sort();
            joints.dedup();
            prop_assert_eq!(
                joints.len(),
                robot.joints.len(),
                "duplicate joint names accepted"
            );
            let mut data = SpatialData::new();
            kinematics(
                &robot.model,
                &mut data,
                &[0.3; 16][..robot.model.joint_count()],
            );
            crba(&robot.model, &mut data);
            let dof = robot.model.dof();
            let h = data.inertia_matrix_local();
            prop_assert!((0..dof).all(|i| h[i][..dof].iter().all(|x| x.is_finite())));
            "accepted".to_string()
        }
        Err(e) => {
            let message = e.to_string();
            prop_assert!(
                message.len() <= 4000,
                "a long message, {} bytes: {}",
                message.len(),
                message
            );
            let lines = text.lines().count() + 1;
            match message
                .strip_prefix("line ")
                .and_then(|r| r.split_once(':'))
            {
                Some((n, _)) => {
                    let n: usize = n
                        .parse()
                        .map_err(|_| TestCaseError::fail(format!("no line number: {message}")))?;
                    prop_assert!(
                        (1..=lines).contains(&n),
                        "line {} of {}: {}",
                        n,
                        lines,
                        message
                    );
                }
                None => prop_assert!(message.contains("the URDF text is"), "no line: {}", message),
            }
            class(&message)
        }
    };
    *tally.lock().unwrap().entry(key).or_default() += 1;
    Ok(())
}

#[test]
fn the_reader_survives_hostile_urdf_trees() {
    let tally = Mutex::new(BTreeMap::new());
    let seed = fuzz::seed();
    let mut runner = fuzz::runner(cases(), seed);
    let started = Instant::now();
    let bytes = Mutex::new(0u64);
    let result = runner.run(&case(), |c| {
        let text = render(&c);
        *bytes.lock().unwrap() += text.len() as u64;
        check(&text, &tally)
    });
    let elapsed = started.elapsed();
    let tally = tally.into_inner().unwrap();
    let total: u64 = tally.values().sum();
    println!(
        "seed {seed}: {total} inputs ({} MB of URDF) in {:.1} s, peak memory {} MB; outcomes:",
        bytes.into_inner().unwrap() >> 20,
        elapsed.as_secs_f64(),
        peak_kb().unwrap_or(0) >> 10
    );
    for (class, n) in &tally {
        println!("{n:>9}  {class}");
    }
    result.unwrap();
    assert_eq!(total, u64::from(cases()));
    // Both ends are reached: robots accepted, and refusals of many classes.
    assert!(
        tally.get("accepted").copied().unwrap_or(0) * 20 > total,
        "{tally:?}"
    );
    assert!(tally.len() > 20, "{tally:?}");
}
