//! The paper's plant `x' = A x + B u + w(t, x)` of eq. (3) as one implementation of
//! [`Dynamics`]: A true (not the nominal A_o the law is designed on), B with m input columns
//! (the paper's plants have m = 1, B = b), and the disturbance terms of w(t, x).

use nalgebra::{SMatrix, SVector};

use crate::config::{Disturbance, PlantConfig};
use crate::dynamics::Dynamics;
use crate::error::{finite_vec, Error, Result};
use crate::model::{check_square, matrix, vector};

/// An LTI plant with its disturbances, in fixed-size form.
#[derive(Debug, Clone)]
pub struct LtiPlant<'a, const N: usize, const M: usize> {
    a: SMatrix<f64, N, N>,
    b: SMatrix<f64, N, M>,
    /// The first term of w(t, x) when it is the ocean current (the paper's only term), kept
    /// out of the list: evaluated in every stage, it then costs no loop and no dispatch.
    current: Option<StateSine<N>>,
    /// The terms after it, in order (all of them when the first is not the current).
    terms: Vec<Term<'a, N>>,
}

/// The ocean current's term of eq. (1), `v * amplitude * sin(phase - x[state])`.
#[derive(Debug, Clone, Copy)]
struct StateSine<const N: usize> {
    v: SVector<f64, N>,
    amplitude: f64,
    phase: f64,
    state: usize,
}

impl<const N: usize> StateSine<N> {
    /// The same expression as `Disturbance::scale`, so the sums are bit-identical.
    #[inline(always)]
    fn add_to(&self, dx: &mut SVector<f64, N>, x: &SVector<f64, N>) {
        *dx += self.v * (self.amplitude * (self.phase - x[self.state]).sin());
    }
}

/// A disturbance term of w(t, x) in the loop's form: the ocean current of eq. (1) with its
/// numbers inline (it is evaluated in every stage), the other terms through their config.
#[derive(Debug, Clone, Copy)]
enum Term<'a, const N: usize> {
    StateSine(StateSine<N>),
    /// `v * d.scale(t, x)`.
    Other {
        v: SVector<f64, N>,
        d: &'a Disturbance,
    },
}

impl<'a, const N: usize> Term<'a, N> {
    fn new(d: &'a Disturbance) -> Self {
        let v = vector::<N>(d.vector());
        match *d {
            Disturbance::StateSine { amplitude, phase, state, .. } => {
                Term::StateSine(StateSine { v, amplitude, phase, state })
            }
            _ => Term::Other { v, d },
        }
    }
}

/// The terms of w(t, x) in the loop's form: the leading current apart, then the others.
fn terms<const N: usize>(disturbances: &[Disturbance]) -> (Option<StateSine<N>>, Vec<Term<'_, N>>) {
    let mut terms: Vec<Term<'_, N>> = disturbances.iter().map(Term::new).collect();
    match terms.first() {
        Some(Term::StateSine(s)) => {
            let s = *s;
            terms.remove(0);
            (Some(s), terms)
        }
        _ => (None, terms),
    }
}

/// Checks every disturbance term against a plant of order `n`, naming `field[i]`.
pub(crate) fn check_disturbances(field: &str, ds: &[Disturbance], n: usize) -> Result<()> {
    for (i, d) in ds.iter().enumerate() {
        d.check(&format!("{field}[{i}]"), n)?;
    }
    Ok(())
}

/// The single loop's plant matrices, checked in the order (and with the names) the single-loop
/// schema has always used: `plant.a`, `plant.a_nominal`, `plant.b`, `plant.c`.
pub(crate) fn check_single_loop_plant(p: &PlantConfig, n: usize) -> Result<()> {
    check_square("plant.a", &p.a, n)?;
    if let Some(ao) = &p.a_nominal {
        check_square("plant.a_nominal", ao, n)?;
    }
    finite_vec("plant.b", &p.b, n)?;
    finite_vec("plant.c", &p.c, n)?;
    if p.b.iter().all(|v| *v == 0.0) {
        return Err(Error::invalid("plant.b", format!("{:?}", p.b), "must not be all zeros (no input)"));
    }
    Ok(())
}

impl<'a, const N: usize, const M: usize> LtiPlant<'a, N, M> {
    /// The plant from checked rows of A and of B; `disturbances` must have been checked.
    pub(crate) fn from_rows(a: &[Vec<f64>], b: &[Vec<f64>], disturbances: &'a [Disturbance]) -> Self {
        let (current, terms) = terms(disturbances);
        LtiPlant { a: matrix::<N>(a), b: SMatrix::from_fn(|i, j| b[i][j]), current, terms }
    }

    /// Checks and builds the general form's plant (`plant.a`, `plant.b` of n x m).
    pub(crate) fn try_new(a: &[Vec<f64>], b: &[Vec<f64>], disturbances: &'a [Disturbance]) -> Result<Self> {
        check_square("plant.a", a, N)?;
        if b.len() != N {
            return Err(Error::shape("plant.b", format!("{N}x{M}"), format!("{} rows", b.len())));
        }
        for (i, row) in b.iter().enumerate() {
            finite_vec(&format!("plant.b[{i}]"), row, M)?;
        }
        check_disturbances("plant.disturbances", disturbances, N)?;
        Ok(Self::from_rows(a, b, disturbances))
    }
}

impl<'a, const N: usize> LtiPlant<'a, N, 1> {
    /// The single loop's plant: A and the input vector b (checked by
    /// [`check_single_loop_plant`]).
    pub(crate) fn single_input(a: &[Vec<f64>], b: &[f64], disturbances: &'a [Disturbance]) -> Self {
        let (current, terms) = terms(disturbances);
        LtiPlant { a: matrix::<N>(a), b: SMatrix::from_fn(|i, _| b[i]), current, terms }
    }
}

impl<const N: usize, const M: usize> Dynamics<N, M> for LtiPlant<'_, N, M> {
    /// eq. (3a): `A x + B u + w(t, x)`.
    #[inline(always)]
    fn deriv(&self, t: f64, x: &SVector<f64, N>, u: &SVector<f64, M>) -> SVector<f64, N> {
        let mut dx = self.a * x;
        // Column by column, so that m = 1 is `A x + b u` to the bit.
        for j in 0..M {
            dx += self.b.column(j) * u[j];
        }
        if let Some(c) = &self.current {
            c.add_to(&mut dx, x);
        }
        for term in &self.terms {
            match term {
                Term::StateSine(s) => s.add_to(&mut dx, x),
                Term::Other { v, d } => dx += v * d.scale(t, x.as_slice()),
            }
        }
        dx
    }
}
