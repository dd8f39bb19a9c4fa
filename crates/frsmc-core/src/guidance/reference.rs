//! The guidance as the reference generator of a vehicle run's heading and depth channels: at
//! every guidance sample it reads the vehicle's position and heading from the plant's state,
//! and hands the channels their references (as deviations from the trim, the channels'
//! coordinates) and the references' rates, held until the next sample. Its own record (the
//! commands, the track errors, the leg, the estimate) is sized once, when the run is built.

use serde::{Deserialize, Serialize};

use super::{Guidance, GuidanceConfig, GuidanceOutput, MissionMetrics, MissionStatus};
use crate::error::{positive, Error, Result};

/// The `guidance` entry of a general-form run: the mission and where it plugs in.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GuidedChannels {
    /// The mission's waypoints and guidance settings.
    pub mission: GuidanceConfig,
    /// The channel (index into `channels`) whose reference is the heading command.
    pub heading_channel: usize,
    /// The channel whose reference is the depth command, if any.
    #[serde(default)]
    pub depth_channel: Option<usize>,
    /// The plant's state indices of north, east, depth and heading.
    pub states: [usize; 4],
    /// The guidance's sample time (s), a whole number of integration steps.
    pub sample_time: f64,
    /// Whether the run ends when the mission does (its last leg completed, or a leg not
    /// acquired within `acquire_time`); `false` flies on to the run's end, holding the last
    /// leg's line.
    #[serde(default = "default_true")]
    pub stop_at_completion: bool,
    /// The plant input whose command the guidance sets to each leg's propeller command (the
    /// leg's rpm less `propeller_trim`, the input being a deviation from the trim): a run
    /// with no channel on the propeller; none holds the propeller at the run's input. The
    /// change reaches the propeller through the vehicle's own servo.
    #[serde(default)]
    pub propeller_input: Option<usize>,
    /// The trim command of `propeller_input` (rpm).
    #[serde(default)]
    pub propeller_trim: f64,
    /// The plant's state indices of the body velocities over the ground (u, v), what a
    /// bottom-locked DVL measures: the DVL-fed ALOS's crab angle atan2(v, u).
    #[serde(default)]
    pub velocity: Option<[usize; 2]>,
    /// What the DVL-fed ALOS reads of the heading channel's instruments, when it has them.
    #[serde(default)]
    pub crab_from: CrabFrom,
}

/// What the DVL-fed ALOS reads of a heading channel with instruments.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CrabFrom {
    /// The DVL's latest reading of v, held between its samples (the default: measured on the
    /// REMUS 100 lawnmower, the channel's Kalman filter, whose model has no current, lags
    /// the current's part of v through every turn; docs/guidance.md).
    #[default]
    Reading,
    /// The channel's estimate of v (its filter's, or the raw hold's).
    Estimate,
}

fn default_true() -> bool {
    true
}

/// The recorded series of the guidance, one entry per recorded sample of the run.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct GuidanceRecord {
    /// Heading command psi_d (rad, absolute).
    pub psi_d: Vec<f64>,
    /// Depth command z_d (m, absolute).
    pub z_d: Vec<f64>,
    /// Along-track distance on the active leg (m).
    pub along: Vec<f64>,
    /// Cross-track error (m).
    pub cross: Vec<f64>,
    /// Vertical error (m).
    pub vertical: Vec<f64>,
    /// Active leg.
    pub leg: Vec<f64>,
    /// The steering law's state (ALOS: beta_hat; ILOS: y_int).
    pub estimate: Vec<f64>,
    /// The active leg's propeller command (rpm).
    pub rpm: Vec<f64>,
    /// The crab angle the DVL-fed ALOS read, atan2(v, u) (rad; 0 for the other laws).
    pub crab: Vec<f64>,
}

/// Where the DVL-fed ALOS takes the body velocities (u, v) of its crab angle from: what the
/// heading channel knows of them when it has instruments, the plant's states only when the
/// run has none.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CrabSource {
    /// The law reads no crab angle.
    #[default]
    None,
    /// The plant's true u, v (a run without instruments: a perfect DVL at every sample).
    TrueStates,
    /// The heading channel's filtered estimate of v (its Kalman or complementary filter fed
    /// by the DVL).
    Estimate,
    /// The heading channel's latest DVL reading of v, held between the DVL's samples (a raw
    /// estimator).
    DvlReading,
}

impl CrabSource {
    /// The source as the Python layer names it.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            CrabSource::None => "none",
            CrabSource::TrueStates => "true_states",
            CrabSource::Estimate => "estimate",
            CrabSource::DvlReading => "dvl_reading",
        }
    }
}

/// What a guided run returns besides the channels'.
#[derive(Debug, Clone, PartialEq)]
pub struct GuidedOutput {
    /// The record (empty without a trajectory).
    pub record: GuidanceRecord,
    /// The per-leg and overall metrics.
    pub metrics: MissionMetrics,
    /// The mission's final status.
    pub status: MissionStatus,
    /// When it was reached (s): completion, or the end of the acquisition time; the run's end
    /// while still running.
    pub status_time: f64,
    /// Where the crab angle came from.
    pub crab_source: CrabSource,
}

/// A run's guidance: validated, with its state and record.
#[derive(Debug, Clone)]
pub struct GuidedReference {
    guidance: Guidance,
    heading: usize,
    depth: Option<usize>,
    states: [usize; 4],
    sample_time: f64,
    steps_per_sample: usize,
    until_sample: usize,
    last: Option<GuidanceOutput>,
    record: GuidanceRecord,
    samples: usize,
    status_time: Option<f64>,
    stop_at_completion: bool,
    propeller: Option<(usize, f64)>,
    velocity: Option<[usize; 2]>,
    /// The index of v in the heading channel's estimate, when the crab angle is read there.
    crab_from: Option<usize>,
    reads: CrabFrom,
    crab_source: CrabSource,
    /// The crab angle read at the last sample (rad).
    crab: f64,
}

fn series(samples: usize) -> Result<Vec<f64>> {
    let mut v = Vec::new();
    v.try_reserve_exact(samples)
        .map_err(|_| Error::shape("guidance", "a record that fits in memory", format!("{samples} samples")))?;
    Ok(v)
}

impl GuidedReference {
    /// Checks `cfg` against a run of `channels` channels on a plant of `states` states and
    /// `inputs` inputs with integration step `h`, and sizes the record for `samples` samples.
    ///
    /// # Errors
    /// The mission's errors ([`Guidance::new`]), or `guidance.heading_channel`,
    /// `guidance.depth_channel`, `guidance.states`, `guidance.sample_time`,
    /// `guidance.propeller_input`, `guidance.velocity` out of range (or missing for the
    /// DVL-fed ALOS).
    pub fn new(
        cfg: &GuidedChannels,
        channels: usize,
        states: usize,
        inputs: usize,
        h: f64,
        samples: usize,
    ) -> Result<Self> {
        let guidance = Guidance::new(&cfg.mission)?;
        let crab_source = if guidance.reads_crab() { CrabSource::TrueStates } else { CrabSource::None };
        if let Some(i) = cfg.propeller_input.filter(|&i| i >= inputs) {
            return Err(Error::invalid(
                "guidance.propeller_input",
                i,
                &format!("must index one of the plant's {inputs} inputs"),
            ));
        }
        match cfg.velocity {
            Some(v) => {
                if let Some(i) = v.iter().position(|&s| s >= states) {
                    return Err(Error::invalid(
                        format!("guidance.velocity[{i}]"),
                        v[i],
                        &format!("must index one of the plant's {states} states"),
                    ));
                }
            }
            None if guidance.reads_crab() => {
                return Err(Error::invalid(
                    "guidance.law",
                    "alos_dvl",
                    "reads the body velocities over the ground (u, v), and the run gives none (guidance.velocity)",
                ));
            }
            None => {}
        }
        if cfg.heading_channel >= channels {
            return Err(Error::invalid(
                "guidance.heading_channel",
                cfg.heading_channel,
                &format!("must name one of the {channels} channels"),
            ));
        }
        if let Some(d) = cfg.depth_channel {
            if d >= channels || d == cfg.heading_channel {
                return Err(Error::invalid(
                    "guidance.depth_channel",
                    d,
                    &format!("must name one of the {channels} channels other than the heading channel"),
                ));
            }
        }
        if let Some(i) = cfg.states.iter().position(|&s| s >= states) {
            return Err(Error::invalid(
                format!("guidance.states[{i}]"),
                cfg.states[i],
                &format!("must index one of the plant's {states} states"),
            ));
        }
        let t_s = positive("guidance.sample_time", cfg.sample_time)?;
        let ratio = t_s / h;
        let per = ratio.round();
        if !(1.0..=1e9).contains(&per) || (per - ratio).abs() > 1e-9 * ratio {
            return Err(Error::invalid(
                "guidance.sample_time",
                t_s,
                &format!("must be a whole number of integration steps dt = {h}"),
            ));
        }
        // Range-checked above.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let steps_per_sample = per as usize;
        Ok(GuidedReference {
            guidance,
            heading: cfg.heading_channel,
            depth: cfg.depth_channel,
            states: cfg.states,
            sample_time: t_s,
            steps_per_sample,
            until_sample: 0,
            last: None,
            record: GuidanceRecord::default(),
            samples,
            status_time: None,
            stop_at_completion: cfg.stop_at_completion,
            propeller: cfg.propeller_input.map(|i| (i, cfg.propeller_trim)),
            velocity: cfg.velocity,
            crab_from: None,
            reads: cfg.crab_from,
            crab_source,
            crab: 0.0,
        })
    }

    /// A fresh copy for one run, its record sized for the run's samples (a clone of the
    /// model's would keep only its length, and the record would grow in the loop).
    ///
    /// # Errors
    /// [`Error::Shape`] naming `guidance` when the record does not fit in memory.
    pub fn for_run(&self) -> Result<Self> {
        let n = self.samples;
        Ok(GuidedReference {
            record: GuidanceRecord {
                psi_d: series(n)?,
                z_d: series(n)?,
                along: series(n)?,
                cross: series(n)?,
                vertical: series(n)?,
                leg: series(n)?,
                estimate: series(n)?,
                rpm: series(n)?,
                crab: series(n)?,
            },
            ..self.clone()
        })
    }

    /// Whether the run ends here: the mission is over (completed, or a leg not acquired) and
    /// `stop_at_completion` is set.
    #[inline]
    #[must_use]
    pub fn ends_run(&self) -> bool {
        self.stop_at_completion && self.status_time.is_some()
    }

    /// The propeller input and its held command (a deviation from the trim) for the active
    /// leg, when the guidance sets the propeller.
    #[inline]
    #[must_use]
    pub fn propeller(&self) -> Option<(usize, f64)> {
        let (i, trim) = self.propeller?;
        Some((i, self.last?.rpm - trim))
    }

    /// The plant state of v whose value the DVL-fed ALOS reads (none for the other laws).
    #[must_use]
    pub fn crab_state(&self) -> Option<usize> {
        self.velocity.filter(|_| self.guidance.reads_crab()).map(|[_, v]| v)
    }

    /// Where the crab angle comes from, given what the heading channel has: `reading`, the
    /// index of v in its estimate and whether that estimate is the DVL's reading held (raw),
    /// when an instrument reads v; `instruments`, whether it has instruments at all. With
    /// instruments the guidance reads v from them (the DVL's latest reading, or with
    /// [`CrabFrom::Estimate`] the channel's estimate, one sample old: the guidance samples
    /// before the channels), and u, which no channel measures, at the trim (the design speed: over the ground it differs by the current's
    /// along-body part, a few per cent of the crab angle's tangent, which the residual
    /// adaptation takes up). Without, the plant's u, v.
    ///
    /// # Errors
    /// `guidance.law` when the channel has instruments none of which reads v: it would fly on
    /// a velocity the vehicle does not measure.
    pub fn read_crab(&mut self, reading: Option<(usize, bool)>, instruments: bool) -> Result<()> {
        if self.crab_state().is_none() {
            return Ok(());
        }
        match reading {
            Some((k, raw)) => {
                self.crab_from = Some(k);
                self.crab_source =
                    if raw || self.reads == CrabFrom::Reading { CrabSource::DvlReading } else { CrabSource::Estimate };
                Ok(())
            }
            None if instruments => Err(Error::invalid(
                "guidance.law",
                "alos_dvl",
                "reads the sway velocity v from the heading channel's instruments, and none of them measures v \
                 (add a DVL to the sensors, or fly crab=\"adaptive\")",
            )),
            None => Ok(()),
        }
    }

    /// Whether the guidance reads the heading channel's estimate rather than its readings.
    #[inline]
    #[must_use]
    pub fn reads_estimate(&self) -> bool {
        self.reads == CrabFrom::Estimate
    }

    /// The mission's guidance.
    #[must_use]
    pub fn guidance(&self) -> &Guidance {
        &self.guidance
    }

    /// The channel fed the heading command, and the one fed the depth command.
    #[must_use]
    pub fn channels(&self) -> (usize, Option<usize>) {
        (self.heading, self.depth)
    }

    /// One integration step at time `t` with the plant's absolute state `x` (the state plus
    /// its operating point): at a guidance sample the guidance advances; returns the held
    /// (heading, heading rate) and (depth, depth rate) commands, absolute.
    #[inline]
    pub fn step(&mut self, t: f64, x: &[f64]) -> ((f64, f64), (f64, f64)) {
        let [n, e, d, psi] = self.states;
        let crab = self.velocity.map_or(0.0, |[u, v]| x[v].atan2(x[u]));
        self.step_at(t, [x[n], x[e], x[d], x[psi]], crab)
    }

    /// [`GuidedReference::step`] from (north, east, depth, heading).
    #[inline]
    fn step_at(&mut self, t: f64, [n, e, d, psi]: [f64; 4], crab: f64) -> ((f64, f64), (f64, f64)) {
        if self.last.is_none() {
            self.guidance.start(t, psi, d);
        }
        if self.until_sample == 0 {
            self.until_sample = self.steps_per_sample;
            self.crab = crab;
            self.guidance.measure_crab(crab);
            let o = self.guidance.update(t, n, e, d, self.sample_time);
            if o.status != MissionStatus::Running && self.status_time.is_none() {
                self.status_time = Some(t);
            }
            self.last = Some(o);
        }
        self.until_sample -= 1;
        match &self.last {
            Some(o) => ((o.psi_d, o.r_d), (o.z_d, self.guidance.depth_rate())),
            None => ((0.0, 0.0), (0.0, 0.0)),
        }
    }

    /// One integration step of a run whose state `x` is the deviation from the operating
    /// point `offset`: at a guidance sample the guidance advances; `refs` gets the held
    /// heading and depth commands and their rates, as deviations (the guided channels' slots
    /// 0 and 1). `estimate` is the heading channel's estimate (of its last sample, as
    /// deviations), when it has one: the DVL-fed ALOS reads v there ([`GuidedReference::read_crab`]).
    #[inline]
    pub fn update(&mut self, t: f64, x: &[f64], offset: &[f64], estimate: Option<&[f64]>, refs: &mut [(f64, f64); 2]) {
        let off = |i: usize| offset.get(i).copied().unwrap_or(0.0);
        let [n, e, d, psi] = self.states;
        let crab = match (self.velocity, self.crab_from.zip(estimate)) {
            (Some([u, v]), Some((k, xe))) => (xe[k] + off(v)).atan2(off(u)),
            (Some([u, v]), None) => (x[v] + off(v)).atan2(x[u] + off(u)),
            (None, _) => 0.0,
        };
        let ((psi_d, r_d), (z_d, w_d)) =
            self.step_at(t, [x[n] + off(n), x[e] + off(e), x[d] + off(d), x[psi] + off(psi)], crab);
        refs[0] = (psi_d - off(psi), r_d);
        refs[1] = (z_d - off(d), w_d);
    }

    /// The guided channels and their final references (the last leg's azimuth, the last
    /// waypoint's depth), as deviations from `offset`: `[(heading channel, psi), (depth
    /// channel, z)]`, the slots 0 and 1 of [`GuidedReference::update`].
    #[must_use]
    pub fn final_values(&self, offset: &[f64]) -> [(Option<usize>, f64); 2] {
        let off = |i: usize| offset.get(i).copied().unwrap_or(0.0);
        let last = self.guidance.legs()[self.guidance.legs().len() - 1];
        [(Some(self.heading), last.azimuth - off(self.states[3])), (self.depth, last.depth[1] - off(self.states[2]))]
    }

    /// Records the held outputs (at the run's recorded samples; within the sized capacity).
    #[inline]
    pub fn record(&mut self) {
        let Some(o) = self.last else { return };
        let r = &mut self.record;
        if r.psi_d.len() >= self.samples {
            return;
        }
        r.psi_d.push(o.psi_d);
        r.z_d.push(o.z_d);
        r.along.push(o.errors.along);
        r.cross.push(o.errors.cross);
        r.vertical.push(o.errors.vertical);
        #[allow(clippy::cast_precision_loss)]
        r.leg.push(o.leg as f64);
        r.estimate.push(o.estimate);
        r.rpm.push(o.rpm);
        r.crab.push(self.crab);
    }

    /// The run's guidance output at its end time `t_end`.
    #[must_use]
    pub fn finish(self, t_end: f64) -> GuidedOutput {
        let status = self.last.map_or(MissionStatus::Running, |o| o.status);
        GuidedOutput {
            record: self.record,
            metrics: self.guidance.metrics(),
            status,
            status_time: self.status_time.unwrap_or(t_end),
            crab_source: self.crab_source,
        }
    }
}
