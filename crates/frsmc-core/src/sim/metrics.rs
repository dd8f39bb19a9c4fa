//! Performance metrics of a run, accumulated on the fly at every integration step (so they do
//! not depend on the recording's decimation and need no stored trajectory). Integrals use the
//! trapezoidal rule on the step grid. A run accumulates the metrics it was asked for
//! (`metrics.select`, every one by default): [`MetricSet`] is decided once, when the model is
//! built, and the accumulator skips the work of the others.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// Metrics of one run. Errors are `e = y - y_d`. (`Default`, all zeros: a run without a
/// channel, which meters nothing.)
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Metrics {
    /// Integral of |e|.
    pub iae: f64,
    /// Integral of e^2.
    pub ise: f64,
    /// max |e|.
    pub max_abs_error: f64,
    /// Peak excursion of y beyond the final reference y_d(t_final), in the direction of travel
    /// from y(0) (output units; 0 when y never passes it).
    pub overshoot: f64,
    /// Time after which |y - y_d(t_final)| stays within the settling band; infinite when the
    /// output is still outside the band at the end.
    pub settling_time: f64,
    /// e at t_final.
    pub final_error: f64,
    /// Integral of u^2.
    pub control_energy: f64,
    /// Sum over steps of |u_k - u_{k-1}| (chattering measure).
    pub total_variation: f64,
    /// max |u|.
    pub max_abs_u: f64,
    /// max |sigma|.
    pub max_abs_sigma: f64,
    /// Time during which an actuator limit was active.
    pub saturation_time: f64,
    /// Chattering index: the total variation of u per unit time (u units / s).
    pub chattering_index: f64,
    /// max |sigma| over the steps at which an actuator limit was active (0 when none was):
    /// how far the integral surface was pushed while the law could not act.
    pub max_abs_sigma_saturated: f64,
    /// Largest |actual actuator position| (input units, absolute): the plant's actuator state
    /// when it models one (the vehicle's fin angle after its servo, with the trim added
    /// back), else the applied input u.
    pub max_abs_fin: f64,
    /// Sum over steps of |changes| of that actual actuator position (input units): the fin
    /// travel.
    pub fin_total_variation: f64,
    /// y at t_final, absolute (the operating point's output added back for a plant written
    /// about a trim).
    pub final_value: f64,
    /// What a run that "worked" should not do, as a bit set (0: none): 1 the actuator limited
    /// for more than half the run, 2 the fuzzy gain ending at its upper clamp `k_max`, 4 the
    /// output still outside the settling band at the end.
    pub warning_flags: f64,
    /// Integral of |y - y_d(t_final)|: the error against where the output should end, the
    /// same for a shaped reference (FRSMC) and a set point held from the start (the baseline
    /// autopilot), so two autopilots on one manoeuvre compare on it.
    pub iae_final: f64,
    /// The fin's travel per second after settling: the total variation of the actual actuator
    /// position from `settling_time` to the end, over that time (input units / s); 0 when the
    /// output never settles or settles only at the end (the unsettled check speaks then). A
    /// settled loop whose fin keeps moving chatters.
    pub settled_fin_rate: f64,
}

/// [`Metrics::warning_flags`]: the actuator limited for more than half the run.
pub const WARN_SATURATED: u32 = 1;
/// [`Metrics::warning_flags`]: the fuzzy gain at its upper clamp at the end.
pub const WARN_GAIN_AT_CLAMP: u32 = 2;
/// [`Metrics::warning_flags`]: not settled at the end.
pub const WARN_UNSETTLED: u32 = 4;

/// A set of metrics, one bit per entry of [`Metrics::NAMES`] (bit i for `NAMES[i]`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MetricSet(u32);

// Bits of the metrics whose work is skipped when unselected, in the order of `Metrics::NAMES`.
const IAE: u32 = 1;
const ISE: u32 = 1 << 1;
const MAX_ABS_ERROR: u32 = 1 << 2;
const OVERSHOOT: u32 = 1 << 3;
const SETTLING_TIME: u32 = 1 << 4;
const CONTROL_ENERGY: u32 = 1 << 6;
const TOTAL_VARIATION: u32 = 1 << 7;
const MAX_ABS_U: u32 = 1 << 8;
const MAX_ABS_SIGMA: u32 = 1 << 9;
const SATURATION_TIME: u32 = 1 << 10;
const CHATTERING_INDEX: u32 = 1 << 11;
const MAX_ABS_SIGMA_SATURATED: u32 = 1 << 12;
const WARNING_FLAGS: u32 = 1 << 13;
const MAX_ABS_FIN: u32 = 1 << 14;
const FIN_TOTAL_VARIATION: u32 = 1 << 15;
const IAE_FINAL: u32 = 1 << 17;
const SETTLED_FIN_RATE: u32 = 1 << 18;

impl MetricSet {
    /// Every metric (the default).
    pub const ALL: MetricSet = MetricSet((1 << Metrics::NAMES.len()) - 1);

    /// The set named by `names` (the configuration's `metrics.select`; `None`: every metric).
    ///
    /// # Errors
    /// [`Error::Invalid`] naming `metrics.select[i]` for a name that is not a metric, with the
    /// valid names.
    pub fn from_names(names: Option<&[String]>) -> Result<MetricSet> {
        let Some(names) = names else { return Ok(MetricSet::ALL) };
        let mut bits = 0;
        for (i, name) in names.iter().enumerate() {
            match Metrics::NAMES.iter().position(|n| n == name) {
                Some(k) => bits |= 1 << k,
                None => {
                    return Err(Error::invalid(
                        format!("metrics.select[{i}]"),
                        format!("{name:?}"),
                        &format!("is not a metric; the metrics are {}", Metrics::NAMES.join(", ")),
                    ))
                }
            }
        }
        Ok(MetricSet(bits))
    }

    /// Whether metric `i` (of [`Metrics::NAMES`]) is in the set.
    #[must_use]
    pub fn contains(self, i: usize) -> bool {
        i < Metrics::NAMES.len() && self.0 & (1 << i) != 0
    }

    /// The names in the set, in the order of [`Metrics::NAMES`].
    pub fn names(self) -> impl Iterator<Item = &'static str> {
        Metrics::NAMES.iter().enumerate().filter(move |(i, _)| self.contains(*i)).map(|(_, n)| *n)
    }

    /// The metrics whose work the set needs: itself and what its members are computed from
    /// (the chattering index from the total variation, the settled fin rate from the fin travel
    /// and the settling time, the warnings from the saturation and the settling times).
    fn work(self) -> u32 {
        let mut w = self.0;
        if w & CHATTERING_INDEX != 0 {
            w |= TOTAL_VARIATION;
        }
        if w & SETTLED_FIN_RATE != 0 {
            w |= FIN_TOTAL_VARIATION | SETTLING_TIME;
        }
        if w & WARNING_FLAGS != 0 {
            w |= SATURATION_TIME | SETTLING_TIME;
        }
        w
    }
}

impl Default for MetricSet {
    fn default() -> Self {
        MetricSet::ALL
    }
}

impl Metrics {
    /// Metric names, in the order of [`Metrics::values`].
    pub const NAMES: [&'static str; 19] = [
        "iae",
        "ise",
        "max_abs_error",
        "overshoot",
        "settling_time",
        "final_error",
        "control_energy",
        "total_variation",
        "max_abs_u",
        "max_abs_sigma",
        "saturation_time",
        "chattering_index",
        "max_abs_sigma_saturated",
        "warning_flags",
        "max_abs_fin",
        "fin_total_variation",
        "final_value",
        "iae_final",
        "settled_fin_rate",
    ];

    /// Values in the order of [`Metrics::NAMES`].
    #[must_use]
    pub fn values(&self) -> [f64; 19] {
        [
            self.iae,
            self.ise,
            self.max_abs_error,
            self.overshoot,
            self.settling_time,
            self.final_error,
            self.control_energy,
            self.total_variation,
            self.max_abs_u,
            self.max_abs_sigma,
            self.saturation_time,
            self.chattering_index,
            self.max_abs_sigma_saturated,
            self.warning_flags,
            self.max_abs_fin,
            self.fin_total_variation,
            self.final_value,
            self.iae_final,
            self.settled_fin_rate,
        ]
    }
}

/// On-line accumulator: the one definition of every metric, for the FRSMC channels and the
/// baseline autopilot's alike.
#[derive(Debug, Clone)]
pub(crate) struct Accumulator {
    h: f64,
    /// Added to y for `final_value` (the operating point's output).
    y_offset: f64,
    r_final: f64,
    direction: f64,
    band: f64,
    first: bool,
    prev_abs_e: f64,
    prev_abs_ef: f64,
    prev_e2: f64,
    prev_u: f64,
    prev_fin: f64,
    last_outside: Option<f64>,
    /// The fin travel up to the grid point after the last one outside the band: the travel
    /// before `settling_time`.
    fin_tv_unsettled: f64,
    /// Whether the last grid point was outside the band.
    was_outside: bool,
    /// The metrics whose work is done ([`MetricSet::work`]); `all` when that is every one.
    work: u32,
    all: bool,
    m: Metrics,
}

impl Accumulator {
    /// An accumulator on a grid of step `h` for an output starting at `y0` and a final
    /// reference `r_final` (the settling band is `band_fraction` of the travel between them,
    /// or absolute without travel); `y_offset` makes y absolute for `final_value`.
    /// Only the work of `select` is done.
    pub(crate) fn new(h: f64, r_final: f64, y0: f64, band_fraction: f64, y_offset: f64, select: MetricSet) -> Self {
        let travel = r_final - y0;
        let band = if travel != 0.0 { band_fraction * travel.abs() } else { band_fraction };
        Accumulator {
            h,
            y_offset,
            r_final,
            direction: if travel >= 0.0 { 1.0 } else { -1.0 },
            band,
            first: true,
            prev_abs_e: 0.0,
            prev_abs_ef: 0.0,
            prev_e2: 0.0,
            prev_u: 0.0,
            prev_fin: 0.0,
            last_outside: None,
            fin_tv_unsettled: 0.0,
            was_outside: false,
            work: select.work(),
            all: select == MetricSet::ALL,
            m: Metrics {
                iae: 0.0,
                ise: 0.0,
                max_abs_error: 0.0,
                overshoot: 0.0,
                settling_time: 0.0,
                final_error: 0.0,
                control_energy: 0.0,
                total_variation: 0.0,
                max_abs_u: 0.0,
                max_abs_sigma: 0.0,
                saturation_time: 0.0,
                chattering_index: 0.0,
                max_abs_sigma_saturated: 0.0,
                warning_flags: 0.0,
                max_abs_fin: 0.0,
                fin_total_variation: 0.0,
                final_value: y0 + y_offset,
                iae_final: 0.0,
                settled_fin_rate: 0.0,
            },
        }
    }

    /// Adds the grid point at time t: output y, reference yd, applied input u (in force from
    /// t on), the actual actuator position `fin` (absolute), sigma, whether a limit changed u.
    // Always inlined: with its two monomorphised bodies, the inliner left it out of line in
    // the fat-LTO build of the paper loop (a call and the arguments spilled at every step).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn push(&mut self, t: f64, y: f64, yd: f64, u: f64, fin: f64, sigma: f64, limited: bool, last: bool) {
        // One predictable branch a step: the full set (the default) runs without a test per
        // metric.
        if self.all {
            self.push_as::<true>(t, y, yd, u, fin, sigma, limited, last);
        } else {
            self.push_as::<false>(t, y, yd, u, fin, sigma, limited, last);
        }
    }

    /// [`Accumulator::push`], with `ALL` saying that every metric's work is done.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn push_as<const ALL: bool>(
        &mut self,
        t: f64,
        y: f64,
        yd: f64,
        u: f64,
        fin: f64,
        sigma: f64,
        limited: bool,
        last: bool,
    ) {
        let w = self.work;
        let on = |bit: u32| ALL || w & bit != 0;
        let e = y - yd;
        let (ae, e2) = (e.abs(), e * e);
        let aef = (y - self.r_final).abs();
        let m = &mut self.m;
        if self.first {
            self.first = false;
        } else {
            let hh = 0.5 * self.h;
            if on(IAE) {
                m.iae += hh * (self.prev_abs_e + ae);
            }
            if on(IAE_FINAL) {
                m.iae_final += hh * (self.prev_abs_ef + aef);
            }
            if on(ISE) {
                m.ise += hh * (self.prev_e2 + e2);
            }
            if on(CONTROL_ENERGY) {
                m.control_energy += hh * (self.prev_u * self.prev_u + u * u);
            }
            if on(TOTAL_VARIATION) {
                m.total_variation += (u - self.prev_u).abs();
            }
            if on(FIN_TOTAL_VARIATION) {
                m.fin_total_variation += (fin - self.prev_fin).abs();
            }
        }
        if self.was_outside {
            // settling_time is the grid point after the last one outside: the travel from here
            // on is the settled travel.
            self.fin_tv_unsettled = m.fin_total_variation;
        }
        if limited {
            if !last && on(SATURATION_TIME) {
                m.saturation_time += self.h;
            }
            if on(MAX_ABS_SIGMA_SATURATED) {
                m.max_abs_sigma_saturated = m.max_abs_sigma_saturated.max(sigma.abs());
            }
        }
        self.prev_abs_e = ae;
        self.prev_abs_ef = aef;
        self.prev_e2 = e2;
        self.prev_u = u;
        self.prev_fin = fin;
        if on(MAX_ABS_FIN) {
            m.max_abs_fin = m.max_abs_fin.max(fin.abs());
        }
        if on(MAX_ABS_ERROR) {
            m.max_abs_error = m.max_abs_error.max(ae);
        }
        if on(MAX_ABS_U) {
            m.max_abs_u = m.max_abs_u.max(u.abs());
        }
        if on(MAX_ABS_SIGMA) {
            m.max_abs_sigma = m.max_abs_sigma.max(sigma.abs());
        }
        if on(OVERSHOOT) {
            m.overshoot = m.overshoot.max(self.direction * (y - self.r_final));
        }
        if on(SETTLING_TIME) {
            self.was_outside = (y - self.r_final).abs() > self.band;
            if self.was_outside {
                self.last_outside = Some(t);
            }
        }
        if last {
            m.final_error = e;
            m.final_value = y + self.y_offset;
        }
    }

    /// The metrics at the end; `gain_at_clamp` says whether the fuzzy gain ends at `k_max`.
    pub(crate) fn finish(mut self, t_final: f64, gain_at_clamp: bool) -> Metrics {
        let m = &mut self.m;
        m.settling_time = match self.last_outside {
            None => 0.0,
            Some(t) if t >= t_final => f64::INFINITY,
            Some(t) => t + self.h,
        };
        m.chattering_index = m.total_variation / t_final;
        let settled_for = t_final - m.settling_time;
        m.settled_fin_rate = if settled_for > 0.0 && m.settling_time.is_finite() {
            (m.fin_total_variation - self.fin_tv_unsettled) / settled_for
        } else {
            0.0
        };
        let mut flags = 0;
        if m.saturation_time > 0.5 * t_final {
            flags |= WARN_SATURATED;
        }
        if gain_at_clamp {
            flags |= WARN_GAIN_AT_CLAMP;
        }
        if m.settling_time.is_infinite() {
            flags |= WARN_UNSETTLED;
        }
        m.warning_flags = f64::from(flags);
        self.m
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn settled_fin_rate_counts_the_travel_from_the_settling_time_on() {
        // Output 0 -> 1 (band 2 %): outside at t = 0 and 1, settled from t = 2.
        let mut a = Accumulator::new(1.0, 1.0, 0.0, 0.02, 0.0, MetricSet::ALL);
        let points = [(0.0, 0.0, 0.0), (1.0, 0.5, 0.1), (2.0, 1.0, 0.3), (3.0, 1.0, 0.2), (4.0, 1.0, 0.25)];
        for (i, &(t, y, fin)) in points.iter().enumerate() {
            a.push(t, y, 1.0, fin, fin, 0.0, false, i + 1 == points.len());
        }
        let m = a.finish(4.0, false);
        assert_eq!(m.settling_time, 2.0);
        assert!((m.fin_total_variation - 0.45).abs() < 1e-15);
        // |0.2 - 0.3| + |0.25 - 0.2| over the 2 s from t = 2 to t = 4.
        assert!((m.settled_fin_rate - 0.075).abs() < 1e-15, "{}", m.settled_fin_rate);
    }

    /// An output with overshoot, saturation and a moving fin, pushed through an accumulator of
    /// `select`.
    fn run_of(select: MetricSet) -> Metrics {
        let mut a = Accumulator::new(0.5, 1.0, 0.0, 0.02, 0.25, select);
        for k in 0..40 {
            let t = 0.5 * f64::from(k);
            let y = 1.0 - (-0.3 * t).exp() * (1.1 * t).cos();
            let u = (0.7 * t).sin();
            a.push(t, y, 1.0 - (-t).exp(), u, 0.5 * u, y - 1.0, k % 3 == 0, k == 39);
        }
        a.finish(19.5, true)
    }

    #[test]
    fn a_selection_gives_its_metrics_the_full_sets_bits() {
        let all = run_of(MetricSet::ALL).values();
        for (i, name) in Metrics::NAMES.iter().enumerate() {
            let one = MetricSet::from_names(Some(&[(*name).to_string()])).unwrap();
            assert_eq!(one.names().collect::<Vec<_>>(), [*name]);
            let got = run_of(one).values();
            assert_eq!(got[i].to_bits(), all[i].to_bits(), "{name}");
        }
        // A metric computed from others is right with them left out.
        assert!(all[11] > 0.0 && all[13] > 0.0 && all[18] > 0.0, "{all:?}");
    }

    #[test]
    fn an_unknown_metric_names_the_setting_and_lists_the_metrics() {
        let names = ["iae".to_string(), "overshot".to_string()];
        let e = MetricSet::from_names(Some(&names)).unwrap_err();
        let msg = e.to_string();
        assert_eq!(e.field(), Some("metrics.select[1]"));
        assert!(msg.contains("\"overshot\"") && msg.contains("settled_fin_rate") && msg.contains("overshoot"), "{msg}");
        assert_eq!(MetricSet::from_names(None).unwrap(), MetricSet::ALL);
        assert_eq!(MetricSet::from_names(Some(&[])).unwrap().names().count(), 0);
    }

    #[test]
    fn an_unsettled_run_has_no_settled_fin_rate() {
        let mut a = Accumulator::new(1.0, 1.0, 0.0, 0.02, 0.0, MetricSet::ALL);
        a.push(0.0, 0.0, 1.0, 0.0, 0.0, 0.0, false, false);
        a.push(1.0, 0.5, 1.0, 0.1, 0.1, 0.0, false, true);
        let m = a.finish(1.0, false);
        assert!(m.settling_time.is_infinite());
        assert_eq!(m.settled_fin_rate, 0.0);
        assert_ne!(m.warning_flags, 0.0);
    }
}
