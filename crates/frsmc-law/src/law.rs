//! The FRSMC law of a channel (eqs. 11-13, 17, 18): the equivalent control on the nominal model
//! `(A_o, b)`, the switching part with its gain (fixed, the bound of eq. 13 or the fuzzy gain of
//! eq. 17) and switching function, on the channel's [`Surface`]; in one of three timings
//! ([`Timing`]): continuous (every RK4 stage), held (computed every T, zero-order hold) or
//! digital (docs/digital.md). The anti-windup of the surface's integral reads the [`Limits`].
//!
//! The numbers it multiplies by are derived and checked once by the simulator's configuration
//! checks (`frsmc-core`'s `model::frsmc_law`) or read from a controller file; this module only
//! evaluates.

use nalgebra::SVector;

use crate::limits::{limit, Limits, LimitsState, Span};
use crate::math::Elementary;
use crate::schedule::{Coefficients, Schedule};
use crate::signals::Signals;
use crate::surface::{Integral, Surface};
use crate::switching::{reaching_target, SwitchFn};
use crate::tuner::FuzzyTuner;

/// How the switching gain is computed inside the loop. (Kept unboxed: it is read in every
/// stage, and the fuzzy tuner's fixed-size tables are what make the variants unequal.)
#[derive(Debug, Clone, Copy, PartialEq)]
#[allow(clippy::large_enum_variant)]
pub enum Gain<const NC: usize> {
    Fixed(f64),
    Bound { alpha: SVector<f64, NC>, offset: f64 },
    Fuzzy { tuner: FuzzyTuner, k0: f64, k_min: f64, k_max: f64, dead_zone: f64 },
}

/// The digital law's coefficients, computed once (docs/digital.md): on the nominal model
/// discretised over T, `x_{k+1} = Phi x_k + Gamma u_k`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DigitalLaw<const NC: usize> {
    /// `(Phi - I)^T g`.
    pub g_phi_i: SVector<f64, NC>,
    /// `1 / (g^T Gamma)`.
    pub inv_g_gamma: f64,
    /// T.
    pub t: f64,
}

/// When the law is evaluated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Timing<const NC: usize> {
    /// At every RK4 stage.
    Continuous,
    /// Every T, eqs. (12)-(13) at the sample, held in between.
    Held,
    /// Every T, the digital law's coefficients.
    Digital(DigitalLaw<NC>),
}

/// The anti-windup in effect.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Windup {
    None,
    Conditional,
    /// `g^T b / (lambda T_t)`: the integral rate that removes the excess `u_cmd - u` from
    /// sigma's rate `g^T b u` within T_t.
    Back {
        gain: f64,
    },
}

/// A validated FRSMC law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrsmcLaw<const NC: usize> {
    pub surface: Surface<NC>,
    /// (g^T A_o)^T, for u_o.
    pub g_a_nominal: SVector<f64, NC>,
    /// 1 / (g^T b): eq. (13)'s `|g^T b|^-1 sgn(g^T b)` is the same number.
    pub inv_gb: f64,
    pub switching: SwitchFn,
    pub gain: Gain<NC>,
    pub timing: Timing<NC>,
    pub windup: Windup,
    /// `-lambda / (g^T b)`: the sign of the integral's pull on u (eqs. 12-13).
    pub windup_direction: f64,
    /// The digital law's coefficients at the measured speed (a gain schedule, issue 21);
    /// None: the one design.
    pub schedule: Option<Schedule<NC>>,
}

/// The parts of a law its timing does not change: the surface, the equivalent control's
/// coefficients, the gain and the switching function.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LawParts<const NC: usize> {
    pub surface: Surface<NC>,
    pub g_a_nominal: SVector<f64, NC>,
    pub inv_gb: f64,
    pub gain: Gain<NC>,
    pub switching: SwitchFn,
}

/// The law's state during a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrsmcState {
    /// The surface's integral.
    pub integral: Integral,
    /// The fuzzy gain in effect (eq. 17).
    pub k: f64,
    /// |sigma| at the previous sample, for DG.
    pub abs_sigma_prev: f64,
    /// The held signals of a sampled law.
    pub held: Option<Signals>,
    /// Under a one-sample delay: the signals computed at the last sample, applied from the next.
    pub computed: Option<Signals>,
}

impl<const NC: usize> FrsmcLaw<NC> {
    /// The law of its parts, its timing, anti-windup and schedule: the one constructor (the
    /// simulator's builder and the controller file's reader), which derives the anti-windup's
    /// direction `-lambda / (g^T b)`.
    #[must_use]
    pub fn new(parts: LawParts<NC>, timing: Timing<NC>, windup: Windup, schedule: Option<Schedule<NC>>) -> Self {
        let LawParts { surface, g_a_nominal, inv_gb, gain, switching } = parts;
        FrsmcLaw {
            windup_direction: -surface.lambda * inv_gb,
            surface,
            g_a_nominal,
            inv_gb,
            switching,
            gain,
            timing,
            windup,
            schedule,
        }
    }

    /// The law's state at the start of a run.
    #[must_use]
    pub fn start(&self) -> FrsmcState {
        let k = if let Gain::Fuzzy { k0, .. } = self.gain { k0 } else { 0.0 };
        FrsmcState { integral: Integral::default(), k, abs_sigma_prev: 0.0, held: None, computed: None }
    }

    /// Whether the law is computed at the samples and held in between.
    #[inline(always)]
    #[must_use]
    pub fn sampled(&self) -> bool {
        !matches!(self.timing, Timing::Continuous)
    }

    /// Whether the law is the digital one: it reads y_d at the samples only (eq. 5's integral
    /// advances at the samples, the command is held between them), so RK4's mid-step needs
    /// no y_d, and RK4 does not advance its integral.
    #[inline(always)]
    #[must_use]
    pub fn digital(&self) -> bool {
        matches!(self.timing, Timing::Digital(_))
    }

    /// Whether the fuzzy gain ended at its upper clamp.
    #[must_use]
    pub fn at_clamp(&self, st: &FrsmcState) -> bool {
        matches!(self.gain, Gain::Fuzzy { k_max, .. } if k_max > 0.0 && st.k >= k_max)
    }

    /// The sample: the fuzzy gain update of eq. (17) from G = |sigma(mT)|, DG = |sigma(mT)| -
    /// |sigma((m-1)T)|, and a sampled law's new value from the estimate `xe`. `first`: the
    /// run's (or the vehicle's) first sample, where eq. (17) has no previous |sigma|.
    /// `delay`: the sensor's one-sample computational delay. `speed`: the measured speed a
    /// scheduled law's coefficients are taken at (ignored without a schedule).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub fn sample<E: Elementary>(
        &self,
        st: &mut FrsmcState,
        limits: &Limits,
        lim: &LimitsState,
        xe: &SVector<f64, NC>,
        yd: (f64, f64),
        first: bool,
        delay: bool,
        speed: f64,
    ) {
        if self.digital() {
            st.integral.z += st.integral.pending;
        }
        let z = st.integral.z;
        let scheduled = self.schedule.as_ref().map(|s| s.at::<E>(speed));
        let sigma = match &scheduled {
            Some(c) => self.surface.sigma_with(&c.g, c.lambda, xe, z),
            None => self.surface.sigma(xe, z, yd.0),
        };
        if let Gain::Fuzzy { tuner, k_min, k_max, dead_zone, .. } = &self.gain {
            // Inside the dead zone eq. (17) is not applied (0: never, the paper's law).
            let hold = first || (lim.limited && self.holds_gain_when_limited());
            if !hold && sigma.abs() >= *dead_zone {
                let dk = tuner.delta_k(sigma.abs(), sigma.abs() - st.abs_sigma_prev);
                // f64::clamp's value for k_min <= k_max (checked by the builder), without its
                // panic on bounds read from a damaged file.
                st.k = limit(st.k + dk, *k_min, *k_max);
            }
            st.abs_sigma_prev = sigma.abs();
        }
        if self.sampled() {
            // The rate limit binds the sequence of commands, the last computed one the anchor.
            let anchor = st.computed.or(st.held).map(|s| s.u);
            let s = if let Timing::Digital(d) = &self.timing {
                let s = self.digital_law::<E>(d, scheduled.as_ref(), limits, xe, z, yd, st.k, anchor);
                st.integral.pending = d.t * self.integrand(s.y - yd.0, &s);
                s
            } else {
                self.law(limits, xe, z, yd.0, yd.1, st.k, anchor, Span::Sample)
            };
            st.held = if delay {
                // The computational delay: u computed at kT goes out at (k+1)T; nothing (u = 0)
                // goes out before the first result.
                Some(st.computed.replace(s).unwrap_or(Signals { k: st.k, ..Signals::default() }))
            } else {
                Some(s)
            };
        }
    }

    /// The signals at the grid point (RK4's first stage), from the measured states `xs`:
    /// these are what is recorded at t.
    #[inline(always)]
    #[must_use]
    pub fn grid(
        &self,
        st: &FrsmcState,
        limits: &Limits,
        lim: &LimitsState,
        xs: &SVector<f64, NC>,
        yd: (f64, f64),
    ) -> Signals {
        let z = st.integral.z;
        match st.held {
            // a scheduled law's sigma is the sample's (its g is the sample's speed's)
            Some(s) if self.sampled() && self.schedule.is_some() => Signals { y: self.surface.output(xs), ..s },
            Some(s) if self.sampled() => {
                Signals { y: self.surface.output(xs), sigma: self.surface.sigma(xs, z, yd.0), ..s }
            }
            _ => self.law(limits, xs, z, yd.0, yd.1, st.k, lim.anchor, Span::Step),
        }
    }

    /// The command at an RK4 stage inside the step and the integral's rate there: the held
    /// command of a sampled law, else the law at the stage's measured states `xm` and
    /// integral `z`, rate-limited about the grid point's command `u_grid`.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    #[must_use]
    pub fn stage(
        &self,
        st: &FrsmcState,
        limits: &Limits,
        xm: &SVector<f64, NC>,
        z: f64,
        r: (f64, f64),
        u_grid: f64,
        span: Span,
    ) -> (f64, f64) {
        let sj = match st.held {
            Some(s) if self.sampled() => s,
            _ => self.law(limits, xm, z, r.0, r.1, st.k, Some(u_grid), span),
        };
        let dz = if self.digital() { 0.0 } else { self.integrand(self.surface.output(xm) - r.0, &sj) };
        (sj.u, dz)
    }

    /// Whether an RK4 stage inside the step needs only u and the integral's rate at the stage's
    /// states, with nothing to decide: the continuous law on the integral surface, its gain
    /// not a function of the state (fixed or fuzzy), no actuator limit and no anti-windup.
    /// [`FrsmcLaw::stage_plain`] then gives [`FrsmcLaw::stage`]'s numbers without its branches
    /// on the timing, the held signals, the surface's kind, the limits and the anti-windup.
    /// Decided once a run (the paper's loop is this case).
    #[must_use]
    pub fn plain_stage(&self, limits: &Limits) -> bool {
        matches!(self.timing, Timing::Continuous)
            && !self.surface.classic
            && self.windup == Windup::None
            && limits.max_abs.is_none()
            && limits.rate.is_none()
            && !matches!(self.gain, Gain::Bound { .. })
    }

    /// The switching gain in force over a step of a law with a plain stage: the fixed gain,
    /// or the fuzzy gain held since the last sample (eq. 17). (Not the state-dependent bound
    /// of eq. 13, which [`FrsmcLaw::plain_stage`] excludes.)
    #[inline(always)]
    #[must_use]
    pub fn stage_gain(&self, st: &FrsmcState) -> f64 {
        if let Gain::Fixed(k) = self.gain {
            k
        } else {
            st.k
        }
    }

    /// The signals of a law with a plain stage ([`FrsmcLaw::plain_stage`]) at the measured
    /// states `xm` and integral `z` under the gain `k` ([`FrsmcLaw::stage_gain`]): eqs. (11),
    /// (12), (18) with the same operations in the same order as the general law, so the same
    /// bits as [`FrsmcLaw::grid`] of a continuous law (no limit: u is the demand), without its
    /// branches on the timing, the held signals, the surface's kind and the limits.
    #[inline(always)]
    #[must_use]
    pub fn plain(&self, xm: &SVector<f64, NC>, z: f64, yd: f64, k: f64) -> Signals {
        let sf = &self.surface;
        let y = sf.output(xm);
        let sigma = sf.g.dot(&(xm - sf.x0)) + sf.lambda * z;
        let u_nominal = -self.inv_gb * (self.g_a_nominal.dot(xm) + sf.lambda * (y - yd));
        let u_switch = -self.inv_gb * k * self.switching.eval(sigma);
        let u = u_nominal + u_switch;
        // (`u != u` is the general law's `u != u_cmd`: true only for NaN)
        #[allow(clippy::eq_op)]
        let limited = u != u;
        Signals { y, sigma, u, u_nominal, u_switch, k, limited, u_command: u }
    }

    /// [`FrsmcLaw::stage`] of a law with a plain stage: u ([`FrsmcLaw::plain`]) and the
    /// integrand `y - y_d` of eq. (5) (no anti-windup), with no [`Signals`] record built.
    #[inline(always)]
    #[must_use]
    pub fn stage_plain(&self, xm: &SVector<f64, NC>, z: f64, yd: f64, k: f64) -> (f64, f64) {
        let s = self.plain(xm, z, yd, k);
        (s.u, s.y - yd)
    }

    /// The integral's rate at the grid point (0 for the digital law, which adds it at the
    /// samples).
    #[inline(always)]
    #[must_use]
    pub fn grid_rate(&self, s: &Signals, yd: f64) -> f64 {
        if self.digital() {
            0.0
        } else {
            self.integrand(s.y - yd, s)
        }
    }

    /// The law `u = u_o + u_s` (eqs. 11-13, 18), then the actuator limits. `k_held` is the
    /// fuzzy gain in effect; the rate limit keeps u within `anchor +- max_rate * span`.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn law(
        &self,
        limits: &Limits,
        xs: &SVector<f64, NC>,
        z: f64,
        yd: f64,
        yd_dot: f64,
        k_held: f64,
        anchor: Option<f64>,
        span: Span,
    ) -> Signals {
        let sf = &self.surface;
        let y = sf.output(xs);
        let sigma = sf.sigma(xs, z, yd);
        // eq. (12) on the nominal model; the classic surface's equivalent control instead
        // cancels g^T A_o x and feeds forward (g^T c) dy_d/dt.
        let u_nominal = if sf.classic {
            -self.inv_gb * (self.g_a_nominal.dot(xs) - sf.gc * yd_dot)
        } else {
            -self.inv_gb * (self.g_a_nominal.dot(xs) + sf.lambda * (y - yd))
        };
        let k = self.k(xs, k_held);
        // eqs. (13)/(18): -|g^T b|^-1 k sgn(g^T b) s(sigma)
        let u_switch = -self.inv_gb * k * self.switching.eval(sigma);
        let u_cmd = u_nominal + u_switch;
        let u = limits.apply(u_cmd, anchor, span);
        Signals { y, sigma, u, u_nominal, u_switch, k, limited: u != u_cmd, u_command: u }
    }

    /// The switching gain in effect.
    #[inline(always)]
    fn k(&self, xs: &SVector<f64, NC>, k_held: f64) -> f64 {
        match &self.gain {
            Gain::Fixed(k) => *k,
            // eq. (13)
            Gain::Bound { alpha, offset } => alpha.dot(&xs.abs()) + offset,
            Gain::Fuzzy { .. } => k_held,
        }
    }

    /// The digital law at a sample (docs/digital.md): u_k such that the nominal sigma_{k+1} is
    /// the reaching law's target, then the actuator limits. `z` is the integral accumulated
    /// at the samples.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn digital_law<E: Elementary>(
        &self,
        d: &DigitalLaw<NC>,
        scheduled: Option<&Coefficients<NC>>,
        limits: &Limits,
        xs: &SVector<f64, NC>,
        z: f64,
        yd: (f64, f64),
        k_held: f64,
        anchor: Option<f64>,
    ) -> Signals {
        let sf = &self.surface;
        let y = sf.output(xs);
        // the schedule's coefficients at the sample's speed, or the one design's
        let (sigma, g_phi_i, lambda, inv_g_gamma) = match scheduled {
            Some(c) => (sf.sigma_with(&c.g, c.lambda, xs, z), c.g_phi_i, c.lambda, c.inv_g_gamma),
            None => (sf.sigma(xs, z, yd.0), d.g_phi_i, sf.lambda, d.inv_g_gamma),
        };
        // sigma_{k+1} - sigma_k without u: g^T (Phi - I) x_k plus the integral's increment
        // lambda T e_k (eq. 5), or the classic surface's -g^T c (y_d,{k+1} - y_d,k).
        let drift =
            if sf.classic { g_phi_i.dot(xs) - sf.gc * yd.1 * d.t } else { g_phi_i.dot(xs) + lambda * d.t * (y - yd.0) };
        let k = self.k(xs, k_held);
        let u_nominal = -inv_g_gamma * drift;
        let u_switch = inv_g_gamma * (reaching_target::<E>(sigma, k, d.t, self.switching) - sigma);
        let u_cmd = u_nominal + u_switch;
        let u = limits.apply(u_cmd, anchor, Span::Sample);
        Signals { y, sigma, u, u_nominal, u_switch, k, limited: u != u_cmd, u_command: u }
    }

    /// The integrand of eq. (5)'s integral, `e = y - y_d`, with the anti-windup: stopped
    /// while the actuator is limited and integrating would pull u further past the limit
    /// (conditional), or driven back by the excess `u_cmd - u` (back-calculation).
    #[inline(always)]
    fn integrand(&self, e: f64, s: &Signals) -> f64 {
        match self.windup {
            Windup::None => e,
            Windup::Conditional => {
                if s.limited && (s.u_cmd() - s.u) * self.windup_direction * e > 0.0 {
                    0.0
                } else {
                    e
                }
            }
            Windup::Back { gain } => e + gain * (s.u_cmd() - s.u),
        }
    }

    /// Whether the fuzzy gain is held while the actuator is limited (any anti-windup).
    #[inline(always)]
    fn holds_gain_when_limited(&self) -> bool {
        self.windup != Windup::None
    }
}
