//! One control channel: an FRSMC loop from NC measured plant states to one plant input. It
//! carries its nominal model `(A_o, b, c)` (eq. 12), its sliding function (eq. 5, or the
//! classic eq. 4) whose integral of the tracking error is the channel's own state, its gain
//! (fixed, the bound of eq. 13 or the fuzzy gain of eq. 17), its switching function and its
//! actuator limits. Everything the law multiplies by is computed and checked here, once.

use std::borrow::Cow;

use nalgebra::SVector;

use crate::config::{
    AntiWindup, Discretization, GainConfig, LawConfig, Reference, SurfaceConfig, SurfaceKind, Switching,
};
use crate::error::{finite, finite_vec, non_negative, positive, Error, Result};
use crate::model::digital::{reaching_target, zoh, DigitalLaw, ZOH_MAX_NORM};
use crate::model::sensor::Sensor;
use crate::model::{check_gb, check_square, vector, FuzzyTuner, MAX_LAW_GAIN};

/// Where the configuration of a channel sits, for error messages: the single loop's fields
/// (`surface.g`, `plant.a_nominal`) or the general form's (`channels[1].surface.g`).
#[derive(Debug, Clone)]
pub(crate) struct ChannelNames {
    pub nominal_a: String,
    pub nominal_b: String,
    pub nominal_c: String,
    pub states: String,
    pub input: String,
    pub surface: String,
    pub law: String,
    pub reference: String,
}

impl ChannelNames {
    /// The single-loop schema's names (the nominal model is the plant's `a_nominal` or `a`).
    pub(crate) fn single_loop(has_nominal: bool) -> Self {
        ChannelNames {
            nominal_a: if has_nominal { "plant.a_nominal" } else { "plant.a" }.into(),
            nominal_b: "plant.b".into(),
            nominal_c: "plant.c".into(),
            states: "plant.a".into(),
            input: "plant.b".into(),
            surface: "surface".into(),
            law: "law".into(),
            reference: "reference".into(),
        }
    }

    /// The general form's names for `channels[i]`.
    pub(crate) fn channel(i: usize) -> Self {
        let p = format!("channels[{i}]");
        ChannelNames {
            nominal_a: format!("{p}.nominal.a"),
            nominal_b: format!("{p}.nominal.b"),
            nominal_c: format!("{p}.nominal.c"),
            states: format!("{p}.states"),
            input: format!("{p}.input"),
            surface: format!("{p}.surface"),
            law: format!("{p}.law"),
            reference: format!("{p}.reference"),
        }
    }
}

/// A channel's configuration, borrowed from either form.
pub(crate) struct ChannelSpec<'a, 's> {
    pub input: usize,
    pub states: &'s [usize],
    pub a: &'a [Vec<f64>],
    pub b: &'a [f64],
    pub c: &'a [f64],
    pub surface: &'a SurfaceConfig,
    pub law: &'a LawConfig,
    pub reference: &'a Reference,
    pub names: ChannelNames,
}

/// How the switching gain is computed inside the loop. (Kept unboxed: it is read in every
/// stage, and the fuzzy tuner's fixed-size tables are what make the variants unequal.)
#[derive(Debug, Clone, Copy)]
#[allow(clippy::large_enum_variant)]
pub(crate) enum Gain<const NC: usize> {
    Fixed(f64),
    Bound { alpha: SVector<f64, NC>, offset: f64 },
    Fuzzy { tuner: FuzzyTuner, k0: f64, k_min: f64, k_max: f64, dead_zone: f64 },
}

/// `s(sigma)`: sgn or sat(sigma / Phi), with 1/Phi precomputed.
#[derive(Debug, Clone, Copy)]
pub(crate) enum SwitchFn {
    Sign,
    Sat { inv_phi: f64 },
}

impl SwitchFn {
    #[inline(always)]
    pub(crate) fn eval(self, sigma: f64) -> f64 {
        match self {
            SwitchFn::Sign => {
                if sigma > 0.0 {
                    1.0
                } else if sigma < 0.0 {
                    -1.0
                } else {
                    0.0
                }
            }
            SwitchFn::Sat { inv_phi } => (sigma * inv_phi).clamp(-1.0, 1.0),
        }
    }
}

/// The span a rate limit covers: a grid step h, half a step (RK4's middle stages) or a
/// sample period T (the sampled-data mode).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Span {
    Step,
    Half,
    Sample,
}

/// `max_rate * span` for each span, computed once.
#[derive(Debug, Clone, Copy)]
struct RateSteps {
    step: f64,
    half: f64,
    sample: f64,
}

/// The anti-windup in effect, resolved from the configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Windup {
    None,
    Conditional,
    /// `g^T b / (lambda T_t)`: the integral rate that removes the excess `u_cmd - u` from
    /// sigma's rate `g^T b u` within T_t.
    Back {
        gain: f64,
    },
}

/// Signals of one law evaluation.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Signals {
    pub y: f64,
    pub sigma: f64,
    pub u: f64,
    pub u_nominal: f64,
    pub u_switch: f64,
    pub k: f64,
    pub limited: bool,
    /// The command sent to the actuator (after its magnitude and rate limits, before its
    /// servo lag); `u` is what the actuator applies, the same number without a lag.
    pub u_command: f64,
}

impl Signals {
    /// The law's demand before the actuator limits.
    #[inline(always)]
    pub(crate) fn u_cmd(&self) -> f64 {
        self.u_nominal + self.u_switch
    }
}

impl Signals {
    /// The first non-finite signal, by name, if any.
    #[inline(always)]
    pub(crate) fn non_finite(&self) -> Option<(&'static str, f64)> {
        // 0 x is 0 for a finite x and NaN otherwise: one NaN test for all six signals.
        let probe = self.u * 0.0
            + self.u_nominal * 0.0
            + self.u_switch * 0.0
            + self.sigma * 0.0
            + self.k * 0.0
            + self.y * 0.0
            + self.u_command * 0.0;
        if !probe.is_nan() {
            return None;
        }
        self.first_non_finite()
    }

    #[cold]
    #[inline(never)]
    fn first_non_finite(&self) -> Option<(&'static str, f64)> {
        [
            ("u", self.u),
            ("u_nominal", self.u_nominal),
            ("u_switch", self.u_switch),
            ("sigma", self.sigma),
            ("k", self.k),
            ("y", self.y),
            ("u_command", self.u_command),
        ]
        .into_iter()
        .find(|(_, v)| !v.is_finite())
    }
}

/// `u` kept within `[lo, hi]`. Unlike `f64::clamp` it cannot panic: a NaN bound lets `u`
/// through (and a non-finite `u` is then reported as divergence).
#[inline(always)]
fn limit(u: f64, lo: f64, hi: f64) -> f64 {
    if u < lo {
        lo
    } else if u > hi {
        hi
    } else {
        u
    }
}

/// A validated channel in fixed-size form.
#[derive(Debug, Clone)]
pub(crate) struct Channel<'a, const NC: usize> {
    /// The plant input it drives.
    pub input: usize,
    /// The plant states it measures, in its nominal model's order.
    pub states: [usize; NC],
    /// Whether `states` is `0..NC` (the single loop): measuring is then a plain copy the
    /// compiler can keep in registers.
    identity: bool,
    c: SVector<f64, NC>,
    g: SVector<f64, NC>,
    /// (g^T A_o)^T, for u_o.
    g_a_nominal: SVector<f64, NC>,
    /// 1 / (g^T b): eq. (13)'s `|g^T b|^-1 sgn(g^T b)` is the same number.
    inv_gb: f64,
    /// g^T c, the classic surface's weight on y_d.
    gc: f64,
    lambda: f64,
    pub classic: bool,
    /// The measured part of the initial state (eq. 5 is zero there).
    x0: SVector<f64, NC>,
    switching: SwitchFn,
    pub gain: Gain<NC>,
    max_abs: Option<f64>,
    max_rate: Option<f64>,
    rate: Option<RateSteps>,
    pub sampled: bool,
    pub sample_time: f64,
    pub steps_per_sample: usize,
    pub reference: Cow<'a, Reference>,
    names: ChannelNames,
    /// The digital law's coefficients (`sampled` with `discretization = "digital"`).
    pub digital: Option<DigitalLaw<NC>>,
    pub windup: Windup,
    /// `-lambda / (g^T b)`: the sign of the integral's pull on u (eqs. 12-13).
    windup_direction: f64,
    /// `1 / lag` of the actuator's first-order servo, when it has one.
    pub inv_lag: Option<f64>,
    /// The sensors of a sampled law (noise, quantisation, delay), when any is on.
    pub sensor: Option<Sensor<NC>>,
}

impl<'a, const NC: usize> Channel<'a, NC> {
    /// Checks a channel against a plant of n states and m inputs and builds it: nominal model,
    /// then surface, law and reference, in that order.
    pub(crate) fn try_new(spec: &ChannelSpec<'a, '_>, n: usize, m: usize) -> Result<Self> {
        let names = &spec.names;
        if spec.input >= m {
            return Err(Error::invalid(&names.input, spec.input, &format!("must be a plant input index in 0..{m}")));
        }
        if spec.states.len() != NC {
            return Err(Error::shape(&names.states, format!("length {NC}"), format!("length {}", spec.states.len())));
        }
        let mut states = [0usize; NC];
        for (i, &s) in spec.states.iter().enumerate() {
            if s >= n || spec.states[..i].contains(&s) {
                return Err(Error::invalid(
                    format!("{}[{i}]", names.states),
                    s,
                    &format!("must be a state index in 0..{n}, each once"),
                ));
            }
            states[i] = s;
        }
        check_square(&names.nominal_a, spec.a, NC)?;
        finite_vec(&names.nominal_b, spec.b, NC)?;
        finite_vec(&names.nominal_c, spec.c, NC)?;

        let s = spec.surface;
        let sf = &names.surface;
        finite_vec(&format!("{sf}.g"), &s.g, NC)?;
        finite(&format!("{sf}.lambda"), s.lambda)?;
        if s.kind == SurfaceKind::Classic && s.lambda != 0.0 {
            return Err(Error::invalid(format!("{sf}.lambda"), s.lambda, "must be 0 for the classic surface (eq. 4)"));
        }
        check_gb(&format!("{sf}.g"), &s.g, spec.b)?;
        let g = vector::<NC>(&s.g);
        let b = vector::<NC>(spec.b);
        let gb = g.dot(&b);
        // eq. (12)-(13): u_o = -(g^T A_o x + lambda (y - y_d)) / (g^T b), u_s = -k s(sigma) / (g^T b).
        // Coefficients beyond MAX_LAW_GAIN are a badly scaled b or g (wrong units): u would
        // overflow (u^2 in the metrics first) while b u stays moderate.
        let ao = nalgebra::SMatrix::<f64, NC, NC>::from_fn(|i, j| spec.a[i][j]);
        let g_a_nominal = ao.transpose() * g;
        let inv_gb = 1.0 / gb;
        let coefficients = g_a_nominal.iter().map(|v| v * inv_gb).chain([s.lambda * inv_gb, inv_gb]);
        let worst = coefficients.fold(0.0f64, |w, v| if v.is_nan() || w.is_nan() { f64::NAN } else { w.max(v.abs()) });
        if worst.is_nan() || worst > MAX_LAW_GAIN {
            return Err(Error::invalid(
                format!("{sf}.g"),
                format!("{:?} (g^T b = {gb:e})", s.g),
                &format!(
                    "the control law's coefficients (g^T A_o, lambda and 1 over g^T b) reach {worst:e}, more \
                     than {MAX_LAW_GAIN:e}: b or g is badly scaled"
                ),
            ));
        }

        let law = spec.law;
        let lf = &names.law;
        let gain = match &law.gain {
            GainConfig::Fixed { k } => {
                non_negative(&format!("{lf}.gain.k"), *k)?;
                switching_coefficient(&format!("{lf}.gain.k"), *k, inv_gb)?;
                Gain::Fixed(*k)
            }
            GainConfig::Bound { alpha, alpha_w, alpha_0 } => {
                finite_vec(&format!("{lf}.gain.alpha"), alpha, NC)?;
                for (i, a) in alpha.iter().enumerate() {
                    non_negative(&format!("{lf}.gain.alpha[{i}]"), *a)?;
                }
                non_negative(&format!("{lf}.gain.alpha_w"), *alpha_w)?;
                non_negative(&format!("{lf}.gain.alpha_0"), *alpha_0)?;
                // eq. (13)'s constant part; its sum must exist before any state enters it.
                let offset = alpha_w + alpha_0;
                if !offset.is_finite() {
                    return Err(Error::invalid(
                        format!("{lf}.gain.alpha_0"),
                        alpha_0,
                        &format!("alpha_w + alpha_0 overflows (alpha_w = {alpha_w:e})"),
                    ));
                }
                switching_coefficient(&format!("{lf}.gain.alpha_0"), offset, inv_gb)?;
                Gain::Bound { alpha: vector::<NC>(alpha), offset }
            }
            GainConfig::Fuzzy { tuner, k0, k_min, k_max, dead_zone } => {
                let tuner = FuzzyTuner::with_prefix(tuner, &format!("{lf}.gain.tuner"))?;
                non_negative(&format!("{lf}.gain.k_min"), *k_min)?;
                finite(&format!("{lf}.gain.k_max"), *k_max)?;
                if k_max < k_min {
                    return Err(Error::invalid(
                        format!("{lf}.gain.k_max"),
                        k_max,
                        &format!("must be >= {lf}.gain.k_min = {k_min}"),
                    ));
                }
                finite(&format!("{lf}.gain.k0"), *k0)?;
                if k0 < k_min || k0 > k_max {
                    return Err(Error::invalid(
                        format!("{lf}.gain.k0"),
                        k0,
                        &format!("must lie in [k_min, k_max] = [{k_min}, {k_max}]"),
                    ));
                }
                switching_coefficient(&format!("{lf}.gain.k_max"), *k_max, inv_gb)?;
                non_negative(&format!("{lf}.gain.dead_zone"), *dead_zone)?;
                Gain::Fuzzy { tuner, k0: *k0, k_min: *k_min, k_max: *k_max, dead_zone: *dead_zone }
            }
        };
        let switching = match law.switching {
            Switching::Sign => SwitchFn::Sign,
            Switching::Saturation { boundary_layer } => {
                let field = format!("{lf}.switching.boundary_layer");
                positive(&field, boundary_layer)?;
                let inv_phi = 1.0 / boundary_layer;
                if !inv_phi.is_finite() {
                    return Err(Error::invalid(
                        field,
                        format!("{boundary_layer:e}"),
                        "is too small (1 / boundary_layer overflows)",
                    ));
                }
                SwitchFn::Sat { inv_phi }
            }
        };
        positive(&format!("{lf}.sample_time"), law.sample_time)?;
        if let Some(m) = law.actuator.max_abs {
            positive(&format!("{lf}.actuator.max_abs"), m)?;
        }
        if let Some(r) = law.actuator.max_rate {
            positive(&format!("{lf}.actuator.max_rate"), r)?;
        }
        let inv_lag = match law.actuator.lag {
            Some(lag) => {
                let field = format!("{lf}.actuator.lag");
                positive(&field, lag)?;
                let inv = 1.0 / lag;
                if !inv.is_finite() {
                    return Err(Error::invalid(field, format!("{lag:e}"), "is too small (1 / lag overflows)"));
                }
                Some(inv)
            }
            None => None,
        };
        let sensor = Sensor::<NC>::try_new(&law.sensor, lf, law.sampled)?;
        let reference = spec.reference.for_run(&names.reference)?;

        let classic = s.kind == SurfaceKind::Classic;
        let digital = if law.sampled && law.discretization == Discretization::Digital {
            let (phi, gamma) = zoh(&ao, &b, law.sample_time).map_err(|norm| {
                Error::invalid(
                    format!("{lf}.sample_time"),
                    law.sample_time,
                    &format!(
                        "the digital law's zero-order hold e^(A_o T) overflows: the 1-norm of [A_o b] T is {norm:e}, \
                         beyond {ZOH_MAX_NORM}; choose a shorter T or discretization = \"held\""
                    ),
                )
            })?;
            let g_gamma = g.dot(&gamma);
            let scale: f64 = s.g.iter().map(|v| v.abs()).sum::<f64>() * spec.b.iter().map(|v| v.abs()).sum::<f64>();
            let inv_g_gamma = 1.0 / g_gamma;
            let g_phi_i = (phi - nalgebra::SMatrix::<f64, NC, NC>::identity()).transpose() * g;
            if !(inv_g_gamma.is_finite() && g_phi_i.iter().all(|v| v.is_finite()))
                || g_gamma.abs() <= 1e-12 * scale * law.sample_time
            {
                return Err(Error::invalid(
                    format!("{lf}.sample_time"),
                    law.sample_time,
                    &format!("the digital law needs g^T Gamma != 0 over T (got {g_gamma:e}); choose another T or discretization = \"held\""),
                ));
            }
            Some(DigitalLaw { g_phi_i, inv_g_gamma, t: law.sample_time })
        } else {
            None
        };
        let limited = law.actuator.max_abs.is_some() || law.actuator.max_rate.is_some();
        // The default that works in each law (docs/digital.md, measured): back-calculation in
        // the continuous law (conditional integration there switches the fin between its
        // stops), conditional integration in the digital law (back-calculation there
        // overshoots).
        let chosen = law.anti_windup.unwrap_or(match (limited, digital.is_some()) {
            (false, _) => AntiWindup::None,
            (true, false) => AntiWindup::BackCalculation,
            (true, true) => AntiWindup::Conditional,
        });
        let windup = match chosen {
            // The classic surface carries no integral to wind up.
            _ if classic || s.lambda == 0.0 => Windup::None,
            AntiWindup::None => Windup::None,
            AntiWindup::Conditional => Windup::Conditional,
            AntiWindup::BackCalculation => {
                let tracking_time = law.tracking_time;
                let field = format!("{lf}.tracking_time");
                positive(&field, tracking_time)?;
                let gain = gb / (s.lambda * tracking_time);
                if !gain.is_finite() {
                    return Err(Error::invalid(
                        field,
                        format!("{tracking_time:e}"),
                        "is too small (g^T b / (lambda T_t) overflows)",
                    ));
                }
                Windup::Back { gain }
            }
        };

        Ok(Channel {
            input: spec.input,
            states,
            identity: states.iter().enumerate().all(|(i, &s)| i == s),
            c: vector::<NC>(spec.c),
            g,
            g_a_nominal,
            inv_gb,
            gc: g.dot(&vector::<NC>(spec.c)),
            lambda: s.lambda,
            classic,
            x0: SVector::zeros(),
            switching,
            gain,
            max_abs: law.actuator.max_abs,
            max_rate: law.actuator.max_rate,
            rate: None,
            sampled: law.sampled,
            sample_time: law.sample_time,
            steps_per_sample: 1,
            reference,
            names: names.clone(),
            digital,
            windup,
            windup_direction: -s.lambda * inv_gb,
            inv_lag,
            sensor,
        })
    }

    /// Ties the channel to the integration step h: its sample period in steps, and the rate
    /// limit's products `max_rate * span`, each checked finite.
    pub(crate) fn bind_step(&mut self, h: f64, ratio: fn(f64, f64) -> Option<usize>) -> Result<()> {
        let field = format!("{}.sample_time", self.names.law);
        self.steps_per_sample = ratio(self.sample_time, h).ok_or_else(|| {
            Error::invalid(&field, self.sample_time, &format!("must be a whole multiple (>= 1) of solver.dt = {h}"))
        })?;
        if let Some(r) = self.max_rate {
            let rate = RateSteps { step: r * h, half: r * (0.5 * h), sample: r * self.sample_time };
            if !(rate.step.is_finite() && rate.half.is_finite() && rate.sample.is_finite()) {
                return Err(Error::invalid(
                    format!("{}.actuator.max_rate", self.names.law),
                    format!("{r:e}"),
                    &format!("max_rate * {field} = {:e} overflows", rate.sample),
                ));
            }
            self.rate = Some(rate);
        }
        Ok(())
    }

    /// Records the measured part of the plant's initial state, where eq. (5) is zero.
    pub(crate) fn set_start<const N: usize>(&mut self, x0: &SVector<f64, N>) {
        self.x0 = self.measure::<N, false>(x0);
    }

    /// Whether an actuator rate limit applies.
    #[inline(always)]
    pub(crate) fn rate_limited(&self) -> bool {
        self.rate.is_some()
    }

    /// The measured states, in the nominal model's order. `ID` says that every channel of the run measures `0..NC` (decided once per run, so that
    /// the single loop's measuring is a plain copy with no branch).
    #[inline(always)]
    pub(crate) fn measure<const N: usize, const ID: bool>(&self, x: &SVector<f64, N>) -> SVector<f64, NC> {
        if ID {
            SVector::from_fn(|i, _| x[i])
        } else {
            SVector::from_fn(|i, _| x[self.states[i]])
        }
    }

    /// Whether the channel measures `0..NC` in order.
    pub(crate) fn is_identity(&self) -> bool {
        self.identity
    }

    /// The output y = c^T x_measured.
    #[inline(always)]
    pub(crate) fn output(&self, xs: &SVector<f64, NC>) -> f64 {
        self.c.dot(xs)
    }

    /// y_d(t) and, for the classic surface's feed-forward only, dy_d/dt(t), for times read in
    /// increasing order from `cursor` (the run's own).
    #[inline(always)]
    pub(crate) fn reference_at(&self, t: f64, cursor: &mut usize) -> (f64, f64) {
        if self.classic {
            self.reference.eval_from(t, cursor)
        } else {
            (self.reference.value_from(t, cursor), 0.0)
        }
    }

    /// Whether the law reads y_d at the samples only: the digital law (eq. 5's integral
    /// advances at the samples, the command is held between them), so RK4's mid-step needs
    /// no y_d.
    #[inline(always)]
    pub(crate) fn reads_at_samples_only(&self) -> bool {
        self.sampled && self.digital.is_some()
    }

    /// Sliding function: eq. (5) with the channel's integral state `z`, or the classic eq. (4)
    /// in tracking form.
    #[inline(always)]
    pub(crate) fn sigma(&self, xs: &SVector<f64, NC>, z: f64, yd: f64) -> f64 {
        if self.classic {
            self.g.dot(xs) - self.gc * yd
        } else {
            self.g.dot(&(xs - self.x0)) + self.lambda * z
        }
    }

    /// The law `u = u_o + u_s` (eqs. 11-13, 18), then the actuator limits. `k_held` is the
    /// fuzzy gain in effect; the rate limit keeps u within `anchor +- max_rate * span`.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn law(
        &self,
        xs: &SVector<f64, NC>,
        z: f64,
        yd: f64,
        yd_dot: f64,
        k_held: f64,
        anchor: Option<f64>,
        span: Span,
    ) -> Signals {
        let y = self.c.dot(xs);
        let sigma = self.sigma(xs, z, yd);
        // eq. (12) on the nominal model; the classic surface's equivalent control instead
        // cancels g^T A_o x and feeds forward (g^T c) dy_d/dt.
        let u_nominal = if self.classic {
            -self.inv_gb * (self.g_a_nominal.dot(xs) - self.gc * yd_dot)
        } else {
            -self.inv_gb * (self.g_a_nominal.dot(xs) + self.lambda * (y - yd))
        };
        let k = match &self.gain {
            Gain::Fixed(k) => *k,
            // eq. (13)
            Gain::Bound { alpha, offset } => alpha.dot(&xs.abs()) + offset,
            Gain::Fuzzy { .. } => k_held,
        };
        // eqs. (13)/(18): -|g^T b|^-1 k sgn(g^T b) s(sigma)
        let u_switch = -self.inv_gb * k * self.switching.eval(sigma);
        let u_cmd = u_nominal + u_switch;
        let mut u = u_cmd;
        if let (Some(r), Some(a)) = (self.rate, anchor) {
            let d = match span {
                Span::Step => r.step,
                Span::Half => r.half,
                Span::Sample => r.sample,
            };
            u = limit(u, a - d, a + d);
        }
        if let Some(m) = self.max_abs {
            u = limit(u, -m, m);
        }
        Signals { y, sigma, u, u_nominal, u_switch, k, limited: u != u_cmd, u_command: u }
    }
}

impl<const NC: usize> Channel<'_, NC> {
    /// The integrand of eq. (5)'s integral, `e = y - y_d`, with the anti-windup: stopped
    /// while the actuator is limited and integrating would pull u further past the limit
    /// (conditional), or driven back by the excess `u_cmd - u` (back-calculation).
    #[inline(always)]
    pub(crate) fn integrand(&self, e: f64, s: &Signals) -> f64 {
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
    pub(crate) fn holds_gain_when_limited(&self) -> bool {
        self.windup != Windup::None
    }

    /// The digital law at a sample (module [`crate::model::digital`]): u_k such that the
    /// nominal sigma_{k+1} is the reaching law's target, then the actuator limits. `z` is the
    /// integral accumulated at the samples.
    #[inline]
    pub(crate) fn digital_law(
        &self,
        d: &DigitalLaw<NC>,
        xs: &SVector<f64, NC>,
        z: f64,
        yd: (f64, f64),
        k_held: f64,
        anchor: Option<f64>,
    ) -> Signals {
        let y = self.c.dot(xs);
        let sigma = self.sigma(xs, z, yd.0);
        // sigma_{k+1} - sigma_k without u: g^T (Phi - I) x_k plus the integral's increment
        // lambda T e_k (eq. 5), or the classic surface's -g^T c (y_d,{k+1} - y_d,k).
        let drift = if self.classic {
            d.g_phi_i.dot(xs) - self.gc * yd.1 * d.t
        } else {
            d.g_phi_i.dot(xs) + self.lambda * d.t * (y - yd.0)
        };
        let k = match &self.gain {
            Gain::Fixed(k) => *k,
            Gain::Bound { alpha, offset } => alpha.dot(&xs.abs()) + offset,
            Gain::Fuzzy { .. } => k_held,
        };
        let u_nominal = -d.inv_g_gamma * drift;
        let u_switch = d.inv_g_gamma * (reaching_target(sigma, k, d.t, self.switching) - sigma);
        let u_cmd = u_nominal + u_switch;
        let mut u = u_cmd;
        if let (Some(r), Some(a)) = (self.rate, anchor) {
            u = limit(u, a - r.sample, a + r.sample);
        }
        if let Some(m) = self.max_abs {
            u = limit(u, -m, m);
        }
        Signals { y, sigma, u, u_nominal, u_switch, k, limited: u != u_cmd, u_command: u }
    }
}

/// Checks that the switching part's coefficient `k / (g^T b)` exists for the largest gain the
/// law can use (`field` names the gain).
fn switching_coefficient(field: &str, k: f64, inv_gb: f64) -> Result<()> {
    if (k * inv_gb).is_finite() {
        Ok(())
    } else {
        Err(Error::invalid(
            field,
            format!("{k:e}"),
            &format!("k / (g^T b) = {k:e} * {inv_gb:e} overflows: the switching part of u would be infinite"),
        ))
    }
}
