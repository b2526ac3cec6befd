//! spatial-case3's NFTSMC-WNN on the 7-joint satellite arm, on the microcontroller: replays
//! `spatial-case3-nftsmc-wnn` traces (see `harness`). The nominal model is built at start-up
//! from the arm's constants (`spacearm_flight_trace::satellite_7dof`); the workspace it evaluates
//! on is a static.
#![no_std]
#![no_main]

use panic_semihosting as _;
use spacearm_control::{Blank, NftsmcWnn};
use spacearm_flight_trace::satellite_7dof::SATELLITE_7DOF;
use spacearm_flight_trace::traced;
use spacearm_model::spatial::{ReducedData, SpatialModel};

#[path = "../harness.rs"]
mod harness;

#[cortex_m_rt::entry]
fn main() -> ! {
    let traced = harness::traced("spatial-case3-nftsmc-wnn");
    let model: &'static SpatialModel = harness::in_static!(
        SpatialModel = SATELLITE_7DOF
            .build()
            .unwrap_or_else(|_| harness::fail(format_args!(
                "the satellite-7dof model was rejected"
            )))
    );
    // Its workspace in a static, built once and reused by every update.
    let workspace = harness::in_static!(const ReducedData = ReducedData::new());
    let mut nominal = traced::spatial_nominal(model, traced.kappa, workspace)
        .unwrap_or_else(|_| harness::fail(format_args!("the nominal model was rejected")));
    let controller = harness::in_static!(const NftsmcWnn<7> = Blank::BLANK);
    harness::build_into(&traced::spatial_case3_nftsmc_wnn(), controller);
    harness::replay(traced, controller, &mut nominal)
}
