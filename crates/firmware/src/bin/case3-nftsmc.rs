//! Case 3's NFTSMC on the microcontroller: replays `case3-nftsmc` traces (see `harness`).
#![no_std]
#![no_main]

use panic_semihosting as _;
use spacearm_control::{Blank, Nftsmc};
use spacearm_flight_trace::traced;

#[path = "../harness.rs"]
mod harness;

#[cortex_m_rt::entry]
fn main() -> ! {
    let traced = harness::traced("case3-nftsmc");
    let controller = harness::in_static!(const Nftsmc<3> = Blank::BLANK);
    harness::build_into(&traced::case3_nftsmc(), controller);
    harness::replay(
        traced,
        controller,
        &mut traced::planar_nominal(traced.kappa),
    )
}
