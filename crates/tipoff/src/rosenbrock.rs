//! A Rosenbrock integrator (`rodas5p`): Steinebach's Rodas5P, order 5 with an embedded
//! order 4, stiffly accurate and L-stable, with no Newton iteration at all.
//!
//! The launch equations are linear in the state but for `theta_r` (module [`crate::model`]),
//! so the implicit stages of an ESDIRK ([`crate::esdirk`]) are linear systems up to that
//! nonlinearity: each costs a Jacobian at the stage's own time, a factorisation and a solve.
//! A Rosenbrock method takes the linearisation into its order conditions instead: one
//! Jacobian `J = df/dz` and one `df/dt` at the step's start, one factorisation of
//! `I - h gamma J`, and per stage one right-hand side and one solve.
//!
//! # One step from `(t, y, y' = f(t, y))` with `h` (Hairer & Wanner IV.7, the transformed
//! form without matrix-vector products, as `rodas.f` and OrdinaryDiffEq.jl run it)
//! - Stages `i = 1..8`: `u_i = y + sum_{j<i} a_ij k_j`,
//!   `(I / (h gamma) - J) k_i = f(t + c_i h, u_i) + d_i h f_t + sum_{j<i} (C_ij / h) k_j`,
//!   solved as `k_i = h gamma (I - h gamma J)^-1 (...)` by the model's diagonal-plus-low-rank
//!   factors ([`StageSolver`], O(n)); `u_1 = y` and `f(t, y)` is the last step's end slope.
//! - Stiffly accurate: `u_7 = u_6 + k_6`, `u_8 = u_7 + k_7`, `y_new = u_8 + k_8`; the
//!   embedded solution is `u_8`, so `k_8` is the local error estimate, in the weighted RMS norm
//!   with weights `1 / (atol_i + rtol max(|y_i|, |y_new_i|))`.
//! - `f_t` is a forward difference in `t` at fixed `y` (one right-hand side; the model's time
//!   dependence is the shoes' motion and the thrust). Its round-off, `eps |f| / delta` with
//!   `delta = sqrt(eps) max(|t|, h)`, enters `k_i` multiplied by `h^2 gamma d_i`.
//! - The dense output is the cubic Hermite of the step's end values and slopes (module `grid`),
//!   as for the ESDIRK, so the new point's `f` and Jacobian are evaluated before the step is
//!   accepted (they are the next step's). The contact forces of that Hermite are error
//!   controlled against those of Rodas5P's own dense output (order 4, built from the stages)
//!   at the step's middle, within [`crate::esdirk::FORCE_TOL_FACTOR`]` rtol (|lambda| + W)`:
//!   two interpolants of different construction, whose difference bounds the Hermite's error
//!   where the forces read it (the pseudo-rigid beams' quasi-static modes).
//! - Step-size control as the ESDIRK's ([`crate::esdirk::step_factor`]).
//!
//! Coefficients: G. Steinebach, "Construction of Rosenbrock-Wanner method Rodas5P and
//! numerical benchmarks within the Julia Differential Equations package", BIT 63 (2023) 27,
//! as OrdinaryDiffEq.jl's `Rodas5PTableau` prints them (compared number by number with it and
//! with Steinebach's own fork). The tests check them by the orders of convergence of the
//! solution (5), the dense output (local order 5) and the error estimate `k_8` (local order
//! 5), against the same method at much finer steps.
//!
//! Statistics: `linear_setups` counts factorisations, `newton_iterations` is 0, and
//! `newton_failures` counts attempts cut short by an undefined right-hand side or a singular
//! `I - h gamma J`.

use crate::esdirk::{step_factor, FORCE_TOL_FACTOR};
use crate::linsolve::StageSolver;
use crate::model::{Scratch, Stage, System};
use crate::output::Stats;
use crate::stepper::{hermite_between, hermite_weights, landing, next_trial, stop_after, Stepper};

/// Stages of Rodas5P.
const S: usize = 8;

/// Rodas5P's coefficients (module docs), in the transformed form.
struct Tableau {
    gamma: f64,
    /// `a_ij` (j < i; rows 7 and 8 are row 6 plus ones, the stiffly accurate structure).
    a: [[f64; S]; S],
    /// `C_ij` (j < i).
    c_mat: [[f64; S]; S],
    c: [f64; S],
    d: [f64; S],
    /// The dense output's rows: `w_r = sum_i h_ri k_i`.
    dense: [[f64; S]; 3],
}

#[allow(clippy::excessive_precision)]
const RODAS5P: Tableau = {
    let mut a = [[0.0; S]; S];
    a[1][0] = 3.0;
    a[2][0] = 2.849394379747939;
    a[2][1] = 0.45842242204463923;
    a[3][0] = -6.954028509809101;
    a[3][1] = 2.489845061869568;
    a[3][2] = -10.358996098473584;
    a[4][0] = 2.8029986275628964;
    a[4][1] = 0.5072464736228206;
    a[4][2] = -0.3988312541770524;
    a[4][3] = -0.04721187230404641;
    a[5][0] = -7.502846399306121;
    a[5][1] = 2.561846144803919;
    a[5][2] = -11.627539656261098;
    a[5][3] = -0.18268767659942256;
    a[5][4] = 0.030198172008377946;
    let mut i = 0;
    while i < 5 {
        a[6][i] = a[5][i];
        a[7][i] = a[5][i];
        i += 1;
    }
    a[6][5] = 1.0;
    a[7][5] = 1.0;
    a[7][6] = 1.0;
    let mut c = [[0.0; S]; S];
    c[1][0] = -14.155112264123755;
    c[2][0] = -17.97296035885952;
    c[2][1] = -2.859693295451294;
    c[3][0] = 147.12150275711716;
    c[3][1] = -1.41221402718213;
    c[3][2] = 71.68940251302358;
    c[4][0] = 165.43517024871676;
    c[4][1] = -0.4592823456491126;
    c[4][2] = 42.90938336958603;
    c[4][3] = -5.961986721573306;
    c[5][0] = 24.854864614690072;
    c[5][1] = -3.0009227002832186;
    c[5][2] = 47.4931110020768;
    c[5][3] = 5.5814197821558125;
    c[5][4] = -0.6610691825249471;
    c[6][0] = 30.91273214028599;
    c[6][1] = -3.1208243349937974;
    c[6][2] = 77.79954646070892;
    c[6][3] = 34.28646028294783;
    c[6][4] = -19.097331116725623;
    c[6][5] = -28.087943162872662;
    c[7][0] = 37.80277123390563;
    c[7][1] = -3.2571969029072276;
    c[7][2] = 112.26918849496327;
    c[7][3] = 66.9347231244047;
    c[7][4] = -40.06618937091002;
    c[7][5] = -54.66780262877968;
    c[7][6] = -9.48861652309627;
    Tableau {
        gamma: 0.21193756319429014,
        a,
        c_mat: c,
        c: [
            0.0,
            0.6358126895828704,
            0.4095798393397535,
            0.9769306725060716,
            0.4288403609558664,
            1.0,
            1.0,
            1.0,
        ],
        d: [
            0.21193756319429014,
            -0.42387512638858027,
            -0.3384627126235924,
            1.8046452872882734,
            2.325825639765069,
            0.0,
            0.0,
            0.0,
        ],
        dense: [
            [
                25.948786856663858,
                -2.5579724845846235,
                10.433815404888879,
                -2.3679251022685204,
                0.524948541321073,
                1.1241088310450404,
                0.4272876194431874,
                -0.17202221070155493,
            ],
            [
                -9.91568850695171,
                -0.9689944594115154,
                3.0438037242978453,
                -24.495224566215796,
                20.176138334709044,
                15.98066361424651,
                -6.789040303419874,
                -6.710236069923372,
            ],
            [
                11.419903575922262,
                2.8879645146136994,
                72.92137995996029,
                80.12511834622643,
                -52.072871366152654,
                -59.78993625266729,
                -0.15582684282751913,
                4.883087185713722,
            ],
        ],
    }
};

/// Where in a step the forces of the Hermite are checked (module docs).
const FORCE_THETA: f64 = 0.5;

/// Shrink factor after an undefined right-hand side or a failed factorisation.
const FAILURE_SHRINK: f64 = 0.25;

/// The Jacobian of one point and what it needs: its own scratch (which keeps the
/// low-rank factors), the slope `f` and `f_t` there.
struct Point {
    scratch: Scratch,
    f: Vec<f64>,
    ft: Vec<f64>,
}

/// Our Rosenbrock integrator on one segment of a launch.
pub(crate) struct Rosenbrock<'s> {
    sys: &'s System,
    stage: Stage,
    rtol: f64,
    atol: Vec<f64>,
    n: usize,
    t: f64,
    h: f64,
    y: Vec<f64>,
    /// The Jacobian, slope and `f_t` at `(t, y)`.
    here: Point,
    /// The same at the last attempt's end (the next step's `here` once accepted).
    next: Point,
    y_old: Vec<f64>,
    dy_old: Vec<f64>,
    t_old: f64,
    stop: Option<f64>,
    prev_error: Option<f64>,
    /// `(I - h gamma J)` factorised, and the `h` it is for (NaN: none).
    lu: StageSolver,
    lu_h: f64,
    /// The stages `k_1..k_8` (`n` each), the stage argument, the new state, buffers.
    k: Vec<f64>,
    u: Vec<f64>,
    y_new: Vec<f64>,
    r: Vec<f64>,
    scratch: Scratch,
    jac: Vec<f64>,
    stats: Stats,
}

/// Rodas5P's own dense output of a step from `y0` to `y1` with stages `k` at the fraction
/// `theta` of the step, into `out`:
/// `(1 - theta) y0 + theta (y1 + (1 - theta) (w1 + theta (w2 + theta w3)))`,
/// `w_r = sum_i h_ri k_i` (the tableau's `dense` rows).
fn dense_output(k: &[f64], y0: &[f64], y1: &[f64], theta: f64, out: &mut [f64]) {
    let n = y0.len();
    for x in 0..n {
        let w = |r: usize| {
            (0..S)
                .map(|i| RODAS5P.dense[r][i] * k[i * n + x])
                .sum::<f64>()
        };
        let tail = w(0) + theta * (w(1) + theta * w(2));
        out[x] = (1.0 - theta) * y0[x] + theta * (y1[x] + (1.0 - theta) * tail);
    }
}

/// Why an attempt failed.
enum Failure {
    /// An undefined right-hand side or a singular `I - h gamma J`.
    Undefined,
}

impl<'s> Rosenbrock<'s> {
    /// At `(t0, y0)` of the segment with stage `stage`, trial step `h0`, `tolerances` =
    /// `(rtol, per-state atol)`.
    pub(crate) fn new(
        sys: &'s System,
        stage: Stage,
        tolerances: (f64, Vec<f64>),
        t0: f64,
        y0: &[f64],
        h0: f64,
    ) -> Self {
        let n = y0.len();
        let point = || Point {
            scratch: sys.scratch(),
            f: vec![0.0; n],
            ft: vec![0.0; n],
        };
        let (rtol, atol) = tolerances;
        let mut me = Self {
            sys,
            stage,
            rtol,
            atol,
            n,
            t: t0,
            h: h0,
            y: y0.to_vec(),
            here: point(),
            next: point(),
            y_old: y0.to_vec(),
            dy_old: vec![0.0; n],
            t_old: t0,
            stop: None,
            prev_error: None,
            lu: StageSolver::default(),
            lu_h: f64::NAN,
            k: vec![0.0; S * n],
            u: vec![0.0; n],
            y_new: vec![0.0; n],
            r: vec![0.0; n],
            scratch: sys.scratch(),
            jac: Vec::new(),
            stats: Stats::default(),
        };
        if !me.evaluate_point(false, t0, h0) {
            // An undefined start: the slope is NaN, every attempt's error is infinite, and the
            // steps shrink until the driver's "step size too small" ends the segment (as the
            // ESDIRK's does).
            me.here.f.fill(f64::NAN);
        }
        me.dy_old.copy_from_slice(&me.here.f);
        me
    }

    /// The Jacobian, `f` and `f_t` at `(t, y_new)` (`next`) or `(t, y)` (`here`, at the
    /// start); `h` scales the difference step. False where the right-hand side is undefined.
    fn evaluate_point(&mut self, next: bool, t: f64, h: f64) -> bool {
        let (sys, stage, n) = (self.sys, self.stage, self.n);
        let nq = n / 2;
        let (p, z) = if next {
            (&mut self.next, &self.y_new)
        } else {
            (&mut self.here, &self.y)
        };
        self.stats.rhs_evals += 2;
        if !sys.low_rank_jacobian(t, z, stage, &mut p.scratch) {
            return false;
        }
        p.f[..nq].copy_from_slice(&z[nq..]);
        p.f[nq..].copy_from_slice(p.scratch.accelerations());
        let delta = f64::EPSILON.sqrt() * t.abs().max(h.abs());
        let t1 = t + delta;
        let delta = t1 - t;
        if !sys.rhs(t1, z, stage, &mut self.scratch, &mut p.ft) {
            return false;
        }
        for (ft, f) in p.ft.iter_mut().zip(&p.f) {
            *ft = (*ft - f) / delta;
        }
        true
    }

    /// Factorise `I - h gamma J` at the step's start for `h` (unless it is already).
    fn factor(&mut self, h: f64) -> Result<(), Failure> {
        if self.lu_h.to_bits() == h.to_bits() {
            return Ok(());
        }
        let (n, hg) = (self.n, h * RODAS5P.gamma);
        self.lu_h = f64::NAN;
        if !self.lu.factor(self.here.scratch.low_rank(), n / 2, hg) {
            self.jac.resize(n * n, 0.0);
            let ok = self.sys.jacobian(
                self.t,
                &self.y,
                self.stage,
                &mut self.scratch,
                &mut self.jac,
            ) && self.lu.factor_dense(&self.jac, n, hg);
            if !ok {
                return Err(Failure::Undefined);
            }
        }
        self.lu_h = h;
        self.stats.linear_setups += 1;
        Ok(())
    }

    /// One attempt of a step of size `h`: the stages, the new state into `y_new`, the next
    /// point evaluated; returns the error norm (the larger of the state's and the forces').
    fn attempt(&mut self, h: f64) -> Result<f64, Failure> {
        self.factor(h)?;
        let (n, tab) = (self.n, &RODAS5P);
        let hg = h * tab.gamma;
        for i in 0..S {
            self.stage_argument(i);
            let ti = if tab.c[i] == 1.0 {
                self.t + h
            } else {
                self.t + tab.c[i] * h
            };
            let r = &mut self.r[..n];
            if i == 0 {
                r.copy_from_slice(&self.here.f);
            } else {
                self.stats.rhs_evals += 1;
                if !self.sys.rhs(ti, &self.u, self.stage, &mut self.scratch, r) {
                    return Err(Failure::Undefined);
                }
            }
            let dh = tab.d[i] * h;
            if dh != 0.0 {
                let ft = &self.here.ft[..n];
                for x in 0..n {
                    r[x] += dh * ft[x];
                }
            }
            for j in 0..i {
                let cij = tab.c_mat[i][j] / h;
                let kj = &self.k[j * n..(j + 1) * n];
                for x in 0..n {
                    r[x] += cij * kj[x];
                }
            }
            self.lu.solve(r);
            let ki = &mut self.k[i * n..(i + 1) * n];
            for x in 0..n {
                ki[x] = hg * r[x];
            }
        }
        // y_new = u_8 + k_8.
        let last = &self.k[(S - 1) * n..S * n];
        for ((y, u), k) in self.y_new.iter_mut().zip(&self.u).zip(last) {
            *y = u + k;
        }
        let state = self.state_error();
        if state > 1.0 {
            // Rejected whatever the forces: the next point is not needed.
            return Ok(state);
        }
        if !self.evaluate_point(true, self.t + h, h) {
            return Err(Failure::Undefined);
        }
        Ok(state.max(self.force_error(h)))
    }

    /// `u_i = y + sum_{j<i} a_ij k_j` into `self.u`.
    fn stage_argument(&mut self, i: usize) {
        let n = self.n;
        let u = &mut self.u[..n];
        u.copy_from_slice(&self.y);
        for j in 0..i {
            let a = RODAS5P.a[i][j];
            if a != 0.0 {
                let kj = &self.k[j * n..(j + 1) * n];
                for x in 0..n {
                    u[x] += a * kj[x];
                }
            }
        }
    }

    /// The weighted norm of the local error estimate `k_8`.
    fn state_error(&self) -> f64 {
        let n = self.n;
        let e = &self.k[(S - 1) * n..S * n];
        let (y0, y1, a) = (&self.y[..n], &self.y_new[..n], &self.atol[..n]);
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

    /// The Hermite's contact forces at [`FORCE_THETA`] against those of Rodas5P's dense
    /// output there, in units of their tolerance (module docs).
    fn force_error(&mut self, h: f64) -> f64 {
        let (n, th) = (self.n, FORCE_THETA);
        let [h00, h10, h01, h11] = hermite_weights(th);
        let (y0, d0, y1, d1) = (
            &self.y[..n],
            &self.here.f[..n],
            &self.y_new[..n],
            &self.next.f,
        );
        let herm = &mut self.u[..n];
        for x in 0..n {
            herm[x] = h00 * y0[x] + h10 * h * d0[x] + h01 * y1[x] + h11 * h * d1[x];
        }
        dense_output(&self.k, &self.y, &self.y_new, th, &mut self.r);
        let ti = self.t + th * h;
        let (sys, stage) = (self.sys, self.stage);
        let forces = |z: &[f64], scratch: &mut Scratch| {
            sys.sample_extrema(ti, z, stage, scratch)
                .map(|(_, lambda, _)| lambda)
        };
        let (Some(interp), Some(exact)) = (
            forces(&self.u, &mut self.scratch),
            forces(&self.r, &mut self.scratch),
        ) else {
            return f64::INFINITY;
        };
        let (w, tol) = (sys.force_scale(), FORCE_TOL_FACTOR * self.rtol);
        let worst = interp
            .iter()
            .zip(&exact)
            .map(|(a, b)| (a - b).abs() / (tol * (b.abs() + w)))
            .fold(0.0, f64::max);
        if worst.is_nan() {
            f64::INFINITY
        } else {
            worst
        }
    }

    /// Accept the attempt of size `h`; `at_stop` lands exactly on the stop time.
    fn accept(&mut self, h: f64, at_stop: bool) {
        std::mem::swap(&mut self.y_old, &mut self.y);
        std::mem::swap(&mut self.y, &mut self.y_new);
        self.dy_old.copy_from_slice(&self.here.f);
        std::mem::swap(&mut self.here, &mut self.next);
        self.lu_h = f64::NAN;
        self.t_old = self.t;
        if at_stop {
            self.t = self.stop.take().expect("a stop to reach");
        } else {
            self.t += h;
        }
        self.stats.steps += 1;
    }
}

impl Stepper for Rosenbrock<'_> {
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
        &self.here.f
    }

    fn set_stop_time(&mut self, t_stop: f64) -> Result<(), String> {
        self.stop = Some(stop_after(self.t, t_stop)?);
        Ok(())
    }

    fn step(&mut self) -> Result<bool, String> {
        let mut h = self.h;
        let order = 5.0;
        loop {
            let reaches;
            (h, reaches) = landing(self.t, h, self.stop)?;
            match self.attempt(h) {
                Ok(err) if err <= 1.0 => {
                    let proposal = h * step_factor(order, err, self.prev_error, true);
                    self.accept(h, reaches);
                    self.prev_error = Some(err.max(crate::esdirk::CONTROL_FLOOR));
                    self.h = next_trial(proposal, reaches, self.h, h);
                    return Ok(reaches);
                }
                Ok(err) => {
                    self.stats.error_test_failures += 1;
                    self.prev_error = None;
                    h *= step_factor(order, err, None, false);
                }
                Err(Failure::Undefined) => {
                    self.stats.newton_failures += 1;
                    self.prev_error = None;
                    h *= FAILURE_SHRINK;
                }
            }
        }
    }

    fn interpolate(&self, t: f64, out: &mut [f64]) -> Result<(), String> {
        let start = (self.t_old, &self.y_old[..], &self.dy_old[..]);
        hermite_between(start, (self.t, &self.y, &self.here.f), t, out);
        Ok(())
    }

    fn stats(&self) -> Stats {
        self.stats
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::Phase;
    use crate::params::Params;

    /// `steps` fixed steps of size `h` in tip-off about the rear shoe, from the static
    /// equilibrium at `t0` (the vehicle then pitches down under its weight).
    fn fixed_steps(p: &Params, t0: f64, h: f64, steps: usize) -> Vec<f64> {
        let sys = System::new(p);
        let (z0, _) = sys.static_equilibrium().expect("static equilibrium");
        let n = z0.len();
        let stage = Stage::captive(Phase::TipOff);
        let mut r = Rosenbrock::new(&sys, stage, (1.0, vec![1.0; n]), t0, &z0, h);
        for _ in 0..steps {
            assert!(r.attempt(h).is_ok(), "a defined step at t = {}", r.t);
            r.accept(h, false);
        }
        r.y
    }

    /// The observed order of convergence over three halvings of a fixed step, against 32x
    /// finer steps, on two launches in tip-off: the truly rigid one (4 states, `theta_r`
    /// nonlinear: the vehicle pitches about the rear shoe) and an elastic one with two modes
    /// per beam, whose right-hand side depends on `t` (the guideway modes at the moving
    /// shoe). A wrong coefficient spoils the order: with `d_2`'s sign flipped the elastic
    /// launch converges at order 1.0 (measured). Observed, `span / h` = 64 .. 512 (rigid)
    /// and 100 .. 800 (elastic): orders 4.06, 4.53, 4.76 and 6.03, 5.60, 5.65 (the elastic
    /// one above 5 while its damped modes' error still decays); asserted on the finest
    /// halving within [4.6, 5.4] and [4.6, 6.2]. (The rigid launch's errors at 1024 steps,
    /// 1e-13, are at the reference's round-off: not used.)
    #[test]
    fn rodas5p_converges_at_order_five() {
        let rigid = Params::case3().with_model(crate::Model::RigidRigid, crate::Rigid::True);
        let elastic = Params {
            n_v: 2,
            n_g: 2,
            ..Params::case3()
        };
        for (name, p, t_end, k0, band) in [
            ("rigid", rigid, 0.5, 64, 4.6..=5.4),
            ("elastic", elastic, 0.2, 100, 4.6..=6.2),
        ] {
            let t0 = 0.1;
            let span = t_end - t0;
            let steps = [k0, 2 * k0, 4 * k0, 8 * k0];
            let fine = 32 * steps[3];
            let reference = fixed_steps(&p, t0, span / fine as f64, fine);
            let errors: Vec<f64> = steps
                .iter()
                .map(|&k| {
                    let y = fixed_steps(&p, t0, span / k as f64, k);
                    y.iter()
                        .zip(&reference)
                        .map(|(a, b)| (a - b).abs() / (1e-6 + b.abs()))
                        .fold(0.0, f64::max)
                })
                .collect();
            let orders: Vec<f64> = errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
            println!("{name}: errors {errors:?}, orders {orders:.2?}");
            let last = orders[orders.len() - 1];
            assert!(
                band.contains(&last),
                "{name}: observed order {last:.2} (errors {errors:?}), expected 5 within {band:?}"
            );
        }
    }

    /// One attempt of size `h` from the static equilibrium at `t0` in tip-off: the new state,
    /// the dense output at the step's middle and the error estimate `k_8`.
    fn one_step(sys: &System, t0: f64, h: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let (z0, _) = sys.static_equilibrium().expect("static equilibrium");
        let n = z0.len();
        let stage = Stage::captive(Phase::TipOff);
        let mut r = Rosenbrock::new(sys, stage, (1.0, vec![1.0; n]), t0, &z0, h);
        assert!(r.attempt(h).is_ok());
        let mut mid = vec![0.0; n];
        dense_output(&r.k, &r.y, &r.y_new, 0.5, &mut mid);
        let estimate = r.k[(S - 1) * n..].to_vec();
        (r.y_new.clone(), mid, estimate)
    }

    /// The local orders of one step (the elastic launch of the test above, `h` = 2e-3 ..
    /// 6.25e-5 s, absolute errors against 128x finer steps): the step's error, at least `h^6`
    /// (a method of order 5; observed `h^7`, the start from rest); the error estimate `k_8`,
    /// `h^5` (the embedded method's order 4); the dense output at the step's middle, `h^5`
    /// (Rodas5P's continuous extension has order 4: with one `dense` entry 0.1 % off the
    /// dense output converges at order 1.0, measured).
    /// Observed (this test's print), halving 2.5e-4 -> 1.25e-4 s: 6.88, 5.04, 5.02 (the next
    /// halving's step errors, 1e-17 m, near round-off, are not used); asserted: at least 5.6,
    /// and within 0.3 of 5, 5.
    #[test]
    fn rodas5p_local_orders_of_step_estimate_and_dense_output() {
        let p = Params {
            n_v: 2,
            n_g: 2,
            ..Params::case3()
        };
        let sys = System::new(&p);
        let t0 = 0.1;
        // Absolute errors (m, rad and their rates): a relative error would divide by the
        // velocities, which grow from rest like `h`, and lose one order.
        let max_abs = |a: &[f64], b: &[f64]| {
            a.iter()
                .zip(b)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
        };
        let (mut step, mut est, mut dense) = (Vec::new(), Vec::new(), Vec::new());
        for h in [2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4, 6.25e-5] {
            let (y1, mid, k8) = one_step(&sys, t0, h);
            let end = fixed_steps(&p, t0, h / 128.0, 128);
            let half = fixed_steps(&p, t0, h / 128.0, 64);
            step.push(max_abs(&y1, &end));
            dense.push(max_abs(&mid, &half));
            est.push(k8.iter().map(|e| e.abs()).fold(0.0, f64::max));
        }
        let orders =
            |e: &[f64]| -> Vec<f64> { e.windows(2).map(|w| (w[0] / w[1]).log2()).collect() };
        for (what, e, band) in [
            ("step", &step, 5.6..=8.0),
            ("estimate", &est, 4.7..=5.3),
            ("dense", &dense, 4.7..=5.3),
        ] {
            let o = orders(e);
            println!("{what}: errors {e:?}, orders {o:.2?}");
            let order = o[3];
            assert!(
                band.contains(&order),
                "{what}: local order {order:.2} at h = 2.5e-4 -> 1.25e-4 s (errors {e:?}), expected {band:?}"
            );
        }
    }
}
