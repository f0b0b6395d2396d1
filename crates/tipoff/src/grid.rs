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
//! **Screening** (summary-only launches). The summary's extrema over the output grid -- the
//! shoe forces' `min`/`max` of `lambda_1`, `lambda_2`, `max |theta|` and the drift
//! `max |G_k|` -- and the regime's pitch check on the grid would need every grid point of a
//! launch's ~7 000 evaluated: the forces were a third of a launch's work, and with them
//! screened the pitch and the constraint values (`System::theta_and_g`) were still 7.6 of
//! Case 3's 74 M instructions. Every step with [`NODES`] or more grid points is screened
//! instead: the forces, the pitch and the constraint values are evaluated exactly at the
//! [`NODES`] equispaced instants `s = 0, 1/4, .., 1` of the step and interpolated (degree 4)
//! to its grid points. The pitch and the drift are screened only where every shoe in contact
//! bears (a gap and its instant are recorded exactly), every node value and Hermite datum is
//! finite and the pitch stays below the regime's `max_abs_theta` by the step's half-width
//! (else they are evaluated at every grid point as the launch goes, so the pitch check's
//! first violation is seen when it happens). Each extremum is a maximum of one or more
//! screened quantities (`|theta|` of `theta` and `-theta`, the drift of `+-G_1`, `+-G_2`).
//!
//! *The bound.* For each screened step and quantity we take an error estimate `e`: how far
//! each interior node lies from the cubic through the other four, the error of a degree-3
//! interpolant there. Where the quantity is smooth on the step the degree-4 interpolant is
//! better than that, so `w = e + floor * scale` is taken as a bound of `|a - a~|` on the step's
//! grid points (`a` the exact quantity, `a~` the interpolant; `floor` [`MARGIN`] for the
//! forces, [`GEO_MARGIN`] for the pitch and the constraint values). Then every step holds its
//! grid maximum within `[max a~ - w, max a~ + w]`; `L`, the largest of the exact values and of
//! the steps' lower ends over the quantities of one extremum, is at most the grid extremum
//! `E`; and the step that holds `E` has `max a~ + w >= E >= L`. So evaluating exactly every
//! step whose upper end reaches `L` (or whose pitch interval reaches the limit), and taking
//! the extremum over the exact values, gives the grid extremum itself: the same number at the
//! same instant as evaluating everywhere. (The recorder takes the pitch's values in any order
//! and keeps the earliest of equal ones and of violations, `solve.rs`.)
//!
//! *What it rests on, and how that is checked.* The forces must be smooth within a step: the
//! state is a cubic in `s` (Hermite), the forces are affine in it with coefficients that vary
//! smoothly with `t` and `theta_r` -- except at the end of the thrust ramp `t_b` (and at every
//! point of a thrust curve, and the rail stop's release: `Kinematics::kinks`), where the
//! thrust's slope jumps, so the integrator stops there (`solve.rs`) and no step straddles it.
//! The pitch (Eq. 2.27) is the rigid pitch plus the arcsine of a combination of coordinates,
//! smooth while that stays clear of +-1 (far beyond any regime limit); `G_k` is affine in the
//! coordinates with the guideway's modes at the shoe, smooth while the shoe is on the
//! guideway (`0 < x < L_g`: the phases end where a shoe leaves it; a vehicle sliding back
//! behind the guideway's start would put a kink there, which the check would have to catch).
//! At every point evaluated exactly in a screened step the error is measured against `w`, and
//! if it exceeds it anywhere, every screened step is evaluated exactly ([`Screen::finish`]).
//! A feature narrower than the node spacing that leaves no trace at the nodes (impossible for
//! a cubic state, possible in principle for a kink not among the stops) would escape both. The
//! unit tests audit the bound at every grid point of every screened step on the benchmark
//! cases (`solve.rs`, `screening_bound_holds_on_the_benchmark_cases`): the largest error is
//! 0.30 of `w` (Case 3 with ESDIRK547, the front shoe's `G_2` just before `t_F`; with the
//! forces' floor of 1e-5 there it was 4.4 of `w`, hence the pitch's and drift's 1e-3), 0.15 of
//! `w` on Case 3 (default method). Without the stop at `t_b` the errors in the step over it
//! reach 7x a fixed margin.
//!
//! Where a force is flat to within `w` (the two-shoe phase of pseudo-rigid bodies), most
//! steps are evaluated and the extremum, decided by round-off and stiff jitter, is still found
//! exactly. Tests: the screened summaries equal the full-history ones bit for bit on eleven
//! cases (`tests/paper.rs`); here, a near-tie only the error estimate resolves, the fallback on
//! a quantity the interpolant cannot follow, the pitch and drift extrema and the pitch limit,
//! and the interpolation itself.
//!
//! *Deferred values.* The screened steps' pitch and drift reach the recorder at the end of the
//! launch, after the rest (`Recorder::finish` in `solve.rs`, which keeps the earliest of equal
//! values and of violations). A launch that fails before its end reports its error with the
//! regime's violations seen so far; those exclude no violation of a deferred step only as far
//! as the bound holds (the check that would have caught a failed bound runs at the end).

use crate::model::Stage;
use crate::output::Phase;

/// Exact evaluations per screened step (the end points and three interior instants).
pub(crate) const NODES: usize = 5;

/// Floor of a step's half-width, relative to a force's scale (its largest magnitude): covers
/// round-off where the error estimate vanishes (a force that is exactly a low-degree
/// polynomial on the step).
pub(crate) const MARGIN: f64 = 1e-5;

/// The same floor for the pitch and the constraint values (the drift is a small difference
/// of large terms, and near the end of the guideway the front shoe's follows its modes
/// vanishing at the end: the error estimate alone is 5x too small there, ESDIRK547,
/// `solve.rs`' audit). Their extrema are single values at the end of a growth (the pitch
/// at `t_R`, the drift where it peaks), so a wider floor marks only the few steps within
/// it of the extremum.
pub(crate) const GEO_MARGIN: f64 = 1e-3;

/// The floor of each base quantity (`lambda_1`, `lambda_2`, `theta`, `G_1`, `G_2`).
const FLOORS: [f64; 5] = [MARGIN, MARGIN, GEO_MARGIN, GEO_MARGIN, GEO_MARGIN];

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

/// What the summary's grid extrema need at one instant, as [`crate::model::System`]'s
/// `sample_extrema` gives it: `(theta, lambda, [G_1, G_2])`.
pub(crate) type Exact = (f64, [f64; 2], [f64; 2]);

/// Exact pitch and constraint values at one grid instant of a step whose pitch and drift
/// were screened (evaluated in [`Screen::finish`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Geometry {
    pub t: f64,
    pub stage: Stage,
    pub theta: f64,
    pub g: [f64; 2],
}

/// Interpolated base quantities: `lambda_1`, `lambda_2`, `theta`, `G_1`, `G_2`.
const BASES: usize = 5;

/// Number of screened quantities, each as a maximum: `-lambda_1`, `lambda_1`, `-lambda_2`,
/// `lambda_2` (the four force extrema), `theta`, `-theta` (their larger is `|theta|`),
/// `G_1`, `-G_1`, `G_2`, `-G_2` (the largest is the drift). Quantity `q` interpolates base
/// `q / 2`.
const Q: usize = 10;

/// The extrema the summary keeps: the four force extrema, `max |theta|`, the drift
/// `max |G_k|`. Quantity `q` counts towards group [`group`]`(q)`.
const GROUPS: usize = 6;

/// The group of quantity `q` (the quantities of one group share one maximum).
fn group(q: usize) -> usize {
    match q {
        0..=3 => q,
        4 | 5 => 4,
        _ => 5,
    }
}

/// The screened quantities as maxima; `lambda_2` and `G_2` only in the two-shoe phase (`-inf`
/// in tip-off, where the summary ignores the one and `G_2 = 0`), the pitch and the drift only
/// where `geo` (the step screens them).
fn as_maxima(stage: Stage, geo: bool, v: [f64; BASES]) -> [f64; Q] {
    let two = stage.phase == Phase::TwoShoe;
    let ninf = f64::NEG_INFINITY;
    let pick = |on: bool, x: f64| if on { x } else { ninf };
    [
        -v[0],
        v[0],
        pick(two, -v[1]),
        pick(two, v[1]),
        pick(geo, v[2]),
        pick(geo, -v[2]),
        pick(geo, v[3]),
        pick(geo, -v[3]),
        pick(geo && two, v[4]),
        pick(geo && two, -v[4]),
    ]
}

/// The base quantities of an exact evaluation.
fn bases((theta, lambda, g): Exact) -> [f64; BASES] {
    [lambda[0], lambda[1], theta, g[0], g[1]]
}

/// One screened step: where its Hermite data are, its grid points, its interpolated maxima.
struct Screened {
    t0: f64,
    t1: f64,
    stage: Stage,
    /// The pitch and the constraint values are screened too (else they were recorded exactly
    /// at every grid point as the launch went).
    geo: bool,
    /// Offset of the step's `4 n` Hermite values in `Screen::hermite`.
    offset: usize,
    /// Its grid points `first * dt ..`, `count` of them.
    first: usize,
    count: usize,
    /// Interpolated maxima over its grid points.
    max: [f64; Q],
    /// Estimated interpolation error of each base quantity in this step (module docs).
    err: [f64; BASES],
    /// The base quantities at the nodes (the interpolant, rebuilt for the error check).
    node: [[f64; BASES]; NODES],
}

/// What [`Screen::finish`] evaluates exactly in a screened step.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Mark {
    /// Nothing: the step holds no extremum.
    No,
    /// The pitch and the constraint values (the step may hold their extremum or a pitch
    /// beyond the limit, no force extremum).
    Geo,
    /// Everything.
    All,
}

/// What [`Screen::finish`] did, for the record and the tests.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct ScreenStats {
    /// Exact multiplier evaluations: nodes, unscreened and marked grid points (not the
    /// points of steps evaluated for their pitch and drift alone).
    pub evaluations: usize,
    /// Screened steps, how many of them screened the pitch and the drift too, and how many
    /// were evaluated exactly.
    pub screened: usize,
    pub geo: usize,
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
    steps: Vec<Screened>,
    exact: Vec<Forces>,
    /// Largest exact value of each force quantity (`q < 4`).
    best_exact: [f64; 4],
    /// Scale of each base quantity: its largest magnitude over the exact and interpolated
    /// values.
    scale: [f64; BASES],
    evaluations: usize,
}

impl Screen {
    pub fn new(n: usize) -> Self {
        Self {
            n,
            best_exact: [f64::NEG_INFINITY; 4],
            ..Self::default()
        }
    }

    /// Record exact shoe forces.
    pub fn push_exact(&mut self, f: Forces) {
        let m = as_maxima(f.stage, false, [f.lambda[0], f.lambda[1], 0.0, 0.0, 0.0]);
        for (best, m) in self.best_exact.iter_mut().zip(m) {
            *best = best.max(m);
        }
        self.note_scale(&f.lambda);
        self.exact.push(f);
    }

    /// Widen the scales of the leading base quantities by the magnitudes `v`.
    fn note_scale(&mut self, v: &[f64]) {
        for (scale, m) in self.scale.iter_mut().zip(v) {
            if m.is_finite() {
                *scale = scale.max(m.abs());
            }
        }
    }

    /// Screen one step and its grid points `grid`: evaluate the shoe forces (and the pitch and
    /// the constraint values) at the nodes, interpolate them to the grid, keep the Hermite
    /// data for [`Screen::finish`]. `eval` gives the exact values at a state, or the error to
    /// return. With `geo = Some(limit)` (every shoe in contact bears; `limit` the regime's
    /// `max_abs_theta`) the pitch and the drift are screened too, unless a node value is not
    /// finite or the pitch could reach the limit on the step; returns whether they were (the
    /// caller records them exactly at every grid point otherwise).
    pub fn screen_step<E, R>(
        &mut self,
        h: &Hermite<'_>,
        stage: Stage,
        grid: GridPoints,
        buf: &mut [f64],
        geo: Option<f64>,
        mut eval: E,
    ) -> Result<bool, R>
    where
        E: FnMut(f64, &[f64]) -> Result<Exact, R>,
    {
        let mut node = [[0.0; BASES]; NODES];
        // The first node is the last one of the step before when that one was screened too
        // and ends where this one starts, with the same state and stage (the same values).
        let n = self.n;
        let reuse = self.steps.last().is_some_and(|p| {
            p.t1.to_bits() == h.t0.to_bits()
                && p.stage == stage
                && self.hermite[p.offset + n..p.offset + 2 * n] == h.data[..n]
        });
        for (k, v) in node.iter_mut().enumerate() {
            if k == 0 && reuse {
                *v = self.steps.last().expect("reuse").node[NODES - 1];
                continue;
            }
            let t = if k == NODES - 1 {
                h.t1
            } else {
                h.t0 + (h.t1 - h.t0) * k as f64 / (NODES - 1) as f64
            };
            h.eval(t, buf);
            *v = bases(eval(t, buf)?);
            self.evaluations += 1;
        }
        let err = error_estimate(&node);
        let GridPoints { first, count, .. } = grid;
        let (hi, lo) = Newton::new(&node, h.t0, h.t1).extremes(grid);
        let max_abs_theta = hi[2].abs().max(lo[2].abs());
        // The pitch and the drift are screened where every value is finite and the pitch
        // stays below the limit with room to spare: the half-width with the margin taken of
        // the limit, at least the scale any launch within the regime can reach. (A step
        // within that room is still evaluated if the launch's final scale says otherwise,
        // `Screen::finish`.)
        let geo = geo.is_some_and(|limit| {
            let finite = node.iter().flatten().all(|x| x.is_finite())
                && h.data.iter().all(|x| x.is_finite());
            let room = max_abs_theta.max(if limit.is_finite() { limit } else { 0.0 });
            finite && max_abs_theta + err[2] + GEO_MARGIN * room < limit
        });
        // Each quantity is a base quantity or its negative: its maximum over the grid is the
        // base's largest or the negative of its smallest.
        let (at_hi, at_lo) = (as_maxima(stage, geo, hi), as_maxima(stage, geo, lo));
        let max: [f64; Q] = std::array::from_fn(|q| at_hi[q].max(at_lo[q]));
        let scale: [f64; BASES] = std::array::from_fn(|b| {
            let m = hi[b].abs().max(lo[b].abs());
            if m.is_finite() {
                m
            } else {
                0.0
            }
        });
        self.note_scale(&scale[..if geo { BASES } else { 2 }]);
        let offset = self.hermite.len();
        self.hermite.extend_from_slice(h.data);
        self.steps.push(Screened {
            t0: h.t0,
            t1: h.t1,
            stage,
            geo,
            offset,
            first,
            count,
            max,
            err,
            node,
        });
        Ok(geo)
    }

    /// Evaluate exactly every screened step that may hold an extremum (all of them if the
    /// interpolation error check fails) and return every exact shoe force in time order,
    /// and the exact pitch and constraint values of the evaluated steps that screened them.
    /// `exact_geo` is the largest `|theta|` and the drift recorded exactly so far (lower
    /// bounds of the summary's values), `limit` the regime's `max_abs_theta`; `eval` as for
    /// [`Screen::screen_step`], with the stage (phase and bearing shoes); `eval_geo` the exact
    /// `(theta, [G_1, G_2])` from the coordinates alone (the leading half of the state), for
    /// the steps that may hold a pitch or drift extremum but no force extremum.
    pub fn finish<E, G, R>(
        mut self,
        dt: f64,
        exact_geo: [f64; 2],
        limit: f64,
        mut eval: E,
        mut eval_geo: G,
    ) -> Result<(Vec<Forces>, Vec<Geometry>, ScreenStats), R>
    where
        E: FnMut(f64, Stage, &[f64]) -> Result<Exact, R>,
        G: FnMut(f64, Stage, &[f64]) -> Result<(f64, [f64; 2]), R>,
    {
        self.note_scale(&[0.0, 0.0, exact_geo[0], exact_geo[1], exact_geo[1]]);
        let margin: [f64; BASES] = std::array::from_fn(|b| FLOORS[b] * self.scale[b]);
        let marked = self.marks(&margin, exact_geo, limit);
        let mut stats = self.stats(&marked);
        let mut buf = vec![0.0; self.n];
        let mut out = std::mem::take(&mut self.exact);
        let mut geo_out = Vec::new();
        let n = self.n;
        let hermite = &self.hermite;
        // Evaluate one step's grid points exactly (everything, or with `Mark::Geo` the pitch
        // and the constraint values only); with `check`, return the largest ratio of the
        // interpolation error to the step's half-width (the check needs it <= 1).
        let mut evaluate = |s: &Screened,
                            mark: Mark,
                            out: &mut Vec<Forces>,
                            geo_out: &mut Vec<Geometry>,
                            check: bool|
         -> Result<f64, R> {
            let h = Hermite {
                t0: s.t0,
                t1: s.t1,
                data: &hermite[s.offset..s.offset + 4 * n],
            };
            let mut worst = 0.0_f64;
            let newton = Newton::new(&s.node, s.t0, s.t1);
            for i in 0..s.count {
                let t = (s.first + i) as f64 * dt;
                let stage = s.stage;
                let exact = if mark == Mark::Geo {
                    h.eval(t, &mut buf[..n / 2]);
                    let (theta, g) = eval_geo(t, stage, &buf[..n / 2])?;
                    (theta, [f64::NAN; 2], g)
                } else {
                    h.eval(t, &mut buf);
                    eval(t, stage, &buf)?
                };
                let (theta, lambda, g) = exact;
                if check {
                    let approx = newton.at(t);
                    // The forces not evaluated (`Mark::Geo`) are not checked here.
                    let lambda = if mark == Mark::Geo {
                        [approx[0], approx[1]]
                    } else {
                        lambda
                    };
                    worst = worst.max(s.ratio(&margin, (theta, lambda, g), approx));
                }
                if mark != Mark::Geo {
                    out.push(Forces { t, stage, lambda });
                }
                if s.geo {
                    geo_out.push(Geometry { t, stage, theta, g });
                }
            }
            Ok(worst)
        };
        #[cfg(test)]
        {
            let (mut scratch_out, mut scratch_geo) = (Vec::new(), Vec::new());
            let mut audit = 0.0_f64;
            for s in &self.steps {
                let all = evaluate(s, Mark::All, &mut scratch_out, &mut scratch_geo, true)?;
                audit = audit.max(all);
            }
            stats.audit_ratio = audit;
        }
        for (s, &m) in self.steps.iter().zip(&marked) {
            if m != Mark::No {
                let worst = evaluate(s, m, &mut out, &mut geo_out, true)?;
                stats.worst_ratio = stats.worst_ratio.max(worst);
                if m == Mark::All {
                    stats.evaluations += s.count;
                }
            }
        }
        if stats.worst_ratio > 1.0 {
            stats.fell_back = true;
            for (s, &m) in self.steps.iter().zip(&marked) {
                if m != Mark::All {
                    evaluate(s, Mark::All, &mut out, &mut geo_out, false)?;
                    stats.evaluations += s.count;
                }
            }
        }
        out.sort_by(|a, b| a.t.total_cmp(&b.t));
        Ok((out, geo_out, stats))
    }

    /// The statistics before the exact evaluations.
    fn stats(&self, marked: &[Mark]) -> ScreenStats {
        ScreenStats {
            evaluations: self.evaluations,
            screened: self.steps.len(),
            geo: self.steps.iter().filter(|s| s.geo).count(),
            marked: marked.iter().filter(|&&m| m != Mark::No).count(),
            fell_back: false,
            worst_ratio: 0.0,
            audit_ratio: f64::NAN,
        }
    }

    /// Which screened steps may hold an extremum (module docs), with the floors `margin`.
    fn marks(&self, margin: &[f64; BASES], exact_geo: [f64; 2], limit: f64) -> Vec<Mark> {
        // A lower bound of each group's grid maximum: the best exact value, or the best
        // interpolated maximum less its half-width.
        let mut lower: [f64; GROUPS] = [
            self.best_exact[0],
            self.best_exact[1],
            self.best_exact[2],
            self.best_exact[3],
            exact_geo[0],
            exact_geo[1],
        ];
        for s in &self.steps {
            for q in 0..Q {
                if s.max[q].is_finite() {
                    let lo = &mut lower[group(q)];
                    *lo = lo.max(s.max[q] - s.width(margin, q));
                }
            }
        }
        // A step may hold a maximum if its interval reaches that bound, and a violation of
        // the pitch limit if its pitch interval reaches the limit.
        let reach = |s: &Screened, q: usize| {
            s.max[q].is_finite() && s.max[q] + s.width(margin, q) >= lower[group(q)]
        };
        let marks = |s: &Screened| {
            if (0..4).any(|q| reach(s, q)) {
                Mark::All
            } else if (4..Q).any(|q| reach(s, q))
                || (s.geo && s.max[4].max(s.max[5]) + s.width(margin, 4) >= limit)
            {
                Mark::Geo
            } else {
                Mark::No
            }
        };
        self.steps.iter().map(marks).collect()
    }
}

impl Screened {
    /// Half-width of the step's interval for quantity `q`: its error estimate plus the floor.
    fn width(&self, margin: &[f64; BASES], q: usize) -> f64 {
        self.err[q / 2] + margin[q / 2]
    }

    /// The largest ratio of the interpolation error to the half-width over the quantities at
    /// one grid point (`exact` there, `approx` the interpolant; the check needs it <= 1).
    fn ratio(&self, margin: &[f64; BASES], exact: Exact, approx: [f64; BASES]) -> f64 {
        let exact = as_maxima(self.stage, self.geo, bases(exact));
        let approx = as_maxima(self.stage, self.geo, approx);
        let mut worst = 0.0_f64;
        for q in 0..Q {
            if exact[q].is_finite() {
                let d = (exact[q] - approx[q]).abs();
                // (An exact interpolant of a zero quantity has zero width.)
                let r = if d == 0.0 {
                    0.0
                } else {
                    d / self.width(margin, q)
                };
                // A NaN interpolant fails the check.
                worst = if r.is_nan() {
                    f64::INFINITY
                } else {
                    worst.max(r)
                };
            }
        }
        worst
    }
}

/// Error estimate of each base quantity on a step: how far each interior node lies from the
/// cubic through the other four, the error of a degree-3 interpolant on this step; the
/// degree-4 one is better than that wherever the quantity is smooth on the step (module docs).
fn error_estimate(node: &[[f64; BASES]; NODES]) -> [f64; BASES] {
    std::array::from_fn(|j| {
        let [v0, v1, v2, v3, v4] = [node[0][j], node[1][j], node[2][j], node[3][j], node[4][j]];
        let r1 = 0.25 * v0 + 1.5 * v2 - v3 + 0.25 * v4 - v1;
        let r2 = -v0 / 6.0 + 2.0 / 3.0 * (v1 + v3) - v4 / 6.0 - v2;
        let r3 = 0.25 * v0 - v1 + 1.5 * v2 + 0.25 * v4 - v3;
        r1.abs().max(r2.abs()).max(r3.abs())
    })
}

/// The degree-4 interpolant of the base quantities through a step's [`NODES`] equispaced
/// nodes, in Newton's form: `p(x) = v_0 + x (D_1 + (x - 1)/2 (D_2 + (x - 2)/3 (D_3 + (x - 3)/4
/// D_4)))`, `D_k` the `k`-th forward difference, `x = 4 (t - t0) / (t1 - t0)` the node
/// coordinate. (Its values serve the bounds only, never a summary.)
struct Newton {
    t0: f64,
    /// `4 / (t1 - t0)`.
    per_s: f64,
    /// `v_0` and the forward differences `D_1 .. D_4` of each base quantity.
    diff: [[f64; BASES]; NODES],
}

impl Newton {
    fn new(node: &[[f64; BASES]; NODES], t0: f64, t1: f64) -> Self {
        let mut diff = *node;
        for k in 1..NODES {
            for j in (k..NODES).rev() {
                let (before, from) = diff.split_at_mut(j);
                for (x, y) in from[0].iter_mut().zip(&before[j - 1]) {
                    *x -= y;
                }
            }
        }
        Self {
            t0,
            per_s: (NODES - 1) as f64 / (t1 - t0),
            diff,
        }
    }

    /// The largest and the smallest interpolated value of each base quantity over the grid
    /// points `grid` (NaNs ignored).
    fn extremes(&self, grid: GridPoints) -> ([f64; BASES], [f64; BASES]) {
        let (mut hi, mut lo) = ([f64::NEG_INFINITY; BASES], [f64::INFINITY; BASES]);
        for i in 0..grid.count {
            let v = self.at((grid.first + i) as f64 * grid.dt);
            for ((h, l), x) in hi.iter_mut().zip(lo.iter_mut()).zip(v) {
                // (A NaN compares false.)
                if x > *h {
                    *h = x;
                }
                if x < *l {
                    *l = x;
                }
            }
        }
        (hi, lo)
    }

    /// The interpolated base quantities at `t`.
    #[inline]
    fn at(&self, t: f64) -> [f64; BASES] {
        let x = (t - self.t0) * self.per_s;
        let f = [x, 0.5 * (x - 1.0), (x - 2.0) / 3.0, 0.25 * (x - 3.0)];
        let d = &self.diff;
        std::array::from_fn(|b| {
            d[0][b] + f[0] * (d[1][b] + f[1] * (d[2][b] + f[2] * (d[3][b] + f[3] * d[4][b])))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn newton_interpolant_reproduces_quartics() {
        // Degree-4 interpolation at 5 nodes is exact for polynomials up to degree 4; the
        // nodes of the step [2, 3] are t = 2, 2.25, .., 3.
        let p = |t: f64| 1.0 - 2.0 * t + 0.5 * t.powi(3) - 0.25 * t.powi(4);
        let node: [[f64; BASES]; NODES] =
            std::array::from_fn(|k| [p(2.0 + 0.25 * k as f64), 1.0, 0.0, -1.0, 2.0]);
        let newton = Newton::new(&node, 2.0, 3.0);
        for &t in &[2.0, 2.1, 2.5, 2.77, 3.0] {
            let v = newton.at(t);
            assert!((v[0] - p(t)).abs() < 1e-12, "t {t}: {} vs {}", v[0], p(t));
            assert_eq!(&v[1..], &[1.0, 0.0, -1.0, 2.0], "constants stay exact");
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
        let eval =
            |_t: f64, z: &[f64]| -> Result<Exact, ()> { Ok((0.0, [f(z[0]), 0.0], [0.0; 2])) };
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
                .screen_step(
                    &h,
                    Stage::captive(Phase::TipOff),
                    grid,
                    &mut buf,
                    None,
                    eval,
                )
                .unwrap();
            brute.extend((first..first + 99).map(|i| (i as f64 * dt, f(i as f64 * dt))));
        }
        let (forces, _, stats) = screen
            .finish(
                dt,
                [f64::NEG_INFINITY, 0.0],
                f64::INFINITY,
                |t, _phase, z| eval(t, z),
                |t, _phase, z| eval(t, z).map(|(theta, _, g)| (theta, g)),
            )
            .unwrap();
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
    fn screening_the_pitch_and_drift_finds_their_extrema_and_keeps_the_limit() {
        // theta = f(z), G_1 = g(z), G_2 = -g(z) / 2 on unit steps of z = t (two-shoe phase,
        // both shoes bearing; the forces linear in z); brute force: every grid point. f' = 0.1 + 0.065 cos(1.3 z) > 0: the pitch
        // grows to f(8) = 0.8 + 0.05 sin(10.4) = 0.759, below the limit 0.9, so every step
        // screens it; its maximum is at the last grid point, the drift's at the first.
        let f = |z: f64| 0.1 * z + 0.05 * (1.3 * z).sin();
        let g = |z: f64| 1e-10 * (z - 2.345).powi(2) * (-z).exp();
        let dt = 0.01;
        let limit = 0.9;
        let stage = Stage::captive(Phase::TwoShoe);
        let eval = |_t: f64, z: &[f64]| -> Result<Exact, ()> {
            Ok((
                f(z[0]),
                [1.0 + z[0], 2.0 - 0.1 * z[0]],
                [g(z[0]), -0.5 * g(z[0])],
            ))
        };
        // Eight unit steps of `z = t`, 99 grid points each, screened against the pitch limit
        // `limit`: the screen and whether each step's pitch and drift were screened.
        let screen_steps = |limit: f64| {
            let mut screen = Screen::new(1);
            let mut buf = [0.0];
            let screened: Vec<bool> = (0..8)
                .map(|k| {
                    let (t0, t1) = (k as f64, (k + 1) as f64);
                    let data = [t0, t1, 1.0, 1.0];
                    let h = Hermite {
                        t0,
                        t1,
                        data: &data,
                    };
                    let grid = GridPoints {
                        first: 100 * k + 1,
                        count: 99,
                        dt,
                    };
                    screen
                        .screen_step(&h, stage, grid, &mut buf, Some(limit), eval)
                        .unwrap()
                })
                .collect();
            (screen, screened)
        };
        let (screen, geo_steps) = screen_steps(limit);
        assert!(geo_steps.iter().all(|&g| g), "{geo_steps:?}");
        let (_, geometry, stats) = screen
            .finish(
                dt,
                [f64::NEG_INFINITY, 0.0],
                limit,
                |t, _st, z| eval(t, z),
                |t, _st, z| eval(t, z).map(|(theta, _, g)| (theta, g)),
            )
            .unwrap();
        assert!(!stats.fell_back && stats.geo == 8, "{stats:?}");
        assert!(stats.marked <= 3, "{stats:?}");
        let brute: Vec<f64> = (1..800)
            .filter(|i| i % 100 != 0)
            .map(|i| i as f64 * dt)
            .collect();
        let best = |v: &mut dyn Iterator<Item = (f64, f64)>| {
            v.fold((f64::NAN, f64::NEG_INFINITY), |b, (t, x)| {
                if x > b.1 {
                    (t, x)
                } else {
                    b
                }
            })
        };
        let want_theta = best(&mut brute.iter().map(|&t| (t, f(t).abs())));
        let got_theta = best(&mut geometry.iter().map(|x| (x.t, x.theta.abs())));
        assert_eq!(got_theta, want_theta);
        let want_drift = best(&mut brute.iter().map(|&t| (t, g(t).abs())));
        let got_drift = best(&mut geometry.iter().map(|x| (x.t, x.g[0].abs())));
        assert_eq!(got_drift.1, want_drift.1);

        // With the limit at 0.5 the pitch reaches it in step 4 (f(4.9) = 0.494, f(4.95) =
        // 0.503): that step is not screened (the caller records its pitch at every point as
        // the launch goes), the ones before are.
        let (_, screened) = screen_steps(0.5);
        let first_out = brute.iter().position(|&t| f(t) > 0.5).unwrap();
        let k_out = brute[first_out].floor() as usize;
        assert_eq!(k_out, 4);
        assert!(screened[..k_out].iter().all(|&g| g), "{screened:?}");
        assert!(!screened[k_out], "{screened:?}");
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
