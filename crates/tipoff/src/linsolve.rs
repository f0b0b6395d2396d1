//! A linear solver for the Newton matrices of a second-order system in first-order form.
//!
//! The state is `z = [q, v]` with `q' = v`, so the Jacobian is `J = [[0, I], [A_q, A_v]]` and
//! every Newton matrix the implicit methods factorise is `I - c J` (diffsol's BDF and SDIRK,
//! identity mass):
//!
//! ```text
//! [ I        -c I     ] [x]   [a]
//! [ -c A_q   I - c A_v] [y] = [b]
//! ```
//!
//! Eliminating `x = a + c y` leaves the half-size system `(B22 + c B21) y = b - B21 a` with
//! `B21 = -c A_q`, `B22 = I - c A_v`: one `n/2` LU instead of an `n` LU (8x fewer flops to
//! factorise, ~2.5x fewer per solve). The structure is checked exactly on every factorisation
//! of a new Jacobian (a matrix of the Jacobian already verified differs only in `c`, and its
//! top blocks `I - c [0, I]` are exact for any finite `c`); a matrix without it falls back to
//! a full LU, so the solver is correct for any matrix.
//!
//! # Diagonal plus low rank
//! The contact multipliers make `A = [A_q, A_v] = [D_q, D_v] + sum_k b_k l_k^T`: diagonal (every
//! modal equation is per-mode) plus one rank-one term per active contact (`b_k = M^-1 dG_k/dq`,
//! `l_k = dlambda_k/dz`; `System::jacobian` documents the derivation). The model publishes
//! these factors with each Jacobian ([`publish_low_rank`], per thread); when they reproduce the
//! Newton matrix (checked entry by entry to 1e-10 of each row's largest entry), the Schur
//! complement `S = D_s - B W^T` (`D_s = I - c D_v - c^2 D_q`, `W = c L_v + c^2 L_q`) is solved
//! by the Woodbury identity `S^-1 r = u + E K^-1 W^T u`, `u = D_s^-1 r`, `E = D_s^-1 B`,
//! `K = I - W^T E` (r x r, r <= 3: the shoes' terms and the aerodynamic force's, which adds a
//! third, `b_a (dN/dz)^T`): O(r n) per solve instead of the O(n^2) of the LU. Otherwise
//! (other factors, a near-singular `D_s` or `K`) the reduced LU above is used.

use std::cell::RefCell;

use diffsol_la::{
    LaError, LinearOp, LinearSolver, Matrix, MatrixCommon, NalgebraContext, NalgebraMat,
    NalgebraVec, Vector,
};
use nalgebra::{DMatrix, Dyn, LU};

/// `A = [diag(dq), diag(dv)] + sum_k b[k] l[k]^T` for `k < rank` (module docs); `l[k]` has `2 nq`
/// entries (`dlambda_k/dq`, then `dlambda_k/dv`). Rank at most [`MAX_RANK`]: the bearing shoes'
/// terms, then the aerodynamic force's (`crate::aero`).
#[derive(Clone, Debug, Default)]
pub(crate) struct LowRank {
    pub(crate) rank: usize,
    pub(crate) dq: Vec<f64>,
    pub(crate) dv: Vec<f64>,
    pub(crate) b: [Vec<f64>; MAX_RANK],
    pub(crate) l: [Vec<f64>; MAX_RANK],
}

/// The largest rank of [`LowRank`]: two shoes and the aerodynamic force.
pub(crate) const MAX_RANK: usize = 3;

thread_local! {
    /// The last published factors and their generation (bumped on every publication).
    static LOW_RANK: RefCell<(u64, LowRank)> = RefCell::new((0, LowRank::default()));
}

/// Publish the factors of the Jacobian just formed, or `None` when it could not be formed
/// (this thread's next factorisations check them against their matrix).
pub(crate) fn publish_low_rank(f: Option<&LowRank>) {
    LOW_RANK.with(|cell| {
        let mut g = cell.borrow_mut();
        g.0 += 1;
        match f {
            Some(f) => g.1.clone_from(f),
            None => g.1.rank = usize::MAX,
        }
    });
}

/// `|x| > bound`, false for NaN.
fn exceeds(x: f64, bound: f64) -> bool {
    x.abs() > bound
}

/// Whether rows `rows` of a lower column `col` of the Newton matrix match the low-rank
/// prediction off the diagonal, `-c (0 + sum_k b_k l_k)` (`k < b.len()`), to `tol`: one
/// branch-free zipped pass per rank.
fn off_diagonal_match(
    col: &[f64],
    tol: &[f64],
    b: &[Vec<f64>],
    [l0, l1, l2]: [f64; MAX_RANK],
    c: f64,
    rows: std::ops::Range<usize>,
) -> bool {
    let (col, tol) = (&col[rows.clone()], &tol[rows.clone()]);
    let mut good = true;
    match b {
        [] => {
            for (&x, &t) in col.iter().zip(tol) {
                good &= (x - 0.0 * -c).abs() <= t;
            }
        }
        [b0] => {
            for ((&x, &t), &b0) in col.iter().zip(tol).zip(&b0[rows]) {
                good &= (x - (0.0 + b0 * l0) * -c).abs() <= t;
            }
        }
        [b0, b1] => {
            let bs = b0[rows.clone()].iter().zip(&b1[rows]);
            for ((&x, &t), (&b0, &b1)) in col.iter().zip(tol).zip(bs) {
                good &= (x - (0.0 + b0 * l0 + b1 * l1) * -c).abs() <= t;
            }
        }
        [b0, b1, b2, ..] => {
            let bs = b0[rows.clone()]
                .iter()
                .zip(&b1[rows.clone()])
                .zip(&b2[rows]);
            for ((&x, &t), ((&b0, &b1), &b2)) in col.iter().zip(tol).zip(bs) {
                good &= (x - (0.0 + b0 * l0 + b1 * l1 + b2 * l2) * -c).abs() <= t;
            }
        }
    }
    good
}

/// Whether the factors have the shapes of a system with `nq` coordinates: rank at most 3,
/// `dq`, `dv` and each `b_k` of `nq` entries, each `l_k` of `2 nq`.
fn fits(f: &LowRank, nq: usize) -> bool {
    let (n, r) = (2 * nq, f.rank);
    r <= MAX_RANK
        && f.dq.len() == nq
        && f.dv.len() == nq
        && f.b[..r].iter().all(|b| b.len() == nq)
        && f.l[..r].iter().all(|l| l.len() == n)
}

/// The diagonals of both lower blocks of the Newton matrix `av` against the factors, to
/// 1e-10 of the larger of the two diagonal entries (the factors already matched the whole
/// matrix at another `c`).
fn diagonals_match(f: &LowRank, av: &[f64], nq: usize, c: f64) -> bool {
    let (n, r) = (2 * nq, f.rank);
    for i in 0..nq {
        let low = |j: usize| (0..r).map(|k| f.b[k][i] * f.l[k][j]).sum::<f64>();
        let left = -c * (low(i) + f.dq[i]);
        let right = 1.0 - c * (low(nq + i) + f.dv[i]);
        let (a_left, a_right) = (av[nq + i + n * i], av[nq + i + n * (nq + i)]);
        let t = 1e-10 * a_left.abs().max(a_right.abs()).max(f64::MIN_POSITIVE);
        if !((av[nq + i + n * i] - left).abs() <= t
            && (av[nq + i + n * (nq + i)] - right).abs() <= t)
        {
            return false;
        }
    }
    true
}

/// Woodbury factors of the Schur complement (module docs); buffers reused between
/// factorisations.
#[derive(Default)]
struct Woodbury {
    rank: usize,
    /// `c dq` (for `c A_q a`), `L_q`, `B`.
    c_dq: Vec<f64>,
    lq: [Vec<f64>; MAX_RANK],
    b: [Vec<f64>; MAX_RANK],
    inv_ds: Vec<f64>,
    e: [Vec<f64>; MAX_RANK],
    w: [Vec<f64>; MAX_RANK],
    k_inv: [[f64; MAX_RANK]; MAX_RANK],
    /// Per row: largest entry, then the check's tolerance.
    row_max: Vec<f64>,
}

impl Woodbury {
    /// Factors for the Newton matrix `av` (column-major, `n = 2 nq`, top blocks already
    /// checked) with step coefficient `c`. With `full_check` every entry of the lower blocks
    /// must match `f` to 1e-10 of its row's largest entry; without (the same published
    /// Jacobian already matched, only `c` may differ) the diagonals of both lower blocks, to
    /// 1e-10 of the larger of the two diagonal entries.
    /// Returns false if `f` does not reproduce the matrix or `D_s` or `K` is near singular.
    fn factor(&mut self, f: &LowRank, av: &[f64], nq: usize, c: f64, full_check: bool) -> bool {
        if !fits(f, nq) {
            return false;
        }
        let reproduced = if full_check {
            self.lower_blocks_match(f, av, nq, c)
        } else {
            diagonals_match(f, av, nq, c)
        };
        reproduced && self.factor_trusted(f, nq, c)
    }

    /// Factors for `I - c J` straight from `f` (no matrix to check them against: the caller
    /// formed `f` as the Jacobian's exact factors). False if `D_s` or `K` is near singular.
    fn factor_trusted(&mut self, f: &LowRank, nq: usize, c: f64) -> bool {
        if !fits(f, nq) || !self.invert_ds(f, nq, c) {
            return false;
        }
        self.take_factors(f, nq, c);
        if !self.invert_k(f.rank) {
            return false;
        }
        self.c_dq.resize(nq, 0.0);
        for (x, &d) in self.c_dq.iter_mut().zip(&f.dq[..nq]) {
            *x = c * d;
        }
        self.rank = f.rank;
        true
    }

    /// Every entry of the lower blocks, `a[nq + i, j] = [j == nq + i] - c A[i, j]`, against
    /// the factors, to 1e-10 of its row's largest entry.
    fn lower_blocks_match(&mut self, f: &LowRank, av: &[f64], nq: usize, c: f64) -> bool {
        let (n, r) = (2 * nq, f.rank);
        self.row_max.clear();
        self.row_max.resize(nq, 0.0);
        for col in av.chunks_exact(n).take(n) {
            // `m.max(|x|)` as a compare-select (it vectorises): the same value, NaN ignored.
            for (m, x) in self.row_max.iter_mut().zip(&col[nq..]) {
                let a = x.abs();
                *m = if a > *m { a } else { *m };
            }
        }
        // Tolerances per row, then each column's prediction against the matrix, fused into
        // one branch-free pass per column (it vectorises; NaN entries fail the comparison).
        for m in self.row_max.iter_mut() {
            *m = 1e-10 * m.max(f64::MIN_POSITIVE);
        }
        let tol = &self.row_max;
        for j in 0..n {
            let l0 = if r > 0 { f.l[0][j] } else { 0.0 };
            let l1 = if r > 1 { f.l[1][j] } else { 0.0 };
            let l2 = if r > 2 { f.l[2][j] } else { 0.0 };
            let col = &av[n * j + nq..n * (j + 1)];
            // The diagonal entry of this column (left or right block) is row `d`.
            let d = if j < nq { j } else { j - nq };
            let raw = match r {
                0 => 0.0,
                1 => 0.0 + f.b[0][d] * l0,
                2 => 0.0 + f.b[0][d] * l0 + f.b[1][d] * l1,
                _ => 0.0 + f.b[0][d] * l0 + f.b[1][d] * l1 + f.b[2][d] * l2,
            };
            let diag = if j < nq {
                -c * (raw + f.dq[d])
            } else {
                1.0 - c * (raw + f.dv[d])
            };
            let good = (col[d] - diag).abs() <= tol[d]
                && off_diagonal_match(col, tol, &f.b[..r], [l0, l1, l2], c, 0..d)
                && off_diagonal_match(col, tol, &f.b[..r], [l0, l1, l2], c, d + 1..nq);
            if !good {
                return false;
            }
        }
        true
    }

    /// `D_s^-1`, `D_s = I - c D_v - c^2 D_q`; false if an entry is near zero.
    fn invert_ds(&mut self, f: &LowRank, nq: usize, c: f64) -> bool {
        self.inv_ds.resize(nq, 0.0);
        let (inv, dv, dq) = (&mut self.inv_ds[..nq], &f.dv[..nq], &f.dq[..nq]);
        // Branch-free (it vectorises); one test of every entry after.
        let mut good = true;
        for i in 0..nq {
            let ds = 1.0 - c * dv[i] - c * c * dq[i];
            good &= exceeds(ds, 1e-8);
            inv[i] = 1.0 / ds;
        }
        good
    }

    /// `E = D_s^-1 B`, `W = c L_v + c^2 L_q`, and the `L_q`, `B` the solves use.
    fn take_factors(&mut self, f: &LowRank, nq: usize, c: f64) {
        let c2 = c * c;
        let inv_ds = &self.inv_ds[..nq];
        for k in 0..f.rank {
            let (e, w, lq, b) = (
                &mut self.e[k],
                &mut self.w[k],
                &mut self.lq[k],
                &mut self.b[k],
            );
            for v in [&mut *e, &mut *w, &mut *lq, &mut *b] {
                v.resize(nq, 0.0);
            }
            let (fb, fl) = (&f.b[k][..nq], &f.l[k][..2 * nq]);
            let (e, w, lq, b) = (&mut e[..nq], &mut w[..nq], &mut lq[..nq], &mut b[..nq]);
            for i in 0..nq {
                e[i] = fb[i] * inv_ds[i];
                w[i] = c * fl[nq + i] + c2 * fl[i];
                lq[i] = fl[i];
                b[i] = fb[i];
            }
        }
    }

    /// `K^-1`, `K = I - W^T E` (`r x r`); false if `K` is near singular.
    fn invert_k(&mut self, r: usize) -> bool {
        let mut kk = [[0.0; MAX_RANK]; MAX_RANK];
        for (a, row) in kk.iter_mut().enumerate().take(r) {
            for (b, x) in row.iter_mut().enumerate().take(r) {
                let dot: f64 = self.w[a].iter().zip(&self.e[b]).map(|(p, q)| p * q).sum();
                *x = if a == b { 1.0 } else { 0.0 } - dot;
            }
        }
        self.k_inv = match r {
            0 => [[0.0; MAX_RANK]; MAX_RANK],
            1 => {
                if !exceeds(kk[0][0], 1e-10) {
                    return false;
                }
                [[1.0 / kk[0][0], 0.0, 0.0], [0.0; 3], [0.0; 3]]
            }
            2 => {
                let det = kk[0][0] * kk[1][1] - kk[0][1] * kk[1][0];
                let scale = (kk[0][0] * kk[1][1]).abs() + (kk[0][1] * kk[1][0]).abs();
                if !exceeds(det, 1e-10 * scale) {
                    return false;
                }
                [
                    [kk[1][1] / det, -kk[0][1] / det, 0.0],
                    [-kk[1][0] / det, kk[0][0] / det, 0.0],
                    [0.0; 3],
                ]
            }
            _ => match inverse3(&kk) {
                Some(inv) => inv,
                None => return false,
            },
        };
        true
    }

    /// `bottom <- S^-1 (bottom - B21 top)`, then `top += c bottom` (module docs): the
    /// solution of the Newton system in place.
    ///
    /// One zipped pass per stage and rank (no bounds checks), the dot products accumulated in
    /// the passes that produce their operands; every entry and every sum gets the operations
    /// of the plain form (`x = y + c dq a; x += b_k proj_k (k < r); y = x / D_s`, sums from
    /// `-0.0` in index order like `Iterator::sum`).
    fn solve(&self, c: f64, top: &mut [f64], bottom: &mut [f64]) {
        let r = self.rank;
        let diag = self.c_dq.iter().zip(&self.inv_ds);
        match r {
            0 => {
                for ((y, x), (&cd, &id)) in bottom.iter_mut().zip(top.iter_mut()).zip(diag) {
                    *y = (*y + cd * *x) * id;
                    *x += c * *y;
                }
            }
            1 => {
                // r = b + c A_q a = b + c dq a + c B (L_q^T a).
                let mut p0 = -0.0;
                for (&l0, &a) in self.lq[0].iter().zip(top.iter()) {
                    p0 += l0 * a;
                }
                let proj0 = c * p0;
                // u = D_s^-1 r and W^T u.
                let mut u0 = -0.0;
                let rows = bottom.iter_mut().zip(top.iter()).zip(diag);
                for ((((y, &a), (&cd, &id)), &b0), &w0) in rows.zip(&self.b[0]).zip(&self.w[0]) {
                    *y = (*y + cd * a + b0 * proj0) * id;
                    u0 += w0 * *y;
                }
                // y = u + E K^-1 W^T u.
                let coef0 = -0.0 + self.k_inv[0][0] * u0;
                for ((y, x), &e0) in bottom.iter_mut().zip(top.iter_mut()).zip(&self.e[0]) {
                    *y += e0 * coef0;
                    *x += c * *y;
                }
            }
            2 => {
                let (mut p0, mut p1) = (-0.0, -0.0);
                let lq = self.lq[0].iter().zip(&self.lq[1]);
                for ((&l0, &l1), &a) in lq.zip(top.iter()) {
                    p0 += l0 * a;
                    p1 += l1 * a;
                }
                let (proj0, proj1) = (c * p0, c * p1);
                let (mut u0, mut u1) = (-0.0, -0.0);
                let rows = bottom.iter_mut().zip(top.iter()).zip(diag);
                let bw = self.b[0]
                    .iter()
                    .zip(&self.b[1])
                    .zip(self.w[0].iter().zip(&self.w[1]));
                for (((y, &a), (&cd, &id)), ((&b0, &b1), (&w0, &w1))) in rows.zip(bw) {
                    *y = (*y + cd * a + b0 * proj0 + b1 * proj1) * id;
                    u0 += w0 * *y;
                    u1 += w1 * *y;
                }
                let k = &self.k_inv;
                let coef0 = -0.0 + k[0][0] * u0 + k[0][1] * u1;
                let coef1 = -0.0 + k[1][0] * u0 + k[1][1] * u1;
                let es = self.e[0].iter().zip(&self.e[1]);
                for ((y, x), (&e0, &e1)) in bottom.iter_mut().zip(top.iter_mut()).zip(es) {
                    *y = *y + e0 * coef0 + e1 * coef1;
                    *x += c * *y;
                }
            }
            _ => self.solve_any_rank(c, top, bottom),
        }
    }

    /// [`Woodbury::solve`] for any rank (the aerodynamic force's third term): the same
    /// stages as the unrolled ranks, in loops over the rank.
    fn solve_any_rank(&self, c: f64, top: &mut [f64], bottom: &mut [f64]) {
        let r = self.rank;
        let mut proj = [0.0; MAX_RANK];
        for (k, p) in proj.iter_mut().enumerate().take(r) {
            let dot: f64 = self.lq[k].iter().zip(top.iter()).map(|(l, a)| l * a).sum();
            *p = c * dot;
        }
        let mut u = [0.0; MAX_RANK];
        for (i, (y, &a)) in bottom.iter_mut().zip(top.iter()).enumerate() {
            let mut x = *y + self.c_dq[i] * a;
            for (k, p) in proj.iter().enumerate().take(r) {
                x += self.b[k][i] * p;
            }
            *y = x * self.inv_ds[i];
            for (k, uk) in u.iter_mut().enumerate().take(r) {
                *uk += self.w[k][i] * *y;
            }
        }
        let mut coef = [0.0; MAX_RANK];
        for (a, ca) in coef.iter_mut().enumerate().take(r) {
            *ca = (0..r).map(|b| self.k_inv[a][b] * u[b]).sum();
        }
        for (i, (y, x)) in bottom.iter_mut().zip(top.iter_mut()).enumerate() {
            for (k, ck) in coef.iter().enumerate().take(r) {
                *y += self.e[k][i] * ck;
            }
            *x += c * *y;
        }
    }
}

/// The inverse of a 3 x 3 matrix by cofactors, `None` if its determinant is below 1e-10 of
/// the sum of the magnitudes of its terms (near singular, as the rank-2 test).
fn inverse3(m: &[[f64; MAX_RANK]; MAX_RANK]) -> Option<[[f64; MAX_RANK]; MAX_RANK]> {
    let cof = |i: usize, j: usize| {
        let (a, b) = ((i + 1) % 3, (i + 2) % 3);
        let (c, d) = ((j + 1) % 3, (j + 2) % 3);
        m[a][c] * m[b][d] - m[a][d] * m[b][c]
    };
    let det = m[0][0] * cof(0, 0) + m[0][1] * cof(0, 1) + m[0][2] * cof(0, 2);
    let scale = (0..3).map(|j| (m[0][j] * cof(0, j)).abs()).sum::<f64>();
    if !exceeds(det, 1e-10 * scale) {
        return None;
    }
    // inv[j][i] = cof(i, j) / det (the adjugate is the cofactors' transpose).
    Some(std::array::from_fn(|j| {
        std::array::from_fn(|i| cof(i, j) / det)
    }))
}

/// The Newton matrices `I - c J` of the stage solves of [`crate::esdirk`], factorised from
/// the Jacobian's diagonal-plus-low-rank factors directly (module docs; the model forms them
/// without the `n x n` matrix): the Woodbury solve, or, where it does not apply (a near-singular
/// `D_s` or `K`), a dense LU of the matrix the caller forms ([`StageSolver::factor_dense`]).
#[derive(Default)]
pub(crate) struct StageSolver {
    woodbury: Woodbury,
    /// `c` and `n/2` of the Woodbury factors.
    c: f64,
    nq: usize,
    /// The dense LU in use instead of the Woodbury factors.
    dense: Option<LU<f64, Dyn, Dyn>>,
}

impl StageSolver {
    /// Factorise `I - c J` for `J` with the acceleration rows `f` (`n = 2 nq` states); false
    /// where the Woodbury factors do not apply (then [`StageSolver::factor_dense`]).
    pub(crate) fn factor(&mut self, f: &LowRank, nq: usize, c: f64) -> bool {
        self.dense = None;
        self.c = c;
        self.nq = nq;
        self.woodbury.factor_trusted(f, nq, c)
    }

    /// Factorise `I - c J` from the Jacobian `jac` (column-major `n x n`) by a dense LU;
    /// false if the matrix is not finite or singular.
    pub(crate) fn factor_dense(&mut self, jac: &[f64], n: usize, c: f64) -> bool {
        let mut m = DMatrix::from_column_slice(n, n, jac);
        m *= -c;
        for i in 0..n {
            m[(i, i)] += 1.0;
        }
        if !m.iter().all(|x| x.is_finite()) {
            self.dense = None;
            return false;
        }
        let lu = m.lu();
        let ok = lu.is_invertible();
        self.dense = ok.then_some(lu);
        ok
    }

    /// `x <- (I - c J)^-1 x` with the last factorisation.
    pub(crate) fn solve(&self, x: &mut [f64]) {
        match &self.dense {
            Some(lu) => {
                let mut v = nalgebra::DVectorViewMut::from_slice(x, x.len());
                if !lu.solve_mut(&mut v) {
                    x.fill(f64::NAN);
                }
            }
            None => {
                let (top, bottom) = x.split_at_mut(self.nq);
                self.woodbury.solve(self.c, top, bottom);
            }
        }
    }
}

/// See the module docs.
#[derive(Default)]
pub struct SecondOrderLu {
    /// Buffer the Newton matrix is written into.
    matrix: Option<NalgebraMat<f64>>,
    factor: Option<Factor>,
    woodbury: Woodbury,
    /// Generation of the published factors that last reproduced this solver's matrix.
    verified: Option<u64>,
}

enum Factor {
    /// The half-size Schur complement, with `B21` and `c`.
    Reduced {
        nq: usize,
        c: f64,
        b21: DMatrix<f64>,
        lu: LU<f64, Dyn, Dyn>,
    },
    /// A full LU (the matrix lacked the structure).
    Full(LU<f64, Dyn, Dyn>),
    /// The Schur complement as diagonal plus low rank (module docs).
    LowRank { c: f64 },
}

fn failed() -> LaError {
    LaError::Other("LU solve failed (singular Newton matrix)".into())
}

impl LinearSolver<NalgebraMat<f64>> for SecondOrderLu {
    fn set_sparsity<
        C: LinearOp<V = NalgebraVec<f64>, T = f64, M = NalgebraMat<f64>, C = NalgebraContext>,
    >(
        &mut self,
        op: &C,
    ) {
        self.matrix = Some(NalgebraMat::zeros(op.nrows(), op.ncols(), *op.context()));
        self.factor = None;
    }

    fn set_linearisation<
        C: LinearOp<V = NalgebraVec<f64>, T = f64, M = NalgebraMat<f64>, C = NalgebraContext>,
    >(
        &mut self,
        op: &C,
    ) {
        let m = self
            .matrix
            .get_or_insert_with(|| NalgebraMat::zeros(op.nrows(), op.ncols(), *op.context()));
        op.matrix_inplace(m);
        let a: &DMatrix<f64> = m.inner();
        let n = a.nrows();
        let nq = n / 2;
        let c = if n % 2 == 0 && nq > 0 {
            -a[(0, nq)]
        } else {
            0.0
        };
        // Column-major storage: entry (i, j) at i + n j. The top blocks must be [I, -c I].
        let av = a.as_slice();
        // Off-diagonal entries by branch-free folds (they vectorise), then the diagonals.
        let off_zero = |col: &[f64], j: usize| {
            let nonzero = |part: &[f64]| part.iter().fold(false, |a, &x| a | (x != 0.0));
            !(nonzero(&col[..j]) | nonzero(&col[j + 1..]))
        };
        // A matrix from the Jacobian this solver already verified (no Jacobian published on
        // this thread since) differs only in `c`: its top blocks are `I + (-c) [0, I]`, exact
        // for every finite `c`, so the scan below would pass again and is skipped.
        let generation = LOW_RANK.with(|cell| cell.borrow().0);
        let same_jacobian = self.verified == Some(generation) && c.is_finite();
        let structured = same_jacobian
            || n % 2 == 0
                && nq > 0
                && (0..nq).all(|j| {
                    let left = &av[j * n..j * n + nq];
                    let right = &av[(nq + j) * n..(nq + j) * n + nq];
                    left[j] == 1.0 && right[j] == -c && off_zero(left, j) && off_zero(right, j)
                });
        if structured {
            let woodbury = &mut self.woodbury;
            let verified = &mut self.verified;
            let ok = LOW_RANK.with(|cell| {
                let g = cell.borrow();
                let full_check = *verified != Some(g.0);
                let ok = woodbury.factor(&g.1, av, nq, c, full_check);
                *verified = ok.then_some(g.0);
                ok
            });
            if ok {
                self.factor = Some(Factor::LowRank { c });
                return;
            }
        }
        self.factor = Some(if structured {
            // B21 = a[nq.., ..nq], S = a[nq.., nq..] + c B21, by plain loops over the columns
            // (nalgebra's view arithmetic allocated twice and cost ~30 instructions an entry;
            // the pseudo-rigid R.R. factorises ~5 000 times a launch).
            let mut b21 = DMatrix::<f64>::zeros(nq, nq);
            let mut s = DMatrix::<f64>::zeros(nq, nq);
            for (j, (bcol, scol)) in b21
                .as_mut_slice()
                .chunks_exact_mut(nq)
                .zip(s.as_mut_slice().chunks_exact_mut(nq))
                .enumerate()
            {
                let lower_left = &av[j * n + nq..(j + 1) * n];
                let lower_right = &av[(nq + j) * n + nq..(nq + j + 1) * n];
                for (((b, x), &l), &r) in bcol
                    .iter_mut()
                    .zip(scol.iter_mut())
                    .zip(lower_left)
                    .zip(lower_right)
                {
                    *b = l;
                    *x = r + c * l;
                }
            }
            Factor::Reduced {
                nq,
                c,
                b21,
                lu: s.lu(),
            }
        } else {
            Factor::Full(a.clone().lu())
        });
    }

    fn solve_in_place(&self, b: &mut NalgebraVec<f64>) -> Result<(), LaError> {
        let factor = self
            .factor
            .as_ref()
            .ok_or_else(|| LaError::Other("linear solver used before factorisation".into()))?;
        let b: &mut [f64] = b.inner_mut().as_mut_slice();
        match factor {
            Factor::Reduced { nq, c, b21, lu } => {
                let nq = *nq;
                let (top, bottom) = b.split_at_mut(nq);
                let mut y = nalgebra::DVectorViewMut::from_slice(bottom, nq);
                let top_v = nalgebra::DVectorView::from_slice(top, nq);
                y.gemv(-1.0, b21, &top_v, 1.0);
                if !lu.solve_mut(&mut y) {
                    return Err(failed());
                }
                for (x, yi) in top.iter_mut().zip(bottom.iter()) {
                    *x += c * yi;
                }
                Ok(())
            }
            Factor::LowRank { c } => {
                let nq = b.len() / 2;
                let (top, bottom) = b.split_at_mut(nq);
                self.woodbury.solve(*c, top, bottom);
                Ok(())
            }
            Factor::Full(lu) => {
                let n = b.len();
                let mut x = nalgebra::DVectorViewMut::from_slice(b, n);
                if lu.solve_mut(&mut x) {
                    Ok(())
                } else {
                    Err(failed())
                }
            }
        }
    }

    fn solve_transpose_in_place(&self, _b: &mut NalgebraVec<f64>) -> Result<(), LaError> {
        // Only adjoint sensitivities need it; the solver does not use them.
        Err(LaError::Other(
            "SecondOrderLu does not solve transposed systems".into(),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use diffsol_la::DenseMatrix;
    use nalgebra::DVector;

    /// A `LinearOp` that hands out a fixed matrix.
    struct Fixed(NalgebraMat<f64>);
    impl LinearOp for Fixed {
        type T = f64;
        type V = NalgebraVec<f64>;
        type M = NalgebraMat<f64>;
        type C = NalgebraContext;
        fn nrows(&self) -> usize {
            self.0.nrows()
        }
        fn ncols(&self) -> usize {
            self.0.ncols()
        }
        fn context(&self) -> &Self::C {
            self.0.context()
        }
        fn matrix_inplace(&self, y: &mut Self::M) {
            y.copy_from(&self.0);
        }
    }

    fn residual(a: &DMatrix<f64>, x: &NalgebraVec<f64>, b: &[f64]) -> f64 {
        let xv = DVector::from_fn(b.len(), |i, _| x[i]);
        let r = a * xv - DVector::from_column_slice(b);
        r.amax()
    }

    /// Solves agree with the defining equations for a structured matrix (reduced path) and an
    /// unstructured one (fallback): residual below 1e-12 for well-conditioned O(1) matrices.
    #[test]
    fn solves_structured_and_general_matrices() {
        let nq = 5;
        let n = 2 * nq;
        let c = 0.37;
        let mut a = DMatrix::<f64>::zeros(n, n);
        for i in 0..nq {
            a[(i, i)] = 1.0;
            a[(i, nq + i)] = -c;
            for j in 0..nq {
                a[(nq + i, j)] = -c * ((i * 7 + j * 3) as f64).sin();
                a[(nq + i, nq + j)] =
                    if i == j { 1.0 } else { 0.0 } - c * ((i + 2 * j) as f64).cos();
            }
        }
        let mut general = a.clone();
        general[(0, 1)] = 0.1;
        for (m, reduced) in [(a, true), (general, false)] {
            let ctx = NalgebraContext::default();
            let mat = NalgebraMat::zeros(n, n, ctx);
            let mut mat = mat;
            for j in 0..n {
                for i in 0..n {
                    mat.set_index(i, j, m[(i, j)]);
                }
            }
            let op = Fixed(mat);
            let mut ls = SecondOrderLu::default();
            ls.set_sparsity(&op);
            ls.set_linearisation(&op);
            assert_eq!(
                matches!(ls.factor, Some(Factor::Reduced { .. })),
                reduced,
                "path"
            );
            let b: Vec<f64> = (0..n).map(|i| (i as f64 + 1.0).ln()).collect();
            let mut x = NalgebraVec::from_slice(&b, ctx);
            ls.solve_in_place(&mut x).unwrap();
            let r = residual(&m, &x, &b);
            assert!(r < 1e-12, "residual {r:e} (reduced = {reduced})");
        }
    }

    /// Diagonal-plus-low-rank factors of rank `rank` for `nq` coordinates: O(1) entries whose
    /// Newton matrices are well conditioned at the `c` the tests use.
    fn low_rank_fixture(rank: usize, nq: usize) -> LowRank {
        let n = 2 * nq;
        LowRank {
            rank,
            dq: (0..nq).map(|i| -(1.0 + i as f64)).collect(),
            dv: (0..nq).map(|i| -0.1 * i as f64).collect(),
            b: [
                (0..nq).map(|i| (i as f64 * 0.7).sin()).collect(),
                (0..nq).map(|i| (i as f64 * 1.3).cos()).collect(),
                (0..nq).map(|i| 0.5 - (i as f64 * 0.3).sin()).collect(),
            ],
            l: [
                (0..n).map(|j| 0.3 * (j as f64 * 0.9).cos()).collect(),
                (0..n).map(|j| 0.2 * (j as f64 * 0.4).sin()).collect(),
                (0..n)
                    .map(|j| 0.25 * (j as f64 * 1.7 + 0.2).cos())
                    .collect(),
            ],
        }
    }

    /// A `Fixed` op of the Newton matrix `I - c J` for `J = [[0, I], [A_q, A_v]]`, `A` from
    /// low-rank factors.
    fn newton_matrix(f: &LowRank, nq: usize, c: f64) -> (DMatrix<f64>, Fixed) {
        let n = 2 * nq;
        let mut m = DMatrix::<f64>::zeros(n, n);
        for i in 0..nq {
            m[(i, i)] = 1.0;
            m[(i, nq + i)] = -c;
            for j in 0..n {
                let mut a: f64 = (0..f.rank).map(|k| f.b[k][i] * f.l[k][j]).sum();
                if j == i {
                    a += f.dq[i];
                }
                if j == nq + i {
                    a += f.dv[i];
                }
                m[(nq + i, j)] = if j == nq + i { 1.0 } else { 0.0 } - c * a;
            }
        }
        let ctx = NalgebraContext::default();
        let mut mat = NalgebraMat::zeros(n, n, ctx);
        for j in 0..n {
            for i in 0..n {
                mat.set_index(i, j, m[(i, j)]);
            }
        }
        (m, Fixed(mat))
    }

    /// The diagonal-plus-low-rank path: published factors that reproduce the matrix are used,
    /// also at a second step coefficient with the same publication (diagonal check only), and
    /// solve to a residual below 1e-12 (O(1) well-conditioned matrices); factors that do not
    /// reproduce it (one entry of `B` off by 0.1) fall back to the reduced LU, as does a
    /// publication of `None` (no Jacobian).
    #[test]
    fn low_rank_path_solves_and_falls_back() {
        let nq = 6;
        let n = 2 * nq;
        let ctx = NalgebraContext::default();
        for rank in [0, 1, 2, 3] {
            let f = low_rank_fixture(rank, nq);
            let b: Vec<f64> = (0..n).map(|i| (i as f64 + 1.0).ln()).collect();
            let mut ls = SecondOrderLu::default();
            publish_low_rank(Some(&f));
            for c in [0.37, 0.05] {
                let (m, op) = newton_matrix(&f, nq, c);
                ls.set_sparsity(&op);
                ls.set_linearisation(&op);
                assert!(
                    matches!(ls.factor, Some(Factor::LowRank { .. })),
                    "rank {rank}, c {c}: low-rank path"
                );
                let mut x = NalgebraVec::from_slice(&b, ctx);
                ls.solve_in_place(&mut x).unwrap();
                let r = residual(&m, &x, &b);
                assert!(r < 1e-12, "rank {rank}, c {c}: residual {r:e}");
            }
            if rank == 0 {
                continue;
            }
            let (m, op) = newton_matrix(&f, nq, 0.2);
            let mut wrong = f.clone();
            wrong.b[0][2] += 0.1;
            for published in [Some(&wrong), None] {
                publish_low_rank(published);
                ls.set_linearisation(&op);
                assert!(
                    matches!(ls.factor, Some(Factor::Reduced { .. })),
                    "rank {rank}: fallback"
                );
                let mut x = NalgebraVec::from_slice(&b, ctx);
                ls.solve_in_place(&mut x).unwrap();
                let r = residual(&m, &x, &b);
                assert!(r < 1e-12, "rank {rank}: fallback residual {r:e}");
            }
        }
    }

    /// Our integrator's stage solver: the Woodbury factors taken straight from `LowRank`
    /// (no matrix to check them against) and the dense LU of the fallback both solve the
    /// Newton matrix `I - c J` to a residual below 1e-12 (O(1) well-conditioned matrices, as
    /// above), for every rank; a `D_s` with a zero entry (`c` at `1 / dv_i` for a
    /// stiffness-free row) is refused by the Woodbury path, whose dense fallback still solves
    /// where the matrix is regular.
    #[test]
    fn stage_solver_solves_by_woodbury_and_dense_lu() {
        let nq = 6;
        let n = 2 * nq;
        let ctx = NalgebraContext::default();
        for rank in [0, 1, 2, 3] {
            let mut f = low_rank_fixture(rank, nq);
            let b: Vec<f64> = (0..n).map(|i| (i as f64 + 1.0).ln()).collect();
            let check = |m: &DMatrix<f64>, x: &[f64], what: &str| {
                let r = residual(m, &NalgebraVec::from_slice(x, ctx), &b);
                assert!(r < 1e-12, "rank {rank}, {what}: residual {r:e}");
            };
            let c = 0.37;
            let (m, _) = newton_matrix(&f, nq, c);
            let mut ss = StageSolver::default();
            assert!(ss.factor(&f, nq, c), "rank {rank}: Woodbury");
            let mut x = b.clone();
            ss.solve(&mut x);
            check(&m, &x, "Woodbury");
            // The dense path is given the Jacobian `J` itself (column-major), as the
            // integrator forms it with `System::jacobian`.
            let mut jac = vec![0.0; n * n];
            for j in 0..n {
                for i in 0..n {
                    let identity = if i == j { 1.0 } else { 0.0 };
                    jac[j * n + i] = (identity - m[(i, j)]) / c;
                }
            }
            assert!(ss.factor_dense(&jac, n, c), "rank {rank}: dense LU");
            let mut x = b.clone();
            ss.solve(&mut x);
            check(&m, &x, "dense LU");
            // A row without stiffness or damping coupling makes `D_s = 1 - c dv` zero at
            // `c = 1 / dv`.
            f.dq[1] = 0.0;
            f.dv[1] = 1.0 / c;
            let (m, _) = newton_matrix(&f, nq, c);
            assert!(!ss.factor(&f, nq, c), "rank {rank}: D_s singular refused");
            for j in 0..n {
                for i in 0..n {
                    let identity = if i == j { 1.0 } else { 0.0 };
                    jac[j * n + i] = (identity - m[(i, j)]) / c;
                }
            }
            // Without low-rank terms the matrix itself is singular (its Schur complement is
            // `D_s`); with them it is not here (rank 1: the determinant lemma gives
            // `det(D_s - b w^T) = -b_1 w_1 prod_(i != 1) D_s,i != 0`; ranks 2 and 3 found
            // regular by the LU), and the dense LU solves it.
            assert_eq!(
                ss.factor_dense(&jac, n, c),
                rank > 0,
                "rank {rank}: dense LU"
            );
            if rank > 0 {
                let mut x = b.clone();
                ss.solve(&mut x);
                check(&m, &x, "dense LU, D_s singular");
            }
        }
    }
}
