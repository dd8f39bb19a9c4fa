//! The digital FRSMC law (`sampled = true`, `discretization = "digital"`): the controller sees
//! the state every T and holds u (zero-order hold). Derivation in docs/digital.md.
//!
//! On the nominal model discretised over T, `x_{k+1} = Phi x_k + Gamma u_k` with
//! `Phi = e^{A_o T}` and `Gamma = int_0^T e^{A_o s} ds b`, and with the error integral of
//! eq. (5) accumulated at the samples, `z_{k+1} = z_k + T e_k`, the sliding function moves as
//! `sigma_{k+1} = sigma_k + g^T (Phi - I) x_k + lambda T e_k + g^T Gamma u_k`. The law picks
//! u_k so that `sigma_{k+1}` lands on the reaching law's target: the equivalent part cancels
//! the drift and the switching part moves sigma along the *exact* T-sample of the continuous
//! reaching dynamics `sigma' = -k s(sigma)` (a discrete reaching law in the sense of Gao, Wang
//! & Homaifa 1995, IEEE Trans. Ind. Electron. 42(2)). That map never crosses zero and
//! contracts for every k T / Phi, so the quasi-sliding band is set by the model mismatch over
//! one period, not by the gain; as T -> 0 both parts tend to eqs. (12)-(13).
//!
//! This module derives the coefficients (the zero-order hold); the law at a sample is
//! `frsmc-law`'s (`FrsmcLaw::sample`, `reaching_target`), the code that flies.

use nalgebra::{DMatrix, SMatrix, SVector};

#[cfg(test)]
use crate::model::gain::SwitchFn;

/// The largest 1-norm of `[[A, b], [0, 0]] T` whose exponential is computed: e^709 is the
/// largest exponential of f64, so beyond it Phi overflows; and a norm near the float limit
/// (or infinite) made the exponential's scaling-and-squaring loop run for ever (found by the
/// fuzz harness).
pub(crate) const ZOH_MAX_NORM: f64 = 700.0;

/// `(Phi, Gamma)` of the zero-order-hold discretisation over `t`, from the exponential of the
/// augmented matrix `[[A, b], [0, 0]] t` (whose top blocks are exactly Phi and Gamma); or the
/// matrix's 1-norm as the error when it exceeds [`ZOH_MAX_NORM`] or is not finite.
pub(crate) fn zoh<const NC: usize>(
    a: &SMatrix<f64, NC, NC>,
    b: &SVector<f64, NC>,
    t: f64,
) -> Result<(SMatrix<f64, NC, NC>, SVector<f64, NC>), f64> {
    let mut m = DMatrix::<f64>::zeros(NC + 1, NC + 1);
    for i in 0..NC {
        for j in 0..NC {
            m[(i, j)] = a[(i, j)] * t;
        }
        m[(i, NC)] = b[i] * t;
    }
    let norm = (0..=NC).map(|j| m.column(j).iter().map(|v| v.abs()).sum::<f64>()).fold(0.0, f64::max);
    if norm.is_nan() || norm > ZOH_MAX_NORM {
        return Err(norm);
    }
    let e = m.exp();
    Ok((SMatrix::from_fn(|i, j| e[(i, j)]), SVector::from_fn(|i, _| e[(i, NC)])))
}

/// The platform's elementary functions (glibc's `exp` here): what the golden runs were
/// recorded with; one home, `frsmc-law`'s `std` feature (`frsmc_law::math`).
pub use frsmc_law::Host as StdMath;

/// `frsmc-law`'s exact T-sample of the reaching law (`frsmc_law::reaching_target`), with the
/// platform's `exp`.
#[cfg(test)]
fn reaching_target(sigma: f64, k: f64, t: f64, switching: SwitchFn) -> f64 {
    frsmc_law::reaching_target::<StdMath>(sigma, k, t, switching)
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn zoh_of_a_scalar_lag_is_the_closed_form() {
        let a = SMatrix::<f64, 1, 1>::new(-2.0);
        let b = SVector::<f64, 1>::new(3.0);
        let (phi, gamma) = zoh(&a, &b, 0.1).unwrap();
        assert!((phi[0] - (-0.2f64).exp()).abs() < 1e-15);
        assert!((gamma[0] - 3.0 * (1.0 - (-0.2f64).exp()) / 2.0).abs() < 1e-15);
    }

    #[test]
    fn zoh_of_a_double_integrator() {
        let a = SMatrix::<f64, 2, 2>::new(0.0, 1.0, 0.0, 0.0);
        let b = SVector::<f64, 2>::new(0.0, 1.0);
        let (phi, gamma) = zoh(&a, &b, 0.5).unwrap();
        assert!((phi[(0, 1)] - 0.5).abs() < 1e-15 && (phi[(0, 0)] - 1.0).abs() < 1e-15);
        assert!((gamma[0] - 0.125).abs() < 1e-15 && (gamma[1] - 0.5).abs() < 1e-15);
    }

    #[test]
    fn a_zoh_beyond_the_float_range_is_refused_not_computed() {
        // A nominal A near the float limit hung the exponential's squaring loop.
        let b = SVector::<f64, 1>::new(1.0);
        for a in [1e300, f64::MAX, 1e3] {
            let err = zoh(&SMatrix::<f64, 1, 1>::new(a), &b, 1.0).unwrap_err();
            assert!(err.is_nan() || err > ZOH_MAX_NORM, "{a}: {err}");
        }
        assert!(zoh(&SMatrix::<f64, 1, 1>::new(-600.0), &b, 1.0).is_ok());
    }

    #[test]
    fn a_gain_near_the_float_limit_still_switches() {
        // Issue 25, item 5: 2 k T overflowed to inf above k ~ 9e307, the layer became infinite
        // and the target equalled sigma (the run of gain 0). Past 2 k T > Phi and |sigma| the
        // target no longer depends on k: sigma e^{-1/2}.
        let sat = SwitchFn::Sat { inv_phi: 1.0 / 0.05 };
        let expected = 0.3 * (-0.5f64).exp();
        for k in [1e10, 1e200, 9e307, 1e308, f64::MAX] {
            for t in [0.01, 1.0, 10.0] {
                let got = reaching_target(0.3, k, t, sat);
                assert!((got - expected).abs() < 1e-15, "k {k:e} T {t}: {got} (sigma unmoved: 0.3)");
                assert_eq!(reaching_target(0.3, k, t, SwitchFn::Sign), 0.0, "k {k:e} T {t}");
            }
        }
    }

    #[test]
    fn reaching_target_never_crosses_zero_and_matches_the_flow() {
        let sat = SwitchFn::Sat { inv_phi: 1.0 / 0.05 };
        for sigma in [-3.0, -0.06, -0.01, 0.0, 0.02, 0.05, 1.0] {
            for k in [0.0, 0.1, 5.0, 50.0, 1e4] {
                for f in [SwitchFn::Sign, sat] {
                    let next = reaching_target(sigma, k, 0.05, f);
                    assert!(next.abs() <= sigma.abs() && next * sigma >= 0.0, "{sigma} {k} -> {next}");
                }
            }
        }
        // Outside the layer for the whole period: a straight line at rate k.
        assert!((reaching_target(1.0, 2.0, 0.1, sat) - 0.8).abs() < 1e-15);
        // Across the layer's edge, the flow integrated finely agrees; the layer is
        // max(Phi, 2 k T) = 0.4 here.
        let (k, t) = (2.0, 0.1);
        let mut s = 0.5f64;
        let n = 100_000;
        for _ in 0..n {
            s -= k * (s / 0.4).clamp(-1.0, 1.0) * t / f64::from(n);
        }
        assert!((reaching_target(0.5, k, t, sat) - s).abs() < 1e-5, "{s}");
        // With a layer wider than 2 k T it is the paper's Phi that acts.
        let mut s = 0.06f64;
        for _ in 0..n {
            s -= 0.1 * (s / 0.05).clamp(-1.0, 1.0) * t / f64::from(n);
        }
        assert!((reaching_target(0.06, 0.1, t, sat) - s).abs() < 1e-7, "{s}");
    }
}
