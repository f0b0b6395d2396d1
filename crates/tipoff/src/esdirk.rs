//! Our own ESDIRK integrator (the default method, `esdirk547_fresh`): the tableaus of
//! [`crate::tableaus`], every implicit stage solved with a Newton matrix formed at that stage.
//!
//! The launch equations are linear in the state but for `theta_r` (the lever arms' `sin`,
//! `cos` and the `theta_r'^2` term, module [`crate::model`]): their Jacobian changes with `t`
//! (the shoes move along the guideway), hardly with `z`. diffsol's SDIRK driver keeps one
//! Jacobian over many steps (modified Newton), so the moving contacts make it stale within
//! a step or two: ~3 Newton iterations a stage and, on the pseudo-rigid cases, a convergence
//! failure about every step (crates/tipoff/benches/README.md). Here each stage gets the
//! Jacobian at its own time and predicted state, as the model's diagonal-plus-low-rank factors
//! ([`System::low_rank_jacobian`], O(n)), factorised by the Woodbury identity
//! ([`StageSolver`], O(n)): the first Newton correction is then exact up to the `theta_r`
//! nonlinearity.
//!
//! # One step from `(t, y, y' = k_0)` with `h` (stiffly accurate, explicit first stage)
//! - Stages `i = 1..s`: `t_i = t + c_i h`, `base_i = y + h sum_{j<i} a_ij k_j`; `Y_i` solves
//!   `Y_i = base_i + h gamma f(t_i, Y_i)` by Newton from `base_i + h gamma k_{i-1}` with
//!   `I - h gamma J(t_i, predictor)`; `k_i = (Y_i - base_i) / (h gamma)`.
//! - Fast mode: every stage but the last takes its first correction; the last iterates until
//!   a correction's weighted RMS norm is below [`NEWTON_TOL`], and if its second correction
//!   exceeds [`FAST_CHECK_LIMIT`] (the stage equations more nonlinear than the first
//!   correction can take) the step is redone, and the segment continues, with every stage
//!   iterated that way (measured on the four benchmark cases: second corrections at most
//!   3e-7 of the tolerance on Case 3, 2e-4 on Case 1, 2.4e-2 on the truly rigid launch, whose
//!   steps are 10x longer).
//! - `y_new = Y_s` (`b` is the last row of `A`), `y_new' = k_s`. The local error estimate
//!   `h sum (b_j - b^_j) k_j`, filtered through the last stage's `(I - h gamma J)^-1`
//!   (Hairer & Wanner IV.8, as diffsol's SDIRK driver does), in the weighted RMS norm with
//!   weights `1 / (atol_i + rtol max(|y_i|, |y_new_i|))`.
//! - The dense output is the cubic Hermite of the step's end values and slopes (module
//!   `grid`). Between step ends it is exact for no stiff mode: a pseudo-rigid beam's
//!   quasi-static modes, at their static values at every stage, are off between them by the
//!   Hermite's `h^4` error, which the shoe forces read multiplied by `m omega^2` (Case 1 with
//!   steps of 0.2 s: the two-shoe rear force 4 467 N at every step end, 1 552 N between). So
//!   the forces are error-controlled where the summary reads them: the Hermite's forces at
//!   stage [`FORCE_STAGE`]'s time against those of that stage's own state (both from the
//!   forces' linearisation where that stage's Newton matrix was formed), within
//!   `FORCE_TOL_FACTOR rtol (|lambda| + W)` ([`FORCE_TOL_FACTOR`]). The step's error norm
//!   is the larger of the two; accepted at <= 1.
//! - The next step: `h_new = h 0.9 err^(-0.7/p) err_prev^(0.4/p)` (PI control, Gustafsson;
//!   `p` the method's order, the order of the estimate's leading term), the norms floored at
//!   [`CONTROL_FLOOR`], clamped to [0.2, 5] (no growth after a rejection) and rounded to a
//!   power of `2^(1/16)` ([`FACTOR_STEPS`]): the error estimate's round-off then moves a step
//!   only where it crosses a rounding boundary. (Without the rounding, the pitch and the yaw
//!   plane of a launch without gravity, whose equations differ by round-off, took steps
//!   5e-10 apart and ended 5e-12 apart.)

use crate::linsolve::StageSolver;
use crate::model::{Scratch, Stage, System};
use crate::output::Stats;
use crate::stepper::{hermite_between, hermite_weights, landing, next_trial, stop_after, Stepper};
use crate::tableaus::Coefficients;

/// A Newton iteration has converged when its correction's weighted RMS norm (the local
/// error test's weights) is below this: 1 % of the local error tolerance, so the stage
/// equations' residual error stays well inside what the error control allows.
pub(crate) const NEWTON_TOL: f64 = 0.01;

/// The last stage's check correction (the second) below which the other stages' first
/// corrections are taken as converged (fast mode, module docs): a tenth of [`NEWTON_TOL`],
/// a margin for a stage whose predictor was further off than the last stage's.
const FAST_CHECK_LIMIT: f64 = 0.1 * NEWTON_TOL;

/// Newton iterations per stage before the step is retried with `h / 4`.
const MAX_NEWTON_ITERATIONS: usize = 5;

/// A correction no smaller than this fraction of the one before is divergence.
const MAX_NEWTON_RATE: f64 = 0.5;

/// The stage whose state checks the dense output's contact forces (`c_1 = 2 gamma`, near the
/// step's middle in both tableaus).
const FORCE_STAGE: usize = 1;

/// The contact forces of the dense output are kept within `FORCE_TOL_FACTOR rtol (|lambda| +
/// W)` (`W` the vehicle's weight, [`System::force_scale`]; module docs): 1e-4 at the default
/// `rtol`, inside what diffsol's driver gave the summary's force extrema (2.2e-3 relative on
/// Case 3, 2.7e-4 on Case 1, against rtol 1e-10). At `FORCE_TOL_FACTOR = 1` (the forces to
/// `rtol` itself) ESDIRK436 took 1 449 steps on Case 3 instead of 604, and 3 364 instead of
/// 731 on Case 1 (measured, `examples/accuracy.rs`).
pub(crate) const FORCE_TOL_FACTOR: f64 = 100.0;

/// Safety factor and bounds of the step-size controller.
const SAFETY: f64 = 0.9;
const MAX_GROWTH: f64 = 5.0;
const MIN_SHRINK: f64 = 0.2;
/// The smallest error norm the controller acts on. Below it the estimate is round-off (the
/// first steps of a phase: ~1e-14 in units of the tolerance, measured), whose noise would
/// otherwise set the next step: two launches whose equations differ by round-off (the pitch
/// and the yaw plane without gravity) took steps 1e-4 apart and ended 1e-9 apart.
pub(crate) const CONTROL_FLOOR: f64 = 1e-8;
/// Step-size factors are powers of `2^(1 / FACTOR_STEPS)` (4.4 % apart): round-off in the
/// error estimate then rarely changes a step (module docs).
const FACTOR_STEPS: f64 = 16.0;
/// PI controller exponents (Gustafsson), divided by the order.
const PI_INTEGRAL: f64 = 0.7;
const PI_PROPORTIONAL: f64 = 0.4;

/// Shrink factor after a failed Newton iteration or an undefined right-hand side.
const NEWTON_SHRINK: f64 = 0.25;

/// Our ESDIRK integrator on one segment of a launch (one phase, one set of bearing shoes).
pub(crate) struct Esdirk<'s> {
    sys: &'s System,
    stage: Stage,
    co: Coefficients,
    gamma: f64,
    rtol: f64,
    /// Per-state absolute tolerances.
    atol: Vec<f64>,
    n: usize,
    t: f64,
    h: f64,
    y: Vec<f64>,
    /// The stage derivatives `k_0..k_s` of the last attempt, stage after stage (`n` each);
    /// `k_0` is `y'` at `t`.
    k: Vec<f64>,
    /// The state and derivative at the start of the last step, and its start (dense output).
    y_old: Vec<f64>,
    dy_old: Vec<f64>,
    t_old: f64,
    stop: Option<f64>,
    prev_error: Option<f64>,
    /// Every stage checked by a second Newton iteration (after a fast step's check failed).
    careful: bool,
    work: Work,
    stats: Stats,
}

/// Buffers of one step.
struct Work {
    scratch: Scratch,
    lu: StageSolver,
    base: Vec<f64>,
    /// The stage's state (the predictor, then the solution).
    stage: Vec<f64>,
    f: Vec<f64>,
    delta: Vec<f64>,
    /// The state of stage [`FORCE_STAGE`].
    mid: Vec<f64>,
    /// Its predictor, where its Newton matrix was formed.
    mid_predictor: Vec<f64>,
    /// The contact forces at that predictor and their gradients there
    /// ([`System::force_linearisation`]).
    mid_lambda: [f64; 2],
    mid_grad: [Vec<f64>; 2],
    /// `1 / (atol + rtol |y|)` at the step start (Newton's norm).
    weights: Vec<f64>,
    /// A dense Jacobian (the fallback of a near-singular Woodbury factorisation).
    jac: Vec<f64>,
}

/// Why a step attempt failed.
enum Failure {
    /// The Newton iteration did not converge or the right-hand side is undefined.
    Newton,
    /// A fast step's check found the stage equations more nonlinear than fast mode allows.
    Careful,
}

/// The weighted RMS norm of `x` with weights `w`.
pub(crate) fn wrms(x: &[f64], w: &[f64]) -> f64 {
    let n = x.len();
    let (x, w) = (&x[..n], &w[..n]);
    let mut sum = 0.0;
    for i in 0..n {
        let e = x[i] * w[i];
        sum += e * e;
    }
    (sum / n as f64).sqrt()
}

/// The step-size factor after an attempt with error norm `err` by a method whose estimate's
/// leading term has order `p`, `prev` the last accepted step's norm (module docs: PI control,
/// clamped, rounded to a power of `2^(1/16)`).
pub(crate) fn step_factor(p: f64, err: f64, prev: Option<f64>, accepted: bool) -> f64 {
    let err = err.max(CONTROL_FLOOR);
    let raw = match (accepted, prev) {
        (true, Some(prev)) => err.powf(-PI_INTEGRAL / p) * prev.powf(PI_PROPORTIONAL / p),
        _ => err.powf(-1.0 / p),
    };
    let upper = if accepted { MAX_GROWTH } else { 1.0 };
    let f = (SAFETY * raw).clamp(MIN_SHRINK, upper);
    if f.is_nan() {
        return MIN_SHRINK;
    }
    // Rounded to the nearest power of 2^(1/16): the error estimate's round-off (~1e-15 in
    // units of the tolerance, measured) then moves the step only where it crosses a
    // rounding boundary, not on every step (module docs).
    ((f.log2() * FACTOR_STEPS).round() / FACTOR_STEPS).exp2()
}

impl<'s> Esdirk<'s> {
    /// At `(t0, y0)` of the segment with stage `stage`, trial step `h0`, the method `co`,
    /// `tolerances` = `(rtol, per-state atol)`.
    pub(crate) fn new(
        sys: &'s System,
        stage: Stage,
        co: Coefficients,
        tolerances: (f64, Vec<f64>),
        t0: f64,
        y0: &[f64],
        h0: f64,
    ) -> Self {
        let n = y0.len();
        let s = co.c.len();
        let gamma = co.a[1][1];
        let mut scratch = sys.scratch();
        let mut k = vec![0.0; s * n];
        sys.rhs(t0, y0, stage, &mut scratch, &mut k[..n]);
        let (rtol, atol) = tolerances;
        Self {
            sys,
            stage,
            gamma,
            rtol,
            atol,
            n,
            t: t0,
            h: h0,
            y: y0.to_vec(),
            y_old: y0.to_vec(),
            dy_old: k[..n].to_vec(),
            t_old: t0,
            k,
            co,
            stop: None,
            prev_error: None,
            careful: false,
            work: Work {
                scratch,
                lu: StageSolver::default(),
                base: vec![0.0; n],
                stage: vec![0.0; n],
                f: vec![0.0; n],
                delta: vec![0.0; n],
                mid: vec![0.0; n],
                mid_predictor: vec![0.0; n],
                mid_lambda: [0.0; 2],
                mid_grad: [vec![0.0; n], vec![0.0; n]],
                weights: vec![0.0; n],
                jac: Vec::new(),
            },
            stats: Stats {
                rhs_evals: 1,
                ..Stats::default()
            },
        }
    }

    /// One attempt of a step of size `h`: the stages into `self.k`, the new state into
    /// `work.stage`; returns the error norm (the larger of the state's and the forces').
    fn attempt(&mut self, h: f64) -> Result<f64, Failure> {
        let (n, s) = (self.n, self.co.c.len());
        let hg = h * self.gamma;
        {
            let (w, y, a) = (&mut self.work.weights[..n], &self.y[..n], &self.atol[..n]);
            for i in 0..n {
                w[i] = 1.0 / (a[i] + self.rtol * y[i].abs());
            }
        }
        for i in 1..s {
            self.predict(i, h);
            let last = i == s - 1;
            if i == FORCE_STAGE {
                self.work.mid_predictor.copy_from_slice(&self.work.stage);
            }
            let check = self.solve_stage(self.t + self.co.c[i] * h, hg, self.careful || last)?;
            if last && !self.careful && check > FAST_CHECK_LIMIT {
                return Err(Failure::Careful);
            }
            if i == FORCE_STAGE {
                let w = &mut self.work;
                w.mid.copy_from_slice(&w.stage);
                self.sys.force_linearisation(
                    self.stage,
                    &w.scratch,
                    &mut w.mid_lambda,
                    &mut w.mid_grad,
                );
            }
            let (k, base, y) = (
                &mut self.k[i * n..(i + 1) * n],
                &self.work.base[..n],
                &self.work.stage[..n],
            );
            let inv = 1.0 / hg;
            for x in 0..n {
                k[x] = (y[x] - base[x]) * inv;
            }
        }
        let state = self.state_error(h);
        Ok(state.max(self.force_error(h)))
    }

    /// `base_i = y + h sum_{j<i} a_ij k_j` and the predictor `base_i + h gamma k_{i-1}`.
    fn predict(&mut self, i: usize, h: f64) {
        let n = self.n;
        let hg = h * self.gamma;
        let (base, stage) = (&mut self.work.base[..n], &mut self.work.stage[..n]);
        base.copy_from_slice(&self.y);
        for (j, kj) in self.k.chunks_exact(n).enumerate().take(i) {
            let a = h * self.co.a[i][j];
            if a != 0.0 {
                let kj = &kj[..n];
                for x in 0..n {
                    base[x] += a * kj[x];
                }
            }
        }
        let prev = &self.k[(i - 1) * n..i * n];
        for x in 0..n {
            stage[x] = base[x] + hg * prev[x];
        }
    }

    /// The weighted norm of the local error estimate `h sum (b - b^) k`, filtered by the
    /// last stage's Newton matrix (module docs).
    fn state_error(&mut self, h: f64) -> f64 {
        let n = self.n;
        let Work {
            delta, stage, lu, ..
        } = &mut self.work;
        let e = &mut delta[..n];
        e.fill(0.0);
        for (j, kj) in self.k.chunks_exact(n).enumerate() {
            let d = h * (self.co.b[j] - self.co.b_hat[j]);
            if d != 0.0 {
                let kj = &kj[..n];
                for x in 0..n {
                    e[x] += d * kj[x];
                }
            }
        }
        lu.solve(e);
        let (y0, y1, a) = (&self.y[..n], &stage[..n], &self.atol[..n]);
        let mut sum = 0.0;
        for x in 0..n {
            let r = e[x] / (a[x] + self.rtol * y0[x].abs().max(y1[x].abs()));
            sum += r * r;
        }
        let norm = (sum / n as f64).sqrt();
        if norm.is_nan() {
            f64::INFINITY
        } else {
            norm
        }
    }

    /// The dense output's error in the contact forces: the forces of the Hermite interpolant
    /// at stage [`FORCE_STAGE`]'s time against those of the stage's own state, in units of
    /// their tolerance (module docs). Both from the forces and their gradients at the stage's
    /// predictor, where its Newton matrix was formed ([`System::force_linearisation`]): the
    /// forces are affine in the state but for the pitch, which the three states share to
    /// well within the tolerance's reach of the second-order term.
    fn force_error(&mut self, h: f64) -> f64 {
        let (n, s) = (self.n, self.co.c.len());
        let c = self.co.c[FORCE_STAGE];
        let Work {
            stage,
            mid,
            mid_predictor,
            mid_lambda,
            mid_grad,
            delta,
            ..
        } = &mut self.work;
        let [h00, h10, h01, h11] = hermite_weights(c);
        let (y0, d0, y1, d1) = (
            &self.y[..n],
            &self.k[..n],
            &stage[..n],
            &self.k[(s - 1) * n..s * n],
        );
        let z = &mut delta[..n];
        for x in 0..n {
            z[x] = h00 * y0[x] + h10 * h * d0[x] + h01 * y1[x] + h11 * h * d1[x];
        }
        let (w, tol) = (self.sys.force_scale(), FORCE_TOL_FACTOR * self.rtol);
        let (mid, pred) = (&mid[..n], &mid_predictor[..n]);
        let mut worst = 0.0_f64;
        for (lambda, g) in mid_lambda.iter().zip(mid_grad.iter()) {
            let g = &g[..n];
            // The stage's force, and the Hermite's less it.
            let (mut exact, mut diff) = (*lambda, 0.0);
            for x in 0..n {
                exact += g[x] * (mid[x] - pred[x]);
                diff += g[x] * (z[x] - mid[x]);
            }
            let ratio = diff.abs() / (tol * (exact.abs() + w));
            if ratio.is_nan() {
                return f64::INFINITY;
            }
            worst = worst.max(ratio);
        }
        worst
    }

    /// Solve the stage equation `Y = base + hg f(ti, Y)` from the predictor in `work.stage`
    /// (module docs). Without `check` the first correction is taken; with it, corrections
    /// follow until one is below [`NEWTON_TOL`]. Returns the norm of the second correction
    /// (0 without `check`).
    fn solve_stage(&mut self, ti: f64, hg: f64, check: bool) -> Result<f64, Failure> {
        let (sys, n) = (self.sys, self.n);
        let nq = n / 2;
        let Work {
            scratch,
            lu,
            base,
            stage,
            f,
            delta,
            weights,
            jac,
            ..
        } = &mut self.work;
        if !sys.low_rank_jacobian(ti, stage, self.stage, scratch) {
            return Err(Failure::Newton);
        }
        self.stats.linear_setups += 1;
        self.stats.rhs_evals += 1;
        f[..nq].copy_from_slice(&stage[nq..]);
        f[nq..].copy_from_slice(scratch.accelerations());
        if !lu.factor(scratch.low_rank(), nq, hg) {
            jac.resize(n * n, 0.0);
            let ok =
                sys.jacobian(ti, stage, self.stage, scratch, jac) && lu.factor_dense(jac, n, hg);
            if !ok {
                return Err(Failure::Newton);
            }
        }
        let mut previous = f64::INFINITY;
        let mut second = 0.0;
        for iteration in 0..MAX_NEWTON_ITERATIONS {
            if iteration > 0 {
                self.stats.rhs_evals += 1;
                if !sys.rhs(ti, stage, self.stage, scratch, f) {
                    return Err(Failure::Newton);
                }
            }
            self.stats.newton_iterations += 1;
            let (d, b, fx, y) = (&mut delta[..n], &base[..n], &f[..n], &mut stage[..n]);
            for x in 0..n {
                d[x] = b[x] + hg * fx[x] - y[x];
            }
            lu.solve(d);
            for x in 0..n {
                y[x] += d[x];
            }
            let norm = wrms(d, weights);
            if iteration == 1 {
                second = norm;
            }
            if norm.is_nan() {
                return Err(Failure::Newton);
            }
            if !check || (iteration > 0 && norm <= NEWTON_TOL) {
                return Ok(second);
            }
            if iteration > 0 && norm > MAX_NEWTON_RATE * previous {
                return Err(Failure::Newton);
            }
            previous = norm;
        }
        Err(Failure::Newton)
    }

    /// The step-size factor after an attempt with error norm `err` (module docs).
    fn factor(&self, err: f64, accepted: bool) -> f64 {
        step_factor(self.co.order as f64, err, self.prev_error, accepted)
    }

    /// Accept the attempt of size `h`: the new state and derivative, the old kept for the
    /// dense output; `at_stop` lands exactly on the stop time.
    fn accept(&mut self, h: f64, at_stop: bool) {
        let (n, s) = (self.n, self.co.c.len());
        std::mem::swap(&mut self.y_old, &mut self.y);
        self.dy_old.copy_from_slice(&self.k[..n]);
        self.y.copy_from_slice(&self.work.stage);
        self.k.copy_within((s - 1) * n..s * n, 0);
        self.t_old = self.t;
        if at_stop {
            self.t = self.stop.take().expect("a stop to reach");
        } else {
            self.t += h;
        }
        self.stats.steps += 1;
    }
}

impl Stepper for Esdirk<'_> {
    fn t(&self) -> f64 {
        self.t
    }

    fn h(&self) -> f64 {
        self.h
    }

    fn set_h(&mut self, h: f64) {
        self.h = h;
    }

    fn y(&self) -> &[f64] {
        &self.y
    }

    fn dy(&self) -> &[f64] {
        &self.k[..self.n]
    }

    fn set_stop_time(&mut self, t_stop: f64) -> Result<(), String> {
        self.stop = Some(stop_after(self.t, t_stop)?);
        Ok(())
    }

    fn step(&mut self) -> Result<bool, String> {
        let mut h = self.h;
        loop {
            let reaches;
            (h, reaches) = landing(self.t, h, self.stop)?;
            match self.attempt(h) {
                Ok(err) if err <= 1.0 => {
                    let proposal = h * self.factor(err, true);
                    self.accept(h, reaches);
                    self.prev_error = Some(err.max(CONTROL_FLOOR));
                    self.h = next_trial(proposal, reaches, self.h, h);
                    return Ok(reaches);
                }
                Ok(err) => {
                    self.stats.error_test_failures += 1;
                    self.prev_error = None;
                    h *= self.factor(err, false);
                }
                Err(Failure::Careful) => self.careful = true,
                Err(Failure::Newton) => {
                    self.stats.newton_failures += 1;
                    self.prev_error = None;
                    h *= NEWTON_SHRINK;
                }
            }
        }
    }

    fn interpolate(&self, t: f64, out: &mut [f64]) -> Result<(), String> {
        let start = (self.t_old, &self.y_old[..], &self.dy_old[..]);
        hermite_between(start, (self.t, &self.y, &self.k[..self.n]), t, out);
        Ok(())
    }

    fn stats(&self) -> Stats {
        self.stats
    }
}
