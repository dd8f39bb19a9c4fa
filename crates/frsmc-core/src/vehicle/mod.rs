//! Vehicles as plants behind [`crate::Dynamics`] and the [`Vehicle`] trait: the REMUS 100 6-DOF
//! model (Fossen 2021, section 8.4.2; Allen et al. 2000) with its actuators ([`Remus100`]) and
//! parameters ([`VehicleConfig`]), the NPS AUV II of Healey & Lienard 1993 ([`NpsAuv2`]),
//! time-profile commands ([`CommandProfile`], the stage of the one stepper before its
//! channels), and any vehicle as a plant of the general simulator about an operating point
//! ([`VehiclePlant`]). The vehicle runs (open loop, the zigzag, the baseline autopilot's
//! flight) are runs of that stepper ([`crate::simulate_system`]).

pub mod command;
pub mod lane_runs;
pub mod lanes;
pub mod nps_auv2;
pub mod params;
mod planes;
pub mod plant;
pub mod remus100;
pub mod run;
pub mod traits;

pub use command::CommandProfile;
pub use nps_auv2::{NpsAuv2, NpsAuv2Config};
pub use params::{hoerner, Derived, VehicleConfig, MASS_RATIO_BOUND, MAX_CROSSFLOW_STRIPS};
pub use plant::{OperatingPoint, VehiclePlant, VehiclePlantConfig};
pub use remus100::{Remus100, COMMANDS, COMMAND_NAMES, STATES, STATE_NAMES};
pub use run::{check_run_length, MAX_VEHICLE_STEPS};
pub use traits::{Roles, Vehicle};

/// The core's names of the registered vehicles (their plants' `type` tags), in order.
pub const VEHICLE_NAMES: [&str; 2] = [
    <Remus100 as Vehicle<{ remus100::STATES }, { remus100::COMMANDS }>>::NAME,
    <NpsAuv2 as Vehicle<{ nps_auv2::STATES }, { nps_auv2::COMMANDS }>>::NAME,
];

/// The vehicle plant types, quoted and joined for messages (`"a", "b" or "c"`).
pub(crate) fn vehicle_types() -> String {
    let quoted: Vec<String> = VEHICLE_NAMES.iter().map(|n| format!("\"{n}\"")).collect();
    match quoted.split_last() {
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
        None => String::new(),
    }
}
