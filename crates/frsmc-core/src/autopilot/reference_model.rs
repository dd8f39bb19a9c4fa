//! The third-order reference model of a heading demand (Fossen 2021, the reference models of
//! the guidance chapter: the low-pass filter (s + wn)(s^2 + 2 zeta wn s + wn^2) with a saturated
//! velocity), integrated by forward Euler at the controller's sample time, as in the reference
//! implementation's `refModel3`.

/// The reference model's state: desired position, velocity and acceleration.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ReferenceModel3 {
    /// Desired position x_d.
    pub x: f64,
    /// Desired velocity v_d; clamped to +-v_max at the start of each step, so the value
    /// after a step may exceed it by one step's worth of acceleration.
    pub v: f64,
    /// Desired acceleration a_d.
    pub a: f64,
}

impl ReferenceModel3 {
    /// One forward-Euler step towards `target` with natural frequency `wn` (rad/s), damping
    /// ratio `zeta` and velocity limit `v_max`:
    /// `j_d = wn^3 (target - x_d) - (2 zeta + 1) wn^2 v_d - (2 zeta + 1) wn a_d`.
    #[inline]
    pub fn step(&mut self, target: f64, wn: f64, zeta: f64, v_max: f64, dt: f64) {
        // The clamp comes before the jerk (not after the update) so that the velocity used by
        // the law in the same sample is the one the reference implementation uses.
        if self.v > v_max {
            self.v = v_max;
        } else if self.v < -v_max {
            self.v = -v_max;
        }
        let k = 2.0 * zeta + 1.0;
        let jerk = wn * wn * wn * (target - self.x) - k * (wn * wn) * self.v - k * wn * self.a;
        self.x += dt * self.v;
        self.v += dt * self.a;
        self.a += dt * jerk;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settles_on_the_target_and_respects_the_velocity_limit() {
        let mut m = ReferenceModel3::default();
        let v_max = 0.05;
        let mut peak: f64 = 0.0;
        for _ in 0..20_000 {
            m.step(1.0, 0.1, 1.0, v_max, 0.02);
            peak = peak.max(m.v);
        }
        assert!((m.x - 1.0).abs() < 1e-6, "x_d = {}", m.x);
        // One step's worth of acceleration above the limit at most.
        assert!(peak <= v_max + 0.02 * 0.01, "peak v_d = {peak}");
    }
}
