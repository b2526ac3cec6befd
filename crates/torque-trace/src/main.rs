//! A bit-exact trace of every feedback controller's torques on a closed loop, printed so that two
//! builds can be compared byte for byte:
//!
//! ```sh
//! cargo run -q -p spacearm-torque-trace                 > no_std.txt   # model and controllers no_std + libm
//! cargo run -q -p spacearm-torque-trace --features std  > host.txt
//! cmp no_std.txt host.txt
//! ```
//!
//! `scripts/test.sh` runs exactly that. Run alone (`cargo run -p …`), cargo builds only this
//! package's dependencies, so without `--features std` the two libraries really are compiled
//! without `std` (within `cargo test --workspace` other members would switch `std` on).
//!
//! The loop: the paper's robot (docs/SPEC.md §1) from `q = [2, 2, 2]` at rest, tracking
//! `q_d = [0.2, 0.6, 0.2] + 0.1 sin t`, a nominal model at `kappa = 0.8`, a disturbance
//! `[2 sin t, cos 2t, 0.5 sin 3t]` N·m, the torque held for each `Tc = 1e-4 s` and the plant
//! integrated by one RK4 step per period, for 4 000 periods. Per controller it prints the number
//! of steps, an FNV-1a hash of every torque's bits, and the last torque in hex.

use spacearm_control::{AnyController, ControlInput, Controller, ControllerConfig};
use spacearm_model::math::{cos, sin};
use spacearm_model::{ChainParams, ScaledModel, TwoLinkClosedForm, Vector, forward_dynamics};

const TC: f64 = 1e-4;
const STEPS: usize = 4_000;

fn disturbance(t: f64) -> Vector<3> {
    Vector::<3>::new(2.0 * sin(t), cos(2.0 * t), 0.5 * sin(3.0 * t))
}

/// `(qdot, qddot)` of the plant under the held torque plus the disturbance at `t`.
fn derivative(
    plant: &mut TwoLinkClosedForm, t: f64, q: &Vector<3>, qdot: &Vector<3>, tau: &Vector<3>,
) -> (Vector<3>, Vector<3>) {
    let mut qddot = Vector::<3>::zeros();
    let total = tau + disturbance(t);
    forward_dynamics(plant, q, qdot, &total, &mut qddot).expect("the plant stays regular");
    (*qdot, qddot)
}

/// FNV-1a over the bytes of `words`.
fn fnv1a(hash: u64, words: &[u64]) -> u64 {
    words
        .iter()
        .flat_map(|w| w.to_le_bytes())
        .fold(hash, |h, b| {
            (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
        })
}

fn main() {
    let mut plant = TwoLinkClosedForm::new(ChainParams::paper());
    let mut nominal = ScaledModel {
        model: plant,
        kappa: 0.8,
    };
    let build = if cfg!(feature = "std") {
        "std"
    } else {
        "no_std + libm"
    };
    eprintln!("torque trace, model and controllers built {build}");
    for kind in ControllerConfig::feedback_kinds() {
        let config = ControllerConfig::default_for(kind).expect("a registered kind");
        let mut controller = AnyController::<3>::new(&config).expect("its default is valid");
        let (mut q, mut qdot) = (Vector::<3>::new(2.0, 2.0, 2.0), Vector::<3>::zeros());
        let mut tau = Vector::<3>::zeros();
        let mut hash = 0xcbf2_9ce4_8422_2325_u64;
        let mut steps = 0;
        for k in 0..STEPS {
            let t = k as f64 * TC;
            let input = ControlInput {
                t,
                q,
                qdot,
                q_d: Vector::<3>::new(0.2, 0.6, 0.2).add_scalar(0.1 * sin(t)),
                qdot_d: Vector::<3>::repeat(0.1 * cos(t)),
                qddot_d: Vector::<3>::repeat(-0.1 * sin(t)),
            };
            if controller
                .update(&input, &mut nominal, TC, &mut tau)
                .is_err()
            {
                break;
            }
            hash = fnv1a(hash, tau.map(f64::to_bits).as_slice());
            steps += 1;
            // One RK4 step of the plant under the held torque.
            let h = TC;
            let (k1q, k1v) = derivative(&mut plant, t, &q, &qdot, &tau);
            let (k2q, k2v) = derivative(
                &mut plant,
                t + h / 2.0,
                &(q + k1q * (h / 2.0)),
                &(qdot + k1v * (h / 2.0)),
                &tau,
            );
            let (k3q, k3v) = derivative(
                &mut plant,
                t + h / 2.0,
                &(q + k2q * (h / 2.0)),
                &(qdot + k2v * (h / 2.0)),
                &tau,
            );
            let (k4q, k4v) = derivative(&mut plant, t + h, &(q + k3q * h), &(qdot + k3v * h), &tau);
            q += (k1q + k2q * 2.0 + k3q * 2.0 + k4q) * (h / 6.0);
            qdot += (k1v + k2v * 2.0 + k3v * 2.0 + k4v) * (h / 6.0);
        }
        let last = tau.map(|x| format!("{:016x}", x.to_bits()));
        println!(
            "{kind:12} {steps} steps  fnv1a {hash:016x}  last tau [{}, {}, {}]",
            last[0], last[1], last[2]
        );
    }
}
