//! The baseline autopilot as a law kind of a channel: the depth autopilot ([`DepthPid`], stern
//! plane) or the heading autopilot ([`HeadingSmc`], rudder) of [`crate::autopilot`], sampled
//! every T with its command held in between (zero-order hold), next to FRSMC channels on the
//! same vehicle plant, the same RK4, recording, metrics and checks. The states it reads are
//! named by the vehicle's [`Roles`]. Without instruments it reads them from the plant state
//! directly, as the reference implementation does. With them (`BaselineEstimation`: a linear
//! block of the vehicle, its instruments and an estimator, the stages an FRSMC channel has) it
//! reads each of its states that the block holds from the estimate, and the others from the
//! plant: the depth autopilot's heave velocity `w` is not a state of the diving block
//! `(q, theta, z)`, so it stays exact, which favours the baseline (docs/estimation.md).
//!
//! The plant is written about the trim (deviation coordinates, [`crate::vehicle::VehiclePlant`]);
//! the autopilots work on the absolute state and give an absolute fin command, so the channel
//! adds the trim state back before its law and takes the trim command off after it. The
//! command is clamped to the fin's travel first (the plant clamps it again, to no effect).

use nalgebra::SVector;

use crate::autopilot::{DepthPid, HeadingSmc};
use crate::config::{BaselineChannelConfig, BaselineLaw as BaselineLawConfig};
use crate::dynamics::Dynamics;
use crate::error::{positive, Error, Result};
use crate::model::Signals;
use crate::vehicle::plant::clamp_to;
use crate::vehicle::{Roles, Vehicle, VehiclePlant};

/// What a baseline channel needs of the vehicle plant: its operating point, fin limits and the
/// roles of its states.
#[derive(Debug, Clone, Copy)]
pub(crate) struct VehicleFrame<const N: usize, const M: usize> {
    pub state: SVector<f64, N>,
    pub command: SVector<f64, M>,
    pub limits: [f64; M],
    pub roles: Roles,
}

impl<const N: usize, const M: usize> VehicleFrame<N, M> {
    /// The frame of a vehicle plant about its trim.
    pub(crate) fn of<V: Vehicle<N, M>>(plant: &VehiclePlant<V, N, M>) -> Self {
        VehicleFrame {
            state: plant.state_offset(),
            command: plant.command_offset(),
            limits: plant.limits(),
            roles: V::ROLES,
        }
    }
}

/// The autopilot's discrete state between samples.
#[derive(Debug, Clone, Copy)]
pub(crate) enum BaselineState {
    Depth(DepthPid),
    Heading(HeadingSmc),
}

/// A validated baseline law.
#[derive(Debug, Clone)]
pub(crate) struct BaselineAutopilot {
    /// The plant input it drives (the stern plane or the rudder).
    pub input: usize,
    /// The state it controls (depth or heading).
    output: usize,
    initial: BaselineState,
    /// The states its law reads: depth (z, theta, w, q), heading (psi, r, unused, unused).
    reads: [usize; 4],
    /// Where each of `reads` is in the estimate, when the channel has an estimator and its
    /// block holds that state.
    slots: [Option<usize>; 4],
    /// The trim state at `reads` (and at `output`), added to the plant's state to give the
    /// autopilot the absolute one.
    x_trim: [f64; 4],
    output_trim: f64,
    /// The trim command of its fin.
    u_trim: f64,
    /// The fin's travel (rad).
    limit: f64,
    /// The set point in the plant's coordinates (the deviation from the trim).
    setpoint: f64,
    sample_time: f64,
}

/// The autopilot's state during a run.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BaselineRun {
    ctl: BaselineState,
    /// The command held since the last sample.
    held: Option<Signals>,
}

impl BaselineAutopilot {
    /// Checks `channels[i]` (gains `channels[i].gains.<gain>`, `channels[i].setpoint`,
    /// `channels[i].sample_time`) and builds it on the vehicle `frame`.
    pub(crate) fn try_new<const N: usize, const M: usize>(
        cfg: &BaselineChannelConfig,
        i: usize,
        frame: &VehicleFrame<N, M>,
    ) -> Result<Self> {
        let name = format!("channels[{i}]");
        let (gains, setpoint) = (format!("{name}.gains"), format!("{name}.setpoint"));
        let r = &frame.roles;
        let (initial, output, input, reads) = match &cfg.law {
            BaselineLawConfig::Depth(g) => (
                BaselineState::Depth(DepthPid::named(g, cfg.setpoint, &gains, &setpoint)?),
                r.depth,
                r.stern_plane,
                [r.depth, r.pitch, r.heave, r.pitch_rate],
            ),
            BaselineLawConfig::Heading(g) => (
                BaselineState::Heading(HeadingSmc::named(g, cfg.setpoint, &gains, &setpoint)?),
                r.heading,
                r.rudder,
                [r.heading, r.yaw_rate, r.heading, r.yaw_rate],
            ),
        };
        // The schema numbers a baseline channel's input (rudder 0, stern plane 1) for the
        // duplicate-input check before any plant is built: the vehicle must agree.
        if input != cfg.input() {
            return Err(Error::invalid(
                format!("{name}.kind"),
                cfg.input(),
                &format!("the vehicle's command for this channel is input {input}, not {}", cfg.input()),
            ));
        }
        let sample_time = positive(&format!("{name}.sample_time"), cfg.sample_time)?;
        Ok(BaselineAutopilot {
            input,
            output,
            initial,
            reads,
            slots: [None; 4],
            x_trim: reads.map(|k| frame.state[k]),
            output_trim: frame.state[output],
            u_trim: frame.command[input],
            limit: frame.limits[input],
            setpoint: cfg.setpoint - frame.state[output],
            sample_time,
        })
    }

    /// Reads the states of the estimator's block (`states`, plant indices in the block's
    /// order) from its estimate.
    pub(crate) fn read_estimate_of(&mut self, states: &[usize]) {
        self.slots = self.reads.map(|k| states.iter().position(|&s| s == k));
    }

    /// The autopilot's own signals of the last sample: depth `(z_d, theta_d)`, heading
    /// `(psi_d, r_d)`.
    pub(crate) fn internals(&self, run: &BaselineRun) -> [f64; 2] {
        match &run.ctl {
            BaselineState::Depth(d) => [d.z_filtered, d.theta_d],
            BaselineState::Heading(h) => [h.psi_d, h.r_d],
        }
    }

    /// The sample period T.
    pub(crate) fn sample_time(&self) -> f64 {
        self.sample_time
    }

    /// The autopilot before its first sample.
    pub(crate) fn start(&self) -> BaselineRun {
        BaselineRun { ctl: self.initial, held: None }
    }

    /// The set point in the plant's coordinates.
    #[inline(always)]
    pub(crate) fn setpoint(&self) -> f64 {
        self.setpoint
    }

    /// The controlled state in the plant's coordinates.
    #[inline(always)]
    pub(crate) fn output<const N: usize>(&self, x: &SVector<f64, N>) -> f64 {
        x[self.output]
    }

    /// The offset that makes the output absolute.
    pub(crate) fn output_offset(&self) -> f64 {
        self.output_trim
    }

    /// The grid point's signals: at the channel's sample instants the autopilot's new
    /// command (held in `held` until the next), in between the held one with the output now.
    /// `at_sample`: whether this grid point is a sample instant (the stepper counts them).
    /// `u` is the command's deviation from the trim command, after the fin's stop;
    /// `u_nominal` the autopilot's command before the stop (also a deviation); `sigma` the
    /// heading autopilot's sliding variable (0 for depth); `u_switch` and `k` are 0.
    /// `guided`: a system-level generator's reference and its rate (a mission's guidance, in
    /// the plant's coordinates), which the autopilot then follows in place of its set point.
    /// `estimate`: the estimator's estimate of its block at this sample, when the channel
    /// has one.
    #[inline]
    pub(crate) fn grid<const N: usize, const NC: usize>(
        &self,
        run: &mut BaselineRun,
        x: &SVector<f64, N>,
        at_sample: bool,
        guided: Option<(f64, f64)>,
        estimate: Option<&SVector<f64, NC>>,
    ) -> Signals {
        let BaselineRun { ctl, held } = run;
        let y = x[self.output];
        match held {
            Some(s) if !at_sample => Signals { y, ..*s },
            _ => {
                let a = |k: usize| match (estimate, self.slots[k]) {
                    (Some(e), Some(i)) => e[i] + self.x_trim[k],
                    _ => x[self.reads[k]] + self.x_trim[k],
                };
                let t = self.sample_time;
                if let Some((r, r_dot)) = guided {
                    match ctl {
                        BaselineState::Depth(d) => d.follow(r + self.output_trim),
                        BaselineState::Heading(hd) => hd.follow(r + self.output_trim, r_dot),
                    }
                }
                let (raw, sigma) = match ctl {
                    BaselineState::Depth(d) => (d.update_from(a(0), a(1), a(2), a(3), t), 0.0),
                    BaselineState::Heading(hd) => {
                        let raw = hd.update_from(a(0), a(1), t);
                        (raw, hd.sigma)
                    }
                };
                let u = clamp_to(raw, self.limit) - self.u_trim;
                let s = Signals {
                    y,
                    sigma,
                    u,
                    // No servo of the channel's own: the vehicle's fin servo is a plant state.
                    u_command: u,
                    u_nominal: raw - self.u_trim,
                    u_switch: 0.0,
                    k: 0.0,
                    limited: raw.abs() >= self.limit,
                };
                *held = Some(s);
                s
            }
        }
    }
}
