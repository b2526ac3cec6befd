//! Recording a trace from a host run of a preset, and replaying it on the host.

use std::format;
use std::string::{String, ToString};
use std::vec::Vec;

use anyhow::{Context, Result, anyhow, bail, ensure};
use spacearm_control::{AnyController, ControlError, ControlInput, Controller, Signals};
use spacearm_model::spatial::ReducedData;
use spacearm_model::{ChainParams, Dynamics, Vector};
use spacearm_sim::{Built, CheckedScenario, RunIdentity, SizeVisitor, presets, run_with};

use crate::format::{
    FileKind, HEADER_BYTES, Header, decode_sample, encode_sample, encode_torque, sample_bytes,
    torque_bytes,
};
use crate::satellite_7dof::SATELLITE_7DOF;
use crate::traced::{Traced, planar_nominal, spatial_nominal};

/// A recorded trace and the torques the host computed for it, as file contents.
#[derive(Clone, Debug, PartialEq)]
pub struct Recording {
    /// The trace file: header and one input record per control sample.
    pub trace: Vec<u8>,
    /// The torque file: header and one torque record per control sample.
    pub torques: Vec<u8>,
}

/// Wraps a controller and keeps every input it is given and every torque it returns.
struct Recorder<C> {
    inner: C,
    trace: Vec<u8>,
    torques: Vec<u8>,
}

impl<const N: usize, C: Controller<N>> Controller<N> for Recorder<C> {
    fn update(
        &mut self, input: &ControlInput<N>, nominal: &mut dyn Dynamics<N>, period: f64,
        tau: &mut Vector<N>,
    ) -> Result<(), ControlError> {
        self.inner.update(input, nominal, period, tau)?;
        let (at, bt) = (self.trace.len(), self.torques.len());
        self.trace.resize(at + sample_bytes(N), 0);
        encode_sample(input, &mut self.trace[at..]);
        self.torques.resize(bt + torque_bytes(N), 0);
        encode_torque(tau, &mut self.torques[bt..]);
        Ok(())
    }
    fn signals(&self) -> Signals<N> {
        self.inner.signals()
    }
    fn reset(&mut self) {
        self.inner.reset();
        self.trace.clear();
        self.torques.clear();
    }
}

/// The preset of `traced`, shortened to `seconds` of simulated time and checked.
pub fn scenario(traced: &Traced, seconds: f64) -> Result<CheckedScenario> {
    let mut scenario =
        presets::preset(traced.preset).ok_or_else(|| anyhow!("no preset {:?}", traced.preset))?;
    scenario.sim.duration = seconds;
    scenario.metrics.window = Some([0.0, seconds]);
    scenario
        .validate()
        .with_context(|| format!("preset {} for {seconds} s", traced.preset))
}

/// Checks that the scenario's controller, size and nominal model are the ones the firmware
/// builds for `traced` ([`crate::traced`]).
pub fn check_matches(traced: &Traced, scenario: &CheckedScenario) -> Result<usize> {
    let index = scenario
        .controllers()
        .iter()
        .position(|c| c.label == traced.label)
        .ok_or_else(|| {
            anyhow!(
                "preset {} has no controller {:?}",
                traced.preset,
                traced.label
            )
        })?;
    let entry = &scenario.controllers()[index];
    ensure!(
        entry.controller == (traced.config)(),
        "{}: the preset's configuration of {} differs from the firmware's (crates/flight-trace/src/traced.rs): {:?}",
        traced.name,
        traced.label,
        entry.controller
    );
    ensure!(
        scenario.n() == traced.n,
        "{}: {} coordinates, the firmware expects {}",
        traced.name,
        scenario.n(),
        traced.n
    );
    let nominal = scenario.nominal();
    ensure!(
        nominal.kappa == traced.kappa,
        "{}: nominal kappa {}, the firmware uses {}",
        traced.name,
        nominal.kappa,
        traced.kappa
    );
    match (nominal.robot.planar(), nominal.robot.spatial()) {
        (Some(params), _) => ensure!(
            params.chain::<3>().ok() == Some(ChainParams::paper()),
            "{}: the nominal robot is not the paper's (the firmware's is)",
            traced.name
        ),
        (None, Some(robot)) => ensure!(
            *robot.model() == SATELLITE_7DOF.build().map_err(|e| anyhow!("{e}"))?,
            "{}: the nominal robot is not the shipped satellite-7dof (the firmware's is)",
            traced.name
        ),
        (None, None) => bail!("{}: a robot neither planar nor spatial", traced.name),
    }
    Ok(index)
}

/// Runs `traced`'s preset for `seconds` on the host, recording every controller input and torque.
pub fn record(traced: &Traced, seconds: f64) -> Result<Recording> {
    let scenario = scenario(traced, seconds)?;
    let index = check_matches(traced, &scenario)?;
    struct Run<'a>(&'a Traced, usize);
    impl SizeVisitor for Run<'_> {
        type Output = Result<Recording>;
        fn visit<const N: usize, M: Dynamics<N> + Clone + Sync>(
            self, scenario: &CheckedScenario, built: &Built<N, M>,
        ) -> Result<Recording> {
            let Run(traced, index) = self;
            let entry = &scenario.controllers()[index];
            let prepared = &built.controllers[index];
            let mut recorder = Recorder {
                inner: prepared.controller.clone(),
                trace: Vec::new(),
                torques: Vec::new(),
            };
            let identity = RunIdentity {
                label: &entry.label,
                folder: &entry.folder,
                kind: entry.controller.kind(),
            };
            let outcome = run_with(scenario, built, identity, &mut recorder, prepared.initial);
            if let Some(stop) = outcome.stop {
                bail!("{}: the host run stopped: {stop}", traced.name);
            }
            let samples = u32::try_from(recorder.torques.len() / torque_bytes(N))?;
            let header = Header::new(
                FileKind::Trace,
                traced.name,
                N as u32,
                samples,
                built.settings.control_period(),
            )
            .ok_or_else(|| anyhow!("{:?}: not a header name", traced.name))?;
            let mut trace = header.encode().to_vec();
            trace.extend_from_slice(&recorder.trace);
            let mut torques = header.with_kind(FileKind::Torques).encode().to_vec();
            torques.extend_from_slice(&recorder.torques);
            Ok(Recording { trace, torques })
        }
    }
    scenario.visit(Run(traced, index))
}

/// Replays a trace on the host through the controller and nominal model the firmware builds for
/// it ([`crate::traced`]): the torque file the firmware must write.
pub fn replay(traced: &Traced, trace: &[u8]) -> Result<Vec<u8>> {
    let header = read_header(trace, FileKind::Trace)?;
    ensure!(
        header.name() == traced.name && header.n as usize == traced.n,
        "the trace is of {} ({} coordinates), not of {}",
        header.name(),
        header.n,
        traced.name
    );
    match traced.n {
        3 => replay_with::<3>(traced, &mut planar_nominal(traced.kappa), &header, trace),
        7 => {
            let model = SATELLITE_7DOF.build().map_err(|e| anyhow!("{e}"))?;
            let mut nominal = spatial_nominal(&model, traced.kappa, ReducedData::new())
                .map_err(|e| anyhow!("{e}"))?;
            replay_with::<7>(traced, &mut nominal, &header, trace)
        }
        n => bail!("{}: no firmware for {n} coordinates", traced.name),
    }
}

fn replay_with<const N: usize>(
    traced: &Traced, nominal: &mut dyn Dynamics<N>, header: &Header, trace: &[u8],
) -> Result<Vec<u8>> {
    let mut controller = AnyController::<N>::new(&(traced.config)()).map_err(|e| anyhow!("{e}"))?;
    let mut out = header.with_kind(FileKind::Torques).encode().to_vec();
    let mut tau = Vector::<N>::zeros();
    let mut record = [0u8; 8 * 16];
    for (k, bytes) in trace[HEADER_BYTES..]
        .chunks_exact(sample_bytes(N))
        .enumerate()
    {
        let input = decode_sample::<N>(bytes);
        controller
            .update(&input, &mut *nominal, header.period, &mut tau)
            .map_err(|e| anyhow!("{}: sample {k}: {e}", traced.name))?;
        encode_torque(&tau, &mut record);
        out.extend_from_slice(&record[..torque_bytes(N)]);
    }
    Ok(out)
}

/// The header of a file of `kind`, checked against the file's length.
pub fn read_header(bytes: &[u8], kind: FileKind) -> Result<Header> {
    let head: &[u8; HEADER_BYTES] = bytes
        .get(..HEADER_BYTES)
        .and_then(|h| h.try_into().ok())
        .ok_or_else(|| anyhow!("{} bytes: shorter than a header", bytes.len()))?;
    let header = Header::decode(head).map_err(|e| anyhow!("{e}"))?;
    ensure!(
        header.kind == kind,
        "a {:?} file, expected {kind:?}",
        header.kind
    );
    let expected = HEADER_BYTES + header.samples as usize * header.record_bytes();
    ensure!(
        bytes.len() == expected,
        "{} bytes: the header announces {} records of {} bytes ({expected} bytes)",
        bytes.len(),
        header.samples,
        header.record_bytes()
    );
    Ok(header)
}

/// A traced controller's file names in a trace folder: `NAME.trace`, `NAME.host.tau` (the
/// host's torques), `NAME.target.tau` (the firmware's), `NAME.qemu.txt` (its output).
pub fn file_name(traced: &Traced, suffix: &str) -> String {
    let mut name = traced.name.to_string();
    name.push('.');
    name.push_str(suffix);
    name
}
