//! The seam between a plant and the simulator: any system `x' = f(t, x, u)` with `N` states and
//! `M` inputs. The paper's LTI plant of eq. (3) is one implementation; the REMUS 100 vehicle
//! (Fossen 2021, section 8.4.2) is another. The controller never calls this: it works on its
//! own nominal model; the simulator integrates the true plant through this trait.

use nalgebra::SVector;

/// A continuous-time plant `x' = f(t, x, u)`.
///
/// Implementations must be cheap to call (it runs four times per RK4 step), allocate
/// nothing, and be pure: the same `(t, x, u)` gives the same bits.
pub trait Dynamics<const N: usize, const M: usize>: Sync {
    /// The state derivative at time `t`, state `x` and plant input `u`.
    fn deriv(&self, t: f64, x: &SVector<f64, N>, u: &SVector<f64, M>) -> SVector<f64, N>;

    /// A reason why `x` lies outside the model's domain (for example a pitch angle at +-90 deg,
    /// where the Euler-angle kinematics are singular), or `None` inside it. The simulator
    /// stops a run whose state leaves the domain with [`crate::Error::Diverged`] carrying this
    /// reason, instead of integrating into NaN.
    fn domain_error(&self, _x: &SVector<f64, N>) -> Option<String> {
        None
    }

    /// The absolute state at `x = 0`: a plant written about an operating point (the vehicle
    /// about its trim) returns that point, so that metrics reporting absolute values
    /// (`final_value`, `max_abs_fin`) can add it back. Zero by default.
    fn state_offset(&self) -> SVector<f64, N> {
        SVector::zeros()
    }

    /// The state holding the actual position of the actuator that input `input` drives (a
    /// servo's output), if the plant models one; `None` (the default) when the input acts
    /// directly, as in the paper's models.
    fn actuator_state(&self, _input: usize) -> Option<usize> {
        None
    }

    /// One step of the reference implementation's forward Euler
    /// ([`crate::sim::Stepping::Reference`]) from `x` under the input `u` held over the step,
    /// or `None` (the default) when the plant has no such stepping (the stepper then refuses
    /// `solver.stepping = "reference"` on it).
    fn reference_step(&self, _t: f64, _h: f64, _x: &SVector<f64, N>, _u: &SVector<f64, M>) -> Option<SVector<f64, N>> {
        None
    }
}
