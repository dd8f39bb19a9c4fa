//! The plain law (`FrsmcLaw::plain`, `stage_plain`: the continuous law without limits or
//! anti-windup, which the simulator's RK4 stages and grid points take without the general
//! law's branches) gives the general law's bits, and is chosen only where it applies.

#![allow(clippy::unwrap_used)]

mod common;

use common::paper_tuner;
use frsmc_law::{
    Defuzzifier, DigitalLaw, FrsmcLaw, Gain, LawParts, Limits, LimitsState, RateSteps, Span, Surface, SwitchFn, Timing,
    Windup,
};
use nalgebra::SVector;

/// A continuous law on the integral surface with a non-zero start (small, so that the states
/// drawn put sigma inside the boundary layer as well as outside it), of the given gain and
/// switching function.
fn law(gain: Gain<3>, switching: SwitchFn) -> FrsmcLaw<3> {
    let mut surface = Surface::new(
        SVector::from([0.0, -20.0 / 3.0, -266.0 / 3.0]),
        SVector::from([0.0, 0.0, 1.0]),
        -980.0 / 3.0,
        false,
    );
    surface.set_start(SVector::from([1e-5, -2e-5, 3e-5]));
    let parts = LawParts { surface, g_a_nominal: SVector::from([0.1, -0.4, 0.0]), inv_gb: -0.42, gain, switching };
    FrsmcLaw::new(parts, Timing::Continuous, Windup::None, None)
}

/// Uniform in [-1, 1) from a 64-bit LCG (Knuth's MMIX constants).
fn uniform(seed: &mut u64) -> f64 {
    *seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
    #[allow(clippy::cast_precision_loss)]
    let v = (*seed >> 11) as f64 / (1u64 << 53) as f64;
    2.0 * v - 1.0
}

fn bits(s: &frsmc_law::Signals) -> [u64; 8] {
    [
        s.y.to_bits(),
        s.sigma.to_bits(),
        s.u.to_bits(),
        s.u_nominal.to_bits(),
        s.u_switch.to_bits(),
        s.k.to_bits(),
        u64::from(s.limited),
        s.u_command.to_bits(),
    ]
}

fn laws() -> Vec<FrsmcLaw<3>> {
    let fuzzy = Gain::Fuzzy {
        tuner: paper_tuner(Defuzzifier::CenterAverage),
        k0: 0.7,
        k_min: 0.0,
        k_max: 50.0,
        dead_zone: 0.0,
    };
    vec![
        law(fuzzy, SwitchFn::Sat { inv_phi: 1.0 / 0.05 }),
        law(fuzzy, SwitchFn::Sign),
        law(Gain::Fixed(3.5), SwitchFn::Sat { inv_phi: 1.0 / 0.05 }),
        law(Gain::Fixed(3.5), SwitchFn::Sign),
    ]
}

#[test]
fn the_plain_law_gives_the_general_laws_bits() {
    let limits = Limits::default();
    let mut seed = 7;
    let (mut compared, mut inside) = (0, 0);
    for l in laws() {
        assert!(l.plain_stage(&limits));
        let mut st = l.start();
        for round in 0..5000 {
            // states from tiny to large (inside and outside the boundary layer), the gain moving
            let scale = 10f64.powi(round % 9 - 6);
            let xs = SVector::from([uniform(&mut seed), uniform(&mut seed), uniform(&mut seed)]) * scale;
            let z = uniform(&mut seed) * scale;
            let yd = uniform(&mut seed);
            st.k = 25.0 * (uniform(&mut seed) + 1.0);
            st.integral.z = z;
            let k = l.stage_gain(&st);
            let general = l.grid(&st, &limits, &LimitsState::default(), &xs, (yd, 0.3));
            assert_eq!(bits(&l.plain(&xs, z, yd, k)), bits(&general), "grid at {xs:?}, z {z}, yd {yd}");
            for span in [Span::Half, Span::Step] {
                let (u, dz) = l.stage(&st, &limits, &xs, z, (yd, 0.3), general.u, span);
                let (pu, pdz) = l.stage_plain(&xs, z, yd, k);
                assert_eq!((pu.to_bits(), pdz.to_bits()), (u.to_bits(), dz.to_bits()), "stage at {xs:?}");
            }
            compared += 1;
            inside += usize::from(general.sigma.abs() < 0.05);
        }
    }
    assert_eq!(compared, 20_000);
    assert!(inside > 4000, "sigma inside the boundary layer at {inside} of the states");
}

#[test]
fn a_non_finite_state_gives_the_general_laws_signals() {
    let limits = Limits::default();
    for l in laws() {
        let st = l.start();
        for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let xs = SVector::from([0.1, v, -0.2]);
            let general = l.grid(&st, &limits, &LimitsState::default(), &xs, (0.5, 0.0));
            let plain = l.plain(&xs, 0.0, 0.5, l.stage_gain(&st));
            assert_eq!(bits(&plain), bits(&general), "at x[1] = {v}");
            assert_eq!(plain.limited, general.limited);
        }
    }
}

#[test]
fn only_the_continuous_unlimited_law_without_anti_windup_is_plain() {
    let base = laws()[0];
    let none = Limits::default();
    assert!(base.plain_stage(&none));
    let limited = [
        Limits { max_abs: Some(0.4), rate: None },
        Limits { max_abs: None, rate: Some(RateSteps::new(1.0, 0.001, 0.01)) },
    ];
    for lim in &limited {
        assert!(!base.plain_stage(lim), "{lim:?}");
    }
    let held = FrsmcLaw { timing: Timing::Held, ..base };
    let digital = FrsmcLaw {
        timing: Timing::Digital(DigitalLaw { g_phi_i: SVector::from([0.1, 0.2, 0.0]), inv_g_gamma: -8.5, t: 0.02 }),
        ..base
    };
    let conditional = FrsmcLaw { windup: Windup::Conditional, ..base };
    let back = FrsmcLaw { windup: Windup::Back { gain: 0.3 }, ..base };
    let bound = FrsmcLaw { gain: Gain::Bound { alpha: SVector::from([0.1, 0.2, 0.3]), offset: 0.5 }, ..base };
    let mut classic = base;
    classic.surface.classic = true;
    for (name, l) in [
        ("held", held),
        ("digital", digital),
        ("conditional", conditional),
        ("back", back),
        ("bound", bound),
        ("classic", classic),
    ] {
        assert!(!l.plain_stage(&none), "{name}");
    }
}
