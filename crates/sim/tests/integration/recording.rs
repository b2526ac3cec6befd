//! What the recorder and the CSV stream keep, row by row and column by column, on samples made
//! by hand: which samples, which columns in which order, and which field fills each.

use spacearm_control::Signals;
use spacearm_model::Vector;
use spacearm_sim::record::{CsvStream, Layout, is_recorded};
use spacearm_sim::{Column, Monitor, Recorder, Sample, Signal, TimeSeries};

/// Sample `index` at `t = index / 10`, every field its own value: field `f` of coordinate `i`
/// holds `100 f + 10 i + index`. A controller with a sliding variable, `rho_hat` and weight
/// norms, and no other optional signal.
fn sample(index: u64, is_final: bool) -> Sample<2> {
    let v = |f: f64| Vector::<2>::new(100.0 * f + index as f64, 100.0 * f + 10.0 + index as f64);
    Sample {
        index,
        t: index as f64 / 10.0,
        period: 0.1,
        q: v(1.0),
        qdot: v(2.0),
        attitude: [1.0, 0.0, 0.0, 0.0],
        q_d: v(3.0),
        qdot_d: v(4.0),
        qddot_d: v(5.0),
        e: v(6.0),
        edot: v(7.0),
        tau: v(8.0),
        signals: Signals {
            s: Some(v(9.0)),
            rho_hat: Some(v(10.0)),
            weight_norm: Some(v(11.0)),
            ..Signals::default()
        },
        is_final,
    }
}

const NAMES: [&str; 21] = [
    "t", "q0", "q1", "qdot0", "qdot1", "qd0", "qd1", "qdot_d0", "qdot_d1", "e0", "e1", "edot0",
    "edot1", "s0", "s1", "tau0", "tau1", "rho_hat0", "rho_hat1", "w_norm0", "w_norm1",
];

/// The row `sample(index)` should give, in `NAMES` order (no `qddot_d`: it is not recorded).
fn expected_row(index: u64) -> Vec<f64> {
    let mut row = vec![index as f64 / 10.0];
    for f in [1.0, 2.0, 3.0, 4.0, 6.0, 7.0, 9.0, 8.0, 10.0, 11.0] {
        row.extend([100.0 * f + index as f64, 100.0 * f + 10.0 + index as f64]);
    }
    row
}

fn record(every: u64, last: u64) -> Recorder {
    let mut recorder = Recorder::new(every, last);
    for k in 0..=last {
        let s = sample(k, k == last);
        assert_eq!(
            Monitor::<2>::needs_signals(&recorder, k, k == last),
            is_recorded(&s, every.max(1)),
            "sample {k}"
        );
        recorder.watch(&s).unwrap();
    }
    recorder
}

#[test]
fn the_recorder_keeps_every_kth_sample_and_the_final_one() {
    let recorder = record(3, 7);
    let series = recorder.series();
    assert_eq!(series.names().collect::<Vec<_>>(), NAMES);
    assert_eq!(series.len(), 4);
    assert!(!series.is_empty());
    for (c, column) in series.columns.iter().enumerate() {
        let rows: Vec<f64> = [0, 3, 6, 7].map(|k| expected_row(k)[c]).to_vec();
        assert_eq!(column.values, rows, "{}", column.name);
    }
    assert_eq!(series.time(), Some(&[0.0, 0.3, 0.6, 0.7][..]));
    assert_eq!(
        series.signal(Signal::Torque, 1),
        Some(&[810.0, 813.0, 816.0, 817.0][..])
    );
    assert_eq!(series.column("Gamma_hat0"), None);
    assert_eq!(series.signal(Signal::NHat, 0), None);
    // Room for every row from the start (P / k + 1 multiples of k and the final sample), and
    // not much more.
    for column in &series.columns {
        assert!(column.values.capacity() >= 4 && column.values.capacity() <= 5);
    }
    let every_one = record(0, 4).into_series();
    assert_eq!(every_one.len(), 5, "every = 0 is every sample");
}

#[test]
fn a_final_sample_on_a_multiple_of_k_is_kept_once() {
    let series = record(3, 6).into_series();
    assert_eq!(series.time(), Some(&[0.0, 0.3, 0.6][..]));
}

#[test]
fn columns_are_fixed_by_the_first_sample_and_missing_values_are_nan() {
    let mut recorder = Recorder::new(1, 2);
    let mut open_loop = sample(0, false);
    open_loop.signals = Signals::default();
    recorder.watch(&open_loop).unwrap();
    // A later sample with more signals does not add columns.
    recorder.watch(&sample(1, true)).unwrap();
    let series = recorder.into_series();
    assert_eq!(series.names().collect::<Vec<_>>(), NAMES[..17]);
    let s0 = series.signal(Signal::Sliding, 0).unwrap();
    assert!(s0[0].is_nan(), "no sliding variable: NaN");
    assert_eq!(s0[1], 901.0);
    // The other way round: a signal the layout has but a later sample lacks is NaN.
    let mut recorder = Recorder::new(1, 2);
    recorder.watch(&sample(0, false)).unwrap();
    let mut lost = sample(1, true);
    lost.signals.rho_hat = None;
    recorder.watch(&lost).unwrap();
    let rho = recorder.series().signal(Signal::RhoHat, 1).unwrap();
    assert_eq!(rho[0], 1010.0);
    assert!(rho[1].is_nan());
}

#[test]
fn every_optional_signal_has_its_own_column_group() {
    let mut all = sample(0, true);
    let v = Vector::<2>::new(1.0, 2.0);
    all.signals = Signals {
        s: Some(v),
        rho_hat: Some(v * 2.0),
        n_hat: Some(v * 3.0),
        disturbance_estimate: Some(v * 4.0),
        weight_norm: Some(v * 5.0),
        reaching_state: Some(v * 6.0),
        ..Signals::default()
    };
    let layout = Layout::for_signals(&all.signals);
    assert_eq!(layout.width(), 1 + 2 * 13);
    assert_eq!(layout.names().len(), layout.width());
    let groups: Vec<Signal> = layout.groups().collect();
    assert_eq!(groups[..8], Signal::ALWAYS);
    assert_eq!(groups[8..], Signal::OPTIONAL);
    let mut row = Vec::new();
    layout.row(&all, |x| row.push(x));
    assert_eq!(row.len(), layout.width());
    assert_eq!(
        row[17..],
        [2.0, 4.0, 3.0, 6.0, 4.0, 8.0, 5.0, 10.0, 6.0, 12.0]
    );
    let names = layout.names();
    assert_eq!(
        names[17..],
        [
            "rho_hat0",
            "rho_hat1",
            "N_hat0",
            "N_hat1",
            "Gamma_hat0",
            "Gamma_hat1"
        ]
        .into_iter()
        .chain(["w_norm0", "w_norm1", "z0", "z1"])
        .collect::<Vec<_>>()[..]
    );
    let none = Layout::for_signals(&Signals::<2>::default());
    assert_eq!(none.width(), 1 + 2 * 8);
}

#[test]
fn the_csv_stream_writes_a_header_and_the_recorded_rows() {
    let mut stream = CsvStream::new(Vec::new(), 2);
    for k in 0..=3 {
        let s = sample(k, k == 3);
        assert_eq!(
            Monitor::<2>::needs_signals(&stream, k, k == 3),
            k % 2 == 0 || k == 3
        );
        stream.watch(&s).unwrap();
    }
    let text = String::from_utf8(stream.finish().unwrap()).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 4);
    assert_eq!(lines[0], NAMES.join(","));
    for (line, k) in lines[1..].iter().zip([0, 2, 3]) {
        let row: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(row, expected_row(k), "sample {k}");
    }
    assert!(text.ends_with('\n'));
    assert!(lines[1].starts_with("0,100,110,200,"), "{}", lines[1]);
}

/// A writer that fails after `room` bytes.
struct Full {
    room: usize,
}

impl std::io::Write for Full {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if buf.len() > self.room {
            return Err(std::io::Error::other("disk full"));
        }
        self.room -= buf.len();
        Ok(buf.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

#[test]
fn a_failing_writer_stops_the_stream_with_its_error() {
    // The header fails at once; a row fails part-way.
    for room in [0, NAMES.join(",").len() + 1 + 10] {
        let mut stream = CsvStream::new(Full { room }, 1);
        let err = stream.watch(&sample(0, false)).unwrap_err();
        assert!(err.0.contains("CSV stream: disk full"), "{}", err.0);
    }
}

#[test]
fn every_nth_row_thins_a_series_as_recording_less_often_would() {
    let full = record(1, 7).into_series();
    for k in [2, 3, 5] {
        let thinned = full.every_nth_row(k);
        let direct = record(k as u64, 7).into_series();
        assert_eq!(thinned, direct, "k = {k}");
    }
    assert_eq!(full.every_nth_row(1), full);
    assert_eq!(full.every_nth_row(0), full);
    let empty = TimeSeries::default();
    assert!(empty.is_empty());
    assert_eq!(empty.len(), 0);
    assert_eq!(empty.time(), None);
    assert_eq!(empty.every_nth_row(3), empty);
    let one = TimeSeries {
        columns: vec![Column {
            name: "t".into(),
            values: vec![],
        }],
    };
    assert!(one.is_empty());
}
