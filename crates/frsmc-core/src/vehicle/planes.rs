//! The mass matrices of a vehicle symmetric port to starboard (the centres of gravity and
//! buoyancy on the centre plane, no product of inertia coupling the planes): its longitudinal
//! motions (u, w, q) and its lateral ones (v, p, r) do not couple through M (Fossen 2021,
//! sec. 7.5 and 8.4, the decoupled models), so MRB, M and M^-1 are two 3x3 blocks each and
//! half their entries are zero (the REMUS 100; the NPS AUV II has products of inertia
//! between the planes, so not it). The derivative runs four times an RK4 step; these products
//! skip the zeros. They keep the order of nalgebra's dense products (column by column; for
//! MRB the first 3x3 block's terms summed before the second's), so they give the same bits:
//! `s + 0 y` is `s`. A vehicle whose planes couple keeps the dense products (`of` is `None`).

use frsmc_law::elementary::Real;
use nalgebra::Matrix6;

/// The longitudinal indices of nu.
const LON: [usize; 3] = [0, 2, 4];
/// The lateral indices of nu.
const LAT: [usize; 3] = [1, 3, 5];

/// Whether every entry of `m` between the two planes is exactly zero.
fn decoupled(m: &Matrix6<f64>) -> bool {
    LON.iter().all(|&i| LAT.iter().all(|&j| m[(i, j)] == 0.0 && m[(j, i)] == 0.0))
}

/// A 6x6 matrix's entries on the plane of each row, `[row][k]` for the row's plane's k-th index.
fn rows_on_planes(m: &Matrix6<f64>) -> [[f64; 3]; 6] {
    let mut out = [[0.0; 3]; 6];
    for (i, row) in out.iter_mut().enumerate() {
        let plane = if i % 2 == 0 { LON } else { LAT };
        for (k, &j) in plane.iter().enumerate() {
            row[k] = m[(i, j)];
        }
    }
    out
}

/// `M^-1 f` on the two planes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SplitInverse([[f64; 3]; 6]);

impl SplitInverse {
    /// `None` when the planes couple.
    pub(crate) fn of(m_inv: &Matrix6<f64>) -> Option<Self> {
        decoupled(m_inv).then(|| SplitInverse(rows_on_planes(m_inv)))
    }

    /// `M^-1 f`: a longitudinal row reads f_0, f_2, f_4, a lateral one f_1, f_3, f_5, in
    /// column order.
    #[inline(always)]
    pub(crate) fn times<R: Real>(&self, f: &[R; 6]) -> [R; 6] {
        let m = &self.0;
        let s = R::splat;
        let lon = |r: &[f64; 3]| s(r[0]) * f[0] + s(r[1]) * f[2] + s(r[2]) * f[4];
        let lat = |r: &[f64; 3]| s(r[0]) * f[1] + s(r[1]) * f[3] + s(r[2]) * f[5];
        [lon(&m[0]), lat(&m[1]), lon(&m[2]), lat(&m[3]), lon(&m[4]), lat(&m[5])]
    }
}

/// The momentum `(M11 v1 + M12 v2, M21 v1 + M22 v2)` of a symmetric 6x6 mass matrix (the
/// symmetrised MRB of the Coriolis term), v1 = (u, v, w), v2 = (p, q, r).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SplitMomentum([[f64; 3]; 6]);

impl SplitMomentum {
    /// `None` when the planes couple.
    pub(crate) fn of(m: &Matrix6<f64>) -> Option<Self> {
        decoupled(m).then(|| SplitMomentum(rows_on_planes(m)))
    }

    /// A longitudinal row reads u, w from v1 and q from v2; a lateral one v from v1 and p, r
    /// from v2 (each block's sum first, as `m11 * v1 + m12 * v2` adds them).
    #[inline(always)]
    pub(crate) fn times<R: Real>(&self, v1: &[R; 3], v2: &[R; 3]) -> ([R; 3], [R; 3]) {
        let m = &self.0;
        let s = R::splat;
        let lon = |r: &[f64; 3]| (s(r[0]) * v1[0] + s(r[1]) * v1[2]) + s(r[2]) * v2[1];
        let lat = |r: &[f64; 3]| s(r[0]) * v1[1] + (s(r[1]) * v2[0] + s(r[2]) * v2[2]);
        ([lon(&m[0]), lat(&m[1]), lon(&m[2])], [lat(&m[3]), lon(&m[4]), lat(&m[5])])
    }
}

/// `m v` of a dense matrix in nalgebra's order (column by column), on lanes.
#[inline(always)]
pub(crate) fn dense_times<R: Real, const N: usize>(m: &nalgebra::SMatrix<f64, N, N>, v: &[R; N]) -> [R; N] {
    let mut out = [R::splat(0.0); N];
    for (i, o) in out.iter_mut().enumerate() {
        let mut acc = R::splat(m[(i, 0)]) * v[0];
        for (j, vj) in v.iter().enumerate().skip(1) {
            acc = R::splat(m[(i, j)]) * *vj + acc;
        }
        *o = acc;
    }
    out
}
