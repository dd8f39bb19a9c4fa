//! The signals of one law evaluation, as the simulator checks, records and meters them and as
//! the vehicle logs them.

/// Signals of one law evaluation.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Signals {
    pub y: f64,
    pub sigma: f64,
    pub u: f64,
    pub u_nominal: f64,
    pub u_switch: f64,
    pub k: f64,
    pub limited: bool,
    /// The command sent to the actuator (after its magnitude and rate limits, before its
    /// servo lag); `u` is what the actuator applies, the same number without a lag.
    pub u_command: f64,
}

impl Signals {
    /// The law's demand before the actuator limits.
    #[inline(always)]
    #[must_use]
    pub fn u_cmd(&self) -> f64 {
        self.u_nominal + self.u_switch
    }

    /// The first non-finite signal, by name, if any.
    #[inline(always)]
    #[must_use]
    pub fn non_finite(&self) -> Option<(&'static str, f64)> {
        // One NaN test for all seven signals: their sum times 0 is 0 when every signal is finite,
        // and NaN when one is NaN or infinite (inf - inf and inf 0 are NaN). A sum of finite
        // signals that overflows reads NaN too, and the exact search below then finds nothing.
        let probe = (self.u + self.u_nominal + self.u_switch + self.sigma + self.k + self.y + self.u_command) * 0.0;
        if !probe.is_nan() {
            return None;
        }
        self.first_non_finite()
    }

    #[cold]
    #[inline(never)]
    fn first_non_finite(&self) -> Option<(&'static str, f64)> {
        [
            ("u", self.u),
            ("u_nominal", self.u_nominal),
            ("u_switch", self.u_switch),
            ("sigma", self.sigma),
            ("k", self.k),
            ("y", self.y),
            ("u_command", self.u_command),
        ]
        .into_iter()
        .find(|(_, v)| !v.is_finite())
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    fn with(i: usize, v: f64) -> Signals {
        let mut s = Signals {
            y: 0.3,
            sigma: -0.2,
            u: 1.5,
            u_nominal: 1.0,
            u_switch: 0.5,
            k: 2.0,
            limited: false,
            u_command: 1.5,
        };
        let f = [&mut s.u, &mut s.u_nominal, &mut s.u_switch, &mut s.sigma, &mut s.k, &mut s.y, &mut s.u_command];
        *f.into_iter().nth(i).unwrap() = v;
        s
    }

    #[test]
    fn the_first_non_finite_signal_is_named_and_finite_signals_pass_even_when_their_sum_overflows() {
        let names = ["u", "u_nominal", "u_switch", "sigma", "k", "y", "u_command"];
        for (i, name) in names.iter().enumerate() {
            for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let found = with(i, v).non_finite().unwrap();
                assert_eq!(found.0, *name);
                assert_eq!(found.1.to_bits(), v.to_bits());
            }
            // finite values whose sum overflows, or cancels exactly
            assert_eq!(with(i, f64::MAX).non_finite(), None);
            assert_eq!(with(i, -f64::MAX).non_finite(), None);
        }
        let big = Signals { u: f64::MAX, u_nominal: f64::MAX, u_command: f64::MAX, ..with(0, 1.0) };
        assert_eq!(big.non_finite(), None);
        // two infinities of opposite sign (their sum is NaN): the first is named
        let both = Signals { u_switch: f64::NEG_INFINITY, ..with(4, f64::INFINITY) };
        assert_eq!(both.non_finite().unwrap().0, "u_switch");
        assert_eq!(with(0, 1.0).non_finite(), None);
    }
}
