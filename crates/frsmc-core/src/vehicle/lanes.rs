//! Four REMUS 100 runs stepped together (issue 22, item 4): the state of four vehicles in
//! structure-of-arrays form, one `F64x4` per state, through the lane-generic derivative
//! ([`Remus100::deriv_lanes`]) and classic RK4 written in the same order of operations as
//! `sim/integrator.rs`, so that each lane follows the scalar step's bits
//! (`tests::a_lane_steps_as_the_scalar_step`). The commands are held over the step, as a
//! sampled channel holds them. [`rk4_step_lanes_about`] is the step the batch's lane driver
//! takes (`vehicle/lane_runs.rs`): four runs of one hull, each in its own current, each about its own
//! operating point (the deviation coordinates of `vehicle/plant.rs`).

use frsmc_law::elementary::F64x4;

use super::remus100::{Remus100, COMMANDS, STATES};

/// Four vehicles' states, state by state.
pub type Lanes = [F64x4; STATES];

/// `x + d k` state by state.
#[inline(always)]
fn axpy(x: &Lanes, d: &Lanes, k: F64x4) -> Lanes {
    let mut out = *x;
    for (o, di) in out.iter_mut().zip(d) {
        *o = *o + *di * k;
    }
    out
}

/// The lanes' own parts of a step: each lane's current `(north, east)` (m/s, NED) and, for
/// runs written about an operating point, each lane's trim state (`None`: absolute states).
#[derive(Debug, Clone, Copy)]
pub struct LaneFrame<'a> {
    /// The current of each lane.
    pub current: (F64x4, F64x4),
    /// The state each lane's deviation is taken from (`VehiclePlant`'s trim state).
    pub offset: Option<&'a Lanes>,
}

/// One RK4 step of `h` for four vehicles at states `x` under held commands `u` (the scalar
/// step of `vehicle::run::rk4_step` in each lane). On an x86-64 with AVX2 (checked once, at
/// run time: a wheel runs on any x86-64) the copy compiled for AVX2, four lanes an
/// instruction; elsewhere the baseline copy (SSE2: two lanes an instruction). Neither uses
/// FMA, so both give the same bits (`tests::the_avx2_step_is_the_baseline_steps_bits`).
#[must_use]
#[inline]
pub fn rk4_step_lanes(v: &Remus100, h: f64, x: &Lanes, u: &[F64x4; COMMANDS]) -> Lanes {
    rk4_step_lanes_about(v, h, x, u, &own_frame(v))
}

/// [`rk4_step_lanes`] in the build's baseline instructions, whatever the processor.
#[must_use]
#[inline(never)]
pub fn rk4_step_lanes_baseline(v: &Remus100, h: f64, x: &Lanes, u: &[F64x4; COMMANDS]) -> Lanes {
    step(v, h, x, u, &own_frame(v))
}

/// The frame of four vehicles in `v`'s own current, in absolute states.
fn own_frame(v: &Remus100) -> LaneFrame<'static> {
    let (n, e) = v.current();
    LaneFrame { current: (F64x4([n; 4]), F64x4([e; 4])), offset: None }
}

/// [`rk4_step_lanes`] for four runs of the hull `v`, each in its lane's current and, with an
/// offset, in deviation coordinates (`VehiclePlant`: the derivative at `offset + x`): each
/// lane the scalar step of `VehiclePlant::deriv` under commands `u` already clamped with the
/// trim's command added (`VehiclePlant::command`).
#[must_use]
#[inline]
pub fn rk4_step_lanes_about(v: &Remus100, h: f64, x: &Lanes, u: &[F64x4; COMMANDS], frame: &LaneFrame<'_>) -> Lanes {
    #[cfg(target_arch = "x86_64")]
    if let Some(next) = avx2::try_step(v, h, x, u, frame) {
        return next;
    }
    step(v, h, x, u, frame)
}

#[cfg(target_arch = "x86_64")]
pub mod avx2 {
    //! The lane step compiled for AVX2 (not FMA: a fused multiply-add rounds once where the
    //! scalar step rounds twice).
    use super::{own_frame, step, LaneFrame, Lanes, Remus100, COMMANDS};
    use frsmc_law::elementary::F64x4;

    /// [`super::rk4_step_lanes`] in AVX2 instructions; `None` on a processor without them
    /// (the check is one load of a cached flag).
    #[must_use]
    #[inline]
    pub fn try_rk4_step_lanes(v: &Remus100, h: f64, x: &Lanes, u: &[F64x4; COMMANDS]) -> Option<Lanes> {
        try_step(v, h, x, u, &own_frame(v))
    }

    /// [`super::rk4_step_lanes_about`] in AVX2 instructions, or `None`.
    #[must_use]
    #[inline]
    pub(super) fn try_step(
        v: &Remus100,
        h: f64,
        x: &Lanes,
        u: &[F64x4; COMMANDS],
        frame: &LaneFrame<'_>,
    ) -> Option<Lanes> {
        if !std::arch::is_x86_feature_detected!("avx2") {
            return None;
        }
        // SAFETY: the processor has AVX2 (checked above), the only feature `compiled` assumes.
        #[allow(unsafe_code)]
        let next = unsafe { compiled(v, h, x, u, frame) };
        Some(next)
    }

    /// Everything below is `#[inline(always)]`, so LLVM compiles it here, for AVX2.
    #[target_feature(enable = "avx2")]
    fn compiled(v: &Remus100, h: f64, x: &Lanes, u: &[F64x4; COMMANDS], frame: &LaneFrame<'_>) -> Lanes {
        step(v, h, x, u, frame)
    }
}

/// The derivative at `offset + x` in each lane's current.
#[inline(always)]
fn deriv_about(v: &Remus100, x: &Lanes, u: &[F64x4; COMMANDS], frame: &LaneFrame<'_>) -> Lanes {
    match frame.offset {
        None => v.deriv_lanes_in(x, u, frame.current),
        Some(o) => {
            let mut abs = *x;
            for (a, oi) in abs.iter_mut().zip(o) {
                *a = *a + *oi;
            }
            v.deriv_lanes_in(&abs, u, frame.current)
        }
    }
}

/// The RK4 step itself, in the same order of operations as `sim/integrator.rs`; the
/// derivative taken at `offset + x` as `VehiclePlant::deriv` takes it.
#[inline(always)]
fn step(v: &Remus100, h: f64, x: &Lanes, u: &[F64x4; COMMANDS], frame: &LaneFrame<'_>) -> Lanes {
    let hh = F64x4([0.5 * h; 4]);
    let hf = F64x4([h; 4]);
    // No closure: one called out of line is compiled for the baseline, even in the AVX2 copy.
    let d1 = deriv_about(v, x, u, frame);
    let d2 = deriv_about(v, &axpy(x, &d1, hh), u, frame);
    let d3 = deriv_about(v, &axpy(x, &d2, hh), u, frame);
    let d4 = deriv_about(v, &axpy(x, &d3, hf), u, frame);
    let h6 = F64x4([h / 6.0; 4]);
    let two = F64x4([2.0; 4]);
    let mut out = *x;
    for i in 0..STATES {
        out[i] = out[i] + (d1[i] + (d2[i] + d3[i]) * two + d4[i]) * h6;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::run::rk4_step;
    use crate::vehicle::VehicleConfig;
    use nalgebra::SVector;

    #[test]
    fn a_lane_steps_as_the_scalar_step() {
        let v =
            Remus100::new(&VehicleConfig { current_speed: 0.5, current_direction: 3.0, ..VehicleConfig::default() })
                .unwrap_or_else(|e| panic!("{e}"));
        // Four runs from different states with different held commands, 300 steps of 10 ms.
        let start = |l: usize| {
            let f = l as f64;
            [0.0, 0.0, 5.0 * f, 0.01 * f, -0.02 * f, 0.3 * f, 1.5 + 0.3 * f, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1200.0]
        };
        let cmds = |l: usize| [0.1 - 0.08 * l as f64, 0.05 * l as f64 - 0.1, 1525.0 - 600.0 * l as f64];
        let mut xs: [SVector<f64, STATES>; 4] = std::array::from_fn(|l| SVector::from(start(l)));
        let mut xl: Lanes = std::array::from_fn(|i| F64x4([start(0)[i], start(1)[i], start(2)[i], start(3)[i]]));
        let ul: [F64x4; COMMANDS] = std::array::from_fn(|k| F64x4([cmds(0)[k], cmds(1)[k], cmds(2)[k], cmds(3)[k]]));
        for step in 0..300 {
            xl = rk4_step_lanes(&v, 0.01, &xl, &ul);
            for (l, x) in xs.iter_mut().enumerate() {
                *x = rk4_step(&v, f64::from(step) * 0.01, 0.01, x, |_| SVector::from(cmds(l)));
                for i in 0..STATES {
                    assert_eq!(xl[i].0[l].to_bits(), x[i].to_bits(), "step {step}, lane {l}, state {i}");
                }
            }
        }
    }

    #[test]
    fn the_avx2_step_is_the_baseline_steps_bits() {
        #[cfg(target_arch = "x86_64")]
        {
            let v = Remus100::new(&VehicleConfig {
                current_speed: 0.4,
                current_direction: -2.0,
                ..VehicleConfig::default()
            })
            .unwrap_or_else(|e| panic!("{e}"));
            // Lanes on different branches: reverse thrust, a fin at its stop, at rest, turning.
            let starts = [
                [0.0, 0.0, 5.0, 0.01, -0.02, 0.3, 1.5, 0.1, 0.0, 0.0, 0.0, 0.2, 0.0, 0.0, 1200.0],
                [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
                [1.0, 2.0, 30.0, -0.1, 0.2, -3.0, 2.0, -0.2, 0.1, 0.05, -0.03, -0.1, 0.5, -0.5, -800.0],
                [0.0, 0.0, 10.0, 0.0, 0.0, 1e6, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1525.0],
            ];
            let mut x: Lanes = std::array::from_fn(|i| F64x4(std::array::from_fn(|l| starts[l][i])));
            let u = [F64x4([0.1, -0.3, 0.5, 0.0]), F64x4([-0.05, 0.3, 0.0, 0.1]), F64x4([1525.0, -900.0, 0.0, 3000.0])];
            let Some(_) = avx2::try_rk4_step_lanes(&v, 0.01, &x, &u) else {
                eprintln!("no AVX2 on this processor: nothing to compare");
                return;
            };
            for step in 0..500 {
                let fast = avx2::try_rk4_step_lanes(&v, 0.01, &x, &u).unwrap_or_else(|| unreachable!());
                let base = rk4_step_lanes_baseline(&v, 0.01, &x, &u);
                for i in 0..STATES {
                    for l in 0..4 {
                        assert_eq!(fast[i].0[l].to_bits(), base[i].0[l].to_bits(), "step {step}, lane {l}, state {i}");
                    }
                }
                x = base;
            }
        }
    }
}
