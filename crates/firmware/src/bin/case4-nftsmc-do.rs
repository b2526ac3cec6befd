//! Case 4's NFTSMC-DO on the microcontroller: replays `case4-nftsmc-do` traces (see `harness`).
#![no_std]
#![no_main]

use panic_semihosting as _;
use spacearm_control::{Blank, NftsmcDo};
use spacearm_flight_trace::traced;

#[path = "../harness.rs"]
mod harness;

#[cortex_m_rt::entry]
fn main() -> ! {
    let traced = harness::traced("case4-nftsmc-do");
    let controller = harness::in_static!(const NftsmcDo<3> = Blank::BLANK);
    harness::build_into(&traced::case4_nftsmc_do(), controller);
    harness::replay(
        traced,
        controller,
        &mut traced::planar_nominal(traced.kappa),
    )
}
