//! A SIL run of a vehicle configuration: its controller file exported, the controller process
//! spawned, the run over the link (the core's one stepper, `simulate_linked`), the link's
//! report, and the in-process run of the same configuration to compare with.

use std::ffi::OsString;
use std::time::Duration;

use frsmc_core::model::link::{Degradation, LinkReport, SharedLink};
use frsmc_core::sim::simulate_linked;
use frsmc_core::{simulate_system, Error, Result, RunContext, RunOutput, SystemConfig};

use crate::link::UdpLink;

/// A SIL run's settings.
#[derive(Debug, Clone)]
pub struct SilOptions {
    /// The controller process's command (`--controller FILE --parent ADDR` are appended).
    pub controller: Vec<OsString>,
    /// Latency and loss, simulated on the simulator's side.
    pub degradation: Degradation,
    /// The longest wait for one answer.
    pub timeout: Duration,
    /// The longest wait for the controller's hello.
    pub startup: Duration,
    /// Also run in process and compare.
    pub compare: bool,
}

/// What a SIL run gives.
#[derive(Debug, Clone)]
pub struct SilOutput {
    pub output: RunOutput,
    pub report: LinkReport,
    /// The in-process run (with `compare`).
    pub in_process: Option<RunOutput>,
    /// Whether every recorded signal and every metric equals the in-process run's bit for bit.
    pub identical: Option<bool>,
}

fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

/// Whether two runs are the same bits: the time, the states, every channel's signals and
/// every metric.
#[must_use]
pub fn identical(a: &RunOutput, b: &RunOutput) -> bool {
    let metrics = a.channel_metrics.len() == b.channel_metrics.len()
        && a.channel_metrics.iter().zip(&b.channel_metrics).all(|(x, y)| same_bits(&x.values(), &y.values()));
    let trajectories = match (&a.trajectory, &b.trajectory) {
        (Some(x), Some(y)) => [
            (&x.t, &y.t),
            (&x.x, &y.x),
            (&x.y, &y.y),
            (&x.y_ref, &y.y_ref),
            (&x.u, &y.u),
            (&x.u_command, &y.u_command),
            (&x.u_nominal, &y.u_nominal),
            (&x.u_switch, &y.u_switch),
            (&x.sigma, &y.sigma),
            (&x.k, &y.k),
        ]
        .iter()
        .all(|(p, q)| same_bits(p, q)),
        (None, None) => true,
        _ => false,
    };
    metrics && trajectories && a.steps == b.steps
}

/// Runs `cfg` with its FRSMC channels' law in the controller process `opts.controller`.
///
/// # Errors
/// The configuration's errors (as a run names them); a channel the controller file cannot
/// carry (as the export names it); `sil.controller` when the process does not start; `sil`
/// with the channel, the sample and the reason when the link fails mid-run (a timeout, a
/// dead controller).
pub fn run(cfg: &SystemConfig, ctx: &RunContext<'_>, opts: &SilOptions) -> Result<SilOutput> {
    let bytes = frsmc_core::export::export_controller(cfg)?;
    let command = opts.controller.iter().map(|s| s.to_string_lossy()).collect::<Vec<_>>().join(" ");
    let link = UdpLink::spawn(&opts.controller, &bytes, opts.timeout, opts.startup)
        .map_err(|reason| Error::Invalid { field: "sil.controller".into(), value: command, reason })?;
    let shared = SharedLink::new(Box::new(link), opts.degradation)?;
    let output = simulate_linked(cfg, ctx, &shared);
    let report = shared.report();
    // the last handle: the link is dropped here, which stops the controller process
    drop(shared);
    let output = output?;
    let in_process = if opts.compare { Some(simulate_system(cfg, ctx)?) } else { None };
    let identical = in_process.as_ref().map(|b| identical(&output, b));
    Ok(SilOutput { output, report, in_process, identical })
}
