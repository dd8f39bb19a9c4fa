//! The recorded time series of a run, in buffers reserved once before the first step (a
//! reservation the machine cannot honour is an error, not an abort).

use nalgebra::SVector;

use crate::error::{Error, RecordFields, Result};
use crate::model::Signals;

/// Names of the recorded series, in the order the binding returns them: time, the plant state
/// and then each channel's signals ([`CHANNEL_SIGNAL_NAMES`]).
pub const SIGNAL_NAMES: [&str; 10] = ["t", "x", "y", "y_ref", "u", "u_nominal", "u_switch", "sigma", "k", "u_command"];

/// Names of the signals every channel records, in the order of [`Trajectory::channel_signals`].
pub const CHANNEL_SIGNAL_NAMES: [&str; 8] = ["y", "y_ref", "u", "u_nominal", "u_switch", "sigma", "k", "u_command"];

/// The recorded time series of a run, signals by time. `x` is row-major `(n, len)`:
/// `x[i * len + j]` is state i at sample j; each channel signal is row-major `(channels, len)`
/// (a plain series of `len` samples for the single loop).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trajectory {
    /// Plant order n.
    pub n: usize,
    /// Number of control channels.
    pub channels: usize,
    /// Times (s).
    pub t: Vec<f64>,
    /// States, `(n, len)` row-major.
    pub x: Vec<f64>,
    /// Output y = c^T x_measured of each channel.
    pub y: Vec<f64>,
    /// Reference y_d.
    pub y_ref: Vec<f64>,
    /// Applied input u (after actuator limits).
    pub u: Vec<f64>,
    /// Nominal part u_o (eq. 12).
    pub u_nominal: Vec<f64>,
    /// Switching part u_s (eqs. 13/18).
    pub u_switch: Vec<f64>,
    /// Sliding function sigma.
    pub sigma: Vec<f64>,
    /// Switching gain k in effect.
    pub k: Vec<f64>,
    /// The command sent to the actuator (after its limits, before its servo lag; `u` itself
    /// without a lag).
    pub u_command: Vec<f64>,
    /// Measured states per channel when some channel has an estimator (0 otherwise).
    pub nc: usize,
    /// What each channel's law read of its measured states at each grid point (its
    /// estimator's estimate, held between samples), `(channels, nc, len)` row-major; empty
    /// when no channel has an estimator.
    pub x_hat: Vec<f64>,
    /// The number of instruments of each channel whose readings are recorded (empty when no
    /// channel has instruments).
    pub measurement_counts: Vec<usize>,
    /// What each channel's instruments delivered: at each grid point the latest reading of
    /// each instrument (deviations from the trim, as `x_hat`; held between its deliveries, the
    /// initial estimate's state before the first), `(sum of counts, len)` row-major, the
    /// channels' rows one after another in the order of their instruments.
    pub measurements: Vec<f64>,
    /// Whether the reading arrived (was delivered, not dropped) since the previous recorded
    /// grid point, the same shape: every delivery when every step is recorded.
    pub measured: Vec<bool>,
    /// Plant inputs per sample when they are recorded (0 otherwise).
    pub m: usize,
    /// The plant input at each grid point, `(m, len)` row-major: what the command profiles
    /// and the channels applied; recorded on runs with profiles or without a channel.
    pub inputs: Vec<f64>,
    /// Each channel's law's own two signals (the baseline autopilot's `(z_d, theta_d)` or
    /// `(psi_d, r_d)`, zeros for other kinds), `(channels, 2, len)` row-major; empty when no
    /// channel's law has any.
    pub law_signals: Vec<f64>,
}

impl Trajectory {
    /// Number of recorded samples.
    #[must_use]
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether nothing was recorded.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// The channel signals by name, in the order of [`CHANNEL_SIGNAL_NAMES`].
    #[must_use]
    pub fn channel_signals(&self) -> [(&'static str, &[f64]); 8] {
        let v = [&self.y, &self.y_ref, &self.u, &self.u_nominal, &self.u_switch, &self.sigma, &self.k, &self.u_command];
        std::array::from_fn(|i| (CHANNEL_SIGNAL_NAMES[i], v[i].as_slice()))
    }

    /// The channel signals by name, moved out (for the binding).
    #[must_use]
    pub fn into_channel_signals(self) -> [(&'static str, Vec<f64>); 8] {
        let Trajectory { y, y_ref, u, u_nominal, u_switch, sigma, k, u_command, .. } = self;
        let mut v = [y, y_ref, u, u_nominal, u_switch, sigma, k, u_command].into_iter();
        std::array::from_fn(|i| (CHANNEL_SIGNAL_NAMES[i], v.next().unwrap_or_default()))
    }
}

/// An empty vector with room for `len` values, or an error naming what it was for.
fn reserve(len: usize, bytes_total: u64) -> Result<Vec<f64>> {
    let mut v = Vec::new();
    v.try_reserve_exact(len).map_err(|_| Error::OutOfMemory { bytes: bytes_total, names: RecordFields::GENERAL })?;
    Ok(v)
}

/// One channel's series.
struct ChannelRecord {
    series: [Vec<f64>; 8],
}

/// Fills a [`Trajectory`] sample by sample.
pub(crate) struct Recorder {
    len: usize,
    j: usize,
    t: Vec<f64>,
    x: Vec<f64>,
    channels: Vec<ChannelRecord>,
    nc: usize,
    x_hat: Vec<f64>,
    /// Each channel's first row of `measurements` and its count.
    meas_rows: Vec<(usize, usize)>,
    measurements: Vec<f64>,
    measured: Vec<bool>,
    m: usize,
    inputs: Vec<f64>,
    law_signals: Vec<f64>,
}

impl Recorder {
    /// Reserves room for `len` samples of n states and `channels` channels.
    pub(crate) fn try_new(n: usize, channels: usize, len: usize, bytes_total: u64) -> Result<Self> {
        let t = reserve(len, bytes_total)?;
        let mut x = reserve(n.saturating_mul(len), bytes_total)?;
        x.resize(n * len, 0.0);
        let mut recs = Vec::with_capacity(channels);
        for _ in 0..channels {
            let mut series: [Vec<f64>; 8] = Default::default();
            for s in &mut series {
                *s = reserve(len, bytes_total)?;
            }
            recs.push(ChannelRecord { series });
        }
        Ok(Recorder {
            len,
            j: 0,
            t,
            x,
            channels: recs,
            nc: 0,
            x_hat: Vec::new(),
            meas_rows: Vec::new(),
            measurements: Vec::new(),
            measured: Vec::new(),
            m: 0,
            inputs: Vec::new(),
            law_signals: Vec::new(),
        })
    }

    /// Reserves room for the readings of `counts[c]` instruments of each channel c.
    pub(crate) fn reserve_measurements(&mut self, counts: &[usize], bytes_total: u64) -> Result<()> {
        let mut first = 0;
        self.meas_rows = counts
            .iter()
            .map(|&m| {
                first += m;
                (first - m, m)
            })
            .collect();
        let total = first.saturating_mul(self.len);
        self.measurements = reserve(total, bytes_total)?;
        self.measurements.resize(total, 0.0);
        let mut mask = Vec::new();
        mask.try_reserve_exact(total)
            .map_err(|_| Error::OutOfMemory { bytes: bytes_total, names: RecordFields::GENERAL })?;
        mask.resize(total, false);
        self.measured = mask;
        Ok(())
    }

    /// Channel `c`'s instrument `i`'s reading at the sample about to be pushed, and whether it
    /// arrived since the previous one (call before [`Self::push`]).
    #[inline(always)]
    pub(crate) fn push_measurement(&mut self, c: usize, i: usize, value: f64, arrived: bool) {
        let Some(&(first, m)) = self.meas_rows.get(c) else { return };
        if i >= m || self.j >= self.len {
            return;
        }
        let at = (first + i) * self.len + self.j;
        if let (Some(v), Some(f)) = (self.measurements.get_mut(at), self.measured.get_mut(at)) {
            (*v, *f) = (value, arrived);
        }
    }

    /// Reserves room for the m plant inputs.
    pub(crate) fn reserve_inputs(&mut self, m: usize, bytes_total: u64) -> Result<()> {
        let total = m.saturating_mul(self.len);
        self.inputs = reserve(total, bytes_total)?;
        self.inputs.resize(total, 0.0);
        self.m = m;
        Ok(())
    }

    /// Reserves room for the laws' own signals.
    pub(crate) fn reserve_law_signals(&mut self, bytes_total: u64) -> Result<()> {
        let total = self.channels.len().saturating_mul(2).saturating_mul(self.len);
        self.law_signals = reserve(total, bytes_total)?;
        self.law_signals.resize(total, 0.0);
        Ok(())
    }

    /// The plant input at the sample about to be pushed (call before [`Self::push`]).
    #[inline(always)]
    pub(crate) fn push_inputs<const M: usize>(&mut self, u: &SVector<f64, M>) {
        if self.j >= self.len || self.m != M {
            return;
        }
        for i in 0..M {
            if let Some(slot) = self.inputs.get_mut(i * self.len + self.j) {
                *slot = u[i];
            }
        }
    }

    /// Channel `c`'s law signals at the sample about to be pushed (call before [`Self::push`]).
    #[inline(always)]
    pub(crate) fn push_law_signals(&mut self, c: usize, v: [f64; 2]) {
        if self.j >= self.len {
            return;
        }
        for (i, vi) in v.into_iter().enumerate() {
            if let Some(slot) = self.law_signals.get_mut((c * 2 + i) * self.len + self.j) {
                *slot = vi;
            }
        }
    }

    /// Reserves room for the channels' estimates of `nc` measured states.
    pub(crate) fn reserve_estimates(&mut self, nc: usize, bytes_total: u64) -> Result<()> {
        let total = nc.saturating_mul(self.channels.len()).saturating_mul(self.len);
        self.x_hat = reserve(total, bytes_total)?;
        self.x_hat.resize(total, 0.0);
        self.nc = nc;
        Ok(())
    }

    /// Channel `c`'s estimate at the sample about to be pushed (call before [`Self::push`]).
    #[inline(always)]
    pub(crate) fn push_estimate<const NC: usize>(&mut self, c: usize, x_hat: &SVector<f64, NC>) {
        if self.j >= self.len || self.nc != NC {
            return;
        }
        for i in 0..NC {
            if let Some(slot) = self.x_hat.get_mut((c * NC + i) * self.len + self.j) {
                *slot = x_hat[i];
            }
        }
    }

    /// Appends the sample at time t.
    #[inline(always)]
    pub(crate) fn push<const N: usize, const C: usize>(
        &mut self,
        t: f64,
        x: &SVector<f64, N>,
        s: &[Signals; C],
        yd: &[f64; C],
    ) {
        if self.j >= self.len {
            return;
        }
        self.t.push(t);
        for i in 0..N {
            self.x[i * self.len + self.j] = x[i];
        }
        for (rec, (s, yd)) in self.channels.iter_mut().zip(s.iter().zip(yd)) {
            let [y, y_ref, u, u_nominal, u_switch, sigma, k, u_command] = &mut rec.series;
            y.push(s.y);
            y_ref.push(*yd);
            u.push(s.u);
            u_nominal.push(s.u_nominal);
            u_switch.push(s.u_switch);
            sigma.push(s.sigma);
            k.push(s.k);
            u_command.push(s.u_command);
        }
        self.j += 1;
    }

    /// The finished trajectory: for several channels each signal is their series end to end.
    pub(crate) fn finish(mut self, n: usize, bytes_total: u64) -> Result<Trajectory> {
        // A run that ended early (a guided run whose mission is over) recorded j < len samples:
        // the rows of x and x_hat, laid out `len` apart, close up to `j` apart.
        if self.j < self.len {
            let (len, j) = (self.len, self.j);
            for (v, r) in [(&mut self.x, n), (&mut self.x_hat, self.nc * self.channels.len())] {
                for i in 0..r.min(v.len() / len.max(1)) {
                    v.copy_within(i * len..i * len + j, i * j);
                }
                v.truncate(r * j);
            }
            self.len = j;
        }
        let channels = self.channels.len();
        let mut series: [Vec<f64>; 8] = Default::default();
        let mut recs = self.channels.into_iter();
        if channels == 1 {
            if let Some(r) = recs.next() {
                series = r.series;
            }
        } else {
            for r in recs {
                for (dst, src) in series.iter_mut().zip(r.series) {
                    dst.try_reserve_exact(src.len())
                        .map_err(|_| Error::OutOfMemory { bytes: bytes_total, names: RecordFields::GENERAL })?;
                    dst.extend(src);
                }
            }
        }
        let [y, y_ref, u, u_nominal, u_switch, sigma, k, u_command] = series;
        let (nc, x_hat, m, inputs, law_signals) = (self.nc, self.x_hat, self.m, self.inputs, self.law_signals);
        let measurement_counts = self.meas_rows.iter().map(|r| r.1).collect();
        let (measurements, measured) = (self.measurements, self.measured);
        Ok(Trajectory {
            n,
            channels,
            t: self.t,
            x: self.x,
            y,
            y_ref,
            u,
            u_nominal,
            u_switch,
            sigma,
            k,
            u_command,
            nc,
            x_hat,
            measurement_counts,
            measurements,
            measured,
            m,
            inputs,
            law_signals,
        })
    }
}
