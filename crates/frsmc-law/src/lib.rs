//! # frsmc-law
//!
//! What runs on the vehicle at each sample of an FRSMC channel (Kuo, Huang & Yu 2009): the
//! state estimator's runtime step (the Kalman and complementary filters, multi-rate), the
//! law stage (the sliding surface with its integral, eq. 5; a gain schedule on the speed; the equivalent control, eq. 12;
//! the switching part with its gain, eqs. 13, 17, 18; the digital law's exact discrete
//! reaching target, docs/digital.md), the actuator limits and the anti-windup, the fuzzy
//! tuner (Table 2, eqs. 14-17), the third-order reference model's step (Fossen 2021, eq.
//! 12.12), the waypoint guidance (LOS, ILOS, ALOS over a table of straight legs, Fossen 2021
//! ch. 12: `guidance`), and the controller file that carries every number of a designed autopilot to the
//! vehicle.
//!
//! `#![no_std]`, no heap (every table is a fixed-size array bounded by a documented
//! maximum), and no panics on any input: construction returns errors as values, and the
//! per-sample code only indexes within bounds established at construction. The simulator
//! (`frsmc-core`) evaluates these same functions, so the law it simulates is the law that
//! flies.

#![no_std]
// On a vehicle's computer (any target but x86-64) the crate has no unsafe code at all; on
// x86-64 one block has it, the SSE2 square root of the simulator's lanes of four
// (`elementary.rs`), which Cargo.toml's `deny` lets through with its own `allow`.
#![cfg_attr(not(target_arch = "x86_64"), forbid(unsafe_code))]

pub mod controller;
pub mod crc32;
pub mod elementary;
pub mod estimator;
pub mod guidance;
pub mod law;
pub mod limits;
pub mod math;
pub mod reference_model;
pub mod schedule;
pub mod signals;
pub mod surface;
pub mod switching;
pub mod tuner;

pub use law::{DigitalLaw, FrsmcLaw, FrsmcState, Gain, LawParts, Timing, Windup};
pub use limits::{Limits, LimitsState, RateSteps, Span};
#[cfg(feature = "std")]
pub use math::Host;
pub use math::{Elementary, Libm};
pub use schedule::{Coefficients, Schedule, ScheduleError, MAX_SCHEDULE_POINTS};
pub use signals::Signals;
pub use surface::{Integral, Surface};
pub use switching::{reaching_target, SwitchFn};
pub use tuner::{Defuzzifier, FuzzyTuner, TunerError, TunerSpec, TunerTable, MAX_SETS};
