//! ROS34PW2 (Rang & Angermann 2005): a linearly implicit Rosenbrock-W method, 4 stages, order 3
//! with an embedded order-2 estimate, L-stable, stiffly accurate. Each stage is one right-hand
//! side and one linear solve with `I - h gamma J`; there is no Newton iteration, and as a
//! W-method its order holds for any matrix `J`, so the Jacobian may lag behind the state.
//!
//! Written for the second-order structure of this model (`J = [[0, I], [A_q, A_v]]`): the
//! stage matrix is factorised through its half-size Schur complement as in
//! [`crate::linsolve`]. The tableau is given in its original form (`alpha`, `Gamma`, `b`,
//! `b_hat`) and transformed at run time to the `u_i = sum_j Gamma_ij k_i` variables of Hairer &
//! Wanner IV.7 (7.25), which need no products with `J`.

use nalgebra::{DMatrix, Dyn, LU};

const S: usize = 4;
const GAMMA: f64 = 0.435_866_521_508_459;

/// Strictly lower `alpha_ij`.
const ALPHA: [[f64; S]; S] = [
    [0.0; 4],
    [0.871_733_043_016_918_01, 0.0, 0.0, 0.0],
    [
        0.844_570_600_153_694_23,
        -0.112_990_642_364_841_85,
        0.0,
        0.0,
    ],
    [0.0, 0.0, 1.0, 0.0],
];

/// Strictly lower `gamma_ij` (the diagonal is [`GAMMA`]).
const GAMMA_OFF: [[f64; S]; S] = [
    [0.0; 4],
    [-0.871_733_043_016_918_01, 0.0, 0.0, 0.0],
    [
        -0.903_380_570_130_440_82,
        0.054_180_672_388_095_326,
        0.0,
        0.0,
    ],
    [
        0.242_123_807_060_953_46,
        -1.223_250_583_904_514_7,
        0.545_260_255_335_102_14,
        0.0,
    ],
];

const B: [f64; S] = [
    0.242_123_807_060_953_46,
    -1.223_250_583_904_514_7,
    1.545_260_255_335_102,
    GAMMA,
];

const B_HAT: [f64; S] = [
    0.378_109_031_458_193_69,
    -0.096_042_292_212_423_178,
    0.5,
    0.217_933_260_754_229_5,
];

/// The tableau in transformed variables.
#[derive(Clone, Debug)]
pub(crate) struct Tableau {
    a: [[f64; S]; S],
    c: [[f64; S]; S],
    /// Stage times `alpha_i = sum_j alpha_ij`.
    alpha: [f64; S],
    /// `gamma_i = gamma + sum_j gamma_ij` (coefficient of `h f_t`).
    gamma_i: [f64; S],
    m: [f64; S],
    /// `m - m_hat`: the error estimate's weights.
    e: [f64; S],
}

impl Tableau {
    pub(crate) fn new() -> Self {
        // Gamma^-1 by forward substitution (lower triangular).
        let mut g = [[0.0; S]; S];
        for i in 0..S {
            g[i][i] = GAMMA;
            for j in 0..i {
                g[i][j] = GAMMA_OFF[i][j];
            }
        }
        let mut inv = [[0.0; S]; S];
        for col in 0..S {
            for i in 0..S {
                let mut x = if i == col { 1.0 } else { 0.0 };
                for j in 0..i {
                    x -= g[i][j] * inv[j][col];
                }
                inv[i][col] = x / g[i][i];
            }
        }
        let mut a = [[0.0; S]; S];
        let mut c = [[0.0; S]; S];
        for i in 0..S {
            for j in 0..i {
                a[i][j] = (j..i).map(|k| ALPHA[i][k] * inv[k][j]).sum();
                c[i][j] = -inv[i][j];
            }
        }
        let row = |w: &[f64; S]| -> [f64; S] {
            std::array::from_fn(|j| (0..S).map(|k| w[k] * inv[k][j]).sum())
        };
        let m = row(&B);
        let m_hat = row(&B_HAT);
        Self {
            a,
            c,
            alpha: std::array::from_fn(|i| ALPHA[i].iter().sum()),
            gamma_i: std::array::from_fn(|i| GAMMA + GAMMA_OFF[i].iter().sum::<f64>()),
            m,
            e: std::array::from_fn(|j| m[j] - m_hat[j]),
        }
    }
}

/// `I - c J` factorised through the Schur complement `S = I - c A_v - c^2 A_q`.
pub(crate) struct StageMatrix {
    nq: usize,
    c: f64,
    /// `A_q`, `nq x nq` (for the right-hand side `b + c A_q a`).
    a_q: DMatrix<f64>,
    lu: LU<f64, Dyn, Dyn>,
}

impl StageMatrix {
    /// From the column-major `n x n` Jacobian `jac` (top blocks `[0, I]`) and `c = h gamma`.
    /// `None` if the Schur complement is singular.
    pub(crate) fn new(jac: &[f64], n: usize, c: f64) -> Option<Self> {
        let nq = n / 2;
        let mut a_q = DMatrix::<f64>::zeros(nq, nq);
        let mut s = DMatrix::<f64>::zeros(nq, nq);
        for j in 0..nq {
            let col_q = &jac[j * n + nq..(j + 1) * n];
            let col_v = &jac[(nq + j) * n + nq..(nq + j + 1) * n];
            for i in 0..nq {
                a_q[(i, j)] = col_q[i];
                let id = if i == j { 1.0 } else { 0.0 };
                s[(i, j)] = id - c * col_v[i] - c * c * col_q[i];
            }
        }
        let lu = s.lu();
        if !lu.is_invertible() {
            return None;
        }
        Some(Self { nq, c, a_q, lu })
    }

    /// Solve `(I - c J) x = r` in place; false if the solve failed.
    fn solve(&self, r: &mut [f64]) -> bool {
        let nq = self.nq;
        let (top, bottom) = r.split_at_mut(nq);
        let mut y = nalgebra::DVectorViewMut::from_slice(bottom, nq);
        let a = nalgebra::DVectorView::from_slice(top, nq);
        y.gemv(self.c, &self.a_q, &a, 1.0);
        if !self.lu.solve_mut(&mut y) {
            return false;
        }
        for (x, yi) in top.iter_mut().zip(bottom.iter()) {
            *x += self.c * yi;
        }
        true
    }
}

/// Work space and state of one integration.
pub(crate) struct Stepper {
    pub(crate) tab: Tableau,
    n: usize,
    u: [Vec<f64>; S],
    stage: Vec<f64>,
    f_t: Vec<f64>,
    pub(crate) y_new: Vec<f64>,
    pub(crate) f_new: Vec<f64>,
    err: Vec<f64>,
}

/// Outcome of one attempted step.
pub(crate) enum Attempt {
    /// Error norm (accept if <= 1) and `y_new`, `f_new` filled.
    Done(f64),
    /// The stage solve failed or produced non-finite values.
    Failed,
}

impl Stepper {
    pub(crate) fn new(n: usize) -> Self {
        Self {
            tab: Tableau::new(),
            n,
            u: std::array::from_fn(|_| vec![0.0; n]),
            stage: vec![0.0; n],
            f_t: vec![0.0; n],
            y_new: vec![0.0; n],
            f_new: vec![0.0; n],
            err: vec![0.0; n],
        }
    }

    /// One step from `(t, y)` with `f0 = f(t, y)`, step `h`, stage matrix for `c = h gamma`.
    /// `f(t, y, out)` evaluates the right-hand side. Error norm: RMS of
    /// `err_i / (atol_i + rtol max(|y_i|, |y_new_i|))`.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn step(
        &mut self,
        f: &mut impl FnMut(f64, &[f64], &mut [f64]),
        t: f64,
        y: &[f64],
        f0: &[f64],
        h: f64,
        mat: &StageMatrix,
        atol: &[f64],
        rtol: f64,
    ) -> Attempt {
        let n = self.n;
        let tab = &self.tab;
        // f_t by a forward difference in t (the model is non-autonomous through zeta(t) and
        // the thrust); its error enters at O(h^2 delta).
        let dt = 1e-7 * h.max(1e-9);
        f(t + dt, y, &mut self.f_t);
        for (ft, f0i) in self.f_t.iter_mut().zip(f0) {
            *ft = (*ft - f0i) / dt;
        }
        let hg = h * GAMMA;
        for i in 0..S {
            // Stage state and its right-hand side.
            let fi: &[f64] = if i == 0 {
                f0
            } else {
                self.stage.copy_from_slice(y);
                for j in 0..i {
                    let a = tab.a[i][j];
                    if a != 0.0 {
                        for (s, uj) in self.stage.iter_mut().zip(&self.u[j]) {
                            *s += a * uj;
                        }
                    }
                }
                f(t + tab.alpha[i] * h, &self.stage, &mut self.y_new);
                &self.y_new
            };
            let (done, rest) = self.u.split_at_mut(i);
            let ui = &mut rest[0];
            let gt = tab.gamma_i[i] * h;
            for k in 0..n {
                ui[k] = fi[k] + gt * self.f_t[k];
            }
            for (j, uj) in done.iter().enumerate() {
                let cij = tab.c[i][j] / h;
                for (x, u) in ui.iter_mut().zip(uj) {
                    *x += cij * u;
                }
            }
            for x in ui.iter_mut() {
                *x *= hg;
            }
            if !mat.solve(ui) || !ui.iter().all(|x| x.is_finite()) {
                return Attempt::Failed;
            }
        }
        self.y_new.copy_from_slice(y);
        self.err.fill(0.0);
        for j in 0..S {
            let (m, e) = (tab.m[j], tab.e[j]);
            for ((yn, er), u) in self
                .y_new
                .iter_mut()
                .zip(self.err.iter_mut())
                .zip(&self.u[j])
            {
                *yn += m * u;
                *er += e * u;
            }
        }
        let mut sum = 0.0;
        for i in 0..n {
            let w = atol[i] + rtol * y[i].abs().max(self.y_new[i].abs());
            let r = self.err[i] / w;
            sum += r * r;
        }
        let norm = (sum / n as f64).sqrt();
        if !norm.is_finite() {
            return Attempt::Failed;
        }
        f(t + h, &self.y_new, &mut self.f_new);
        Attempt::Done(norm)
    }
}

/// Cubic Hermite interpolation on `[t0, t0 + h]` from the values and derivatives at both ends.
#[allow(clippy::too_many_arguments)]
pub(crate) fn hermite(
    t0: f64,
    h: f64,
    y0: &[f64],
    f0: &[f64],
    y1: &[f64],
    f1: &[f64],
    t: f64,
    out: &mut [f64],
) {
    let s = (t - t0) / h;
    let h00 = (1.0 + 2.0 * s) * (1.0 - s) * (1.0 - s);
    let h10 = s * (1.0 - s) * (1.0 - s);
    let h01 = s * s * (3.0 - 2.0 * s);
    let h11 = s * s * (s - 1.0);
    for i in 0..out.len() {
        out[i] = h00 * y0[i] + h10 * h * f0[i] + h01 * y1[i] + h11 * h * f1[i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The classical order conditions up to order 3 (Hairer & Wanner IV.7, Table 7.1) with
    /// `beta_ij = alpha_ij + gamma_ij`, and the embedded method's up to order 2; stiff accuracy
    /// (`b_j = alpha_4j + gamma_4j`). Exact identities: tolerance 1e-14 (round-off of the
    /// printed 17-digit coefficients).
    #[test]
    fn order_conditions() {
        let beta = |i: usize, j: usize| ALPHA[i][j] + GAMMA_OFF[i][j];
        let beta_i: [f64; S] = std::array::from_fn(|i| (0..i).map(|j| beta(i, j)).sum());
        let alpha_i: [f64; S] = std::array::from_fn(|i| ALPHA[i].iter().sum());
        let g = GAMMA;
        for (w, order) in [(&B, 3), (&B_HAT, 2)] {
            let c1: f64 = w.iter().sum();
            let c2: f64 = (0..S).map(|i| w[i] * beta_i[i]).sum();
            assert!((c1 - 1.0).abs() < 1e-14, "sum b = {c1}");
            assert!((c2 - (0.5 - g)).abs() < 1e-14, "sum b beta' = {c2}");
            if order == 3 {
                let c3: f64 = (0..S).map(|i| w[i] * alpha_i[i] * alpha_i[i]).sum();
                let c4: f64 = (0..S)
                    .map(|i| w[i] * (0..i).map(|j| beta(i, j) * beta_i[j]).sum::<f64>())
                    .sum();
                assert!((c3 - 1.0 / 3.0).abs() < 1e-14, "sum b alpha^2 = {c3}");
                assert!(
                    (c4 - (1.0 / 6.0 - g + g * g)).abs() < 1e-14,
                    "sum b beta beta' = {c4}"
                );
            }
        }
        for j in 0..S {
            let last = ALPHA[3][j] + if j == 3 { GAMMA } else { GAMMA_OFF[3][j] };
            assert!((B[j] - last).abs() < 1e-14, "stiffly accurate, b_{j}");
        }
    }

    /// Convergence on `y'' = -y + sin(2t)` (in first-order form, non-autonomous) with a fixed
    /// step: halving h divides the error at t = 1 by ~8 (order 3). Exact solution from
    /// y(0) = 1, y'(0) = 0: y = cos t + (2 sin t - sin 2t) / 3.
    #[test]
    fn third_order_on_a_forced_oscillator() {
        let exact = |t: f64| t.cos() + (2.0 * t.sin() - (2.0 * t).sin()) / 3.0;
        let mut f = |t: f64, y: &[f64], out: &mut [f64]| {
            out[0] = y[1];
            out[1] = -y[0] + (2.0 * t).sin();
        };
        let jac = [0.0, -1.0, 1.0, 0.0]; // column-major [[0, 1], [-1, 0]]
        let atol = [1.0; 2];
        let mut errs = Vec::new();
        for steps in [20, 40, 80] {
            let h = 1.0 / steps as f64;
            let mat = StageMatrix::new(&jac, 2, h * GAMMA).unwrap();
            let mut st = Stepper::new(2);
            let mut y = vec![1.0, 0.0];
            let mut f0 = vec![0.0; 2];
            f(0.0, &y, &mut f0);
            for k in 0..steps {
                let t = k as f64 * h;
                assert!(matches!(
                    st.step(&mut f, t, &y, &f0, h, &mat, &atol, 0.0),
                    Attempt::Done(_)
                ));
                y.copy_from_slice(&st.y_new);
                f0.copy_from_slice(&st.f_new);
            }
            errs.push((y[0] - exact(1.0)).abs());
        }
        for w in errs.windows(2) {
            let ratio = w[0] / w[1];
            assert!(ratio > 7.0 && ratio < 9.5, "error ratio {ratio} ({errs:?})");
        }
    }
}
