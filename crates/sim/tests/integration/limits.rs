//! `[sim.limits]`: sizes refused when the scenario is checked, with the key, the size and the
//! limit; raising a limit lets the scenario through; long values are shortened in messages.

use spacearm_sim::presets;
use spacearm_sim::scenario::settings::LimitsSpec;
use spacearm_sim::values::shorten;

#[test]
fn too_many_steps_are_refused_at_check_time_naming_the_key_and_limit() {
    let mut s = presets::case3();
    s.sim.duration = 1e9;
    let e = s.validate().unwrap_err();
    assert_eq!(e.path, "sim.duration");
    assert!(
        e.expected().unwrap().contains("sim.limits.samples = 1e9"),
        "{e}"
    );
    assert!(e.expected().unwrap().contains("1e13 steps"), "{e}");
}

#[test]
fn a_record_over_the_memory_limit_is_refused_and_a_raised_limit_passes() {
    let mut s = presets::case3();
    s.sim.duration = 1e5;
    let e = s.validate().unwrap_err();
    assert_eq!(e.path, "record.every");
    assert!(
        e.expected()
            .unwrap()
            .contains("sim.limits.record_bytes = 2 GiB"),
        "{e}"
    );
    s.sim.limits.record_bytes = 100 << 30;
    s.validate().unwrap();
    s.record.every = 1_000;
    s.sim.limits = LimitsSpec::default();
    s.validate().unwrap();
}

#[test]
fn default_limits_are_not_written_and_raised_ones_read_back() {
    let mut s = presets::case3();
    assert!(!s.to_toml_string().unwrap().contains("limits"));
    s.sim.limits.samples = 5_000_000_000;
    let text = s.to_toml_string().unwrap();
    assert!(text.contains("[sim.limits]"), "{text}");
    let back = spacearm_sim::Scenario::from_toml_str(&text).unwrap();
    assert_eq!(back.sim.limits.samples, 5_000_000_000);
    // A whole float is a count too (`--set sim.limits.samples=5e9`).
    let text = text.replace("samples = 5000000000", "samples = 5e9");
    let back = spacearm_sim::Scenario::from_toml_str(&text).unwrap();
    assert_eq!(back.sim.limits.samples, 5_000_000_000);
}

#[test]
fn long_values_are_shortened_with_their_count() {
    let list = format!(
        "[{}]",
        (0..1000)
            .map(|i| i.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    );
    let short = shorten(&list);
    assert!(short.chars().count() < 100, "{short}");
    assert!(short.ends_with("… (1000 values)]"), "{short}");
    let text = "x".repeat(500);
    assert!(shorten(&text).ends_with("… (500 characters)"));
    assert_eq!(shorten("[1, 2]"), "[1, 2]");
}

#[test]
fn the_record_bound_is_controllers_times_rows_times_columns_times_8_bytes_exactly() {
    // The bound record.every is checked against (docs: "controller(s) × rows × up to columns
    // × 8 bytes"): rows = floor(T / (Tc every)) + 2, columns = 1 + 13 n (time, then the 8
    // signal groups every controller has and the 5 optional ones, one column per coordinate).
    // Case 3: two controllers, n = 3 coordinates (base angle and two joints).
    let mut s = presets::case3();
    assert_eq!(s.controllers.len(), 2);
    s.sim.duration = 10.0;
    s.sim.dt = 1e-3;
    s.sim.control_period = 1e-3;
    for (every, rows) in [(1, 10_002), (3, 3_335)] {
        s.record.every = every;
        let bytes = 2 * rows * (1 + 13 * 3) * 8;
        s.sim.limits.record_bytes = bytes;
        s.validate()
            .unwrap_or_else(|e| panic!("every = {every}: {bytes} bytes must pass: {e}"));
        s.sim.limits.record_bytes = bytes - 1;
        let e = s.validate().unwrap_err();
        assert_eq!(e.path, "record.every", "{e}");
        assert!(
            e.expected().unwrap().contains("2 controller(s) × ")
                && e.expected()
                    .unwrap()
                    .contains("× up to 40 columns × 8 bytes"),
            "every = {every}: {e}"
        );
    }
}

#[test]
fn each_limit_defaults_alone_and_a_float_counts_only_when_whole() {
    let read = |limits: &str| {
        spacearm_sim::Scenario::from_toml_str(&format!("[sim.limits]\n{limits}"))
            .map(|s| (s.sim.limits.samples, s.sim.limits.record_bytes))
    };
    // Either key alone leaves the other at its documented default (10^9 steps, 2 GiB).
    assert_eq!(read("record_bytes = 1000").unwrap(), (1_000_000_000, 1000));
    assert_eq!(read("samples = 7").unwrap(), (7, 2 * 1024 * 1024 * 1024));
    assert_eq!(read("samples = 7.0").unwrap().0, 7);
    for bad in ["2.5", "0.5", "0.0", "-3.0", "2e19"] {
        assert!(
            read(&format!("samples = {bad}")).is_err(),
            "samples = {bad}"
        );
    }
}

#[test]
fn sizes_and_counts_in_messages_follow_their_rules() {
    use spacearm_sim::numbers::{format_bytes, format_count};
    // Powers of 1024 up to TiB, whole values without a decimal, others with one.
    let kib = 1024.0f64;
    for (bytes, text) in [
        (512.0, "512 B"),
        (1023.0, "1023 B"),
        (kib, "1 KiB"),
        (1.5 * kib, "1.5 KiB"),
        (2.0 * kib.powi(3), "2 GiB"),
        (19.6 * kib.powi(3), "19.6 GiB"),
        (kib.powi(4), "1 TiB"),
        (kib.powi(5), "1024 TiB"),
    ] {
        assert_eq!(format_bytes(bytes), text, "{bytes} bytes");
    }
    // Below a million as they are; from a million in 4 significant digits, zeros trimmed.
    for (n, text) in [
        (0.0, "0"),
        (999_999.0, "999999"),
        (1e6, "1e6"),
        (1_234_567.0, "1.235e6"),
        (2.5e13, "2.5e13"),
    ] {
        assert_eq!(format_count(n), text, "{n}");
    }
}
