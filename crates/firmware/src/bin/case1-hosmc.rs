//! Case 1's HOSMC on the microcontroller: replays `case1-hosmc` traces (see `harness`).
#![no_std]
#![no_main]

use panic_semihosting as _;
use spacearm_control::{Blank, Hosmc};
use spacearm_flight_trace::traced;

#[path = "../harness.rs"]
mod harness;

#[cortex_m_rt::entry]
fn main() -> ! {
    let traced = harness::traced("case1-hosmc");
    let controller = harness::in_static!(const Hosmc<3> = Blank::BLANK);
    harness::build_into(&traced::case1_hosmc(), controller);
    harness::replay(
        traced,
        controller,
        &mut traced::planar_nominal(traced.kappa),
    )
}
