//! The output grid inside one integrator step: the step's dense output and, for launches that
//! keep only the summary, the screening that finds the grid extrema without evaluating the
//! contact forces at every grid point.
//!
//! **Dense output.** diffsol's SDIRK methods without a continuous extension (ESDIRK34 and
//! ours) interpolate by cubic Hermite between the step's end points, from `y` and `f = h y'`
//! at both ends. [`Hermite`] is that interpolant, kept by us so that a step can be
//! interpolated after the integrator has moved on (tested against diffsol's own
//! `interpolate_inplace`, `solve.rs`).
//!
//! **Screening** (summary-only launches). The summary's shoe-force extrema (`min`/`max` of
//! `lambda_1`, `lambda_2`) are taken over the output grid, and evaluating the contact forces
//! at each of a launch's ~7 000 grid points is a third of its work. The pitch and the
//! constraint values need only the coordinates and stay exact at every grid point
//! (`System::theta_and_g`; the drift is a small difference of large terms, which no
//! interpolant follows to its own size). The shoe forces of a step with [`NODES`] or more grid
//! points are screened instead: evaluated exactly at the [`NODES`] equispaced instants
//! `s = 0, 1/4, .., 1` of the step and interpolated (degree 4) to its grid points.
//!
//! *The bound.* For each screened step and force we take an error estimate `e`: how far each
//! interior node lies from the cubic through the other four, the error of a degree-3
//! interpolant there. Where the force is smooth on the step the degree-4 interpolant is better
//! than that, so `w = e + MARGIN * scale` is taken as a bound of `|a - a~|` on the step's grid
//! points (`a` the exact force or its negative, `a~` the interpolant). Then every step holds
//! its grid maximum within `[max a~ - w, max a~ + w]`; `L`, the largest of the exact values and
//! of the steps' lower ends, is at most the grid maximum `E`; and the step that holds `E` has
//! `max a~ + w >= E >= L`. So evaluating exactly every step whose upper end reaches `L`, and
//! taking the extremum over the exact values, gives the grid extremum itself: the same number
//! at the same instant as evaluating everywhere.
//!
//! *What it rests on, and how that is checked.* The forces must be smooth within a step: the
//! state is a cubic in `s` (Hermite), the forces are affine in it with coefficients that vary
//! smoothly with `t` and `theta_r` -- except at the end of the thrust ramp `t_b` (and at every
//! point of a thrust curve, and the rail stop's release: `Kinematics::kinks`), where the
//! thrust's slope jumps, so the integrator stops there (`solve.rs`) and no step straddles it.
//! At every point evaluated exactly in a screened step the error is measured against `w`, and
//! if it exceeds it anywhere, every screened step is evaluated exactly ([`Screen::finish`]).
//! A feature narrower than the node spacing that leaves no trace at the nodes (impossible for
//! a cubic state, possible in principle for a kink not among the stops) would escape both. The
//! unit tests audit the bound at every grid point of every screened step on the benchmark
//! cases (`solve.rs`, `screening_bound_holds_on_the_benchmark_cases`): the largest error is
//! 0.18 of `w` (Case 1 with ESDIRK34), 1e-3 of `w` on Case 3. Without the stop at `t_b` the
//! errors in the step over it reach 7x a fixed margin.
//!
//! Where a force is flat to within `w` (the two-shoe phase of pseudo-rigid bodies), most
//! steps are evaluated and the extremum, decided by round-off and stiff jitter, is still found
//! exactly. Tests: the screened summaries equal the full-history ones bit for bit on eleven
//! cases (`tests/paper.rs`); here, a near-tie only the error estimate resolves, the fallback on
//! a quantity the interpolant cannot follow, and the interpolation itself.

use crate::model::Stage;
use crate::output::Phase;

/// Exact evaluations per screened step (the end points and three interior instants).
pub(crate) const NODES: usize = 5;

/// Floor of a step's half-width, relative to a force's scale (its largest magnitude): covers
/// round-off where the error estimate vanishes (a force that is exactly a low-degree
/// polynomial on the step).
pub(crate) const MARGIN: f64 = 1e-5;

/// Cubic Hermite interpolant of one step `[t0, t1]`: `u0`, `u1` the states, `f0`, `f1` the
/// derivatives times `t1 - t0`, stored one after the other (`4 n` values).
pub(crate) struct Hermite<'a> {
    pub t0: f64,
    pub t1: f64,
    pub data: &'a [f64],
}

impl Hermite<'_> {
    /// The interpolated state at `t` into `out`, with diffsol's formula (`runge_kutta.rs`,
    /// `interpolate_hermite`): `p = (1 - s) u0 + s u1 + s (s - 1) Q`,
    /// `Q = (1 - 2 s)(u1 - u0) + (s - 1) f0 + s f1`, `s = (t - t0) / (t1 - t0)`.
    /// `out` may be shorter than the state: its leading components are interpolated.
    #[inline]
    pub fn eval(&self, t: f64, out: &mut [f64]) {
        let n = self.data.len() / 4;
        let s = (t - self.t0) / (self.t1 - self.t0);
        let (u0, rest) = self.data.split_at(n);
        let (u1, rest) = rest.split_at(n);
        let (f0, f1) = rest.split_at(n);
        let (a, b, c) = (1.0 - 2.0 * s, s - 1.0, s * (s - 1.0));
        for ((((o, &u0), &u1), &f0), &f1) in out.iter_mut().zip(u0).zip(u1).zip(f0).zip(f1) {
            let q = a * (u1 - u0) + b * f0 + s * f1;
            *o = c * q + (1.0 - s) * u0 + s * u1;
        }
    }
}

/// The output grid points `t_i = i dt` of one step, `i` in `first..first + count`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct GridPoints {
    pub first: usize,
    pub count: usize,
    /// The grid spacing, s.
    pub dt: f64,
}

/// Exact shoe forces at one instant.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Forces {
    pub t: f64,
    pub stage: Stage,
    pub lambda: [f64; 2],
}

/// Number of screened quantities, each as a maximum: `-lambda_1`, `lambda_1`, `-lambda_2`,
/// `lambda_2`.
const Q: usize = 4;

/// The screened quantities as maxima; `lambda_2` only in the two-shoe phase (`-inf` in
/// tip-off, where the summary ignores it).
fn as_maxima(stage: Stage, lambda: [f64; 2]) -> [f64; Q] {
    let two = stage.phase == Phase::TwoShoe;
    [
        -lambda[0],
        lambda[0],
        if two { -lambda[1] } else { f64::NEG_INFINITY },
        if two { lambda[1] } else { f64::NEG_INFINITY },
    ]
}

/// One screened step: where its Hermite data are, its grid points, its interpolated maxima.
struct Screened {
    t0: f64,
    t1: f64,
    stage: Stage,
    /// Offset of the step's `4 n` Hermite values in `Screen::hermite`.
    offset: usize,
    /// Its grid points `first * dt ..`, `count` of them.
    first: usize,
    count: usize,
    /// Interpolated maxima over its grid points.
    max: [f64; Q],
    /// Estimated interpolation error of `lambda_1`, `lambda_2` in this step (module docs).
    err: [f64; 2],
    /// Offset of the interpolated `lambda` at its grid points (`2 * count` values) in
    /// `Screen::interp`, for the error check.
    interp: usize,
}

/// What [`Screen::finish`] did, for the record and the tests.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct ScreenStats {
    /// Exact multiplier evaluations: nodes, unscreened and marked grid points.
    pub evaluations: usize,
    /// Screened steps, and how many of them were evaluated exactly.
    pub screened: usize,
    pub marked: usize,
    /// True if the error check failed and every screened step was evaluated exactly.
    pub fell_back: bool,
    /// Largest measured interpolation error over the assumed bound (the step's half-width),
    /// over the points evaluated exactly in screened steps; the check needs it <= 1.
    pub worst_ratio: f64,
    /// The same ratio over every grid point of every screened step (unit tests only: it
    /// evaluates everything; the guarantee needs it <= 1).
    pub audit_ratio: f64,
}

/// Screened steps of a summary-only launch, and the exact shoe forces evaluated so far.
#[derive(Default)]
pub(crate) struct Screen {
    n: usize,
    hermite: Vec<f64>,
    interp: Vec<f64>,
    steps: Vec<Screened>,
    exact: Vec<Forces>,
    /// Largest exact value of each quantity, and its scale (largest magnitude of exact and
    /// interpolated values).
    best_exact: [f64; Q],
    scale: [f64; Q],
    evaluations: usize,
}

impl Screen {
    pub fn new(n: usize) -> Self {
        Self {
            n,
            best_exact: [f64::NEG_INFINITY; Q],
            ..Self::default()
        }
    }

    /// Record exact shoe forces.
    pub fn push_exact(&mut self, f: Forces) {
        let m = as_maxima(f.stage, f.lambda);
        for (best, m) in self.best_exact.iter_mut().zip(m) {
            *best = best.max(m);
        }
        self.note_scale(m);
        self.exact.push(f);
    }

    fn note_scale(&mut self, m: [f64; Q]) {
        for (scale, m) in self.scale.iter_mut().zip(m) {
            if m.is_finite() {
                *scale = scale.max(m.abs());
            }
        }
    }

    /// Screen one step and its grid points `grid`: evaluate the shoe forces at the nodes,
    /// interpolate them to the grid, keep the Hermite data for [`Screen::finish`]. `eval`
    /// gives the exact forces at a state, or the error to return.
    pub fn screen_step<E, R>(
        &mut self,
        h: &Hermite<'_>,
        stage: Stage,
        grid: GridPoints,
        buf: &mut [f64],
        mut eval: E,
    ) -> Result<(), R>
    where
        E: FnMut(f64, &[f64]) -> Result<[f64; 2], R>,
    {
        let mut node = [[0.0; 2]; NODES];
        for (k, v) in node.iter_mut().enumerate() {
            let t = if k == NODES - 1 {
                h.t1
            } else {
                h.t0 + (h.t1 - h.t0) * k as f64 / (NODES - 1) as f64
            };
            h.eval(t, buf);
            *v = eval(t, buf)?;
            self.evaluations += 1;
        }
        // Error estimate: how far each interior node lies from the cubic through the other
        // four, the error of a degree-3 interpolant on this step; the degree-4 one is better
        // than that wherever the forces are smooth on the step (module docs).
        let mut err = [0.0; 2];
        for (j, e) in err.iter_mut().enumerate() {
            let [v0, v1, v2, v3, v4] = [node[0][j], node[1][j], node[2][j], node[3][j], node[4][j]];
            let r1 = 0.25 * v0 + 1.5 * v2 - v3 + 0.25 * v4 - v1;
            let r2 = -v0 / 6.0 + 2.0 / 3.0 * (v1 + v3) - v4 / 6.0 - v2;
            let r3 = 0.25 * v0 - v1 + 1.5 * v2 + 0.25 * v4 - v3;
            *e = r1.abs().max(r2.abs()).max(r3.abs());
        }
        let GridPoints { first, count, dt } = grid;
        let interp = self.interp.len();
        let mut max = [f64::NEG_INFINITY; Q];
        for i in 0..count {
            let t = (first + i) as f64 * dt;
            let s = (t - h.t0) / (h.t1 - h.t0) * (NODES - 1) as f64;
            let w = lagrange_weights(s);
            let mut v = [0.0; 2];
            for (wk, nk) in w.iter().zip(&node) {
                v[0] += wk * nk[0];
                v[1] += wk * nk[1];
            }
            self.interp.extend_from_slice(&v);
            let m = as_maxima(stage, v);
            for (mx, m) in max.iter_mut().zip(m) {
                *mx = mx.max(m);
            }
            self.note_scale(m);
        }
        let offset = self.hermite.len();
        self.hermite.extend_from_slice(h.data);
        self.steps.push(Screened {
            t0: h.t0,
            t1: h.t1,
            stage,
            offset,
            first,
            count,
            max,
            err,
            interp,
        });
        Ok(())
    }

    /// Evaluate exactly every screened step that may hold an extremum (all of them if the
    /// interpolation error check fails) and return every exact shoe force in time order.
    /// `eval` as for [`Screen::screen_step`], with the stage (phase and bearing shoes).
    pub fn finish<E, R>(mut self, dt: f64, mut eval: E) -> Result<(Vec<Forces>, ScreenStats), R>
    where
        E: FnMut(f64, Stage, &[f64]) -> Result<[f64; 2], R>,
    {
        let margin: [f64; Q] = std::array::from_fn(|q| MARGIN * self.scale[q]);
        // Half-width of a step's interval for quantity q: its error estimate plus the margin.
        let width = |s: &Screened, q: usize| s.err[q / 2] + margin[q];
        // A lower bound of each grid maximum: the best exact value, or the best interpolated
        // maximum less its half-width.
        let mut lower = self.best_exact;
        for s in &self.steps {
            for (q, lo) in lower.iter_mut().enumerate() {
                if s.max[q].is_finite() {
                    *lo = lo.max(s.max[q] - width(s, q));
                }
            }
        }
        // A step may hold a maximum if its interval reaches that bound.
        let marked: Vec<bool> = self
            .steps
            .iter()
            .map(|s| (0..Q).any(|q| s.max[q].is_finite() && s.max[q] + width(s, q) >= lower[q]))
            .collect();
        let mut stats = ScreenStats {
            evaluations: self.evaluations,
            screened: self.steps.len(),
            marked: marked.iter().filter(|&&m| m).count(),
            fell_back: false,
            worst_ratio: 0.0,
            audit_ratio: f64::NAN,
        };
        let mut buf = vec![0.0; self.n];
        let mut out = std::mem::take(&mut self.exact);
        let n = self.n;
        let (hermite, interp) = (&self.hermite, &self.interp);
        // Evaluate one step's grid points exactly; with `check`, return the largest ratio of
        // the interpolation error to the step's half-width (the check needs it <= 1).
        let mut evaluate = |s: &Screened, out: &mut Vec<Forces>, check: bool| -> Result<f64, R> {
            let h = Hermite {
                t0: s.t0,
                t1: s.t1,
                data: &hermite[s.offset..s.offset + 4 * n],
            };
            let mut worst = 0.0_f64;
            for i in 0..s.count {
                let t = (s.first + i) as f64 * dt;
                h.eval(t, &mut buf);
                let lambda = eval(t, s.stage, &buf)?;
                if check {
                    let v = [interp[s.interp + 2 * i], interp[s.interp + 2 * i + 1]];
                    let (exact, approx) = (as_maxima(s.stage, lambda), as_maxima(s.stage, v));
                    for q in 0..Q {
                        if exact[q].is_finite() {
                            let r = (exact[q] - approx[q]).abs() / width(s, q);
                            // A NaN interpolant fails the check.
                            worst = if r.is_nan() {
                                f64::INFINITY
                            } else {
                                worst.max(r)
                            };
                        }
                    }
                }
                out.push(Forces {
                    t,
                    stage: s.stage,
                    lambda,
                });
            }
            Ok(worst)
        };
        #[cfg(test)]
        {
            let mut scratch_out = Vec::new();
            let mut audit = 0.0_f64;
            for s in &self.steps {
                audit = audit.max(evaluate(s, &mut scratch_out, true)?);
            }
            stats.audit_ratio = audit;
        }
        for (s, &m) in self.steps.iter().zip(&marked) {
            if m {
                let worst = evaluate(s, &mut out, true)?;
                stats.worst_ratio = stats.worst_ratio.max(worst);
                stats.evaluations += s.count;
            }
        }
        if stats.worst_ratio > 1.0 {
            stats.fell_back = true;
            for (s, &m) in self.steps.iter().zip(&marked) {
                if !m {
                    evaluate(s, &mut out, false)?;
                    stats.evaluations += s.count;
                }
            }
        }
        out.sort_by(|a, b| a.t.total_cmp(&b.t));
        Ok((out, stats))
    }
}

/// Lagrange weights of the [`NODES`] equispaced nodes `0, 1, .., NODES - 1` at `s`.
fn lagrange_weights(s: f64) -> [f64; NODES] {
    std::array::from_fn(|k| {
        let mut w = 1.0;
        for j in 0..NODES {
            if j != k {
                w *= (s - j as f64) / (k as f64 - j as f64);
            }
        }
        w
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lagrange_weights_reproduce_quartics_and_sum_to_one() {
        // Degree-4 interpolation at 5 nodes is exact for polynomials up to degree 4.
        let p = |s: f64| 1.0 - 2.0 * s + 0.5 * s.powi(3) - 0.25 * s.powi(4);
        for &s in &[0.0, 0.3, 1.0, 2.5, 3.9, 4.0] {
            let w = lagrange_weights(s);
            let sum: f64 = w.iter().sum();
            assert!((sum - 1.0).abs() < 1e-13, "sum {sum}");
            let v: f64 = w.iter().enumerate().map(|(k, w)| w * p(k as f64)).sum();
            assert!((v - p(s)).abs() < 1e-12, "s {s}: {v} vs {}", p(s));
        }
    }

    #[test]
    fn hermite_matches_end_values_and_slopes() {
        // u(t) = t^3 on [1, 2]: the cubic Hermite interpolant is exact.
        let (t0, t1) = (1.0_f64, 2.0_f64);
        let h = t1 - t0;
        let data = [t0.powi(3), t1.powi(3), 3.0 * t0 * t0 * h, 3.0 * t1 * t1 * h];
        let he = Hermite {
            t0,
            t1,
            data: &data,
        };
        let mut out = [0.0];
        for &t in &[1.0, 1.25, 1.5, 1.9, 2.0] {
            he.eval(t, &mut out);
            assert!(
                (out[0] - t.powi(3)).abs() < 1e-14,
                "t {t}: {} vs {}",
                out[0],
                t.powi(3)
            );
        }
    }

    /// Screen `steps` unit steps of `z = t` on a grid of spacing 0.01 with `f(z)` as
    /// `lambda_1` (tip-off: `lambda_2` ignored); returns the screening's exact values and its
    /// statistics, and the brute-force list.
    fn screen_unit_steps(
        steps: impl IntoIterator<Item = usize>,
        f: impl Fn(f64) -> f64,
    ) -> (Vec<Forces>, ScreenStats, Vec<(f64, f64)>) {
        let dt = 0.01;
        let mut screen = Screen::new(1);
        let mut buf = [0.0];
        let mut brute = Vec::new();
        let eval = |_t: f64, z: &[f64]| -> Result<[f64; 2], ()> { Ok([f(z[0]), 0.0]) };
        for k in steps {
            let (t0, t1) = (k as f64, (k + 1) as f64);
            // u0, u1, h u0', h u1' of z = t: the Hermite interpolant is exact.
            let data = [t0, t1, 1.0, 1.0];
            let h = Hermite {
                t0,
                t1,
                data: &data,
            };
            let first = 100 * k + 1;
            let grid = GridPoints {
                first,
                count: 99,
                dt,
            };
            screen
                .screen_step(&h, Stage::captive(Phase::TipOff), grid, &mut buf, eval)
                .unwrap();
            brute.extend((first..first + 99).map(|i| (i as f64 * dt, f(i as f64 * dt))));
        }
        let (forces, stats) = screen.finish(dt, |t, _phase, z| eval(t, z)).unwrap();
        (forces, stats, brute)
    }

    fn extrema(v: impl Iterator<Item = (f64, f64)>) -> ((f64, f64), (f64, f64)) {
        v.fold(
            ((f64::NAN, f64::INFINITY), (f64::NAN, f64::NEG_INFINITY)),
            |(lo, hi), (t, x)| {
                (
                    if x < lo.1 { (t, x) } else { lo },
                    if x > hi.1 { (t, x) } else { hi },
                )
            },
        )
    }

    #[test]
    fn screening_finds_the_grid_extrema_and_evaluates_few_steps() {
        // A smooth quantity with its minimum inside step 3 and its maximum at the far end.
        let f = |z: f64| (z - 3.456).powi(2) + 0.1 * (0.7 * z).sin();
        let (forces, stats, brute) = screen_unit_steps(0..8, f);
        assert!(!stats.fell_back);
        assert_eq!(stats.screened, 8);
        assert!(stats.marked <= 2, "marked {} of 8", stats.marked);
        assert!(forces.windows(2).all(|w| w[0].t < w[1].t), "time order");
        let got = extrema(forces.iter().map(|f| (f.t, f.lambda[0])));
        assert_eq!(got, extrema(brute.into_iter()));
    }

    #[test]
    fn screening_falls_back_where_the_interpolant_is_poor() {
        // Oscillating 6 times per step: degree-4 interpolation through 5 nodes cannot follow
        // it, the check sees errors far above the margin and every step is evaluated.
        let f = |z: f64| (2.0 * std::f64::consts::PI * 6.0 * z + 0.3).sin() + 0.01 * z;
        let (forces, stats, brute) = screen_unit_steps(0..5, f);
        assert!(stats.fell_back);
        assert_eq!(forces.len(), brute.len());
        let got = extrema(forces.iter().map(|f| (f.t, f.lambda[0])));
        assert_eq!(got, extrema(brute.into_iter()));
    }

    #[test]
    fn screening_keeps_a_step_whose_interpolant_underestimates_the_maximum() {
        // Two near-equal peaks in the steps [1, 2] and [3, 4]: in the first, the true maximum
        // 1 at z = 1.37 (a grid point) is underestimated by the degree-4 interpolant by 1e-3
        // (the function is not a quartic); in the second, a parabola interpolated exactly,
        // topping at 0.9995. The interpolated maximum is the second step's, 50x the margin
        // above the first's; only the first step's error estimate keeps it in play.
        let f = |z: f64| {
            if z < 2.5 {
                let u = z - 1.37;
                1.0 - 5.0 * u.powi(4) * (1.0 + u * u)
            } else {
                0.9995 - (z - 3.5).powi(2)
            }
        };
        let (forces, stats, brute) = screen_unit_steps([1, 3], f);
        let got = extrema(forces.iter().map(|f| (f.t, f.lambda[0])));
        let want = extrema(brute.into_iter());
        assert_eq!(want.1, (1.37, 1.0), "the true maximum is the first step's");
        assert_eq!(got.1, want.1, "{stats:?}");
        assert!(!stats.fell_back, "{stats:?}");
    }
}
