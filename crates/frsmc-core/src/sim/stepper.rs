//! The closed-loop simulator: plant, sliding function, law and tuner stepped by RK4, recorded
//! into buffers allocated once. The order n is a const generic, so every vector in the hot loop
//! is a fixed-size nalgebra type on the stack; [`simulate`] dispatches on n at run time.

use nalgebra::SVector;

use crate::config::{RunPlan, SimConfig};
use crate::disturbance::Disturbance;
use crate::error::{Error, Result};
use crate::integrator::{rk4_step, Deriv, StageAt};
use crate::law::{GainConfig, SwitchFn};
use crate::metrics::{Accumulator, Metrics};
use crate::plant::{matrix, vector};
use crate::reference::Reference;
use crate::surface::SurfaceKind;
use crate::tuner::FuzzyTuner;

/// The recorded time series of a run, signals by time. `x` is row-major `(n, len)`:
/// `x[i * len + j]` is state i at sample j.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trajectory {
    /// Plant order n.
    pub n: usize,
    /// Times (s).
    pub t: Vec<f64>,
    /// States, `(n, len)` row-major.
    pub x: Vec<f64>,
    /// Output y = c^T x.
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
}

impl Trajectory {
    fn with_capacity(n: usize, len: usize) -> Self {
        let v = || Vec::with_capacity(len);
        Trajectory {
            n,
            t: v(),
            x: vec![0.0; n * len],
            y: v(),
            y_ref: v(),
            u: v(),
            u_nominal: v(),
            u_switch: v(),
            sigma: v(),
            k: v(),
        }
    }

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
}

/// What a run returns.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutput {
    /// The metrics, always.
    pub metrics: Metrics,
    /// The time series, when `record.trajectory` is set.
    pub trajectory: Option<Trajectory>,
    /// Integration steps taken.
    pub steps: usize,
}

/// How the switching gain is computed inside the loop. (Kept unboxed: it is read in every
/// stage, and the fuzzy tuner's fixed-size tables are what make the variants unequal.)
#[derive(Debug, Clone, Copy)]
#[allow(clippy::large_enum_variant)]
enum Gain<const N: usize> {
    Fixed(f64),
    Bound { alpha: SVector<f64, N>, offset: f64 },
    Fuzzy { tuner: FuzzyTuner, k0: f64, k_min: f64, k_max: f64 },
}

/// Signals of one law evaluation.
#[derive(Debug, Clone, Copy)]
struct Signals {
    y: f64,
    sigma: f64,
    u: f64,
    u_nominal: f64,
    u_switch: f64,
    k: f64,
    limited: bool,
}

/// A validated configuration in fixed-size form.
struct Model<'a, const N: usize> {
    a: nalgebra::SMatrix<f64, N, N>,
    b: SVector<f64, N>,
    c: SVector<f64, N>,
    g: SVector<f64, N>,
    /// (g^T A_o)^T, for u_o.
    g_a_nominal: SVector<f64, N>,
    /// 1 / (g^T b): eq. (13)'s `|g^T b|^-1 sgn(g^T b)` is the same number.
    inv_gb: f64,
    /// g^T c, the classic surface's weight on y_d.
    gc: f64,
    lambda: f64,
    classic: bool,
    x0: SVector<f64, N>,
    switching: SwitchFn,
    gain: Gain<N>,
    max_abs: Option<f64>,
    max_rate: Option<f64>,
    reference: &'a Reference,
    disturbances: Vec<Term<'a, N>>,
}

/// A disturbance term of w(t, x) in the loop's form: the ocean current of eq. (1) with its
/// numbers inline (it is evaluated in every stage), the other terms through their config.
#[derive(Debug, Clone, Copy)]
enum Term<'a, const N: usize> {
    /// `v * amplitude * sin(phase - x[state])`.
    StateSine { v: SVector<f64, N>, amplitude: f64, phase: f64, state: usize },
    /// `v * d.scale(t, x)`.
    Other { v: SVector<f64, N>, d: &'a Disturbance },
}

impl<'a, const N: usize> Term<'a, N> {
    fn new(d: &'a Disturbance) -> Self {
        let v = vector::<N>(d.vector());
        match *d {
            Disturbance::StateSine { amplitude, phase, state, .. } => Term::StateSine { v, amplitude, phase, state },
            _ => Term::Other { v, d },
        }
    }
}

impl<'a, const N: usize> Model<'a, N> {
    fn new(cfg: &'a SimConfig) -> Result<Self> {
        let a = matrix::<N>(&cfg.plant.a);
        let a_nominal = matrix::<N>(cfg.plant.nominal());
        let b = vector::<N>(&cfg.plant.b);
        let c = vector::<N>(&cfg.plant.c);
        let g = vector::<N>(&cfg.surface.g);
        let gain = match &cfg.law.gain {
            GainConfig::Fixed { k } => Gain::Fixed(*k),
            GainConfig::Bound { alpha, alpha_w, alpha_0 } => {
                Gain::Bound { alpha: vector::<N>(alpha), offset: alpha_w + alpha_0 }
            }
            GainConfig::Fuzzy { tuner, k0, k_min, k_max } => Gain::Fuzzy {
                tuner: FuzzyTuner::with_prefix(tuner, "law.gain.tuner")?,
                k0: *k0,
                k_min: *k_min,
                k_max: *k_max,
            },
        };
        Ok(Model {
            a,
            b,
            c,
            g,
            g_a_nominal: a_nominal.transpose() * g,
            inv_gb: 1.0 / g.dot(&b),
            gc: g.dot(&c),
            lambda: cfg.surface.lambda,
            classic: cfg.surface.kind == SurfaceKind::Classic,
            x0: cfg.x0.as_deref().map_or_else(SVector::zeros, vector::<N>),
            switching: SwitchFn::new(cfg.law.switching),
            gain,
            max_abs: cfg.law.actuator.max_abs,
            max_rate: cfg.law.actuator.max_rate,
            reference: &cfg.reference,
            disturbances: cfg.disturbances.iter().map(Term::new).collect(),
        })
    }

    /// y_d(t) and, for the classic surface's feed-forward only, dy_d/dt(t).
    #[inline(always)]
    fn reference_at(&self, t: f64) -> (f64, f64) {
        if self.classic {
            self.reference.eval(t)
        } else {
            (self.reference.value(t), 0.0)
        }
    }

    /// Sliding function: eq. (5), or the classic eq. (4) in tracking form.
    #[inline(always)]
    fn sigma(&self, x: &SVector<f64, N>, z: f64, yd: f64) -> f64 {
        if self.classic {
            self.g.dot(x) - self.gc * yd
        } else {
            self.g.dot(&(x - self.x0)) + self.lambda * z
        }
    }

    /// The law `u = u_o + u_s` (eqs. 11-13, 18), then the actuator limits. `k_held` is the
    /// fuzzy gain in effect; the rate limit keeps u within `anchor +- max_rate * span`.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn law(
        &self,
        x: &SVector<f64, N>,
        z: f64,
        yd: f64,
        yd_dot: f64,
        k_held: f64,
        anchor: Option<f64>,
        span: f64,
    ) -> Signals {
        let y = self.c.dot(x);
        let sigma = self.sigma(x, z, yd);
        // eq. (12) on the nominal model; the classic surface's equivalent control instead
        // cancels g^T A_o x and feeds forward (g^T c) dy_d/dt.
        let u_nominal = if self.classic {
            -self.inv_gb * (self.g_a_nominal.dot(x) - self.gc * yd_dot)
        } else {
            -self.inv_gb * (self.g_a_nominal.dot(x) + self.lambda * (y - yd))
        };
        let k = match &self.gain {
            Gain::Fixed(k) => *k,
            // eq. (13)
            Gain::Bound { alpha, offset } => alpha.dot(&x.abs()) + offset,
            Gain::Fuzzy { .. } => k_held,
        };
        // eqs. (13)/(18): -|g^T b|^-1 k sgn(g^T b) s(sigma)
        let u_switch = -self.inv_gb * k * self.switching.eval(sigma);
        let u_cmd = u_nominal + u_switch;
        let mut u = u_cmd;
        if let (Some(r), Some(a)) = (self.max_rate, anchor) {
            u = u.clamp(a - r * span, a + r * span);
        }
        if let Some(m) = self.max_abs {
            u = u.clamp(-m, m);
        }
        Signals { y, sigma, u, u_nominal, u_switch, k, limited: u != u_cmd }
    }

    /// Plant right-hand side, eq. (3a), and the integral state's derivative y - y_d.
    #[inline(always)]
    fn plant(&self, t: f64, x: &SVector<f64, N>, u: f64, y: f64, yd: f64) -> Deriv<N> {
        let mut dx = self.a * x + self.b * u;
        for term in &self.disturbances {
            match term {
                // The same expression as `Disturbance::scale`, so the sums are bit-identical.
                Term::StateSine { v, amplitude, phase, state } => dx += v * (amplitude * (phase - x[*state]).sin()),
                Term::Other { v, d } => dx += v * d.scale(t, x.as_slice()),
            }
        }
        (dx, y - yd)
    }
}

/// The grid time of step i (computed the same way everywhere, so the end of one step is
/// bit-for-bit the start of the next).
#[inline(always)]
#[allow(clippy::cast_precision_loss)]
fn grid_time(i: usize, h: f64) -> f64 {
    i as f64 * h
}

#[allow(clippy::too_many_lines)]
fn run_n<const N: usize>(cfg: &SimConfig, plan: RunPlan) -> Result<RunOutput> {
    let m = Model::<N>::new(cfg)?;
    let h = cfg.solver.dt;
    let bound = cfg.solver.divergence_bound;
    let sps = plan.steps_per_sample;
    let t_sample = cfg.law.sample_time;
    let every = cfg.record.every;
    let t_final = grid_time(plan.steps, h);

    let mut traj = if cfg.record.trajectory { Some(Trajectory::with_capacity(N, plan.samples)) } else { None };

    let mut x = m.x0;
    let mut z = 0.0;
    let (mut yd, mut yd_dot) = m.reference_at(0.0);
    let mut acc = Accumulator::new(h, m.reference.eval(t_final).0, m.c.dot(&x), cfg.metrics.settling_band);

    let mut k_fuzzy = match m.gain {
        Gain::Fuzzy { k0, .. } => k0,
        _ => 0.0,
    };
    let mut abs_sigma_prev = 0.0;
    // Rate-limit anchors: u at the previous grid point (continuous) or sample (sampled).
    let mut u_prev_grid: Option<f64> = None;
    let mut held: Option<Signals> = None;
    let mut rec_j = 0usize;

    for step in 0..=plan.steps {
        let t = grid_time(step, h);
        let last = step == plan.steps;

        if step % sps == 0 {
            let sigma = m.sigma(&x, z, yd);
            if let Gain::Fuzzy { tuner, k_min, k_max, .. } = &m.gain {
                // eq. (17), updated once per T from G = |sigma(mT)|, DG = |sigma(mT)| - |sigma((m-1)T)|.
                if step > 0 {
                    let dk = tuner.delta_k(sigma.abs(), sigma.abs() - abs_sigma_prev);
                    k_fuzzy = (k_fuzzy + dk).clamp(*k_min, *k_max);
                }
                abs_sigma_prev = sigma.abs();
            }
            if cfg.law.sampled {
                let anchor = held.map(|s| s.u);
                held = Some(m.law(&x, z, yd, yd_dot, k_fuzzy, anchor, t_sample));
            }
        }

        // Stage 1 at the grid point: these are the signals recorded at t.
        let s1 = match held {
            Some(s) if cfg.law.sampled => Signals { y: m.c.dot(&x), sigma: m.sigma(&x, z, yd), ..s },
            _ => m.law(&x, z, yd, yd_dot, k_fuzzy, u_prev_grid, h),
        };
        acc.push(t, s1.y, yd, s1.u, s1.sigma, s1.limited, last);
        if let Some(tr) = traj.as_mut() {
            if step % every == 0 {
                let len = plan.samples;
                tr.t.push(t);
                for i in 0..N {
                    tr.x[i * len + rec_j] = x[i];
                }
                tr.y.push(s1.y);
                tr.y_ref.push(yd);
                tr.u.push(s1.u);
                tr.u_nominal.push(s1.u_nominal);
                tr.u_switch.push(s1.u_switch);
                tr.sigma.push(s1.sigma);
                tr.k.push(s1.k);
                rec_j += 1;
            }
        }
        if last {
            break;
        }

        let k1 = m.plant(t, &x, s1.u, s1.y, yd);
        let t_mid = (grid_time(step, h) + grid_time(step + 1, h)) * 0.5;
        let t_end = grid_time(step + 1, h);
        let (yd_mid, yd_dot_mid) = m.reference_at(t_mid);
        let (yd_end, yd_dot_end) = m.reference_at(t_end);
        let anchor = s1.u;
        rk4_step(
            h,
            &mut x,
            &mut z,
            k1,
            // Inlined: called out of line (three times a step), the stage returned its
            // derivative through memory and the next stage stalled reloading it.
            #[inline(always)]
            |at, xs, zs| {
                let (ts, r, rd, span) = match at {
                    StageAt::Mid => (t_mid, yd_mid, yd_dot_mid, 0.5 * h),
                    StageAt::End => (t_end, yd_end, yd_dot_end, h),
                };
                let u = match held {
                    Some(s) if cfg.law.sampled => s.u,
                    _ => m.law(xs, zs, r, rd, k_fuzzy, Some(anchor), span).u,
                };
                let y = m.c.dot(xs);
                m.plant(ts, xs, u, y, r)
            },
        );
        // A limit only binds once there is a previous value; the first grid point is free.
        if m.max_rate.is_some() {
            u_prev_grid = Some(anchor);
        }
        yd = yd_end;
        yd_dot = yd_dot_end;

        let bad = x.iter().position(|v| !v.is_finite() || v.abs() > bound);
        if bad.is_some() || !z.is_finite() {
            let reason = match bad {
                Some(i) if x[i].is_finite() => {
                    format!("|x[{i}]| = {:e} exceeds solver.divergence_bound = {bound:e}", x[i].abs())
                }
                Some(i) => format!("x[{i}] is not finite"),
                None => "the tracking-error integral is not finite".to_string(),
            };
            return Err(Error::Diverged { t: t_end, state: x.iter().copied().collect(), reason });
        }
    }

    let metrics = acc.finish(t_final);
    // A state can stay under a huge divergence_bound while u^2 or an integral overflows: that
    // run did not succeed either (settling_time alone is infinite by definition when unsettled).
    if let Some((name, value)) =
        Metrics::NAMES.iter().zip(metrics.values()).find(|(name, v)| **name != "settling_time" && !v.is_finite())
    {
        return Err(Error::Diverged {
            t: t_final,
            state: x.iter().copied().collect(),
            reason: format!("metric {name} = {value} overflowed; lower solver.divergence_bound"),
        });
    }
    Ok(RunOutput { metrics, trajectory: traj, steps: plan.steps })
}

/// Validates a configuration and runs it.
pub fn simulate(cfg: &SimConfig) -> Result<RunOutput> {
    let plan = cfg.validate()?;
    macro_rules! dispatch {
        ($($n:literal)*) => {
            match plan.n {
                $($n => run_n::<$n>(cfg, plan),)*
                n => Err(Error::shape("plant.a", format!("n x n with 1 <= n <= {}", crate::config::MAX_ORDER), format!("{n} rows"))),
            }
        };
    }
    dispatch!(1 2 3 4 5 6 7 8 9 10 11 12)
}
