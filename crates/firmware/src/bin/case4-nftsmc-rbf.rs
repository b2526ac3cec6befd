//! Case 4's NFTSMC-RBF on the microcontroller: replays `case4-nftsmc-rbf` traces (see `harness`).
#![no_std]
#![no_main]

use panic_semihosting as _;
use spacearm_control::{Blank, NftsmcRbf};
use spacearm_flight_trace::traced;

#[path = "../harness.rs"]
mod harness;

#[cortex_m_rt::entry]
fn main() -> ! {
    let traced = harness::traced("case4-nftsmc-rbf");
    let controller = harness::in_static!(const NftsmcRbf<3> = Blank::BLANK);
    harness::build_into(&traced::case4_nftsmc_rbf(), controller);
    harness::replay(
        traced,
        controller,
        &mut traced::planar_nominal(traced.kappa),
    )
}
