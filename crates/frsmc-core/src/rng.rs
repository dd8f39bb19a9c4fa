//! A small, reproducible random number generator for the sensor noise: xoshiro256++
//! (Blackman & Vigna 2021, "Scrambled linear pseudorandom number generators", ACM TOMS
//! 47(4)) seeded by SplitMix64 (Steele, Lea & Flood 2014, as the xoshiro authors recommend),
//! and standard normal variates by Marsaglia's polar method (Marsaglia & Bray 1964, SIAM
//! Review 6(3)). Everything is integer arithmetic plus `ln` and `sqrt`, so a stream is the
//! same bits on every machine; the state is four words on the stack and nothing allocates.

/// SplitMix64's output function (the finaliser of its state sequence).
#[inline]
fn splitmix_mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The SplitMix64 generator (only used to expand a seed into xoshiro's state).
#[derive(Debug, Clone, Copy)]
struct SplitMix64(u64);

impl SplitMix64 {
    #[inline]
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        splitmix_mix(self.0)
    }
}

/// xoshiro256++ with a cached second normal variate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rng {
    s: [u64; 4],
    spare: Option<f64>,
}

impl Rng {
    /// The generator whose state is SplitMix64's first four outputs from `seed`.
    #[must_use]
    pub fn from_seed(seed: u64) -> Self {
        let mut sm = SplitMix64(seed);
        Rng { s: [sm.next_u64(), sm.next_u64(), sm.next_u64(), sm.next_u64()], spare: None }
    }

    /// The stream of one channel of a run: the run's seed and the channel's index are mixed
    /// (through SplitMix64's finaliser) into the seed, so that the channels' streams differ
    /// and each depends on nothing else (not on the batch, its workers or its chunks).
    #[must_use]
    pub fn for_channel(seed: u64, channel: usize) -> Self {
        Rng::from_seed(splitmix_mix(seed) ^ splitmix_mix((channel as u64).wrapping_add(1)))
    }

    /// The next 64 random bits (the reference `next()` of xoshiro256++).
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[0].wrapping_add(s[3]).rotate_left(23).wrapping_add(s[0]);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// A uniform variate in `[0, 1)` with 53 random bits.
    #[inline]
    #[allow(clippy::cast_precision_loss)]
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A standard normal variate (mean 0, variance 1), by the polar method: a point drawn
    /// uniformly in the unit disc gives two independent normals; the second is kept for the
    /// next call.
    #[inline]
    pub fn normal(&mut self) -> f64 {
        if let Some(v) = self.spare.take() {
            return v;
        }
        loop {
            let a = 2.0 * self.uniform() - 1.0;
            let b = 2.0 * self.uniform() - 1.0;
            let r2 = a * a + b * b;
            if r2 > 0.0 && r2 < 1.0 {
                let f = (-2.0 * r2.ln() / r2).sqrt();
                self.spare = Some(b * f);
                return a * f;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // Reference values from an independent transcription of the authors' C code.
    #[test]
    fn splitmix64_reference_outputs() {
        let mut sm = SplitMix64(0);
        assert_eq!(sm.next_u64(), 0xe220_a839_7b1d_cdaf);
        assert_eq!(sm.next_u64(), 0x6e78_9e6a_a1b9_65f4);
    }

    #[test]
    fn xoshiro256pp_reference_outputs() {
        let mut r = Rng { s: [1, 2, 3, 4], spare: None };
        assert_eq!(r.next_u64(), 0x0280_0001);
        assert_eq!(r.next_u64(), 0x0380_0067);
        assert_eq!(r.next_u64(), 0x000c_c000_0380_0067);
        let mut r = Rng::from_seed(0);
        assert_eq!(r.next_u64(), 0x5317_5d61_490b_23df);
        assert_eq!(r.next_u64(), 0x61da_6f3d_c380_d507);
    }

    #[test]
    fn normals_have_zero_mean_unit_variance_and_gaussian_tails() {
        let mut r = Rng::for_channel(42, 0);
        let n = 200_000;
        let (mut s1, mut s2, mut s4, mut beyond2) = (0.0, 0.0, 0.0, 0usize);
        for _ in 0..n {
            let v = r.normal();
            s1 += v;
            s2 += v * v;
            s4 += v * v * v * v;
            if v.abs() > 2.0 {
                beyond2 += 1;
            }
        }
        let nf = f64::from(n);
        let mean = s1 / nf;
        let var = s2 / nf - mean * mean;
        // 5 standard errors: 5 / sqrt(n) for the mean, 5 sqrt(2 / n) for the variance.
        assert!(mean.abs() < 5.0 / nf.sqrt(), "mean {mean}");
        assert!((var - 1.0).abs() < 5.0 * (2.0 / nf).sqrt(), "variance {var}");
        assert!((s4 / nf - 3.0).abs() < 0.1, "kurtosis {}", s4 / nf);
        // P(|v| > 2) = 0.0455 for a normal.
        let p = beyond2 as f64 / nf;
        assert!((p - 0.0455).abs() < 0.003, "tail {p}");
    }

    #[test]
    fn channel_streams_are_reproducible_and_distinct() {
        let a: Vec<u64> = (0..8)
            .map({
                let mut r = Rng::for_channel(7, 0);
                move |_| r.next_u64()
            })
            .collect();
        let b: Vec<u64> = (0..8)
            .map({
                let mut r = Rng::for_channel(7, 0);
                move |_| r.next_u64()
            })
            .collect();
        let c: Vec<u64> = (0..8)
            .map({
                let mut r = Rng::for_channel(7, 1);
                move |_| r.next_u64()
            })
            .collect();
        assert_eq!(a, b);
        assert!(a.iter().all(|v| !c.contains(v)));
        assert_ne!(Rng::for_channel(7, 0), Rng::for_channel(8, 0));
    }
}
