//! Case 3's NFTSMC-WNN on the microcontroller: replays `case3-nftsmc-wnn` traces (see `harness`).
#![no_std]
#![no_main]

use panic_semihosting as _;
use spacearm_control::{Blank, NftsmcWnn};
use spacearm_flight_trace::traced;

#[path = "../harness.rs"]
mod harness;

#[cortex_m_rt::entry]
fn main() -> ! {
    let traced = harness::traced("case3-nftsmc-wnn");
    let controller = harness::in_static!(const NftsmcWnn<3> = Blank::BLANK);
    harness::build_into(&traced::case3_nftsmc_wnn(), controller);
    harness::replay(
        traced,
        controller,
        &mut traced::planar_nominal(traced.kappa),
    )
}
