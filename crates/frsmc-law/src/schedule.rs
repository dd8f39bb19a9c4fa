//! A gain schedule of the digital law on a measured speed (issue 21): the channel's designs at
//! a grid of speeds, and at every sample the law's coefficients at the measured speed.
//!
//! Each grid point holds what the digital law multiplies by (`g`, `lambda`, `(Phi - I)^T g`,
//! `1 / (g^T Gamma)`), computed once by the builder (`frsmc-core`'s `model::schedule`, from
//! `law.schedule`) with the unscheduled law's arithmetic, so a one-point schedule is the
//! unscheduled law bit for bit. Between two grid points each coefficient is the power of the
//! speed through both (`c_0 (U / U_0)^p`), linear where it is zero or changes sign: the rule of
//! `python/frsmc/vehicles/schedule.py` (fin lift goes as U^2, `z' = -U theta`, and the surfaces
//! follow). Outside the grid the end point's coefficients hold (a run cannot refuse a speed;
//! the design refuses one outside). `ln` and `exp` are the caller's [`Elementary`] functions,
//! as in the reaching law.

use nalgebra::SVector;

use crate::math::Elementary;

/// The most grid points a schedule holds (the designs use 9).
pub const MAX_SCHEDULE_POINTS: usize = 16;

/// The digital law's coefficients at one speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coefficients<const NC: usize> {
    pub g: SVector<f64, NC>,
    pub lambda: f64,
    /// `(Phi - I)^T g`.
    pub g_phi_i: SVector<f64, NC>,
    /// `1 / (g^T Gamma)`.
    pub inv_g_gamma: f64,
}

impl<const NC: usize> Coefficients<NC> {
    fn zero() -> Self {
        Coefficients { g: SVector::zeros(), lambda: 0.0, g_phi_i: SVector::zeros(), inv_g_gamma: 0.0 }
    }

    /// Each coefficient through `f(self's, other's)`.
    #[inline(always)]
    fn zip(&self, other: &Self, f: impl Fn(f64, f64) -> f64) -> Self {
        Coefficients {
            g: SVector::from_fn(|k, _| f(self.g[k], other.g[k])),
            lambda: f(self.lambda, other.lambda),
            g_phi_i: SVector::from_fn(|k, _| f(self.g_phi_i[k], other.g_phi_i[k])),
            inv_g_gamma: f(self.inv_g_gamma, other.inv_g_gamma),
        }
    }
}

/// Why grid points do not make a schedule (the builder names the configuration's field).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ScheduleError {
    /// No point, more than [`MAX_SCHEDULE_POINTS`], or not one coefficient set per speed.
    Count { speeds: usize, points: usize },
    /// `speeds[index]` is not finite, not > 0, or not above the previous speed.
    Speed { index: usize },
}

/// A schedule: its grid, each point's coefficients and, per interval, each coefficient's
/// power-law exponent (NaN: linear).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Schedule<const NC: usize> {
    /// The plant state the host reads the speed from (the simulator's; the law only takes the
    /// speed).
    pub state: usize,
    /// The speed at that state's zero (the trim's, for a plant about a trim).
    pub offset: f64,
    pub(crate) len: usize,
    pub(crate) speeds: [f64; MAX_SCHEDULE_POINTS],
    pub(crate) points: [Coefficients<NC>; MAX_SCHEDULE_POINTS],
    pub(crate) exponents: [Coefficients<NC>; MAX_SCHEDULE_POINTS],
}

/// The exponent of the power law through `a` at `u0` and `b` at `u1`, NaN where the entry is
/// zero or changes sign (then linear).
fn exponent<E: Elementary>(a: f64, b: f64, u0: f64, u1: f64) -> f64 {
    if a * b > 0.0 {
        E::ln(b / a) / E::ln(u1 / u0)
    } else {
        f64::NAN
    }
}

/// Between two grid points (module doc): `ln_r = ln(u / u0)`, `w` the linear weight.
#[inline(always)]
fn between<E: Elementary>(a: f64, b: f64, p: f64, ln_r: f64, w: f64) -> f64 {
    if p.is_nan() {
        (1.0 - w) * a + w * b
    } else {
        a * E::exp(p * ln_r)
    }
}

impl<const NC: usize> Schedule<NC> {
    /// The grid and its points, checked (the count, the table's room, an increasing grid of
    /// finite speeds > 0); the exponents left to the caller.
    fn grid(state: usize, offset: f64, speeds: &[f64], points: &[Coefficients<NC>]) -> Result<Self, ScheduleError> {
        let m = speeds.len();
        if m == 0 || m > MAX_SCHEDULE_POINTS || points.len() != m {
            return Err(ScheduleError::Count { speeds: m, points: points.len() });
        }
        let mut prev = 0.0;
        for (i, &u) in speeds.iter().enumerate() {
            if !(u.is_finite() && u > prev) {
                return Err(ScheduleError::Speed { index: i });
            }
            prev = u;
        }
        let mut s = Schedule {
            state,
            offset,
            len: m,
            speeds: [0.0; MAX_SCHEDULE_POINTS],
            points: [Coefficients::zero(); MAX_SCHEDULE_POINTS],
            exponents: [Coefficients::zero(); MAX_SCHEDULE_POINTS],
        };
        s.speeds[..m].copy_from_slice(speeds);
        s.points[..m].copy_from_slice(points);
        Ok(s)
    }

    /// The schedule through `points[i]` at `speeds[i]` (increasing, > 0), the speed read from
    /// plant state `state` plus `offset`.
    ///
    /// # Errors
    /// [`ScheduleError`].
    pub fn new<E: Elementary>(
        state: usize,
        offset: f64,
        speeds: &[f64],
        points: &[Coefficients<NC>],
    ) -> Result<Self, ScheduleError> {
        let mut s = Self::grid(state, offset, speeds, points)?;
        for i in 1..s.len {
            let (u0, u) = (s.speeds[i - 1], s.speeds[i]);
            s.exponents[i - 1] = s.points[i - 1].zip(&s.points[i], |a, b| exponent::<E>(a, b, u0, u));
        }
        Ok(s)
    }

    /// The schedule of a controller file: the grid, its points and each interval's exponents
    /// as [`Schedule::new`] computed them (read back verbatim, so the vehicle multiplies by
    /// the simulator's numbers whatever its `ln`).
    ///
    /// # Errors
    /// [`ScheduleError`] as [`Schedule::new`]; `exponents` must hold one set per interval.
    pub fn from_parts(
        state: usize,
        offset: f64,
        speeds: &[f64],
        points: &[Coefficients<NC>],
        exponents: &[Coefficients<NC>],
    ) -> Result<Self, ScheduleError> {
        if exponents.len() + 1 != speeds.len() {
            return Err(ScheduleError::Count { speeds: speeds.len(), points: points.len() });
        }
        let mut s = Self::grid(state, offset, speeds, points)?;
        s.exponents[..exponents.len()].copy_from_slice(exponents);
        Ok(s)
    }

    /// The grid's speeds.
    #[must_use]
    pub fn speeds(&self) -> &[f64] {
        &self.speeds[..self.len.min(MAX_SCHEDULE_POINTS)]
    }

    /// Each grid point's coefficients.
    #[must_use]
    pub fn points(&self) -> &[Coefficients<NC>] {
        &self.points[..self.len.min(MAX_SCHEDULE_POINTS)]
    }

    /// Each interval's exponents (NaN: linear).
    #[must_use]
    pub fn exponents(&self) -> &[Coefficients<NC>] {
        &self.exponents[..self.len.clamp(1, MAX_SCHEDULE_POINTS) - 1]
    }

    /// The coefficients at `speed` (a NaN speed: the lowest design, never a NaN law).
    #[inline]
    #[must_use]
    pub fn at<E: Elementary>(&self, speed: f64) -> Coefficients<NC> {
        let speeds = &self.speeds[..self.len.clamp(1, MAX_SCHEDULE_POINTS)];
        let last = speeds.len() - 1;
        if speed.is_nan() || speed <= speeds[0] {
            return self.points[0];
        }
        if speed >= speeds[last] {
            return self.points[last];
        }
        // speeds[0] < speed < speeds[last]: 1 <= j <= last
        let j = speeds.partition_point(|&u| u <= speed);
        let i = j - 1;
        if speeds[i] == speed {
            return self.points[i];
        }
        let (u0, u1) = (speeds[i], speeds[j]);
        let (p, q, e) = (&self.points[i], &self.points[j], &self.exponents[i]);
        let (ln_r, w) = (E::ln(speed / u0), (speed - u0) / (u1 - u0));
        Coefficients {
            g: SVector::from_fn(|k, _| between::<E>(p.g[k], q.g[k], e.g[k], ln_r, w)),
            lambda: between::<E>(p.lambda, q.lambda, e.lambda, ln_r, w),
            g_phi_i: SVector::from_fn(|k, _| between::<E>(p.g_phi_i[k], q.g_phi_i[k], e.g_phi_i[k], ln_r, w)),
            inv_g_gamma: between::<E>(p.inv_g_gamma, q.inv_g_gamma, e.inv_g_gamma, ln_r, w),
        }
    }
}
