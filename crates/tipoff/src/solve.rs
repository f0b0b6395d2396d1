//! Time integration of a launch with diffsol, phase by phase, and the outputs.
//!
//! The two-shoe phase runs from the static equilibrium at `t = 0` to `t_F` (a stop time of the
//! integrator, so `t_F` is hit exactly); the tip-off phase restarts the integrator from the
//! state at `t_F` (the state is continuous, only the constraint set changes) and runs to `t_R`.
//! Outputs are taken on the regular grid `t_i = i dt` by the integrator's dense output, plus
//! `t_F` and `t_R` exactly. In summary mode nothing but the summary is kept.
//!
//! The Jacobian the implicit methods need is derived by hand ([`crate::model`]) and written
//! straight into diffsol's matrix by our own equations type ([`Equations`]).

use std::cell::{Cell, RefCell};
use std::ops::Range;

use diffsol::{
    ConstantOp, NalgebraMat, NonLinearOp, NonLinearOpJacobian, OdeBuilder, OdeEquations,
    OdeEquationsRef, Op, VectorCommon,
};
use diffsol_la::{Matrix, Vector};

use crate::aero::Plane;
use crate::contact::{Found, ShoeLog, StepProbe, Watch, Watcher};
use crate::error::{OutOfRegime, ParamError, SolveError};
use crate::esdirk::Esdirk;
use crate::grid::{self, Forces, GridPoints, Hermite, Screen};
use crate::model::{Scratch, Stage, System};
use crate::output::{
    Contacts, Extremum, Phase, Sample, Shoe, Solution, Stats, Summary, WindSummary,
};
use crate::params::{Method, Params, Shoes};
use crate::regime::{Check, Detail, Instant, Violation};
use crate::rosenbrock::Rosenbrock;
use crate::stepper::{Diffsol, Stepper};
use crate::tableaus;

type M = NalgebraMat<f64>;
type Ls = crate::linsolve::SecondOrderLu;

/// First trial step of each phase, s.
const INITIAL_STEP: f64 = 1e-6;

/// Smallest step growth the SDIRK methods act on. diffsol keeps `h` unless its controller asks
/// for a factor outside [0.9, 2] (the growth bound defaults to 2): a step that could grow by
/// 1.9 stays put, and the solution that rings after `t_F` is followed with steps up to 2x too
/// small. Acting from 1.2 on (below diffsol's Jacobian-update threshold, so the Newton matrix
/// is kept with the old `h`) takes 22 % fewer steps on Case 3 and 10 % fewer instructions
/// (callgrind; take-off rate error against rtol 1e-10: 1.1e-6 -> 1.8e-6, still 5x inside
/// the tolerance test). Measured in ARCHITECTURE.md "Integrator"; 1.1 and 1.3 are within 2 %,
/// 1.1 with more rejected steps.
const MIN_STEP_GROWTH: f64 = 1.2;

/// The Jacobian of the right-hand side at the last `(t, x)` it was asked for.
struct JacobianCache {
    t: f64,
    x: Vec<f64>,
    /// Column-major `n x n`.
    jac: Vec<f64>,
    /// False where the right-hand side is undefined (singular contact matrix).
    ok: bool,
}

/// The equations of one phase as diffsol sees them: the right-hand side, its Jacobian formed
/// directly by [`System::jacobian`] into diffsol's matrix (diffsol's default builds it from
/// one Jacobian-vector product per column), and the initial state.
struct Equations<'s> {
    sys: &'s System,
    stage: Stage,
    scratch: RefCell<Scratch>,
    rhs_evals: Cell<usize>,
    /// The Jacobian at the last point a Jacobian-vector product was asked for (ESDIRK34
    /// asks for none in the measured launches: it forms whole matrices; kept so that any
    /// other caller gets correct products).
    cache: RefCell<JacobianCache>,
    z0: Vec<f64>,
    /// No parameters.
    p: diffsol::NalgebraVec<f64>,
    ctx: diffsol::NalgebraContext,
}

/// The right-hand side operator of [`Equations`].
struct RhsOp<'a, 's> {
    eqn: &'a Equations<'s>,
}

/// The initial-state operator of [`Equations`].
struct InitOp<'a, 's> {
    eqn: &'a Equations<'s>,
}

macro_rules! impl_op {
    ($t:ty, $e:ident) => {
        impl Op for $t {
            type M = M;
            type V = diffsol::NalgebraVec<f64>;
            type T = f64;
            type C = diffsol::NalgebraContext;
            fn nstates(&self) -> usize {
                self.$e().sys.nstates()
            }
            fn nout(&self) -> usize {
                self.$e().sys.nstates()
            }
            fn nparams(&self) -> usize {
                0
            }
            fn context(&self) -> &Self::C {
                &self.$e().ctx
            }
        }
    };
}

impl<'s> Equations<'s> {
    fn eqn(&self) -> &Self {
        self
    }

    /// The Jacobian at `(t, x)` into `jac` (column-major), its low-rank factors published
    /// for the linear solver; NaN everywhere where the right-hand side is undefined.
    fn jacobian_into(&self, t: f64, x: &[f64], jac: &mut [f64]) -> bool {
        let mut s = self.scratch.borrow_mut();
        let ok = self.sys.jacobian(t, x, self.stage, &mut s, jac);
        crate::linsolve::publish_low_rank(ok.then(|| s.low_rank()));
        if !ok {
            jac.fill(f64::NAN);
        }
        ok
    }
}

impl<'a, 's> RhsOp<'a, 's> {
    fn eqn(&self) -> &Equations<'s> {
        self.eqn
    }
}

impl<'a, 's> InitOp<'a, 's> {
    fn eqn(&self) -> &Equations<'s> {
        self.eqn
    }
}

impl_op!(Equations<'_>, eqn);
impl_op!(RhsOp<'_, '_>, eqn);
impl_op!(InitOp<'_, '_>, eqn);

impl NonLinearOp for RhsOp<'_, '_> {
    fn call_inplace(&self, x: &Self::V, t: f64, y: &mut Self::V) {
        let e = self.eqn;
        e.rhs_evals.set(e.rhs_evals.get() + 1);
        e.sys.rhs(
            t,
            x.inner().as_slice(),
            e.stage,
            &mut e.scratch.borrow_mut(),
            y.inner_mut().as_mut_slice(),
        );
    }
}

impl NonLinearOpJacobian for RhsOp<'_, '_> {
    fn jac_mul_inplace(&self, x: &Self::V, t: f64, v: &Self::V, y: &mut Self::V) {
        let e = self.eqn;
        let (x, v) = (x.inner().as_slice(), v.inner().as_slice());
        let y = y.inner_mut().as_mut_slice();
        let n = x.len();
        let mut c = e.cache.borrow_mut();
        if c.t.to_bits() != t.to_bits() || c.x != x {
            c.t = t;
            c.x.copy_from_slice(x);
            let JacobianCache { jac, ok, .. } = &mut *c;
            *ok = e.jacobian_into(t, x, jac);
        }
        if !c.ok {
            y.fill(f64::NAN);
            return;
        }
        y.fill(0.0);
        for (j, &a) in v.iter().enumerate() {
            if a != 0.0 {
                for (yi, jv) in y.iter_mut().zip(&c.jac[j * n..(j + 1) * n]) {
                    *yi += a * jv;
                }
            }
        }
    }

    fn jacobian_inplace(&self, x: &Self::V, t: f64, y: &mut Self::M) {
        let e = self.eqn;
        // A product after this must not use the cache of an older point's Jacobian while
        // the published factors are this one's: the cache is rebuilt on its next use.
        e.cache.borrow_mut().t = f64::NAN;
        e.jacobian_into(t, x.inner().as_slice(), y.inner_mut().as_mut_slice());
    }
}

impl ConstantOp for InitOp<'_, '_> {
    fn call_inplace(&self, _t: f64, y: &mut Self::V) {
        y.inner_mut().as_mut_slice().copy_from_slice(&self.eqn.z0);
    }
}

impl<'a, 's> OdeEquationsRef<'a> for Equations<'s> {
    type Rhs = RhsOp<'a, 's>;
    type Init = InitOp<'a, 's>;
    type Mass = diffsol::ParameterisedOp<'a, diffsol::UnitCallable<M>>;
    type Root = diffsol::ParameterisedOp<'a, diffsol::UnitCallable<M>>;
    type Out = diffsol::ParameterisedOp<'a, diffsol::UnitCallable<M>>;
    type Reset = diffsol::ParameterisedOp<'a, diffsol::UnitCallable<M>>;
}

impl<'s> OdeEquations for Equations<'s> {
    fn rhs(&self) -> RhsOp<'_, 's> {
        RhsOp { eqn: self }
    }
    fn init(&self) -> InitOp<'_, 's> {
        InitOp { eqn: self }
    }
    fn mass(&self) -> Option<<Self as OdeEquationsRef<'_>>::Mass> {
        None
    }
    fn root(&self) -> Option<<Self as OdeEquationsRef<'_>>::Root> {
        None
    }
    fn out(&self) -> Option<<Self as OdeEquationsRef<'_>>::Out> {
        None
    }
    fn set_params(&mut self, p: &Self::V) {
        self.p.copy_from(p);
    }
    fn get_params(&self, p: &mut Self::V) {
        p.copy_from(&self.p);
    }
}

/// Run one launch and keep the full time history (on the output grid, plus `t_F`, `t_R` and,
/// with resting shoes, the instant of every contact event: the state just after it, so a
/// grid point that falls on an event appears twice, before and after; at most
/// `solver.max_events` samples more than the grid's).
pub fn simulate(params: &Params) -> Result<Solution, SolveError> {
    params.validate()?;
    let sys = System::new(params);
    let n = expected_samples(params, &sys);
    let mut rec = Recorder::new(
        Some(Vec::with_capacity(n)),
        None,
        params.regime.max_abs_theta,
    );
    match with_yaw(params, run(params, &sys, &mut rec)) {
        Ok(summary) => Ok(Solution {
            summary,
            history: rec.history.unwrap_or_default(),
        }),
        Err(SolveError::OutOfRegime(mut o)) => {
            o.history = rec.history.unwrap_or_default();
            Err(SolveError::OutOfRegime(o))
        }
        Err(e) => Err(e),
    }
}

/// Run one launch and keep only the take-off summary (no time history is built).
///
/// The summary is bit for bit the one [`simulate`] returns; the shoe-force, pitch and drift
/// extrema are found by screening the output grid (module `grid`), which keeps the dense
/// output of the screened steps until the end of the launch (`4 n` values a step: ~0.4 MB
/// for N = 10, ~3 MB for N = 50). On failure the two can differ in which error they report:
/// a singular contact matrix or a non-finite state at a grid point that the screening never
/// evaluates is not seen here, and an error in the deferred evaluation of a two-shoe step is
/// reported after the tip-off phase ran.
pub fn takeoff(params: &Params) -> Result<Summary, SolveError> {
    params.validate()?;
    let sys = System::new(params);
    let pitch = run(params, &sys, &mut summary_recorder(params, &sys));
    with_yaw(params, pitch)
}

/// The recorder of a summary-only launch of `sys`. Screening needs the step's dense output
/// after the integrator has moved on: ours (module `grid`) for the methods that interpolate
/// by Hermite, diffsol's own (TR-BDF2's continuous extension, BDF's Nordsieck polynomial) and
/// no screening for the others. Without elastic modes (4 states) an exact evaluation costs
/// about what screening a point does (truly rigid R.R.: 11.5 M instructions without, 13.0 M
/// with the forces screened; 9.95 M without, 13.6 M with the pitch and the drift screened
/// too, `examples/accuracy.rs once rigid`, callgrind).
fn summary_recorder(params: &Params, sys: &System) -> Recorder {
    let screen = (hermite_dense(params.solver.method) && sys.nstates() > 4)
        .then(|| Screen::new(sys.nstates()));
    Recorder::new(None, screen, params.regime.max_abs_theta)
}

/// The yaw plane beside the pitch plane's result (docs/MODEL.md, "Wind at the rail"): with a
/// crosswind, the same launch in the plane of the rail's horizontal normal, its take-off
/// values into [`Summary::wind`]; then the angle of attack at take-off against
/// [`crate::Regime::max_aoa`]. A yaw-plane launch that leaves the regime makes the launch
/// out of regime (its violation marked [`Violation::yaw`], the pitch plane's summary kept).
/// Without aerodynamics, or when the pitch plane failed, `pitch` as it is.
fn with_yaw(params: &Params, pitch: Result<Summary, SolveError>) -> Result<Summary, SolveError> {
    let mut summary = match pitch {
        Ok(s) if params.aero.is_some() => s,
        other => return other,
    };
    let Some(mut wind) = summary.wind else {
        return Ok(summary);
    };
    if params.wind().yaw != 0.0 {
        match yaw_plane(params) {
            Ok(yaw) => wind.add_yaw(&yaw),
            Err(SolveError::OutOfRegime(mut o)) => {
                o.violation.yaw = true;
                if let Some(yaw) = o.summary.take() {
                    wind.add_yaw(&yaw);
                    summary.wind = Some(wind);
                    o.summary = Some(summary);
                }
                return Err(SolveError::OutOfRegime(o));
            }
            Err(e) => return Err(e),
        }
    }
    summary.wind = Some(wind);
    if let Some((name, _)) = wind.fields().find(|(_, v)| !v.is_finite()) {
        return Err(out_of_regime(non_finite(name), Some(summary), None));
    }
    let aoa = wind.aoa();
    let limit = params.regime.max_aoa;
    if aoa.is_nan() || aoa > limit {
        let v = Violation {
            check: Check::AngleOfAttack,
            value: aoa,
            limit,
            at: Instant::Summary,
            x: None,
            detail: Detail::None,
            yaw: false,
        };
        return Err(out_of_regime(v, Some(summary), None));
    }
    Ok(summary)
}

/// The yaw plane's launch of `params`: captive shoes (they hold the vehicle sideways), no
/// thrust offset (it lies in the pitch plane), the crosswind ([`System::new_in`]).
fn yaw_plane(params: &Params) -> Result<Summary, SolveError> {
    let yaw = Params {
        shoes: Shoes::CAPTIVE,
        restitution: 0.0,
        thrust_offset: 0.0,
        ..params.clone()
    };
    let sys = System::new_in(&yaw, Plane::Yaw);
    run(&yaw, &sys, &mut summary_recorder(&yaw, &sys))
}

/// Whether a launch of `params` (valid: [`Params::validate`] passed) can start on its shoes:
/// with a resting shoe ([`crate::ShoeKind::Resting`]), the static initial equilibrium
/// (Sec. 2.2) must not need that shoe to pull the vehicle onto the guideway -- the rule
/// whose breach [`takeoff`] reports as [`SolveError::NotAtRest`], here as the
/// [`ParamError`] of field `shoes` without integrating anything (the modes and the static
/// balance only: ~0.1 ms for N = 10 modes a beam, `sweep check studies/resting_shoes.toml`
/// taking 0.17 s of CPU for its 1 681 points against 0.01 s without it). Always `Ok` with
/// captive shoes (nothing computed), and when the static start itself fails (the launch
/// reports that as it always did: out of regime, or an equilibrium that does not converge).
pub fn check_rest(params: &Params) -> Result<(), ParamError> {
    if !params.shoes.any_resting() {
        return Ok(());
    }
    let sys = System::new(params);
    let Ok(z0) = static_start(&sys) else {
        return Ok(());
    };
    let mut scratch = sys.scratch();
    let Ok(start) = sample_or_err(&sys, 0.0, &z0, Stage::captive(Phase::TwoShoe), &mut scratch)
    else {
        return Ok(());
    };
    match check_at_rest(params, &start) {
        Err(e @ SolveError::NotAtRest { shoe, .. }) => Err(ParamError::new(
            "shoes",
            format!("resting ({shoe} shoe)"),
            e.to_string(),
        )),
        _ => Ok(()),
    }
}

/// True for the methods whose dense output is diffsol's cubic Hermite (no continuous
/// extension in the tableau), which module `grid` reproduces.
fn hermite_dense(method: Method) -> bool {
    match method {
        Method::Esdirk34
        | Method::Esdirk436
        | Method::Esdirk547
        | Method::Esdirk436Fresh
        | Method::Esdirk547Fresh
        | Method::Rodas5p => true,
        Method::Bdf | Method::TrBdf2 => false,
    }
}

/// Samples of a full history on the output grid (at most [`crate::params::MAX_SAMPLES`]:
/// [`Params::validate`] refuses a finer grid).
fn expected_samples(params: &Params, sys: &System) -> usize {
    ((sys.kin.t_r() / params.output_dt).ceil() + 3.0) as usize
}

/// What [`Driver::screen_forces`] screened in a step.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Screening {
    /// The shoe forces; the pitch and the constraint values are recorded at every point.
    Forces,
    /// The shoe forces, the pitch and the constraint values: nothing to record now.
    All,
    /// Nothing: a node could not be evaluated; every point is sampled exactly.
    Failed,
}

/// Collects samples: the running extrema always, the history if asked for.
struct Recorder {
    history: Option<Vec<Sample>>,
    /// Summary-only launches: the grid screening (module `grid`); the shoe-force extrema
    /// below are filled from it at the end, and the pitch and drift completed with the
    /// screened steps' values (`Recorder::finish`).
    screen: Option<Screen>,
    max_abs_theta: Extremum,
    min_l1: Extremum,
    max_l1: Extremum,
    min_l2: Extremum,
    max_l2: Extremum,
    max_drift: f64,
    /// Largest gap of a shoe that does not bear (resting shoes), m, and when.
    max_gap: Extremum,
    /// [`crate::Regime::max_abs_theta`], and the first grid sample whose `|theta|` is beyond
    /// it or NaN (time, phase, `|theta|`): the grid part of the regime's pitch check.
    theta_limit: f64,
    theta_out: Option<(f64, Phase, f64)>,
}

impl Recorder {
    fn new(history: Option<Vec<Sample>>, screen: Option<Screen>, theta_limit: f64) -> Self {
        let lo = Extremum {
            value: f64::INFINITY,
            t: f64::NAN,
        };
        let hi = Extremum {
            value: f64::NEG_INFINITY,
            t: f64::NAN,
        };
        Self {
            history,
            screen,
            max_abs_theta: hi,
            min_l1: lo,
            max_l1: hi,
            min_l2: lo,
            max_l2: hi,
            max_drift: 0.0,
            max_gap: Extremum {
                value: 0.0,
                t: f64::NAN,
            },
            theta_limit,
            theta_out: None,
        }
    }

    fn record(&mut self, s: Sample) {
        let stage = Stage {
            phase: s.phase,
            on: s.on,
        };
        if let Some(screen) = self.screen.as_mut() {
            screen.push_exact(Forces {
                t: s.t,
                stage,
                lambda: [s.lambda_1, s.lambda_2],
            });
            self.update_theta_g(s.t, stage, s.theta, [s.g_1, s.g_2]);
            return;
        }
        self.update(
            s.t,
            stage,
            s.theta,
            [s.lambda_1, s.lambda_2],
            [s.g_1, s.g_2],
        );
        if let Some(h) = self.history.as_mut() {
            h.push(s);
        }
    }

    /// Update the running extrema with the values of one sample (samples in time order: the
    /// first instant of an extreme value is the one kept).
    fn update(&mut self, t: f64, stage: Stage, theta: f64, lambda: [f64; 2], g: [f64; 2]) {
        self.update_theta_g(t, stage, theta, g);
        self.update_lambda(t, stage.phase, lambda);
    }

    /// The pitch, the drift of the bearing shoes and the gap of the others. The result does
    /// not depend on the order of the samples (the screened steps' are evaluated at the end,
    /// `Recorder::finish`): of equal values and of violations the earliest is kept.
    fn update_theta_g(&mut self, t: f64, stage: Stage, theta: f64, g: [f64; 2]) {
        let phase = stage.phase;
        // A NaN pitch is out too (it is never an extremum below).
        if !crate::regime::within(theta.abs(), self.theta_limit)
            && self.theta_out.is_none_or(|(t_out, ..)| t < t_out)
        {
            self.theta_out = Some((t, phase, theta.abs()));
        }
        let best = self.max_abs_theta;
        if theta.abs() > best.value || (theta.abs() == best.value && t < best.t) {
            self.max_abs_theta = Extremum {
                value: theta.abs(),
                t,
            };
        }
        if stage.on == Contacts::of(phase) {
            self.max_drift = self.max_drift.max(g[0].abs()).max(g[1].abs());
            return;
        }
        for (k, &gk) in g.iter().enumerate().take(phase.contacts()) {
            if stage.on.on(k) {
                self.max_drift = self.max_drift.max(gk.abs());
            } else if gk > self.max_gap.value || (gk == self.max_gap.value && t < self.max_gap.t) {
                self.max_gap = Extremum { value: gk, t };
            }
        }
    }

    fn update_lambda(&mut self, t: f64, phase: Phase, lambda: [f64; 2]) {
        let upd_max = |e: &mut Extremum, v: f64| {
            if v > e.value {
                *e = Extremum { value: v, t };
            }
        };
        let upd_min = |e: &mut Extremum, v: f64| {
            if v < e.value {
                *e = Extremum { value: v, t };
            }
        };
        upd_min(&mut self.min_l1, lambda[0]);
        upd_max(&mut self.max_l1, lambda[0]);
        if phase == Phase::TwoShoe {
            upd_min(&mut self.min_l2, lambda[1]);
            upd_max(&mut self.max_l2, lambda[1]);
        }
    }

    /// Record the state `z` at grid time `t`: a full sample when the history is kept, else
    /// only what the extrema need ([`System::sample_extrema`], the same values; the rest of a
    /// sample cost ~20 % of the sampling, callgrind).
    fn record_state(
        &mut self,
        sys: &System,
        t: f64,
        z: &[f64],
        stage: Stage,
        scratch: &mut Scratch,
    ) -> Result<(), SolveError> {
        if self.history.is_some() {
            self.record(sample_or_err(sys, t, z, stage, scratch)?);
            return Ok(());
        }
        let (theta, lambda, g) = extrema_or_err(sys, t, z, stage, scratch)?;
        match self.screen.as_mut() {
            Some(screen) => {
                screen.push_exact(Forces { t, stage, lambda });
                self.update_theta_g(t, stage, theta, g);
            }
            None => self.update(t, stage, theta, lambda, g),
        }
        Ok(())
    }

    /// Record the pitch and the constraint values at grid time `t` of a screened step from
    /// the coordinates `q` ([`System::theta_and_g`]: the same values as a full sample).
    fn record_theta_g(
        &mut self,
        sys: &System,
        t: f64,
        q: &[f64],
        stage: Stage,
        psi: &mut [f64],
    ) -> Result<(), SolveError> {
        let phase = stage.phase;
        if !q.iter().all(|x| x.is_finite()) {
            return Err(SolveError::NonFinite { t, phase });
        }
        let (theta, g) = sys.theta_and_g(t, q, phase, psi);
        self.update_theta_g(t, stage, theta, g);
        Ok(())
    }

    /// Summary-only launches: evaluate the screened steps that may hold a shoe-force, pitch or
    /// drift extremum (or a pitch beyond the limit), take the force extrema over every exact
    /// value in time order and add the exact pitch and constraint values (module `grid`).
    fn finish(&mut self, sys: &System, dt: f64) -> Result<(), SolveError> {
        let Some(screen) = self.screen.take() else {
            return Ok(());
        };
        let mut scratch = sys.scratch();
        let mut psi = sys.psi_buffer();
        let exact_geo = [self.max_abs_theta.value, self.max_drift];
        let (forces, geometry, stats) = screen.finish(
            dt,
            exact_geo,
            self.theta_limit,
            |t, stage, z| extrema_or_err(sys, t, z, stage, &mut scratch),
            |t, stage, q| {
                if !q.iter().all(|x| x.is_finite()) {
                    let phase = stage.phase;
                    return Err(SolveError::NonFinite { t, phase });
                }
                Ok(sys.theta_and_g(t, q, stage.phase, &mut psi))
            },
        )?;
        for gm in geometry {
            self.update_theta_g(gm.t, gm.stage, gm.theta, gm.g);
        }
        #[cfg(test)]
        LAST_SCREEN.with(|c| c.set(Some(stats)));
        #[cfg(not(test))]
        let _ = stats;
        for f in forces {
            self.update_lambda(f.t, f.stage.phase, f.lambda);
        }
        Ok(())
    }
}

/// [`System::sample_extrema`], or the error that names the instant.
fn extrema_or_err(
    sys: &System,
    t: f64,
    z: &[f64],
    stage: Stage,
    scratch: &mut Scratch,
) -> Result<(f64, [f64; 2], [f64; 2]), SolveError> {
    let phase = stage.phase;
    if !z.iter().all(|x| x.is_finite()) {
        return Err(SolveError::NonFinite { t, phase });
    }
    sys.sample_extrema(t, z, stage, scratch)
        .ok_or(SolveError::SingularContact { t, phase })
}

/// The integrator-independent part of a phase run.
struct PhaseRun<'s> {
    sys: &'s System,
    /// The phase and the shoes bearing now (changes at every contact event).
    stage: Stage,
    t_end: f64,
    dt: f64,
    /// Index of the next output grid point.
    next: usize,
    max_steps: usize,
    /// Steps taken in this phase by the segments before the current one.
    steps_before: usize,
    /// The first trial step of the next segment: [`INITIAL_STEP`], or after a lift-off (the
    /// right-hand side is continuous there) the last step of the segment it ends.
    first_step: f64,
    /// The last accepted step of the segment just integrated.
    last_step: f64,
    /// Interpolate with our copy of diffsol's Hermite dense output ([`hermite_dense`]).
    own_dense: bool,
    /// The first regime violation seen at a step end (the launch goes on, for a look).
    violation: Option<Violation>,
    /// The event function watched at each shoe (rear, front) in the current segment
    /// (module [`crate::contact`]).
    watch: [Watch; 2],
}

fn sample_or_err(
    sys: &System,
    t: f64,
    z: &[f64],
    stage: Stage,
    scratch: &mut Scratch,
) -> Result<Sample, SolveError> {
    let phase = stage.phase;
    if !z.iter().all(|x| x.is_finite()) {
        return Err(SolveError::NonFinite { t, phase });
    }
    sys.sample(t, z, stage, scratch)
        .ok_or(SolveError::SingularContact { t, phase })
}

/// The launch starts from the static equilibrium on both shoes: a resting shoe that it needs
/// to pull means the vehicle does not rest on its shoes at all.
fn check_at_rest(params: &Params, start: &Sample) -> Result<(), SolveError> {
    for (k, lambda) in [start.lambda_1, start.lambda_2].into_iter().enumerate() {
        if params.shoes.kind(k) == crate::params::ShoeKind::Resting && lambda < 0.0 {
            return Err(SolveError::NotAtRest {
                shoe: Shoe::of(k),
                pull: -lambda,
            });
        }
    }
    Ok(())
}

impl<'s> PhaseRun<'s> {
    /// The two-shoe phase, from the static equilibrium to `t_F`.
    fn two_shoe(params: &Params, sys: &'s System, t_f: f64) -> Self {
        PhaseRun {
            sys,
            stage: Stage::captive(Phase::TwoShoe),
            t_end: t_f,
            dt: params.output_dt,
            next: 1,
            max_steps: params.solver.max_steps,
            steps_before: 0,
            first_step: INITIAL_STEP,
            last_step: INITIAL_STEP,
            own_dense: hermite_dense(params.solver.method),
            violation: None,
            watch: [Watch::Nothing; 2],
        }
    }

    /// On to the tip-off phase, until `t_R`: the front shoe gone, the rear as it is at `t_F`.
    fn start_tip_off(&mut self, t_r: f64) {
        self.stage = Stage {
            phase: Phase::TipOff,
            on: Contacts {
                rear: self.stage.on.rear,
                front: false,
            },
        };
        self.t_end = t_r;
        self.steps_before = 0;
        self.first_step = INITIAL_STEP;
    }
}

/// One launch: the static start, the two-shoe phase to `t_F`, the tip-off phase to `t_R`,
/// the summary, the regime's verdict on all of it.
fn run(params: &Params, sys: &System, rec: &mut Recorder) -> Result<Summary, SolveError> {
    let z0 = static_start(sys)?;
    let mut scratch = sys.scratch();
    let t_f = sys.kin.t_f();
    let t_r = sys.kin.t_r();
    let mut shoes = ShoeLog::new(params);
    let start = sample_or_err(sys, 0.0, &z0, Stage::captive(Phase::TwoShoe), &mut scratch)?;
    check_at_rest(params, &start)?;
    rec.record(start);

    let mut pr = PhaseRun::two_shoe(params, sys, t_f);
    // An error at or after the instant the launch left the regime is explained by that: out
    // of regime. (`takeoff` evaluates some two-shoe grid points only after the tip-off phase:
    // an error there is dated by its own time, as `simulate` meets it.)
    let after = |pr: &PhaseRun<'_>, rec: &Recorder, e: SolveError| match first_violation(
        pr.violation.clone(),
        grid_violation(rec),
    ) {
        Some(v) if error_time(&e).is_none_or(|t| violation_time(&v) <= t) => {
            out_of_regime(v, None, Some(e))
        }
        _ => e,
    };
    let (z_f, stats_two_shoe) =
        run_phase(params, &mut pr, &mut shoes, 0.0, z0, rec).map_err(|e| after(&pr, rec, e))?;
    let at_t_f =
        sample_or_err(sys, t_f, &z_f, pr.stage, &mut scratch).map_err(|e| after(&pr, rec, e))?;
    rec.record(at_t_f);
    shoes.leaves(1, t_f);

    pr.start_tip_off(t_r);
    let (z_r, stats_tip_off) =
        run_phase(params, &mut pr, &mut shoes, t_f, z_f, rec).map_err(|e| after(&pr, rec, e))?;
    let at_t_r =
        sample_or_err(sys, t_r, &z_r, pr.stage, &mut scratch).map_err(|e| after(&pr, rec, e))?;
    rec.record(at_t_r);
    shoes.leaves(0, t_r);
    rec.finish(sys, params.output_dt)
        .map_err(|e| after(&pr, rec, e))?;

    let mut contact = shoes.log;
    if !contact.is_quiet() {
        contact.max_gap = (rec.max_gap.value > 0.0).then_some(rec.max_gap);
    }
    let summary = Summary {
        t_f,
        t_r,
        at_t_f,
        at_t_r,
        max_abs_theta: rec.max_abs_theta,
        min_lambda_1: rec.min_l1,
        max_lambda_1: rec.max_l1,
        min_lambda_2: rec.min_l2,
        max_lambda_2: rec.max_l2,
        max_drift: rec.max_drift,
        stats_two_shoe,
        stats_tip_off,
        contact,
        wind: sys.aero_state(t_r, &z_r).map(|(u, w_n, n)| WindSummary {
            airspeed: u,
            cross_flow_pitch: w_n,
            normal_force_pitch: n,
            ..WindSummary::AT_REST
        }),
    };
    let first = first_violation(pr.violation, grid_violation(rec));
    match first.or_else(|| summary_violation(&summary)) {
        Some(v) => Err(out_of_regime(v, Some(summary), None)),
        None => Ok(summary),
    }
}

/// One phase from `(t0, z0)` to `pr.t_end`, segment by segment: each segment integrates
/// with one set of bearing shoes until the phase ends or a resting shoe's event (lift-off,
/// impact), which changes the set (and, at an impact, the velocities) for the next.
fn run_phase(
    params: &Params,
    pr: &mut PhaseRun<'_>,
    shoes: &mut ShoeLog,
    t0: f64,
    z0: Vec<f64>,
    rec: &mut Recorder,
) -> Result<(Vec<f64>, Stats), SolveError> {
    let sys = pr.sys;
    let mut scratch = sys.scratch();
    let (mut t, mut z) = (t0, z0);
    let mut stats = Stats::default();
    let mut after_event = false;
    loop {
        if shoes.any_resting() {
            shoes.settle(sys, t, &z, &mut pr.stage, &mut scratch)?;
            pr.watch = shoes.watch(pr.stage);
        }
        // The instant of an event, once the contacts are settled (a closed shoe that is
        // pulled at once has lifted off again: its force is never recorded negative).
        if after_event {
            rec.record(sample_or_err(sys, t, &z, pr.stage, &mut scratch)?);
        }
        let (z1, s, found) = integrate(params, pr, t, &z, rec)?;
        stats = stats + s;
        pr.steps_before += s.steps;
        let Some(found) = found else {
            return Ok((z1, stats));
        };
        (t, z) = (found.t, z1);
        after_event = match found.watch {
            Watch::Force => {
                shoes.lift_off(sys, t, &z, &mut pr.stage, found.shoe, &mut scratch)?;
                pr.first_step = pr.last_step;
                true
            }
            Watch::Gap { .. } => {
                let struck =
                    shoes.impact(sys, t, &mut z, &mut pr.stage, found.shoe, &mut scratch)?;
                // A graze changes nothing: the state is continuous, as after a lift-off.
                pr.first_step = if struck { INITIAL_STEP } else { pr.last_step };
                struck
            }
            Watch::Nothing => unreachable!("an event is found only where one is watched"),
        };
    }
}

/// The grid part of the pitch check: the first output sample with `|theta|` beyond the limit
/// (or NaN: the arcsine of Eq. 2.27 left its domain between two step ends).
fn grid_violation(rec: &Recorder) -> Option<Violation> {
    let (t, phase, value) = rec.theta_out?;
    let at = Instant::Step { t, phase };
    Some(if value.is_nan() {
        Violation {
            check: Check::NonFinite,
            value,
            limit: f64::NAN,
            at,
            x: None,
            detail: Detail::Output("theta (Eq. 2.27) on the output grid".into()),
            yaw: false,
        }
    } else {
        Violation {
            check: Check::Pitch,
            value,
            limit: rec.theta_limit,
            at,
            x: None,
            detail: Detail::None,
            yaw: false,
        }
    })
}

/// The earlier of two violations (the first argument on a tie).
fn first_violation(a: Option<Violation>, b: Option<Violation>) -> Option<Violation> {
    match (a, b) {
        (Some(a), Some(b)) => Some(if violation_time(&b) < violation_time(&a) {
            b
        } else {
            a
        }),
        (a, b) => a.or(b),
    }
}

/// When a violation was seen, s (the static equilibrium is `t = 0`, before every step).
fn violation_time(v: &Violation) -> f64 {
    match v.at {
        Instant::StaticEquilibrium => f64::NEG_INFINITY,
        Instant::Step { t, .. } => t,
        Instant::Summary => f64::INFINITY,
    }
}

/// The time an error names, if it names one.
fn error_time(e: &SolveError) -> Option<f64> {
    match e {
        SolveError::SingularContact { t, .. }
        | SolveError::Integration { t, .. }
        | SolveError::StepBudget { t, .. }
        | SolveError::NonFinite { t, .. }
        | SolveError::TooManyEvents { t, .. } => Some(*t),
        SolveError::Param(_)
        | SolveError::Equilibrium { .. }
        | SolveError::NotAtRest { .. }
        | SolveError::OutOfRegime(_) => None,
    }
}

/// The static initial equilibrium `z(0)`, checked against the regime before any integration:
/// a launch that starts outside it is not integrated. A failed equilibrium whose last
/// iterate lies outside the regime (or that needs `|sin(theta_r)| > 1`) is out of regime too:
/// the small-deflection balance it solves has no meaningful solution there.
fn static_start(sys: &System) -> Result<Vec<f64>, SolveError> {
    let nq = sys.nq();
    let mut psi = sys.psi_buffer();
    let at = Instant::StaticEquilibrium;
    match sys.static_equilibrium() {
        Ok((z0, _)) => match sys.regime_check(0.0, &z0[..nq], Phase::TwoShoe, at, &mut psi) {
            Some(v) => Err(out_of_regime(v, None, None)),
            None => Ok(z0),
        },
        Err(fail) => {
            let error = SolveError::Equilibrium {
                iterations: fail.iterations,
                last_correction: fail.last_correction,
            };
            let static_pitch = |sine: f64| {
                (sine.abs() > 1.0).then_some(Violation {
                    check: Check::StaticPitch,
                    value: sine.abs(),
                    limit: 1.0,
                    at,
                    x: None,
                    detail: Detail::None,
                    yaw: false,
                })
            };
            // A balance that needs |sin(theta_r)| > 1 says so first: its iterate's pitch was
            // clamped to +-90 deg, which the pitch check would report instead.
            let mut check = |(z, sine): &(Vec<f64>, f64)| {
                static_pitch(*sine)
                    .or_else(|| sys.regime_check(0.0, &z[..nq], Phase::TwoShoe, at, &mut psi))
            };
            // The first iterate is the static sag under the lever-rule loads; the last is
            // where the iteration gave up (diverged, or oscillating).
            let violation = check(&fail.first).or_else(|| check(&fail.last));
            Err(match violation {
                Some(v) => out_of_regime(v, None, Some(error)),
                None => error,
            })
        }
    }
}

/// The check only a finished summary allows: every number of it finite (the pitch on the
/// output grid and at every step end was checked as the launch went).
fn summary_violation(s: &Summary) -> Option<Violation> {
    s.fields()
        .find(|(_, v)| !v.is_finite())
        .map(|(name, _)| non_finite(name))
}

/// The violation of a summary's output `name` that is not finite.
fn non_finite(name: &str) -> Violation {
    Violation {
        check: Check::NonFinite,
        value: f64::NAN,
        limit: f64::NAN,
        at: Instant::Summary,
        x: None,
        detail: Detail::Output(name.to_string()),
        yaw: false,
    }
}

fn out_of_regime(v: Violation, summary: Option<Summary>, then: Option<SolveError>) -> SolveError {
    SolveError::OutOfRegime(Box::new(OutOfRegime {
        violation: v,
        summary,
        history: Vec::new(),
        then: then.map(Box::new),
    }))
}

/// Integrate one segment from `(t0, z0)` to `pr.t_end` or the first watched event,
/// recording the grid points strictly inside. Returns the state at the end (`t_end`, or the
/// event's instant), the statistics and the event.
fn integrate(
    params: &Params,
    pr: &mut PhaseRun<'_>,
    t0: f64,
    z0: &[f64],
    rec: &mut Recorder,
) -> Result<(Vec<f64>, Stats, Option<Found>), SolveError> {
    match params.solver.method {
        Method::Esdirk436Fresh | Method::Esdirk547Fresh => {
            let sys = pr.sys;
            let co = tableaus::coefficients(params.solver.method).expect("a tableau of ours");
            let tolerances = (params.solver.rtol, absolute_tolerances(params, sys));
            let solver = Esdirk::new(sys, pr.stage, co, tolerances, t0, z0, pr.first_step);
            drive(solver, pr, rec)
        }
        Method::Rodas5p => {
            let sys = pr.sys;
            let tolerances = (params.solver.rtol, absolute_tolerances(params, sys));
            let solver = Rosenbrock::new(sys, pr.stage, tolerances, t0, z0, pr.first_step);
            drive(solver, pr, rec)
        }
        Method::Bdf | Method::TrBdf2 | Method::Esdirk34 | Method::Esdirk436 | Method::Esdirk547 => {
            integrate_diffsol(params, pr, t0, z0, rec)
        }
    }
}

/// [`integrate`] by one of diffsol's solvers: the problem built from our [`Equations`], the
/// solver behind [`Diffsol`].
fn integrate_diffsol(
    params: &Params,
    pr: &mut PhaseRun<'_>,
    t0: f64,
    z0: &[f64],
    rec: &mut Recorder,
) -> Result<(Vec<f64>, Stats, Option<Found>), SolveError> {
    let sys = pr.sys;
    let phase = pr.stage.phase;
    let n = sys.nstates();
    let eqn = Equations {
        sys,
        stage: pr.stage,
        scratch: RefCell::new(sys.scratch()),
        rhs_evals: Cell::new(0),
        cache: RefCell::new(JacobianCache {
            t: f64::NAN,
            x: vec![f64::NAN; n],
            jac: vec![0.0; n * n],
            ok: false,
        }),
        z0: z0.to_vec(),
        p: diffsol::NalgebraVec::zeros(0, Default::default()),
        ctx: Default::default(),
    };
    let mut problem = OdeBuilder::<M>::new()
        .t0(t0)
        .rtol(params.solver.rtol)
        .atol(absolute_tolerances(params, sys))
        .build_from_eqn(eqn)
        .map_err(|e| integration_error(t0, 0.0, 0, phase, e.to_string()))?;
    problem.ode_options.max_number_timesteps = params.solver.max_steps;
    if params.solver.method != Method::Bdf {
        problem.ode_options.min_timestep_growth = Some(MIN_STEP_GROWTH);
    }
    let map = |e: diffsol::error::DiffsolError| integration_error(t0, 0.0, 0, phase, e.to_string());
    let (z, mut stats, found) = match params.solver.method {
        Method::Bdf => drive(Diffsol::new(problem.bdf::<Ls>().map_err(map)?), pr, rec),
        Method::TrBdf2 => drive(Diffsol::new(problem.tr_bdf2::<Ls>().map_err(map)?), pr, rec),
        Method::Esdirk34 => drive(
            Diffsol::new(problem.esdirk34::<Ls>().map_err(map)?),
            pr,
            rec,
        ),
        Method::Esdirk436 | Method::Esdirk547 => {
            let tab = tableaus::tableau(params.solver.method).expect("a tableau of ours");
            let state = problem.rk_state(&tab).map_err(map)?;
            let solver = problem.sdirk_solver::<Ls, _>(state, tab).map_err(map)?;
            drive(Diffsol::new(solver), pr, rec)
        }
        Method::Esdirk436Fresh | Method::Esdirk547Fresh | Method::Rodas5p => {
            unreachable!("our own methods are integrated by `integrate`")
        }
    }?;
    stats.rhs_evals = problem.eqn.rhs_evals.get();
    Ok((z, stats, found))
}

/// Per-state absolute tolerances: `atol`, widened for modal coordinates by
/// `max(1, xi w T)` with `T` = [`crate::SolverOptions::damped_mode_horizon`] (derivation
/// there), the same factor for a mode's displacement and velocity.
fn absolute_tolerances(params: &Params, sys: &System) -> Vec<f64> {
    let atol = params.solver.atol;
    let horizon = params.solver.damped_mode_horizon;
    let per_q: Vec<f64> = sys
        .decay_rates()
        .into_iter()
        .map(|rate| atol * (rate * horizon).max(1.0))
        .collect();
    per_q.iter().chain(&per_q).copied().collect()
}

#[cfg(test)]
thread_local! {
    /// What the last summary-only launch's screening did (unit tests only).
    static LAST_SCREEN: Cell<Option<grid::ScreenStats>> = const { Cell::new(None) };
}

/// Our Hermite interpolant of the step just taken against diffsol's dense output, at three
/// instants inside it (compiled into the library's unit tests only, so every launch of those
/// tests checks it). The two differ by round-off, and by our `h = t1 - t0` against diffsol's
/// own step size, which can differ in the last bits of `t` (measured: up to 6.5e-11 relative
/// on the shortest steps right after `t_F`).
#[cfg(test)]
fn check_dense_output<S: Stepper>(solver: &S, step: &Hermite<'_>) {
    let n = step.data.len() / 4;
    let mut ours = vec![0.0; n];
    let mut theirs = vec![0.0; n];
    for s in [0.1, 0.5, 0.9] {
        let t = step.t0 + s * (step.t1 - step.t0);
        step.eval(t, &mut ours);
        solver.interpolate(t, &mut theirs).unwrap();
        for (i, (a, b)) in ours.iter().zip(&theirs).enumerate() {
            // Per component: 1e-9 of the largest of its four Hermite data (end values and
            // h times the end slopes; 15x the largest difference measured, 6.5e-11), plus an absolute
            // 1e-18 for components that are zero throughout.
            let scale = (0..4).fold(0.0_f64, |m, k| m.max(step.data[k * n + i].abs()));
            assert!(
                (a - b).abs() <= 1e-9 * scale + 1e-18,
                "dense output at t = {t}, component {i}: ours {a}, diffsol {b}"
            );
        }
    }
}

fn integration_error(t: f64, h: f64, steps: usize, phase: Phase, reason: String) -> SolveError {
    SolveError::Integration {
        t,
        h,
        steps,
        phase,
        reason,
    }
}

/// Integrate one segment with `solver` (a fresh integrator at the segment's start), step by
/// step ([`Driver`]): take the step's Hermite data, scan it for a watched event, check the
/// regime at its end, sample the output grid points it passes, move the stop time on, until
/// the phase end or the event. Returns the state at the end, the statistics and the event.
fn drive<S: Stepper>(
    solver: S,
    pr: &mut PhaseRun<'_>,
    rec: &mut Recorder,
) -> Result<(Vec<f64>, Stats, Option<Found>), SolveError> {
    let mut d = Driver::new(solver, pr, rec)?;
    let mut buffer = StepBuffer::new(d.solver.t(), d.solver.y(), d.solver.dy());
    let event = loop {
        let reason = d.step()?;
        let step = d.take_step(&mut buffer);
        // A watched event in the step ends the segment there (resting shoes only).
        let event = d.scan_events(&step);
        d.check_regime(event.as_ref());
        let t_cut = event.as_ref().map_or(step.t1, |(found, _)| found.t);
        let points = d.pass_grid(t_cut);
        #[cfg(test)]
        if d.pr.own_dense {
            check_dense_output(&d.solver, &step);
        }
        d.sample_grid(&step, points, event.is_some())?;
        if event.is_some() {
            break event;
        }
        // The end of this step starts the next.
        buffer.advance(d.solver.dy());
        if d.next_stop(reason)? {
            break None;
        }
        d.check_budget()?;
    };
    Ok(d.finish(event))
}

/// The Hermite data of the step just taken, `[u0, u1, h y0', h y1']` (module `grid`), kept
/// while the integrator moves on; the end of one step is the start of the next.
struct StepBuffer {
    n: usize,
    t0: f64,
    t1: f64,
    data: Vec<f64>,
    /// `y'` at the step's start.
    dy0: Vec<f64>,
}

impl StepBuffer {
    /// At the segment's start `(t0, y0, y0')`.
    fn new(t0: f64, y0: &[f64], dy0: &[f64]) -> Self {
        let n = y0.len();
        let mut data = vec![0.0; 4 * n];
        data[..n].copy_from_slice(y0);
        Self {
            n,
            t0,
            t1: t0,
            data,
            dy0: dy0.to_vec(),
        }
    }

    /// The step from the buffer's start to `(t1, y1, y1')`.
    fn take(&mut self, t1: f64, y1: &[f64], dy1: &[f64]) -> Hermite<'_> {
        let n = self.n;
        let h = t1 - self.t0;
        let (_, rest) = self.data.split_at_mut(n);
        let (u1, rest) = rest.split_at_mut(n);
        let (f0, f1) = rest.split_at_mut(n);
        u1.copy_from_slice(y1);
        for (f, d) in f0.iter_mut().zip(&self.dy0) {
            *f = h * d;
        }
        for (f, d) in f1.iter_mut().zip(dy1) {
            *f = h * d;
        }
        self.t1 = t1;
        Hermite {
            t0: self.t0,
            t1,
            data: &self.data,
        }
    }

    /// The next step starts where the one taken ends, with `y1'` there.
    fn advance(&mut self, dy1: &[f64]) {
        let n = self.n;
        self.t0 = self.t1;
        self.data.copy_within(n..2 * n, 0);
        self.dy0.copy_from_slice(dy1);
    }
}

/// One segment's integration ([`drive`]): the integrator, the phase run it advances, the
/// recorder it samples into, and the work space of a step.
struct Driver<'p, 's, S> {
    solver: S,
    pr: &'p mut PhaseRun<'s>,
    rec: &'p mut Recorder,
    /// The phase and the bearing shoes of the segment.
    stage: Stage,
    /// The events watched in the segment.
    watcher: Watcher,
    scratch: Scratch,
    /// Room for one state (interpolated states: event scan, grid samples).
    buf: Vec<f64>,
    psi: Vec<f64>,
    /// Steps taken in the segment.
    steps: usize,
    /// The integrator's stop time: the next kink of the thrust, or the phase end.
    stop: f64,
}

impl<'p, 's, S: Stepper> Driver<'p, 's, S> {
    /// The first trial step set and the first stop time.
    fn new(
        mut solver: S,
        pr: &'p mut PhaseRun<'s>,
        rec: &'p mut Recorder,
    ) -> Result<Self, SolveError> {
        let sys = pr.sys;
        // diffsol's initial-step heuristic (Hairer's) takes h = 0.01 |y| / |y'| once the
        // weighted state norm exceeds 1e-5: with round-off-sized rigid-body states at t_F and
        // atol <= 1e-11 that is ~1e-17 s, below the minimum step. Start every phase from a
        // fixed trial step instead; the error control shrinks it where needed.
        solver.set_h(pr.first_step);
        let scratch = sys.scratch();
        let buf = vec![0.0; sys.nstates()];
        let psi = sys.psi_buffer();
        let watcher = Watcher {
            stage: pr.stage,
            watch: pr.watch,
            t_end: pr.t_end,
        };
        let mut d = Driver {
            stage: pr.stage,
            solver,
            pr,
            rec,
            watcher,
            scratch,
            buf,
            psi,
            steps: 0,
            stop: f64::NAN,
        };
        d.stop = d.kink_after(d.solver.t());
        d.set_stop()?;
        Ok(d)
    }

    /// The first kink of the thrust after `after` inside the phase (the end of the ramp
    /// `t_b`, a curve's points, the rail stop's release), else the phase end. The right-hand
    /// side has a kink or a jump in `t` there, which a step should not straddle (the error
    /// control would shrink the step around it anyway, and a screened step must be smooth;
    /// module `grid`): the integrator stops at each.
    fn kink_after(&self, after: f64) -> f64 {
        let t_end = self.pr.t_end;
        self.pr
            .sys
            .kin
            .kinks()
            .iter()
            .copied()
            .find(|&k| after < k && k < t_end - 1e-12)
            .unwrap_or(t_end)
    }

    /// Hand the stop time to the integrator.
    fn set_stop(&mut self) -> Result<(), SolveError> {
        let (phase, steps) = (self.stage.phase, self.steps);
        let solver = &mut self.solver;
        solver
            .set_stop_time(self.stop)
            .map_err(|e| integration_error(solver.t(), solver.h(), steps, phase, e))
    }

    /// One integrator step.
    /// One integrator step; true when it reached the stop time.
    fn step(&mut self) -> Result<bool, SolveError> {
        let (phase, steps) = (self.stage.phase, self.steps);
        let solver = &mut self.solver;
        let reached = solver
            .step()
            .map_err(|e| integration_error(solver.t(), solver.h(), steps, phase, e))?;
        self.steps += 1;
        Ok(reached)
    }

    /// The step just taken, into `buffer`; its size is the phase run's last step.
    fn take_step<'b>(&mut self, buffer: &'b mut StepBuffer) -> Hermite<'b> {
        let s = &self.solver;
        let step = buffer.take(s.t(), s.y(), s.dy());
        self.pr.last_step = step.t1 - step.t0;
        step
    }

    /// The first watched event in the step and the state there, interpolated; `None` if
    /// nothing is watched or nothing happens.
    fn scan_events(&mut self, step: &Hermite<'_>) -> Option<(Found, Vec<f64>)> {
        if !self.watcher.watching() {
            return None;
        }
        let own_dense = self.pr.own_dense;
        let solver = &self.solver;
        let mut interp = |t: f64, out: &mut [f64]| {
            if own_dense {
                step.eval(t, out);
            } else if solver.interpolate(t, out).is_err() {
                out.fill(f64::NAN);
            }
        };
        let (dt, t1) = (self.pr.dt, step.t1);
        let grid = (self.pr.next..)
            .map(|i| i as f64 * dt)
            .take_while(|&t| t < t1);
        let y1 = solver.y();
        let sys = self.pr.sys;
        let mut probe = StepProbe {
            sys,
            interp: &mut interp,
            buf: &mut self.buf,
            scratch: &mut self.scratch,
        };
        let found = self
            .watcher
            .scan(&mut probe, (step.t0, step.t1), y1, grid)?;
        let mut z = vec![0.0; sys.nstates()];
        interp(found.t, &mut z);
        Some((found, z))
    }

    /// The regime at the step's end, or at the event that cuts it (until the first
    /// violation, which the launch keeps going past, for a look).
    fn check_regime(&mut self, event: Option<&(Found, Vec<f64>)>) {
        let (t_cut, y_cut) = match event {
            Some((found, z)) => (found.t, z.as_slice()),
            None => (self.solver.t(), self.solver.y()),
        };
        if self.pr.violation.is_none() {
            let sys = self.pr.sys;
            let phase = self.stage.phase;
            let nq = sys.nstates() / 2;
            let at = Instant::Step { t: t_cut, phase };
            self.pr.violation = sys.regime_check(t_cut, &y_cut[..nq], phase, at, &mut self.psi);
        }
    }

    /// The output grid points the step passes up to `t_cut` (its end, or the event that cuts
    /// it), strictly before the phase end (`t_F` and `t_R` are recorded exactly by the
    /// caller; a grid point within 1e-12 s of them is the same instant): their indices, the
    /// phase run's next point moved past them.
    fn pass_grid(&mut self, t_cut: f64) -> Range<usize> {
        let pr = &mut *self.pr;
        let first = pr.next;
        while {
            let tg = pr.next as f64 * pr.dt;
            tg <= t_cut && tg < pr.t_end - 1e-12
        } {
            pr.next += 1;
        }
        first..pr.next
    }

    /// Record the step's grid points `points`: the shoe forces screened where the launch
    /// screens and the step allows it ([`Driver::screen_forces`]), else every point sampled.
    fn sample_grid(
        &mut self,
        step: &Hermite<'_>,
        points: Range<usize>,
        cut: bool,
    ) -> Result<(), SolveError> {
        match self.screen_forces(step, &points, cut) {
            Some(Screening::All) => Ok(()),
            Some(screened) => self.record_screened(step, points, screened == Screening::Forces),
            None => self.sample_points(step, points),
        }
    }

    /// Screen the step's grid points (summary-only launches, module `grid`): `None` where the
    /// launch keeps no screen, the step has fewer than [`grid::NODES`] grid points or an
    /// event cuts it (the forces change their law at the event); else what was screened: the
    /// shoe forces, and the pitch and the constraint values too where every shoe in contact
    /// bears (no gap to date) and the pitch stays clear of the regime's limit. A step whose
    /// nodes cannot be evaluated -- a non-finite state, a singular contact matrix -- is
    /// sampled exactly instead ([`Screening::Failed`]), which fails where `simulate` would.
    fn screen_forces(
        &mut self,
        step: &Hermite<'_>,
        points: &Range<usize>,
        cut: bool,
    ) -> Option<Screening> {
        let screen = self.rec.screen.as_mut()?;
        if points.len() < grid::NODES || cut {
            return None;
        }
        let (sys, stage) = (self.pr.sys, self.stage);
        let grid = GridPoints {
            first: points.start,
            count: points.len(),
            dt: self.pr.dt,
        };
        let geo = (stage.on == Contacts::of(stage.phase)).then_some(self.rec.theta_limit);
        let scratch = &mut self.scratch;
        let screened = screen.screen_step(step, stage, grid, &mut self.buf, geo, |t, z| {
            extrema_or_err(sys, t, z, stage, scratch)
        });
        Some(match screened {
            Ok(true) => Screening::All,
            Ok(false) => Screening::Forces,
            Err(_) => Screening::Failed,
        })
    }

    /// The grid points of a step whose forces alone were screened: the pitch and the
    /// constraint values from the coordinates alone (or every number, if the screening could
    /// not evaluate its nodes).
    fn record_screened(
        &mut self,
        step: &Hermite<'_>,
        points: Range<usize>,
        screened: bool,
    ) -> Result<(), SolveError> {
        let (sys, stage, dt) = (self.pr.sys, self.stage, self.pr.dt);
        let nq = sys.nstates() / 2;
        for i in points {
            let tg = i as f64 * dt;
            if screened {
                step.eval(tg, &mut self.buf[..nq]);
                self.rec
                    .record_theta_g(sys, tg, &self.buf[..nq], stage, &mut self.psi)?;
            } else {
                step.eval(tg, &mut self.buf);
                self.rec
                    .record_state(sys, tg, &self.buf, stage, &mut self.scratch)?;
            }
        }
        Ok(())
    }

    /// The grid points of a step, each sampled exactly from the dense output (ours or
    /// diffsol's).
    fn sample_points(
        &mut self,
        step: &Hermite<'_>,
        points: Range<usize>,
    ) -> Result<(), SolveError> {
        let (sys, stage, dt) = (self.pr.sys, self.stage, self.pr.dt);
        let (phase, steps) = (stage.phase, self.steps);
        for i in points {
            let tg = i as f64 * dt;
            if self.pr.own_dense {
                step.eval(tg, &mut self.buf);
            } else {
                let solver = &self.solver;
                solver
                    .interpolate(tg, &mut self.buf)
                    .map_err(|e| integration_error(tg, solver.h(), steps, phase, e))?;
            }
            self.rec
                .record_state(sys, tg, &self.buf, stage, &mut self.scratch)?;
        }
        Ok(())
    }

    /// At a stop the integrator reached: true at the phase end, else the next stop set.
    fn next_stop(&mut self, reached: bool) -> Result<bool, SolveError> {
        if reached {
            if self.stop == self.pr.t_end {
                return Ok(true);
            }
            self.stop = self.kink_after(self.stop);
            self.set_stop()?;
        }
        Ok(false)
    }

    /// The phase's step budget (`solver.max_steps`, over all its segments).
    fn check_budget(&self) -> Result<(), SolveError> {
        if self.pr.steps_before + self.steps >= self.pr.max_steps {
            return Err(SolveError::StepBudget {
                t: self.solver.t(),
                h: self.solver.h(),
                max_steps: self.pr.max_steps,
                phase: self.stage.phase,
                t_end: self.pr.t_end,
            });
        }
        Ok(())
    }

    /// The segment's end: the grid points at the phase end skipped (unless an event cut the
    /// segment), the statistics, the state there.
    fn finish(self, event: Option<(Found, Vec<f64>)>) -> (Vec<f64>, Stats, Option<Found>) {
        if event.is_none() {
            while (self.pr.next as f64 * self.pr.dt) <= self.pr.t_end + 1e-12 {
                self.pr.next += 1;
            }
        }
        let stats = self.solver.stats();
        match event {
            Some((found, z)) => (z, stats, Some(found)),
            None => (self.solver.y().to_vec(), stats, None),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{Model, Rigid};

    /// The screened steps' pitch and constraint values reach the recorder after the rest
    /// (`Recorder::finish`): the same extrema, first instants and first violation as in time
    /// order.
    #[test]
    fn pitch_and_drift_updates_do_not_depend_on_the_order() {
        let st = Stage::captive(Phase::TwoShoe);
        // (t, theta, G_1): |theta| peaks at 0.3 twice (first at t = 0.2), beyond the limit
        // 0.25 first at t = 0.2; the drift peaks at 4e-10.
        let samples = [
            (0.1, 0.1, 1e-10),
            (0.2, -0.3, -4e-10),
            (0.3, 0.3, 2e-10),
            (0.4, 0.26, 0.0),
        ];
        let run = |order: &[usize]| {
            let mut rec = Recorder::new(None, None, 0.25);
            for &i in order {
                let (t, theta, g) = samples[i];
                rec.update_theta_g(t, st, theta, [g, 0.0]);
            }
            (
                rec.max_abs_theta.value,
                rec.max_abs_theta.t,
                rec.max_drift,
                rec.theta_out.map(|(t, _, v)| (t, v)),
            )
        };
        let in_order = run(&[0, 1, 2, 3]);
        assert_eq!(in_order, (0.3, 0.2, 4e-10, Some((0.2, 0.3))));
        assert_eq!(run(&[3, 2, 0, 1]), in_order);
        assert_eq!(run(&[2, 3, 1, 0]), in_order);
    }

    /// The grid part of the pitch check: a NaN pitch on the output grid (an arcsine argument
    /// beyond 1 between two step ends, which no extremum update sees) and the first crossing
    /// of the limit are violations, dated by their own sample; the earlier of a grid and a
    /// step violation is reported.
    #[test]
    fn grid_pitch_violations_are_kept_and_dated() {
        let limit = 0.25;
        let mut rec = Recorder::new(None, None, limit);
        rec.update_theta_g(0.1, Stage::captive(Phase::TwoShoe), 0.2, [0.0; 2]);
        assert!(grid_violation(&rec).is_none());
        rec.update_theta_g(0.2, Stage::captive(Phase::TwoShoe), f64::NAN, [0.0; 2]);
        rec.update_theta_g(0.3, Stage::captive(Phase::TipOff), 0.3, [0.0; 2]);
        let v = grid_violation(&rec).expect("the NaN sample");
        assert_eq!(v.check, Check::NonFinite);
        assert_eq!(
            v.at,
            Instant::Step {
                t: 0.2,
                phase: Phase::TwoShoe
            }
        );
        // The NaN is no extremum: max |theta| is the 0.3 sample.
        assert_eq!(rec.max_abs_theta.value, 0.3);

        let mut rec = Recorder::new(None, None, limit);
        rec.update_theta_g(0.4, Stage::captive(Phase::TipOff), -0.26, [0.0; 2]);
        rec.update_theta_g(0.5, Stage::captive(Phase::TipOff), -0.3, [0.0; 2]);
        let grid = grid_violation(&rec).unwrap();
        assert_eq!((grid.check, grid.value), (Check::Pitch, 0.26));
        let step = |t: f64| Violation {
            check: Check::Slope(crate::regime::Beam::Guideway),
            value: 0.2,
            limit: 0.15,
            at: Instant::Step {
                t,
                phase: Phase::TipOff,
            },
            x: Some(0.0),
            detail: Detail::None,
            yaw: false,
        };
        let first = |t| {
            first_violation(Some(step(t)), Some(grid.clone()))
                .unwrap()
                .check
        };
        assert_eq!(first(0.45), Check::Pitch);
        assert_eq!(first(0.35), Check::Slope(crate::regime::Beam::Guideway));
    }

    /// Every step of these launches compares our Hermite dense output with diffsol's
    /// (`check_dense_output`, compiled into the unit tests): elastic, pseudo-rigid and truly
    /// rigid bodies, each Hermite method, both paths.
    #[test]
    fn our_dense_output_is_diffsols() {
        for method in [Method::Esdirk34, Method::Esdirk436, Method::Esdirk547] {
            for base in [
                Params::case3(),
                Params::case1(),
                Params::case3().with_model(Model::RigidRigid, Rigid::True),
            ] {
                let mut p = base;
                p.solver.method = method;
                takeoff(&p).unwrap();
            }
        }
        simulate(&Params::case2()).unwrap();
    }

    /// The screening's precondition on real launches: the interpolation error at every grid
    /// point of every screened step within the step's half-width (`audit_ratio <= 1`, which
    /// evaluates everything), so the check never needs its fallback; and it evaluates few
    /// points.
    #[test]
    fn screening_bound_holds_on_the_benchmark_cases() {
        let cases = [
            ("case3", Params::case3()),
            ("case2", Params::case2()),
            ("case1", Params::case1()),
            (
                "truly rigid R.E.",
                Params::case3().with_model(Model::RigidElastic, Rigid::True),
            ),
            (
                "N = 50",
                Params {
                    n_v: 50,
                    n_g: 50,
                    ..Params::case3()
                },
            ),
            (
                "dt 1e-3",
                Params {
                    output_dt: 1e-3,
                    ..Params::case3()
                },
            ),
        ];
        for (name, p) in cases {
            for method in [Method::Esdirk436, Method::Esdirk34, Method::Esdirk547] {
                let mut p = p.clone();
                p.solver.method = method;
                LAST_SCREEN.with(|c| c.set(None));
                takeoff(&p).unwrap();
                let st = LAST_SCREEN.with(|c| c.get()).expect("screened");
                println!("{name} {method:?}: {st:?}");
                assert!(
                    st.audit_ratio <= 1.0 && !st.fell_back,
                    "{name} {method:?}: {st:?}"
                );
            }
        }
    }
}
