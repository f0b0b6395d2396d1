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
//! factorise, ~2.5x fewer per solve). The structure is checked exactly on every factorisation;
//! a matrix without it falls back to a full LU, so the solver is correct for any matrix.

use diffsol_la::{
    LaError, LinearOp, LinearSolver, Matrix, MatrixCommon, NalgebraContext, NalgebraMat,
    NalgebraVec, Vector,
};
use nalgebra::{DMatrix, Dyn, LU};

/// See the module docs.
#[derive(Default)]
pub struct SecondOrderLu {
    /// Buffer the Newton matrix is written into.
    matrix: Option<NalgebraMat<f64>>,
    factor: Option<Factor>,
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
        let structured = n % 2 == 0
            && nq > 0
            && (0..nq).all(|j| {
                let left = &av[j * n..j * n + nq];
                let right = &av[(nq + j) * n..(nq + j) * n + nq];
                left.iter().zip(right).enumerate().all(|(i, (&tl, &tr))| {
                    if i == j {
                        tl == 1.0 && tr == -c
                    } else {
                        tl == 0.0 && tr == 0.0
                    }
                })
            });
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
}
