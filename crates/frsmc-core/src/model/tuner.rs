//! The fuzzy switching-gain tuner of section III.2 (Tables 1-2, Fig. 5, eqs. 14-17), built from
//! a [`crate::config::TunerConfig`]; see that module for the rules and the defuzzifiers.

use crate::config::{Defuzzifier, TunerConfig, MAX_SETS};
use crate::error::{positive, Error, Result};

/// Triangular membership; `a == c` or `c == b` give a vertical edge (a shoulder).
#[inline]
fn membership(x: f64, t: &[f64; 3]) -> f64 {
    let [a, c, b] = *t;
    if x < a || x > b {
        0.0
    } else if x < c {
        (x - a) / (c - a)
    } else if x > c {
        (b - x) / (b - c)
    } else {
        1.0
    }
}

/// The largest power of two not above `x` (> 0, finite), found exactly from the exponent bits.
fn power_of_two_below(x: f64) -> f64 {
    if !(x.is_finite() && x >= f64::MIN_POSITIVE) {
        return 1.0;
    }
    f64::from_bits(x.to_bits() & 0x7ff0_0000_0000_0000)
}

/// A validated tuner, ready to evaluate without allocating.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FuzzyTuner {
    g: [[f64; 3]; MAX_SETS],
    ng: usize,
    dg: [[f64; 3]; MAX_SETS],
    ndg: usize,
    dk: [[f64; 3]; MAX_SETS],
    ndk: usize,
    g_u: [f64; 2],
    dg_u: [f64; 2],
    dk_u: [f64; 2],
    rules: [[u8; MAX_SETS]; MAX_SETS],
    defuzzifier: Defuzzifier,
    sigma_scale: f64,
    dsigma_scale: f64,
    dk_scale: f64,
    /// The DK sets and universe are stored divided by this power of two, so that the
    /// defuzzifiers' sums and moments stay finite for universes up to the largest float (an
    /// exact rescaling: 1 for the paper's [-1, 1]).
    dk_unit: f64,
}

fn load_sets(field: &str, sets: &[[f64; 3]], universe: [f64; 2]) -> Result<([[f64; 3]; MAX_SETS], usize)> {
    let [lo, hi] = universe;
    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
        return Err(Error::invalid(
            format!("{field}_universe"),
            format!("[{lo}, {hi}]"),
            "must be two finite numbers lo < hi",
        ));
    }
    if sets.is_empty() || sets.len() > MAX_SETS {
        return Err(Error::shape(
            format!("{field}_sets"),
            format!("1 to {MAX_SETS} triangles"),
            format!("{} triangles", sets.len()),
        ));
    }
    let mut out = [[0.0; 3]; MAX_SETS];
    for (i, t) in sets.iter().enumerate() {
        let [a, c, b] = *t;
        if !(a.is_finite() && c.is_finite() && b.is_finite() && a <= c && c <= b && a < b) {
            return Err(Error::invalid(
                format!("{field}_sets[{i}]"),
                format!("[{a}, {c}, {b}]"),
                "a triangle must be finite [left, centre, right] with left <= centre <= right and left < right",
            ));
        }
        if b <= lo || a >= hi {
            return Err(Error::invalid(
                format!("{field}_sets[{i}]"),
                format!("[{a}, {c}, {b}]"),
                &format!("must overlap the universe [{lo}, {hi}]"),
            ));
        }
        out[i] = *t;
    }
    Ok((out, sets.len()))
}

impl FuzzyTuner {
    /// Validates a configuration and builds the tuner.
    pub fn new(cfg: &TunerConfig) -> Result<Self> {
        Self::with_prefix(cfg, "tuner")
    }

    /// As [`FuzzyTuner::new`], naming fields under `prefix`.
    pub fn with_prefix(cfg: &TunerConfig, prefix: &str) -> Result<Self> {
        let (g, ng) = load_sets(&format!("{prefix}.g"), &cfg.g_sets, cfg.g_universe)?;
        let (dg, ndg) = load_sets(&format!("{prefix}.dg"), &cfg.dg_sets, cfg.dg_universe)?;
        let (mut dk, ndk) = load_sets(&format!("{prefix}.dk"), &cfg.dk_sets, cfg.dk_universe)?;
        let largest = dk[..ndk].iter().flatten().chain(&cfg.dk_universe).fold(0.0f64, |m, v| m.max(v.abs()));
        let dk_unit = power_of_two_below(largest);
        for t in &mut dk[..ndk] {
            for v in t.iter_mut() {
                *v /= dk_unit;
            }
        }
        let dk_u = [cfg.dk_universe[0] / dk_unit, cfg.dk_universe[1] / dk_unit];
        let dk_scale = positive(&format!("{prefix}.dk_scale"), cfg.dk_scale)?;
        let reach = dk_scale * cfg.dk_universe[0].abs().max(cfg.dk_universe[1].abs());
        if !reach.is_finite() {
            return Err(Error::invalid(
                format!("{prefix}.dk_scale"),
                format!("{dk_scale:e}"),
                &format!("dk_scale times the DK universe overflows ({reach:e})"),
            ));
        }
        if cfg.rules.len() != ng {
            return Err(Error::shape(
                format!("{prefix}.rules"),
                format!("{ng} rows (one per G set)"),
                format!("{} rows", cfg.rules.len()),
            ));
        }
        let mut rules = [[0u8; MAX_SETS]; MAX_SETS];
        for (i, row) in cfg.rules.iter().enumerate() {
            if row.len() != ndg {
                return Err(Error::shape(
                    format!("{prefix}.rules[{i}]"),
                    format!("{ndg} entries (one per DG set)"),
                    format!("{} entries", row.len()),
                ));
            }
            for (j, &r) in row.iter().enumerate() {
                if r >= ndk {
                    return Err(Error::invalid(
                        format!("{prefix}.rules[{i}][{j}]"),
                        r,
                        &format!("must index a DK set, 0..{ndk}"),
                    ));
                }
                #[allow(clippy::cast_possible_truncation)]
                {
                    rules[i][j] = r as u8;
                }
            }
        }
        Ok(FuzzyTuner {
            g,
            ng,
            dg,
            ndg,
            dk,
            ndk,
            g_u: cfg.g_universe,
            dg_u: cfg.dg_universe,
            dk_u,
            rules,
            defuzzifier: cfg.defuzzifier,
            sigma_scale: positive(&format!("{prefix}.sigma_scale"), cfg.sigma_scale)?,
            dsigma_scale: positive(&format!("{prefix}.dsigma_scale"), cfg.dsigma_scale)?,
            dk_scale,
            dk_unit,
        })
    }

    /// Calls `f(w_j, consequent_j)` for every fired rule j at the (saturated) inputs, with the
    /// firing strength `w_j = min(mu_G, mu_DG)` of eq. (14).
    #[inline]
    #[allow(clippy::needless_range_loop)] // parallel fixed-size tables indexed together
    fn fire(&self, g: f64, dg: f64, mut f: impl FnMut(f64, usize)) {
        let g = g.clamp(self.g_u[0], self.g_u[1]);
        let dg = dg.clamp(self.dg_u[0], self.dg_u[1]);
        let mut mu_dg = [0.0; MAX_SETS];
        for j in 0..self.ndg {
            mu_dg[j] = membership(dg, &self.dg[j]);
        }
        for i in 0..self.ng {
            let mg = membership(g, &self.g[i]);
            if mg == 0.0 {
                continue;
            }
            for j in 0..self.ndg {
                let w = mg.min(mu_dg[j]);
                if w > 0.0 {
                    f(w, self.rules[i][j] as usize);
                }
            }
        }
    }

    /// The normalised output DK for normalised inputs G and DG (saturated to their universes).
    /// Returns 0 when no rule fires (possible only with sets that leave gaps). NaN inputs give 0.
    #[must_use]
    pub fn evaluate(&self, g: f64, dg: f64) -> f64 {
        if g.is_nan() || dg.is_nan() {
            return 0.0;
        }
        match self.defuzzifier {
            Defuzzifier::CenterAverage => {
                // eq. (16) as intended: sum w_j c_j / sum w_j
                let (mut num, mut den) = (0.0, 0.0);
                self.fire(g, dg, |w, m| {
                    num += w * self.dk[m][1];
                    den += w;
                });
                if den > 0.0 {
                    num / den * self.dk_unit
                } else {
                    0.0
                }
            }
            Defuzzifier::Centroid => {
                // Strength of each output set: max over the rules that conclude it.
                let mut s = [0.0f64; MAX_SETS];
                self.fire(g, dg, |w, m| s[m] = s[m].max(w));
                self.centroid(&s) * self.dk_unit
            }
        }
    }

    /// delta k = dk_scale * DK(|sigma|/sigma_scale, delta|sigma|/dsigma_scale), eq. (17)'s increment.
    #[inline]
    #[must_use]
    pub fn delta_k(&self, abs_sigma: f64, delta_abs_sigma: f64) -> f64 {
        self.dk_scale * self.evaluate(abs_sigma / self.sigma_scale, delta_abs_sigma / self.dsigma_scale)
    }

    /// Exact centroid of `mu(y) = max_m s_m tri_m(y)` over the output universe.
    ///
    /// `mu` is piecewise linear; its kinks lie at the triangles' vertices and where two edge
    /// lines cross. Between consecutive kinks it is one straight line, found exactly from two
    /// interior points (so vertical edges are handled), and integrated in closed form.
    #[allow(clippy::needless_range_loop)]
    fn centroid(&self, s: &[f64; MAX_SETS]) -> f64 {
        let [lo, hi] = self.dk_u;
        // Edge lines (slope, intercept) of the active sets.
        let mut lines = [(0.0f64, 0.0f64, 0usize); 2 * MAX_SETS];
        let mut nl = 0;
        let mut pts = [0.0f64; 2 + 3 * MAX_SETS + (2 * MAX_SETS) * (2 * MAX_SETS - 1) / 2];
        let mut np = 0;
        pts[np] = lo;
        pts[np + 1] = hi;
        np += 2;
        for m in 0..self.ndk {
            if s[m] <= 0.0 {
                continue;
            }
            let [a, c, b] = self.dk[m];
            for v in [a, c, b] {
                if v > lo && v < hi {
                    pts[np] = v;
                    np += 1;
                }
            }
            if c > a {
                let k = s[m] / (c - a);
                lines[nl] = (k, -k * a, m);
                nl += 1;
            }
            if b > c {
                let k = -s[m] / (b - c);
                lines[nl] = (k, -k * b, m);
                nl += 1;
            }
        }
        if nl == 0 && (0..self.ndk).all(|m| s[m] <= 0.0) {
            return 0.0;
        }
        for i in 0..nl {
            for j in (i + 1)..nl {
                let (k1, d1, m1) = lines[i];
                let (k2, d2, m2) = lines[j];
                if m1 != m2 && k1 != k2 {
                    let y = (d2 - d1) / (k1 - k2);
                    if y > lo && y < hi {
                        pts[np] = y;
                        np += 1;
                    }
                }
            }
        }
        let pts = &mut pts[..np];
        pts.sort_unstable_by(f64::total_cmp);
        let mu = |y: f64| {
            let mut v = 0.0f64;
            for m in 0..self.ndk {
                if s[m] > 0.0 {
                    v = v.max(s[m] * membership(y, &self.dk[m]));
                }
            }
            v
        };
        let (mut area, mut moment) = (0.0, 0.0);
        for w in pts.windows(2) {
            let (p, q) = (w[0], w[1]);
            let len = q - p;
            if len <= 0.0 {
                continue;
            }
            let m1 = mu(p + len / 3.0);
            let m2 = mu(p + 2.0 * len / 3.0);
            // The line through the two interior points, at the ends.
            let fp = 2.0 * m1 - m2;
            let fq = 2.0 * m2 - m1;
            area += 0.5 * len * (fp + fq);
            moment += len / 6.0 * (p * (2.0 * fp + fq) + q * (fp + 2.0 * fq));
        }
        if area > 0.0 {
            moment / area
        } else {
            0.0
        }
    }

    /// Centres of the DK sets (for reporting).
    #[must_use]
    pub fn dk_centres(&self) -> Vec<f64> {
        self.dk[..self.ndk].iter().map(|t| t[1] * self.dk_unit).collect()
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::needless_range_loop)]
mod tests {
    use super::*;

    fn paper() -> FuzzyTuner {
        FuzzyTuner::new(&TunerConfig::default()).unwrap()
    }

    #[test]
    fn all_twenty_rules_at_their_centres() {
        let cfg = TunerConfig::default();
        for defuzz in [Defuzzifier::CenterAverage, Defuzzifier::Centroid] {
            let t = FuzzyTuner::new(&TunerConfig { defuzzifier: defuzz, ..cfg.clone() }).unwrap();
            for (i, row) in cfg.rules.iter().enumerate() {
                for (j, &r) in row.iter().enumerate() {
                    let out = t.evaluate(cfg.g_sets[i][1], cfg.dg_sets[j][1]);
                    let want = cfg.dk_sets[r][1];
                    if defuzz == Defuzzifier::CenterAverage {
                        assert!((out - want).abs() < 1e-15, "rule ({i},{j}): {out} vs {want}");
                    } else if want.abs() < 1.0 - 1e-12 {
                        // A lone symmetric triangle inside the universe has its centre as centroid.
                        assert!((out - want).abs() < 1e-12, "rule ({i},{j}): {out} vs {want}");
                    } else {
                        // PB is cut at the universe's edge: centroid of its left half.
                        assert!((out - (want - (1.0 / 3.0) / 3.0)).abs() < 1e-12, "rule ({i},{j}): {out}");
                    }
                }
            }
        }
    }

    fn numeric_centroid(t: &FuzzyTuner, s: &[f64; MAX_SETS]) -> f64 {
        let [lo, hi] = t.dk_u;
        let n = 400_000;
        let h = (hi - lo) / f64::from(n);
        let (mut a, mut m) = (0.0, 0.0);
        for i in 0..n {
            let y = lo + (f64::from(i) + 0.5) * h;
            let mut v = 0.0f64;
            for k in 0..t.ndk {
                v = v.max(s[k] * membership(y, &t.dk[k]));
            }
            a += v * h;
            m += v * y * h;
        }
        m / a
    }

    #[test]
    fn closed_form_centroid_matches_numerical_integral() {
        let t = paper();
        let cases: [[f64; MAX_SETS]; 4] = [
            [0.0, 0.3, 0.7, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 0.2, 0.9, 0.4, 0.6, 0.0, 0.0],
            [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.0, 0.0],
            [0.0, 0.0, 0.0, 0.0, 0.0, 0.25, 1.0, 0.0, 0.0],
        ];
        for s in &cases {
            let exact = t.centroid(s);
            let num = numeric_centroid(&t, s);
            // Midpoint rule on a piecewise-linear integrand with a few kinks: error O(h^2).
            assert!((exact - num).abs() < 1e-9, "{exact} vs {num}");
        }
    }

    #[test]
    fn saturates_and_stays_in_universe() {
        let t = paper();
        assert_eq!(t.evaluate(5.0, 9.0), t.evaluate(1.0, 1.0));
        assert_eq!(t.evaluate(-3.0, -9.0), t.evaluate(0.0, -1.0));
        for i in 0..=20 {
            for j in 0..=20 {
                let v = t.evaluate(f64::from(i) / 20.0, f64::from(j) / 10.0 - 1.0);
                assert!((-1.0..=1.0).contains(&v));
            }
        }
        assert_eq!(t.evaluate(f64::NAN, 0.0), 0.0);
    }

    #[test]
    fn bad_configs_are_refused() {
        let base = TunerConfig::default();
        let mut c = base.clone();
        c.rules[1][2] = 7;
        let e = FuzzyTuner::new(&c).unwrap_err().to_string();
        assert!(e.contains("tuner.rules[1][2]"), "{e}");
        let mut c = base.clone();
        c.rules.pop();
        assert!(FuzzyTuner::new(&c).unwrap_err().to_string().contains("tuner.rules"));
        let mut c = base.clone();
        c.g_sets[0] = [0.5, 0.2, 0.9];
        assert!(FuzzyTuner::new(&c).unwrap_err().to_string().contains("tuner.g_sets[0]"));
        let mut c = base.clone();
        c.dsigma_scale = -1.0;
        assert!(FuzzyTuner::new(&c).unwrap_err().to_string().contains("dsigma_scale"));
        let mut c = base;
        c.dk_universe = [1.0, -1.0];
        assert!(FuzzyTuner::new(&c).unwrap_err().to_string().contains("tuner.dk_universe"));
    }
}
