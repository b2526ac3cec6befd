//! Recording a trace from a preset and replaying it through the firmware's construction on the
//! host: the replay reproduces the host run's torques bit for bit, the trace holds what the
//! runner fed the controller, and a construction that differs from the preset is refused.

use spacearm_control::{ControllerConfig, NftsmcConfig};
use spacearm_flight_trace::format::{FileKind, HEADER_BYTES, decode_sample, sample_bytes};
use spacearm_flight_trace::host::compare::compare;
use spacearm_flight_trace::host::record::{check_matches, read_header, record, replay, scenario};
use spacearm_flight_trace::{TRACED, Traced};

#[test]
fn every_traced_controller_replays_to_the_host_run_bit_for_bit() {
    for traced in &TRACED {
        // 0.05 s: 500 planar samples, 50 spatial ones (the firmware check runs 3 s of each).
        let recording = record(traced, 0.05).unwrap_or_else(|e| panic!("{}: {e:#}", traced.name));
        let header = read_header(&recording.trace, FileKind::Trace).unwrap();
        assert_eq!(header.name(), traced.name);
        assert_eq!(header.n as usize, traced.n);
        let per_second = if traced.n == 3 { 10_000 } else { 1_000 };
        assert_eq!(header.samples as usize, per_second / 20, "{}", traced.name);
        let replayed = replay(traced, &recording.trace).unwrap();
        let comparison = compare(&recording.torques, &replayed).unwrap();
        assert!(comparison.identical(), "{}: {comparison:?}", traced.name);
        assert_eq!(replayed, recording.torques);
    }
}

#[test]
fn the_trace_holds_the_runners_inputs() {
    // Case 3 starts at q = [2, 2, 2] at rest, at t = 0, and samples every 0.1 ms.
    let traced = &TRACED[0];
    let recording = record(traced, 0.01).unwrap();
    let body = &recording.trace[HEADER_BYTES..];
    let first = decode_sample::<3>(body);
    assert_eq!(first.t, 0.0);
    assert_eq!(first.q.as_slice(), &[2.0, 2.0, 2.0]);
    assert_eq!(first.qdot.as_slice(), &[0.0, 0.0, 0.0]);
    let tenth = decode_sample::<3>(&body[10 * sample_bytes(3)..]);
    assert_eq!(tenth.t, 10.0 * 1e-4);
    assert!(tenth.q != first.q, "the plant moved");
}

#[test]
fn a_construction_that_differs_from_the_preset_is_refused() {
    let changed = Traced {
        config: || {
            let mut c = NftsmcConfig::default();
            c.surface.g2 = 1.3;
            ControllerConfig::Nftsmc(c)
        },
        ..TRACED[0]
    };
    let checked = scenario(&changed, 0.01).unwrap();
    let error = check_matches(&changed, &checked).unwrap_err().to_string();
    assert!(error.contains("differs from the firmware's"), "{error}");
    let kappa = Traced {
        kappa: 1.0,
        ..TRACED[0]
    };
    let error = check_matches(&kappa, &checked).unwrap_err().to_string();
    assert!(error.contains("kappa"), "{error}");
    // A firmware controller replayed on another controller's trace does not match.
    let recording = record(&TRACED[0], 0.01).unwrap();
    let mut other = Traced {
        name: TRACED[0].name,
        ..TRACED[1]
    };
    other.n = 3;
    let replayed = replay(&other, &recording.trace).unwrap();
    assert!(!compare(&recording.torques, &replayed).unwrap().identical());
}
