//! Scenario files: presets round-trip through TOML, tiny files work, unknown keys are rejected,
//! and validation errors name the key path, the value and the rule.

use spacearm_control::ControllerConfig;
use spacearm_sim::output::folder_name;
use spacearm_sim::presets::{self, PRESETS};
use spacearm_sim::{InputError, Scenario};

fn parse(text: &str) -> Result<Scenario, InputError> {
    Scenario::from_toml_str(text)
}

fn invalid(text: &str) -> InputError {
    parse(text)
        .unwrap_or_else(|e| panic!("parse failed: {e}\n{text}"))
        .validate()
        .expect_err("validation should fail")
}

#[test]
fn every_preset_round_trips_through_toml_and_validates() {
    for (info, scenario) in presets::all() {
        let text = scenario.to_toml_string().unwrap();
        let back = parse(&text).unwrap_or_else(|e| panic!("{}: {e}\n{text}", info.name));
        assert_eq!(
            back, scenario,
            "{} changed through TOML:\n{text}",
            info.name
        );
        let checked = scenario
            .validate()
            .unwrap_or_else(|e| panic!("{}: {e}", info.name));
        assert_eq!(checked.name(), info.name);
        // Printing the parsed copy again gives the same text.
        assert_eq!(back.to_toml_string().unwrap(), text);
    }
    assert_eq!(PRESETS.len(), 12);
    assert!(presets::preset("nope").is_none());
}

#[test]
fn an_empty_file_is_the_papers_setup_with_nftsmc_wnn() {
    let s = parse("").unwrap();
    let c = s.validate().unwrap();
    assert_eq!(c.name(), "scenario");
    assert_eq!(c.n(), 3);
    assert_eq!(c.controllers().len(), 1);
    assert_eq!(c.controllers()[0].controller.kind(), "nftsmc_wnn");
    assert_eq!(c.controllers()[0].q0, vec![2.0; 3]);
    assert_eq!(c.sim().duration, 20.0);
    assert_eq!(c.metrics().window_start, 5.0);
    assert_eq!(c.metrics().window_end, 20.0);
    assert_eq!(c.record_every(), 10);
}

#[test]
fn a_written_file_leaves_out_the_optional_values_that_are_at_their_defaults() {
    // One of the nominal model's three errors set, the paper reference at its default reading:
    // only the error that was set is written, and the file reads back equal.
    let s = parse(
        r#"
        nominal = { kind = "perturbed", mass_error = 0.1 }
        reference = { kind = "paper" }
        "#,
    )
    .unwrap();
    let text = s.to_toml_string().unwrap();
    assert!(text.contains("mass_error = 0.1"), "{text}");
    for absent in ["inertia_error", "length_error", "reading"] {
        assert!(!text.contains(absent), "{absent} in:\n{text}");
    }
    assert_eq!(parse(&text).unwrap(), s);
}

#[test]
fn a_tiny_file_reads_well() {
    let s = parse(
        r#"
        name = "tiny"
        nominal = { kind = "scaled", kappa = 0.8 }
        disturbance = [{ kind = "paper" }]
        sim = { duration = 2.0, dt = 5e-4, control_period = 1e-3 }
        [[controllers]]
        kind = "nftsmc"
        [[controllers]]
        label = "open"
        kind = "open_loop"
        torque = [{ offset = 1.0 }, {}, { terms = [{ omega = 2.0, sin = 0.5 }] }]
        "#,
    )
    .unwrap();
    let c = s.validate().unwrap();
    assert_eq!(
        c.controllers()[0].label,
        "nftsmc",
        "a missing label defaults to the kind"
    );
    assert!(matches!(
        c.controllers()[1].controller,
        ControllerConfig::OpenLoop(_)
    ));
    assert_eq!(c.nominal().kappa, 0.8);
    assert_eq!(
        (c.metrics().window_start, c.metrics().window_end),
        (0.5, 2.0),
        "a run shorter than 20 s keeps its last three quarters"
    );
}

#[test]
fn unknown_keys_are_rejected_everywhere() {
    for (text, key) in [
        ("colour = 1", "colour"),
        ("[robot]\nmass = [1, 2, 3]", "mass"),
        ("[sim]\nstep = 1e-4", "step"),
        (
            "[sim]\nintegrator = { kind = \"dopri5\", rtl = 1e-6 }",
            "rtl",
        ),
        (
            "[nominal]\nkind = \"scaled\"\nkappa = 0.8\nkapa = 1",
            "kapa",
        ),
        ("[metrics]\nthreshold = 1e-3", "threshold"),
        (
            "[sim]\nintegrator = { kind = \"rk4\", rtol = 1e-6 }",
            "rtol",
        ),
        ("[nominal]\nkind = \"exact\"\nkappa = 0.8", "kappa"),
        (
            "[reference]\nkind = \"paper\"\ncoordinates = []",
            "coordinates",
        ),
        ("[[disturbance]]\nkind = \"paper\"\nscale = 2", "scale"),
        ("[record]\nevry = 2", "evry"),
        ("[initial]\nqd = 1", "qd"),
        (
            "[[disturbance]]\nkind = \"step\"\ntime = 1\nvalue = 1\nwidth = 2",
            "width",
        ),
        (
            "[[controllers]]\nkind = \"nftsmc_wnn\"\nwnn = { dilaton = 2 }",
            "dilaton",
        ),
        ("[[controllers]]\nkind = \"nftsmc\"\ngain = 3", "gain"),
        (
            "[[controllers]]\nkind = \"open_loop\"\ntorque = []\nextra = 1",
            "extra",
        ),
        (
            "[reference]\nkind = \"custom\"\ncoordinates = [{ kind = \"constant\", value = 1, slope = 2 }, { kind = \"constant\", value = 1 }, { kind = \"constant\", value = 1 }]",
            "slope",
        ),
    ] {
        let err = parse(text).expect_err(text).to_string();
        assert!(
            err.contains(key),
            "error for `{text}` does not name `{key}`: {err}"
        );
    }
    let err = parse("[[controllers]]\nkind = \"pid\"")
        .unwrap_err()
        .to_string();
    assert!(err.contains("pid") && err.contains("nftsmc_wnn"), "{err}");
}

#[test]
fn validation_errors_name_path_value_and_rule() {
    let e = invalid(
        "[[controllers]]\nkind = \"nftsmc\"\n[[controllers]]\nlabel = \"w\"\nkind = \"nftsmc_wnn\"\nwnn = { dilation = -2 }",
    );
    assert_eq!(e.path, "controllers[1].wnn.dilation");
    assert_eq!(e.value().unwrap(), "-2");
    assert!(
        e.to_string()
            .contains("controllers[1].wnn.dilation = -2: expected"),
        "{e}"
    );

    // Path, value as written and rule, not a bare word: SPEC §4, Tc a whole multiple of dt.
    let e = invalid("[sim]\ndt = 1e-4\ncontrol_period = 1.5e-4");
    assert_eq!(e.path, "sim.control_period");
    assert_eq!(e.value().unwrap(), "0.00015");
    assert!(
        e.to_string().starts_with(
            "sim.control_period = 0.00015: expected a whole multiple of sim.dt = 0.0001"
        ),
        "{e}"
    );

    let e = invalid("[sim]\ndt = -1");
    assert_eq!(
        e.to_string(),
        "sim.dt = -1: expected a positive finite number (s)"
    );

    let e = invalid("[sim]\nduration = 0");
    assert_eq!(
        e.to_string(),
        "sim.duration = 0: expected a positive finite number (s)"
    );

    let e = invalid("[initial]\nq = [1, 2]");
    assert_eq!(e.path, "initial.q");
    assert!(e.expected().unwrap().contains("3 numbers"), "{e}");

    let e = invalid("[initial]\nqdot = [0, nan, 0]");
    assert_eq!(e.path, "initial.qdot[1]");
    assert_eq!(e.value().unwrap(), "nan");
    assert!(
        e.to_string()
            .starts_with("initial.qdot[1] = nan: expected a finite number"),
        "{e}"
    );

    let e = invalid(
        "[[controllers]]\nlabel = \"A\"\nkind = \"nftsmc\"\n[[controllers]]\nlabel = \"A\"\nkind = \"tsmc\"",
    );
    assert_eq!(e.path, "controllers[1].label");
    assert!(e.expected().unwrap().contains("unique"), "{e}");

    let e = invalid(
        "[[controllers]]\nlabel = \"a b\"\nkind = \"nftsmc\"\n[[controllers]]\nlabel = \"A_B\"\nkind = \"tsmc\"",
    );
    assert!(e.expected().unwrap().contains("folder"), "{e}");

    let e = invalid("[[controllers]]\nlabel = \" \"\nkind = \"nftsmc\"");
    assert_eq!(e.path, "controllers[0].label");

    let e = invalid("[metrics]\nwindow = [5, 30]");
    assert_eq!(e.path, "metrics.window");

    let e = invalid("[record]\nevery = 0");
    assert_eq!(e.path, "record.every");

    let e = invalid(
        "[robot]\nmasses = [40, 4]\ninertias = [1, 1, 1]\nlengths = [1, 1]\ncom_offsets = [0, 0.5]",
    );
    assert_eq!(e.path, "robot.inertias");

    let e = invalid("[robot]\npreset = \"paper\"\nmasses = [40, -4, 3]");
    assert_eq!(e.path, "robot.masses[1]");
    assert_eq!(e.value().unwrap(), "-4");
    assert!(e.expected().unwrap().contains("positive"), "{e}");

    let e = invalid("[nominal]\nkind = \"perturbed\"\nmass_error = [0, -1.5, 0]");
    assert_eq!(e.path, "nominal.mass_error[1]");

    let e = invalid("[nominal]\nkind = \"scaled\"\nkappa = 0");
    assert_eq!(e.path, "nominal.kappa");
    assert_eq!(e.value().unwrap(), "0");
    assert!(e.expected().unwrap().contains("positive"), "{e}");

    let e = invalid("[[controllers]]\nkind = \"nftsmc\"\ntorque_limit = [1, 2]");
    assert!(e.path.starts_with("controllers[0].torque_limit"), "{e}");

    let e = invalid("[[controllers]]\nkind = \"open_loop\"\ntorque = [{}, {}]");
    assert_eq!(e.path, "controllers[0].torque");

    let e = invalid("[[disturbance]]\nkind = \"noise\"\nseed = 1\nstd = 0.1\nbandwidth = 0");
    assert_eq!(e.path, "disturbance[0].bandwidth");

    let e = invalid("[sim]\nintegrator = { kind = \"dopri5\", rtol = -1 }");
    assert_eq!(e.path, "sim.integrator.rtol");

    let e = invalid("[sim]\nbounds = { q = [1, 0, 1] }");
    assert_eq!(e.path, "sim.bounds.q[1]");
}

#[test]
fn robots_of_other_sizes_need_their_own_reference() {
    let four = r#"
        [robot]
        masses = [40, 4, 3, 2]
        inertias = [16.67, 1.5, 1.5, 1]
        lengths = [1, 1, 1, 0.8]
        com_offsets = [0, 0.5, 0.5, 0.4]
        [[controllers]]
        kind = "nftsmc"
    "#;
    let e = invalid(four);
    assert_eq!(e.path, "reference.kind");
    let with_reference = format!(
        "{four}\n[reference]\nkind = \"custom\"\ncoordinates = [{{ kind = \"constant\", value = 0 }}, {{ kind = \"constant\", value = 0.5 }}, {{ kind = \"polynomial\", coefficients = [0, 0.1] }}, {{ kind = \"sinusoids\", terms = [{{ omega = 1, sin = 0.1 }}] }}]"
    );
    let c = parse(&with_reference).unwrap().validate().unwrap();
    assert_eq!(c.n(), 4);
}

#[test]
fn folder_names_are_safe() {
    assert_eq!(folder_name("NFTSMC-WNN"), "NFTSMC-WNN");
    assert_eq!(folder_name("q0 = 1.5"), "q0_=_1.5");
    assert_eq!(folder_name("../etc/passwd"), "_._etc_passwd");
    assert_eq!(folder_name(".hidden"), "_hidden");
    assert_eq!(folder_name("κ=0.8"), "_=0.8");
    assert_eq!(folder_name(""), "run");
    assert_eq!(folder_name(&"x".repeat(100)).len(), 64);
}

#[test]
fn com_offsets_may_leave_out_the_base() {
    let links_only = parse("[robot]\npreset = \"paper\"\ncom_offsets = [0.4, 0.3]")
        .unwrap()
        .validate()
        .unwrap();
    assert_eq!(
        links_only.robot().planar().unwrap().com_offsets,
        vec![0.0, 0.4, 0.3]
    );
    let with_base = parse("[robot]\npreset = \"paper\"\ncom_offsets = [0, 0.4, 0.3]")
        .unwrap()
        .validate()
        .unwrap();
    assert_eq!(with_base.robot(), links_only.robot());
    let e = invalid("[robot]\npreset = \"paper\"\ncom_offsets = [0.4]");
    assert_eq!(e.path, "robot.com_offsets");
    assert!(
        e.to_string()
            .contains("2 values (one per link) or 3 starting with 0"),
        "{e}"
    );
    let e = invalid("[robot]\npreset = \"paper\"\ncom_offsets = [0.1, 0.4, 0.3]");
    assert_eq!(e.path, "robot.com_offsets[0]");
}

#[test]
fn a_perturbed_nominal_model_scales_masses_inertias_and_lengths() {
    let c = parse(
        "[nominal]\nkind = \"perturbed\"\nmass_error = [0.1, -0.5, 0]\ninertia_error = 0.2\nlength_error = [0, 0.1, -0.2]",
    )
    .unwrap()
    .validate()
    .unwrap();
    let p = c.nominal().planar().unwrap();
    assert_eq!(c.nominal().kappa, 1.0);
    assert_eq!(p.masses, vec![44.0, 2.0, 3.0]);
    assert_eq!(p.inertias[0], 16.67 * 1.2);
    assert_eq!(p.lengths, vec![1.0, 1.1, 0.8]);
    assert_eq!(p.com_offsets, vec![0.0, 0.5 * 1.1, 0.5 * 0.8]);
    // The plant keeps the true parameters.
    assert_eq!(c.robot().planar().unwrap().masses, vec![40.0, 4.0, 3.0]);
}

#[test]
fn the_integrator_reads_as_a_name_or_a_table() {
    use spacearm_sim::{DopriSettings, Integrator};
    let s = parse("[sim]\nintegrator = \"dopri5\"").unwrap();
    assert_eq!(
        s.sim.integrator,
        Integrator::Dopri5(DopriSettings::default())
    );
    let s = parse("[sim]\nintegrator = { kind = \"dopri5\", rtol = 1e-9 }").unwrap();
    match s.sim.integrator {
        Integrator::Dopri5(d) => {
            assert_eq!((d.rtol, d.atol), (1e-9, DopriSettings::default().atol))
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(
        parse("[sim]\nintegrator = { kind = \"rk4\" }")
            .unwrap()
            .sim
            .integrator,
        Integrator::Rk4
    );
    let err = parse("[sim]\nintegrator = \"euler\"")
        .unwrap_err()
        .to_string();
    assert!(err.contains("euler") && err.contains("rk4"), "{err}");
    // Type errors inside a controller table name the key.
    let err = parse("[[controllers]]\nkind = \"nftsmc\"\nreaching = { eps = \"big\" }")
        .unwrap_err()
        .to_string();
    assert!(err.contains("nftsmc") && err.contains("big"), "{err}");
}

#[test]
fn the_metric_window_is_a_non_empty_interval_within_the_run() {
    // 0 <= t_a < t_b <= T (the paper's T = 20 s), T itself up to a relative 1e-12.
    for window in ["[5, 5]", "[-1, 5]", "[6, 5]", "[5, 20.5]", "[5, 21]"] {
        let e = invalid(&format!("[metrics]\nwindow = {window}"));
        assert_eq!(e.path, "metrics.window", "{window}");
        assert!(
            e.expected()
                .unwrap()
                .contains("0 <= t_a < t_b <= sim.duration = 20"),
            "{window}: {e}"
        );
    }
    for (window, start) in [
        ("[0, 20]", 0.0),
        ("[5, 20.000000000001]", 5.0),
        ("[19.5, 20]", 19.5),
    ] {
        let s = parse(&format!("[metrics]\nwindow = {window}")).unwrap();
        let c = s.validate().unwrap_or_else(|e| panic!("{window}: {e}"));
        assert_eq!(c.metrics().window_start, start, "{window}");
        assert_eq!(c.metrics().window_end, 20.0, "{window}: ends at T");
    }
}

#[test]
fn a_robot_from_lists_is_that_robot_and_a_partial_list_without_preset_is_refused() {
    // Every value differs from the paper's Table 1, so a list left at the default shows.
    let mut s = presets::open_loop();
    s.robot = spacearm_sim::scenario::RobotSpec::lists(
        vec![50.0, 5.0, 4.0],
        vec![20.0, 2.0, 1.8],
        vec![1.2, 0.9, 1.1],
        vec![0.4, 0.6],
    );
    let checked = s.validate().unwrap();
    let robot = checked.robot().planar().unwrap();
    assert_eq!(robot.masses, [50.0, 5.0, 4.0]);
    assert_eq!(robot.inertias, [20.0, 2.0, 1.8]);
    assert_eq!(robot.lengths, [1.2, 0.9, 1.1]);
    // Links only: the base's offset 0 goes first.
    assert_eq!(robot.com_offsets, [0.0, 0.4, 0.6]);
    // Without a preset, every list is needed; the first one missing is named.
    let lists = [
        "masses = [40, 4, 3]",
        "inertias = [16.67, 1.5, 1.5]",
        "lengths = [1, 1, 1]",
        "com_offsets = [0.5, 0.5]",
    ];
    for (missing, name) in ["masses", "inertias", "lengths", "com_offsets"]
        .iter()
        .enumerate()
    {
        let given: Vec<&str> = (0..4).filter(|&k| k != missing).map(|k| lists[k]).collect();
        let e = invalid(&format!("[robot]\n{}", given.join("\n")));
        assert_eq!(e.path, format!("robot.{name}"), "{given:?}");
        assert_eq!(e.value().unwrap(), "missing", "{given:?}");
    }
    // Only masses: the next list is the one named.
    let e = invalid("[robot]\nmasses = [40, 4, 3]");
    assert_eq!(
        (e.path.as_str(), e.value().unwrap()),
        ("robot.inertias", "missing")
    );
}

#[test]
fn a_mass_error_of_minus_one_is_refused_where_it_is_given() {
    // -1 would make the nominal body massless: refused as the error's value, not later as the
    // nominal model's mass.
    let e = invalid("[nominal]\nkind = \"perturbed\"\nmass_error = [0, -1, 0]");
    assert_eq!(
        (e.path.as_str(), e.value().unwrap()),
        ("nominal.mass_error[1]", "-1")
    );
    assert!(e.expected().unwrap().contains("> -1"), "{e}");
}

#[test]
fn a_perturbed_nominal_mass_that_overflows_is_refused_as_the_nominal_models() {
    // Every value given is valid, but (1 + 1e300) * 1e9 overflows to infinity: the error names
    // the perturbed nominal model's body, not the robot's (whose mass is in range) and not the
    // error (which is a valid fraction).
    let e = invalid(
        "[robot]\npreset = \"paper\"\nmasses = [40, 1e9, 3]\n\
         [nominal]\nkind = \"perturbed\"\nmass_error = [0, 1e300, 0]",
    );
    assert_eq!(
        (e.path.as_str(), e.value().unwrap()),
        ("nominal (perturbed).masses[1]", "inf")
    );
    assert!(e.expected().unwrap().contains("finite"), "{e}");
}

#[test]
fn a_planar_body_past_the_spatial_ranges_is_refused_naming_its_entry() {
    // 1e308 kg·m² is finite and positive but overflows the controller's first torque; the
    // planar robot keeps to the spatial robot's ranges (spacearm_urdf::limits), at both ends.
    for (key, list, index, value) in [
        ("inertias", "[1e308, 1, 1]", 0, "1e308"),
        ("inertias", "[1, 1e-30, 1]", 1, "1e-30"),
        ("masses", "[40, 1e10, 3]", 1, "1e10"),
        ("lengths", "[1, 1, 1e7]", 2, "1e7"),
    ] {
        let e = invalid(&format!("[robot]\npreset = \"paper\"\n{key} = {list}"));
        assert_eq!(
            (e.path.as_str(), e.value().unwrap()),
            (format!("robot.{key}[{index}]").as_str(), value),
            "{e}"
        );
    }
    // The ends themselves are accepted.
    let tree: toml::Table =
        toml::from_str("[robot]\npreset = \"paper\"\nmasses = [1e9, 1e-9, 3]").unwrap();
    spacearm_sim::source::check_tree(tree, "ends").unwrap();
}

#[test]
fn a_long_list_is_echoed_up_to_the_entry_that_passes_56_characters() {
    // 25 bodies (too many): "[10" then ", 1" per entry; before entry k the text has 3k + 2
    // characters, so entries up to k = 18 (56 characters, not past MAX_ECHO - 24) are shown.
    let masses = vec!["1"; 24].join(", ");
    let e = invalid(&format!(
        "[robot]\npreset = \"paper\"\nmasses = [10, {masses}]"
    ));
    assert_eq!(e.path, "robot.masses");
    let shown = format!("[10{}, … (25 values)]", ", 1".repeat(18));
    assert_eq!(e.value().unwrap(), shown);
}

#[test]
fn the_example_spatial_scenario_is_the_spatial_case3_preset_with_its_robot_from_a_file() {
    // README: examples/spatial-arm.toml is `spatial-case3` with its robot read from a file.
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/spatial-arm.toml"
    ))
    .unwrap();
    let mut example = parse(&text).unwrap();
    let preset = presets::spatial_case3();
    assert_eq!(
        example.robot.urdf.as_deref(),
        Some("robots/satellite-7dof.urdf")
    );
    assert_eq!(preset.robot.shipped.as_deref(), Some("satellite-7dof"));
    example.name.clone_from(&preset.name);
    example.robot = preset.robot.clone();
    assert_eq!(example, preset);
}
