//! The sensors of a sampled controller: what the law sees of its measured states at a sample
//! is the state plus white Gaussian noise (a standard deviation per state), quantised to a
//! step per state (an ADC or an encoder count), and optionally one sample late (the
//! computational delay: the u computed from the sample at kT is applied at (k+1)T, which the
//! stepper does). Noise comes before quantisation, as in a sensor read through a converter.
//!
//! Only a sampled law has sensors: white noise read at every RK4 stage would have no defined
//! bandwidth (its effect would depend on the integration step, not on the controller), so the
//! continuous law refuses them.

use nalgebra::SVector;

use crate::config::SensorConfig;
use crate::error::{non_negative, Error, Result};
use crate::model::vector;
use crate::rng::Rng;

/// A channel's validated sensors (only built when one of them is on).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Sensor<const NC: usize> {
    /// Standard deviation of the noise per measured state (`None`: no noise).
    std: Option<SVector<f64, NC>>,
    /// Quantisation step per measured state (0: that state is not quantised).
    step: Option<SVector<f64, NC>>,
    /// The u computed at kT is applied at (k+1)T.
    pub delay: bool,
}

/// The largest noise standard deviation or quantisation step a sensor may have, in the units of
/// its measured state (rad, m, m/s...). A million units describes no sensor of a control loop,
/// and far above it the law's products of the reading overflow f64: a run with such a sensor
/// would be reported as a divergence for a typo in the sensor (docs/digital.md, "The sensors").
pub(crate) const MAX_SENSOR_LEVEL: f64 = 1e6;

/// A per-state vector of entries in [0, [`MAX_SENSOR_LEVEL`]], named as the caller wrote it.
fn per_state<const NC: usize>(field: &str, v: Option<&Vec<f64>>) -> Result<Option<SVector<f64, NC>>> {
    let Some(v) = v else { return Ok(None) };
    if v.len() != NC {
        return Err(Error::shape(
            field,
            format!("length {NC} (one per measured state)"),
            format!("length {}", v.len()),
        ));
    }
    for (i, x) in v.iter().enumerate() {
        let x = non_negative(&format!("{field}[{i}]"), *x)?;
        if x > MAX_SENSOR_LEVEL {
            return Err(Error::invalid(
                format!("{field}[{i}]"),
                format!("{x:e}"),
                &format!(
                    "must be at most {MAX_SENSOR_LEVEL:e} (in the measured state's units): no sensor of a control \
                     loop is that coarse"
                ),
            ));
        }
    }
    // All zeros is the same as none: nothing to draw or round.
    Ok(if v.iter().all(|x| *x == 0.0) { None } else { Some(vector::<NC>(v)) })
}

impl<const NC: usize> Sensor<NC> {
    /// Checks the sensor settings of a channel (`law` names its law); `None` when all are off.
    pub(crate) fn try_new(cfg: &SensorConfig, law: &str, sampled: bool) -> Result<Option<Self>> {
        let std = per_state::<NC>(&format!("{law}.sensor.noise_std"), cfg.noise_std.as_ref())?;
        let step = per_state::<NC>(&format!("{law}.sensor.quantization"), cfg.quantization.as_ref())?;
        if cfg.delay > 1 {
            return Err(Error::invalid(
                format!("{law}.sensor.delay"),
                cfg.delay,
                "must be 0 or 1 (samples of computational delay)",
            ));
        }
        let delay = cfg.delay == 1;
        if !sampled {
            let on = [(std.is_some(), "noise_std"), (step.is_some(), "quantization"), (delay, "delay")];
            if let Some((_, name)) = on.iter().find(|(on, _)| *on) {
                let value = match *name {
                    "noise_std" => format!("{:?}", cfg.noise_std.as_deref().unwrap_or_default()),
                    "quantization" => format!("{:?}", cfg.quantization.as_deref().unwrap_or_default()),
                    _ => cfg.delay.to_string(),
                };
                return Err(Error::invalid(
                    format!("{law}.sensor.{name}"),
                    value,
                    &format!(
                        "needs a sampled law ({law}.sampled = true): the continuous law has no samples to read \
                         the sensors at"
                    ),
                ));
            }
        }
        Ok(if std.is_some() || step.is_some() || delay { Some(Sensor { std, step, delay }) } else { None })
    }

    /// What the controller reads of the measured states `xs` at a sample. One normal variate
    /// is drawn per measured state whenever there is noise (also for a state of zero std), so
    /// a stream's use depends only on the number of samples.
    #[inline]
    pub(crate) fn read(&self, xs: &SVector<f64, NC>, rng: &mut Rng) -> SVector<f64, NC> {
        let mut v = *xs;
        if let Some(std) = &self.std {
            for i in 0..NC {
                v[i] += std[i] * rng.normal();
            }
        }
        if let Some(step) = &self.step {
            for i in 0..NC {
                if step[i] > 0.0 {
                    v[i] = step[i] * (v[i] / step[i]).round();
                }
            }
        }
        v
    }
}
