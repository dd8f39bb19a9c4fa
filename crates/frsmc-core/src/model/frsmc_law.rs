//! The FRSMC law of a channel (eqs. 11-13, 17, 18): the equivalent control on the nominal model
//! `(A_o, b)`, the switching part with its gain (fixed, the bound of eq. 13 or the fuzzy gain of
//! eq. 17) and switching function, on the channel's [`Surface`]; in one of three timings
//! ([`Timing`]): continuous (every RK4 stage), held (computed every T, zero-order hold) or
//! digital (module [`crate::model::digital`]). The anti-windup of the surface's integral reads
//! the limits. Everything the law multiplies by is computed and checked here (the gain and
//! the switching function in `model/gain.rs`), once; the law's evaluation at a sample, a grid
//! point and an RK4 stage is `frsmc-law`'s [`FrsmcLaw`] (the code that flies), for every
//! channel and timing.

use nalgebra::{SMatrix, SVector};

use crate::config::{AntiWindup, Discretization, LawConfig};
use crate::error::{positive, Error, Result};
use crate::model::digital::{zoh, ZOH_MAX_NORM};
use crate::model::schedule;
use crate::model::surface::Surface;
use crate::model::MAX_LAW_GAIN;

pub(crate) use frsmc_law::{DigitalLaw, FrsmcLaw, FrsmcState, Timing, Windup};

/// The nominal model's part of the law (eq. 12) and its check: `(g^T A_o)^T` and `1 / (g^T b)`.
pub(crate) fn nominal<const NC: usize>(
    surface: &Surface<NC>,
    g_cfg: &[f64],
    ao: &SMatrix<f64, NC, NC>,
    b: &SVector<f64, NC>,
    sf: &str,
) -> Result<(SVector<f64, NC>, f64)> {
    let g = surface.g;
    let gb = g.dot(b);
    // eq. (12)-(13): u_o = -(g^T A_o x + lambda (y - y_d)) / (g^T b), u_s = -k s(sigma) / (g^T b).
    // Coefficients beyond MAX_LAW_GAIN are a badly scaled b or g (wrong units): u would
    // overflow (u^2 in the metrics first) while b u stays moderate.
    let g_a_nominal = ao.transpose() * g;
    let inv_gb = 1.0 / gb;
    let coefficients = g_a_nominal.iter().map(|v| v * inv_gb).chain([surface.lambda * inv_gb, inv_gb]);
    let worst = coefficients.fold(0.0f64, |w, v| if v.is_nan() || w.is_nan() { f64::NAN } else { w.max(v.abs()) });
    if worst.is_nan() || worst > MAX_LAW_GAIN {
        return Err(Error::invalid(
            format!("{sf}.g"),
            format!("{g_cfg:?} (g^T b = {gb:e})"),
            &format!(
                "the control law's coefficients (g^T A_o, lambda and 1 over g^T b) reach {worst:e}, more \
                 than {MAX_LAW_GAIN:e}: b or g is badly scaled"
            ),
        ));
    }
    Ok((g_a_nominal, inv_gb))
}

/// The parts of a law checked before the other stages (the order of the checks is the
/// order of the messages a caller sees).
pub(crate) use frsmc_law::LawParts;

/// Completes the law: its timing (the digital law's zero-order hold on `(A_o, b)` over T)
/// and its anti-windup (`limited`: whether the channel has an actuator limit); a gain
/// schedule on the plant's `n` states (model/schedule.rs).
pub(crate) fn try_new<const NC: usize>(
    parts: LawParts<NC>,
    law: &LawConfig,
    lf: &str,
    ao: &SMatrix<f64, NC, NC>,
    (b, b_cfg, g_cfg): (&SVector<f64, NC>, &[f64], &[f64]),
    limited: bool,
    n: usize,
) -> Result<FrsmcLaw<NC>> {
    let LawParts { surface, g_a_nominal, inv_gb, gain, switching } = parts;
    let g = surface.g;
    let timing = if law.sampled && law.discretization == Discretization::Digital {
        let (phi, gamma) = zoh(ao, b, law.sample_time).map_err(|norm| {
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
        let scale: f64 = g_cfg.iter().map(|v| v.abs()).sum::<f64>() * b_cfg.iter().map(|v| v.abs()).sum::<f64>();
        let inv_g_gamma = 1.0 / g_gamma;
        let g_phi_i = (phi - SMatrix::<f64, NC, NC>::identity()).transpose() * g;
        if !(inv_g_gamma.is_finite() && g_phi_i.iter().all(|v| v.is_finite()))
            || g_gamma.abs() <= 1e-12 * scale * law.sample_time
        {
            return Err(Error::invalid(
                format!("{lf}.sample_time"),
                law.sample_time,
                &format!("the digital law needs g^T Gamma != 0 over T (got {g_gamma:e}); choose another T or discretization = \"held\""),
            ));
        }
        Timing::Digital(DigitalLaw { g_phi_i, inv_g_gamma, t: law.sample_time })
    } else if law.sampled {
        Timing::Held
    } else {
        Timing::Continuous
    };
    let digital = matches!(timing, Timing::Digital(_));
    // The default that works in each law (docs/digital.md, measured): back-calculation in
    // the continuous law (conditional integration there switches the fin between its
    // stops), conditional integration in the digital law (back-calculation there
    // overshoots).
    let chosen = law.anti_windup.unwrap_or(match (limited, digital) {
        (false, _) => AntiWindup::None,
        (true, false) => AntiWindup::BackCalculation,
        (true, true) => AntiWindup::Conditional,
    });
    let windup = match chosen {
        // The classic surface carries no integral to wind up.
        _ if !surface.integrates() => Windup::None,
        AntiWindup::None => Windup::None,
        AntiWindup::Conditional => Windup::Conditional,
        AntiWindup::BackCalculation => {
            let tracking_time = law.tracking_time;
            let field = format!("{lf}.tracking_time");
            positive(&field, tracking_time)?;
            let gain = g.dot(b) / (surface.lambda * tracking_time);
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
    let schedule = match &law.schedule {
        None => None,
        Some(cfg) => {
            let field = format!("{lf}.schedule");
            if !digital || surface.classic {
                return Err(Error::invalid(
                    field,
                    "a schedule",
                    "needs the digital law (sampled = true, discretization = \"digital\") on the integral surface",
                ));
            }
            Some(schedule::try_new(cfg, law.sample_time, n, &field)?)
        }
    };
    Ok(FrsmcLaw::new(LawParts { surface, g_a_nominal, inv_gb, gain, switching }, timing, windup, schedule))
}
