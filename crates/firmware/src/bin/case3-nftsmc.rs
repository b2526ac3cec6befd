//! Case 3's NFTSMC on the microcontroller: replays `case3-nftsmc` traces (see `harness`).
#![no_std]
#![no_main]

use panic_semihosting as _;
use spacearm_control::Nftsmc;
use spacearm_flight_trace::traced;

#[path = "../harness.rs"]
mod harness;

#[cortex_m_rt::entry]
fn main() -> ! {
    let traced = harness::traced("case3-nftsmc");
    let controller = harness::in_static!(Nftsmc<3> = harness::build(&traced::case3_nftsmc()));
    harness::replay(
        traced,
        controller,
        &mut traced::planar_nominal(traced.kappa),
    )
}
