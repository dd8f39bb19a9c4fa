//! Version 2's blocks of a channel: the speed schedule and the estimator (module doc of
//! [`super`] gives their layout). Each is written from the runtime's own numbers and read
//! back through the runtime's constructors, which check them again.

use nalgebra::SVector;

use super::codec::{Load, Reader, Writer};
use super::LoadError;
use crate::estimator::{
    Arrivals, Complementary, DisturbanceParts, Estimator, EstimatorError, Filter, Kalman, KalmanParts, MAX_GAINS,
    MAX_INSTRUMENTS, MAX_PHASES,
};
use crate::schedule::{Coefficients, Schedule, ScheduleError, MAX_SCHEDULE_POINTS};

/// A channel's estimator as the file carries it: the runtime estimator and the estimate it
/// starts from (the measured part of the vehicle's initial state, as the simulator starts it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimatorSpec<const NC: usize> {
    pub estimator: Estimator<NC>,
    pub initial: SVector<f64, NC>,
}

const ZERO_STATE: usize = u32::MAX as usize;

fn write_coefficients<const NC: usize>(w: &mut Writer<'_>, c: &Coefficients<NC>) {
    w.vec(&c.g);
    w.f64(c.lambda);
    w.vec(&c.g_phi_i);
    w.f64(c.inv_g_gamma);
}

fn read_coefficients<const NC: usize>(r: &mut Reader<'_>) -> Load<Coefficients<NC>> {
    Ok(Coefficients { g: r.vec()?, lambda: r.f64()?, g_phi_i: r.vec()?, inv_g_gamma: r.f64()? })
}

pub(crate) fn write_schedule<const NC: usize>(w: &mut Writer<'_>, s: Option<&Schedule<NC>>) {
    let Some(s) = s else {
        w.u8(0);
        return;
    };
    w.u8(1);
    w.index(s.state);
    w.f64(s.offset);
    w.index(s.speeds().len());
    for u in s.speeds() {
        w.f64(*u);
    }
    for c in s.points().iter().chain(s.exponents()) {
        write_coefficients(w, c);
    }
}

pub(crate) fn read_schedule<const NC: usize>(r: &mut Reader<'_>) -> Load<Option<Schedule<NC>>> {
    if !r.flag("schedule")? {
        return Ok(None);
    }
    let state = r.index("schedule.state", ZERO_STATE)?;
    let offset = r.f64()?;
    let m = r.index("schedule.speeds", MAX_SCHEDULE_POINTS)?;
    if m == 0 {
        return Err(LoadError::Invalid { field: "schedule.speeds", value: 0 });
    }
    let zero = Coefficients { g: SVector::zeros(), lambda: 0.0, g_phi_i: SVector::zeros(), inv_g_gamma: 0.0 };
    let mut speeds = [0.0; MAX_SCHEDULE_POINTS];
    let mut points = [zero; MAX_SCHEDULE_POINTS];
    let mut exponents = [zero; MAX_SCHEDULE_POINTS];
    for u in &mut speeds[..m] {
        *u = r.f64()?;
    }
    for c in &mut points[..m] {
        *c = read_coefficients(r)?;
    }
    for c in &mut exponents[..m - 1] {
        *c = read_coefficients(r)?;
    }
    Schedule::from_parts(state, offset, &speeds[..m], &points[..m], &exponents[..m - 1]).map(Some).map_err(
        |e| match e {
            ScheduleError::Count { speeds, .. } => {
                LoadError::Invalid { field: "schedule.speeds", value: speeds as u64 }
            }
            ScheduleError::Speed { index } => LoadError::Invalid { field: "schedule.speeds", value: index as u64 },
        },
    )
}

fn arrivals_of<const NC: usize>(f: &Filter<NC>) -> &Arrivals {
    match f {
        Filter::Raw(a) => a,
        Filter::Kalman(k) => &k.arrivals,
        Filter::Complementary(c) => &c.arrivals,
    }
}

pub(crate) fn write_estimator<const NC: usize>(w: &mut Writer<'_>, e: Option<&EstimatorSpec<NC>>) {
    let Some(spec) = e else {
        w.u8(0);
        return;
    };
    let est = &spec.estimator;
    w.u8(match est.filter {
        Filter::Raw(_) => 1,
        Filter::Kalman(_) => 2,
        Filter::Complementary(_) => 3,
    });
    let states = est.instrument_states();
    w.index(states.len());
    for s in states {
        w.index(*s);
    }
    w.vec(&spec.initial);
    let a = arrivals_of(&est.filter);
    w.index(a.len);
    for m in &a.mask[..a.len.min(MAX_PHASES)] {
        w.u16(*m);
    }
    let m = states.len();
    match &est.filter {
        Filter::Raw(_) => {}
        Filter::Kalman(k) => {
            w.mat(&k.phi);
            w.vec(&k.gamma);
            w.mat(&k.q);
            for c in &k.c[..m] {
                w.vec(c);
            }
            for v in &k.var[..m] {
                w.f64(*v);
            }
            w.mat(&k.p0);
            w.u8(u8::from(k.steady));
            if k.steady {
                let n = a.count().min(MAX_GAINS);
                w.index(n);
                for g in &k.gains[..n] {
                    w.vec(g);
                }
            }
            // The disturbance state (docs/estimation.md): flag, then its parts.
            w.u8(u8::from(k.dist.is_some()));
            if let Some(d) = &k.dist {
                w.vec(&d.g);
                for c in &d.c[..m] {
                    w.f64(*c);
                }
                w.vec(&d.q_xd);
                w.f64(d.q_dd);
                w.vec(&d.p0_xd);
                w.f64(d.p0_dd);
                if k.steady {
                    for g in &d.gains[..a.count().min(MAX_GAINS)] {
                        w.f64(*g);
                    }
                }
            }
        }
        Filter::Complementary(c) => {
            w.mat(&c.phi);
            w.vec(&c.gamma);
            for (state, alpha) in &c.blend[..m] {
                w.index(*state);
                w.f64(*alpha);
            }
        }
    }
}

fn invalid(field: &'static str) -> impl Fn(EstimatorError) -> LoadError {
    move |e| {
        let value = match e {
            EstimatorError::Instruments { count } | EstimatorError::Gains { count } => count,
            EstimatorError::Phases { len } => len,
            EstimatorError::State { instrument } => instrument,
            EstimatorError::GainCount { given, .. } => given,
        };
        LoadError::Invalid { field, value: value as u64 }
    }
}

pub(crate) fn read_estimator<const NC: usize>(r: &mut Reader<'_>) -> Load<Option<EstimatorSpec<NC>>> {
    let kind = r.u8()?;
    if kind == 0 {
        return Ok(None);
    }
    if kind > 3 {
        return Err(LoadError::Invalid { field: "estimator.kind", value: u64::from(kind) });
    }
    let m = r.index("estimator.instruments", MAX_INSTRUMENTS)?;
    let mut states = [0usize; MAX_INSTRUMENTS];
    for s in &mut states[..m] {
        *s = r.index("estimator.state", NC.saturating_sub(1))?;
    }
    let initial = r.vec()?;
    let len = r.index("estimator.phases", MAX_PHASES)?;
    let mut mask = [0u16; MAX_PHASES];
    for v in &mut mask[..len] {
        *v = r.u16()?;
        if u32::from(*v) >> m != 0 {
            return Err(LoadError::Invalid { field: "estimator.arrivals", value: u64::from(*v) });
        }
    }
    let arrivals = Arrivals::new(len, m, |p, i| mask[p] & (1 << i) != 0).map_err(invalid("estimator.phases"))?;
    let filter = match kind {
        1 => Filter::Raw(arrivals),
        2 => {
            let (phi, gamma, q) = (r.mat()?, r.vec()?, r.mat()?);
            let mut rows = [SVector::<f64, NC>::zeros(); MAX_INSTRUMENTS];
            for c in &mut rows[..m] {
                *c = r.vec()?;
            }
            let mut vars = [0.0; MAX_INSTRUMENTS];
            for v in &mut vars[..m] {
                *v = r.f64()?;
            }
            let p0 = r.mat()?;
            let steady = r.flag("estimator.steady")?;
            let mut gains = [SVector::<f64, NC>::zeros(); MAX_GAINS];
            let n = if steady { r.index("estimator.gains", MAX_GAINS)? } else { 0 };
            for g in &mut gains[..n] {
                *g = r.vec()?;
            }
            let parts = KalmanParts {
                phi,
                gamma,
                q,
                rows: &rows[..m],
                vars: &vars[..m],
                arrivals,
                gains: steady.then_some(&gains[..n]),
                p0,
            };
            let kalman = Kalman::new(&parts).map_err(invalid("estimator.gains"))?;
            let kalman = if r.flag("estimator.disturbance")? {
                let g = r.vec()?;
                let mut c = [0.0; MAX_INSTRUMENTS];
                for v in &mut c[..m] {
                    *v = r.f64()?;
                }
                let (q_xd, q_dd, p0_xd, p0_dd) = (r.vec()?, r.f64()?, r.vec()?, r.f64()?);
                let mut d_gains = [0.0; MAX_GAINS];
                for v in &mut d_gains[..n] {
                    *v = r.f64()?;
                }
                let d = DisturbanceParts {
                    g,
                    c: &c[..m],
                    q_xd,
                    q_dd,
                    gains: steady.then_some(&d_gains[..n]),
                    p0_xd,
                    p0_dd,
                };
                kalman.with_disturbance(&d).map_err(invalid("estimator.disturbance"))?
            } else {
                kalman
            };
            Filter::Kalman(kalman)
        }
        _ => {
            let (phi, gamma) = (r.mat()?, r.vec()?);
            let mut blend = [(0usize, 0.0); MAX_INSTRUMENTS];
            for b in &mut blend[..m] {
                *b = (r.index("estimator.blend.state", NC.saturating_sub(1))?, r.f64()?);
            }
            Filter::Complementary(
                Complementary::new(phi, gamma, &blend[..m], arrivals).map_err(invalid("estimator.blend"))?,
            )
        }
    };
    let estimator = Estimator::new(filter, &states[..m]).map_err(invalid("estimator.state"))?;
    Ok(Some(EstimatorSpec { estimator, initial }))
}
