//! A hostile, seeded random probe of resting shoes: random parameter sets over wide
//! physical ranges (those of `scripts/probe.py`, plus restitution, thrust offset, rigid bodies,
//! per-shoe kinds, tolerances, methods, thrust curves), each launched captive and resting with
//! [`tipoff::takeoff`] and resting with [`tipoff::simulate`], every call under
//! `catch_unwind`; the invariants of the contact log and the histories checked; outcomes
//! counted by error kind; the cost of resting against captive; and a few hand-made corners.
//!
//! `cargo run --release -p tipoff --example shoe_probe -- --points N --seed S [--jobs J]
//! [--no-corners] [--show K] [--strict]`, `--point I` for one point in detail
//!
//! `--strict` (what `.ci/run` uses): exit 1 if a hard invariant breaks or more than 1 % of
//! the valid resting launches reach the event cap.
//!
//! The generator is ChaCha8 (`rand_chacha`), one stream per point keyed by the seed, so a
//! point's parameters do not depend on the thread count. Every violation is printed with the
//! parameters as a Rust expression that reproduces it.

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use rand_chacha::ChaCha8Rng;
use rand_core::{Rng as _, SeedableRng};

use tipoff::{
    simulate, takeoff, ContactEvent, EventKind, Method, Model, Params, Rigid, ShoeKind, Shoes,
    Solution, SolveError, Summary, ThrustCurve,
};

/// ChaCha8 keyed by the seed, one stream per point (`set_stream(index)`): a point's
/// parameters do not depend on the thread count or on the other points.
struct Rng(ChaCha8Rng);

impl Rng {
    fn new(seed: u64, index: u64) -> Self {
        let mut r = ChaCha8Rng::seed_from_u64(seed);
        r.set_stream(index);
        Rng(r)
    }
    fn next(&mut self) -> u64 {
        self.0.next_u64()
    }
    /// Uniform in [0, 1).
    fn u(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.u()
    }
    fn log_uniform(&mut self, lo: f64, hi: f64) -> f64 {
        10f64.powf(self.uniform(lo.log10(), hi.log10()))
    }
    fn int(&mut self, lo: usize, hi: usize) -> usize {
        lo + (self.next() % (hi - lo + 1) as u64) as usize
    }
    fn chance(&mut self, p: f64) -> bool {
        self.u() < p
    }
}

/// One random parameter set: the captive launch (`shoes` captive) and the resting shoes to
/// try on it.
fn draw(seed: u64, index: u64) -> (Params, Shoes) {
    let mut r = Rng::new(seed, index);
    let d = r.uniform(1.0, 3.9);
    let mut p = Params {
        e_v_i_v: r.log_uniform(1e5, 1e9),
        e_g_i_g: r.log_uniform(1e5, 1e9),
        rho_v_a_v: r.uniform(100.0, 1000.0),
        rho_g_a_g: r.uniform(20.0, 2000.0),
        xi_v: r.uniform(0.0, 0.1),
        xi_g: r.uniform(0.0, 0.1),
        l_g: r.uniform(4.0, 15.0),
        d,
        r1_d: d * r.uniform(0.001, 0.999),
        theta_e: r.uniform(0.05, 1.4),
        t_b: r.uniform(0.02, 0.3),
        p_max: r.uniform(2e4, 2e5),
        n_v: r.int(1, 20),
        n_g: r.int(1, 20),
        ..Params::default()
    };
    p.restitution = match r.u() {
        x if x < 0.35 => 0.0,
        x if x < 0.45 => 1.0,
        _ => r.u(),
    };
    if r.chance(0.35) {
        p.thrust_offset = r.uniform(-1.0, 1.0);
    }
    let model = r.u();
    if model < 0.08 {
        p = p.with_model(Model::RigidElastic, Rigid::True);
    } else if model < 0.14 {
        p = p.with_model(Model::RigidRigid, Rigid::True);
    } else if model < 0.20 {
        p = p.with_model(Model::YaoZhang, Rigid::True);
    } else if model < 0.23 {
        p = p.with_model(Model::RigidElastic, Rigid::Pseudo);
    }
    match r.u() {
        x if x < 0.12 => {
            p.solver.rtol = 1e-9;
            p.solver.atol = 1e-11;
        }
        x if x < 0.24 => {
            p.solver.rtol = 1e-3;
            p.solver.atol = 1e-5;
        }
        _ => {}
    }
    p.solver.method = match r.u() {
        x if x < 0.1 => Method::Bdf,
        x if x < 0.2 => Method::TrBdf2,
        x if x < 0.3 => Method::Esdirk34,
        x if x < 0.4 => Method::Esdirk547,
        x if x < 0.5 => Method::Esdirk436,
        x if x < 0.6 => Method::Esdirk436Fresh,
        x if x < 0.7 => Method::Rodas5p,
        _ => Method::default(),
    };
    if r.chance(0.1) {
        // A motor: ramp up, a peak, then a tail that may burn out on the rail.
        let t1 = r.uniform(0.01, 0.1);
        let t2 = t1 + r.uniform(0.02, 0.5);
        let t3 = t2 + r.uniform(0.01, 0.5);
        let peak = r.uniform(2e4, 2e5);
        p.thrust_curve = Some(
            ThrustCurve {
                points: vec![
                    [0.0, 0.0],
                    [t1, peak],
                    [t2, peak * r.uniform(0.2, 1.0)],
                    [t3, 0.0],
                ],
            }
            .into(),
        );
    }
    let shoes = match r.u() {
        x if x < 0.15 => Shoes {
            rear: ShoeKind::Resting,
            front: ShoeKind::Captive,
        },
        x if x < 0.25 => Shoes {
            rear: ShoeKind::Captive,
            front: ShoeKind::Resting,
        },
        _ => Shoes::RESTING,
    };
    (p, shoes)
}

/// The parameters as a Rust expression: the fields that differ from `Params::default()`
/// (floats in `{:?}`, shortest round-trip digits).
fn literal(p: &Params) -> String {
    let d = Params::default();
    let mut s = String::from("Params { ");
    macro_rules! f {
        ($($field:ident),*) => {$(
            if p.$field != d.$field {
                let _ = write!(s, "{}: {:?}, ", stringify!($field), p.$field);
            }
        )*};
    }
    f!(e_v_i_v, rho_v_a_v, xi_v, l_v, e_g_i_g, rho_g_a_g, xi_g, l_g, theta_e, d, r1_d, d_r, j);
    f!(
        zeta_r,
        zeta_f,
        t_b,
        p_max,
        thrust_scale,
        rail_stop,
        heading,
        thrust_offset
    );
    f!(
        restitution,
        g,
        n_v,
        n_g,
        rigid_vehicle,
        rigid_guideway,
        output_dt
    );
    if let Some(c) = &p.thrust_curve {
        let _ = write!(
            s,
            "thrust_curve: Some(ThrustCurve {{ points: vec!{:?} }}.into()), ",
            c.points
        );
    }
    if p.shoes != d.shoes {
        let _ = write!(
            s,
            "shoes: Shoes {{ rear: ShoeKind::{:?}, front: ShoeKind::{:?} }}, ",
            p.shoes.rear, p.shoes.front
        );
    }
    if p.pivot != d.pivot {
        let _ = write!(s, "pivot: PivotTerm::{:?}, ", p.pivot);
    }
    let (o, od) = (&p.solver, &d.solver);
    if o != od {
        s.push_str("solver: SolverOptions { ");
        if o.method != od.method {
            let _ = write!(s, "method: Method::{:?}, ", o.method);
        }
        macro_rules! g {
            ($($field:ident),*) => {$(
                if o.$field != od.$field {
                    let _ = write!(s, "{}: {:?}, ", stringify!($field), o.$field);
                }
            )*};
        }
        g!(
            rtol,
            atol,
            max_steps,
            baumgarte,
            damped_mode_horizon,
            max_events,
            chatter_speed
        );
        s.push_str("..SolverOptions::default() }, ");
    }
    s.push_str("..Params::default() }");
    s
}

thread_local! {
    static PANIC: RefCell<String> = const { RefCell::new(String::new()) };
}

/// A call under `catch_unwind`: `Err(message)` if it panicked.
fn guarded<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    catch_unwind(AssertUnwindSafe(f)).map_err(|_| PANIC.with(|m| m.borrow().clone()))
}

fn kind(e: &SolveError) -> String {
    match e {
        SolveError::Param(p) => format!("Param({})", p.field),
        SolveError::Equilibrium { .. } => "Equilibrium".into(),
        SolveError::SingularContact { .. } => "SingularContact".into(),
        SolveError::Integration { .. } => "Integration".into(),
        SolveError::StepBudget { .. } => "StepBudget".into(),
        SolveError::TooManyEvents { .. } => "TooManyEvents".into(),
        SolveError::NotAtRest { .. } => "NotAtRest".into(),
        SolveError::NonFinite { .. } => "NonFinite".into(),
        SolveError::OutOfRegime(o) => format!(
            "OutOfRegime({:?}{})",
            o.violation.check,
            match &o.then {
                Some(e) => format!(", then {}", kind(e)),
                None => String::new(),
            }
        ),
    }
}

/// The summary a launch produced: its own, or the one an out-of-regime launch computed anyway.
fn summary_of(r: &Result<Summary, SolveError>) -> Option<&Summary> {
    match r {
        Ok(s) => Some(s),
        Err(e) => e.out_of_regime().and_then(|o| o.summary.as_ref()),
    }
}

/// Everything learnt from one point.
#[derive(Default)]
struct Outcome {
    /// (what launch, outcome kind).
    outcomes: Vec<(&'static str, String)>,
    /// Invariant violations: (invariant, detail).
    violations: Vec<(&'static str, String)>,
    /// Resting-over-captive step and time ratios (both reached `t_R`), and whether the resting
    /// launch had events.
    cost: Option<(f64, f64, bool)>,
    /// Most negative resting-shoe force seen (N) and the force scale `m_v g` (N).
    min_force: Option<(f64, f64)>,
    /// The message of a TooManyEvents at the default cap.
    too_many: Option<String>,
    /// Events of the resting launch.
    events: usize,
    /// Largest |relative| error of an impact's restitution law, and |velocity after| of a
    /// closure.
    restitution_err: f64,
    closure_v: f64,
    /// Most negative energy lost in an impact (J, energy gained).
    energy_gain: f64,
    /// Most negative gap of a lifted shoe in the history (m).
    min_gap: f64,
    /// Largest separating velocity before an impact (m/s), most negative impulse per unit
    /// vehicle mass (m/s).
    separating: f64,
    pulling: f64,
    /// A TooManyEvents at the default cap that a cap of 50 meets within 1e-6 s: events
    /// stuck at one instant.
    stuck: bool,
    /// The integrator.
    method: Option<Method>,
}

fn message_ok(e: &SolveError) -> Option<String> {
    let m = e.to_string();
    if m.is_empty() {
        return Some("empty message".into());
    }
    if let SolveError::TooManyEvents { t, .. } = e {
        if !t.is_finite() {
            return Some(format!("TooManyEvents at a non-finite t: {m}"));
        }
    }
    None
}

/// The contact-log invariants of a resting launch that reached `t_R`: the shoe forces, each
/// event replayed in order ([`Replay`]), then the log's totals against the replay.
fn check_log(p: &Params, s: &Summary, out: &mut Outcome) {
    check_min_forces(p, s, out);
    let mut replay = Replay::default();
    for i in 0..s.contact.events.len() {
        replay.event(p, s, i, out);
    }
    replay.check_totals(s, out);
    out.events = s.contact.events.len();
}

/// A resting shoe's force never goes negative, and resting shoes never pull.
fn check_min_forces(p: &Params, s: &Summary, out: &mut Outcome) {
    let v = &mut out.violations;
    let scale = p.m_v() * p.g;
    let mut min_force = f64::INFINITY;
    for (k, m) in [(0, s.min_lambda_1.value), (1, s.min_lambda_2.value)] {
        if p.shoes.kind(k) == ShoeKind::Resting {
            min_force = min_force.min(m);
            if m < 0.0 {
                v.push(("min_lambda >= 0", format!("shoe {k}: {m:e} N")));
            }
        }
    }
    out.min_force = Some((min_force, scale));
    if p.shoes == Shoes::RESTING && s.contact_pulled() {
        v.push((
            "contact_pulled false",
            format!("{} / {}", s.min_lambda_1.value, s.min_lambda_2.value),
        ));
    }
}

/// A contact log replayed event by event: the counts, the time each shoe spent off and the
/// largest impulse its totals must come to.
#[derive(Default)]
struct Replay {
    lifts: usize,
    hits: usize,
    last_t: f64,
    /// Since when each shoe has been off.
    off: [Option<f64>; 2],
    time_off: [f64; 2],
    max_imp: f64,
}

impl Replay {
    /// Event `i` of the log: in `[0, t_R]`, in time order, of a resting shoe, and what its
    /// kind requires.
    fn event(&mut self, p: &Params, s: &Summary, i: usize, out: &mut Outcome) {
        let c = &s.contact;
        let x = &c.events[i];
        let v = &mut out.violations;
        let (t_f, t_r) = (s.t_f, s.t_r);
        let k = x.shoe.index();
        if !(x.t >= 0.0 && x.t <= t_r) {
            v.push((
                "event in [0, t_R]",
                format!("event {i} at {} (t_R {t_r})", x.t),
            ));
        }
        if k == 1 && x.t > t_f {
            v.push((
                "front events before t_F",
                format!("event {i}: {x:?}, t_F {t_f}"),
            ));
        }
        if x.t < self.last_t {
            v.push((
                "events in time order",
                format!("event {i} at {} after {}", x.t, self.last_t),
            ));
        }
        self.last_t = x.t;
        if p.shoes.kind(k) != ShoeKind::Resting {
            v.push(("events of resting shoes only", format!("{x:?}")));
        }
        match x.kind {
            EventKind::LiftOff => {
                self.lifts += 1;
                if self.off[k].is_some() {
                    v.push(("lift-off from a bearing shoe", format!("event {i}: {x:?}")));
                }
                self.off[k] = Some(x.t);
            }
            // A rocking-chatter closure keeps a bearing shoe on with a small pull, logged at
            // the striking shoe's closure (same instant, the event before): docs/MODEL.md.
            EventKind::Closure
                if i > 0
                    && c.events[i - 1].t == x.t
                    && c.events[i - 1].shoe != x.shoe
                    && c.events[i - 1].kind == EventKind::Closure
                    && self.off[k].is_none() =>
            {
                self.hits += 1;
                self.max_imp = self.max_imp.max(x.impulse.abs());
                if x.impulse.abs() > p.m_v() * p.solver.chatter_speed.max(1e-12) {
                    v.push((
                        "rocking closure's pull within m_v chatter_speed",
                        format!("event {i}: {x:?}"),
                    ));
                }
            }
            EventKind::Impact | EventKind::Closure => self.strike(p, i, x, out),
        }
    }

    /// A strike (impact or closure) of a lifted shoe: closing, not pulling, not gaining
    /// energy, and the law of its kind.
    fn strike(&mut self, p: &Params, i: usize, x: &ContactEvent, out: &mut Outcome) {
        let k = x.shoe.index();
        let v = &mut out.violations;
        self.hits += 1;
        self.max_imp = self.max_imp.max(x.impulse.abs());
        if self.off[k].is_none() {
            v.push(("impact of a lifted shoe", format!("event {i}: {x:?}")));
        }
        // A closure at the drift level (|G'| ~ 1e-8 m/s) may carry either sign.
        out.separating = out.separating.max(x.velocity_before);
        out.pulling = out.pulling.min(x.impulse / p.m_v());
        // A touch-down (closure without impulse) is found where the gap closed while the
        // dense output's velocity says 0 or up: it may carry either sign.
        let touch_down = x.kind == EventKind::Closure && x.impulse == 0.0;
        if touch_down && x.velocity_after != x.velocity_before {
            v.push(("touch-down keeps its velocity", format!("event {i}: {x:?}")));
        }
        if x.velocity_before > 1e-7 && !touch_down {
            v.push((
                "impact closing (v_before <= 1e-7 m/s)",
                format!("event {i}: {x:?}"),
            ));
        }
        if x.impulse < -1e-6 * p.m_v() {
            v.push((
                "impact impulse >= -1e-6 m_v x 1 m/s",
                format!("event {i}: {x:?}"),
            ));
        }
        out.energy_gain = out.energy_gain.min(x.energy_lost);
        if x.kind == EventKind::Impact {
            check_impact_law(p, i, x, out);
        } else {
            check_closure_law(p, i, x, touch_down, out);
            if let Some(t0) = self.off[k].take() {
                self.time_off[k] += x.t - t0;
            }
        }
    }

    /// The log's totals against the replay: the time off of each shoe (up to its end, `t_R`
    /// or `t_F`), the counts, the first lift-off, the largest impulse, the largest gap.
    fn check_totals(&mut self, s: &Summary, out: &mut Outcome) {
        let c = &s.contact;
        let v = &mut out.violations;
        let (t_f, t_r) = (s.t_f, s.t_r);
        for (k, end) in [(0, t_r), (1, t_f)] {
            if let Some(t0) = self.off[k] {
                self.time_off[k] += end - t0;
            }
            let got = c.time_off[k];
            if !(got >= 0.0 && got <= end) {
                v.push((
                    "time_off in [0, t_end]",
                    format!("shoe {k}: {got} (end {end})"),
                ));
            }
            if (got - self.time_off[k]).abs() > 1e-9 {
                v.push((
                    "time_off = sum of off intervals",
                    format!("shoe {k}: {got} vs {}", self.time_off[k]),
                ));
            }
        }
        let (lifts, hits) = (self.lifts, self.hits);
        if (lifts, hits) != (c.lift_offs, c.impacts) {
            v.push((
                "counts match events",
                format!(
                    "log {} / {}, events {lifts} / {hits}",
                    c.lift_offs, c.impacts
                ),
            ));
        }
        let first = c
            .events
            .iter()
            .find(|x| x.kind == EventKind::LiftOff)
            .map(|x| x.t);
        if first != c.t_first_lift_off {
            v.push((
                "t_first_lift_off",
                format!("{:?} vs {first:?}", c.t_first_lift_off),
            ));
        }
        let max_imp = self.max_imp;
        if c.max_impact_impulse != max_imp {
            v.push((
                "max_impact_impulse",
                format!("{} vs {max_imp}", c.max_impact_impulse),
            ));
        }
        if let Some(g) = c.max_gap {
            let inside = g.value >= 0.0 && (0.0..=t_r).contains(&g.t);
            if !inside {
                v.push(("max_gap >= 0 within [0, t_R]", format!("{g:?}")));
            }
        }
        if c.events.is_empty() && c.max_gap.is_some() {
            v.push(("no gap without events", format!("{:?}", c.max_gap)));
        }
    }
}

/// An impact: `v_after = -e v_before`, and only above the chattering speed.
fn check_impact_law(p: &Params, i: usize, x: &ContactEvent, out: &mut Outcome) {
    let e = p.restitution;
    let want = -e * x.velocity_before;
    let err = (x.velocity_after - want).abs() / want.abs().max(1e-300);
    out.restitution_err = out.restitution_err.max(err);
    let v = &mut out.violations;
    if err > 1e-9 {
        v.push((
            "impact v_after = -e v_before",
            format!("event {i}: {x:?} (e {e}, rel {err:e})"),
        ));
    }
    if e == 0.0 || x.velocity_before.abs() < p.solver.chatter_speed {
        v.push((
            "impact only above chatter_speed",
            format!("event {i}: {x:?}"),
        ));
    }
}

/// A closure: `v_after ~ 0`, and (but a touch-down) only below the chattering speed.
fn check_closure_law(p: &Params, i: usize, x: &ContactEvent, touch_down: bool, out: &mut Outcome) {
    let e = p.restitution;
    out.closure_v = out.closure_v.max(x.velocity_after.abs());
    let v = &mut out.violations;
    if x.velocity_after.abs() > 1e-9 && !touch_down {
        v.push(("closure v_after ~ 0", format!("event {i}: {x:?}")));
    }
    if e > 0.0 && x.velocity_before.abs() >= p.solver.chatter_speed && !touch_down {
        v.push((
            "closure only below chatter_speed",
            format!("event {i}: {x:?} (e {e})"),
        ));
    }
}

/// The history invariants of a resting `simulate`.
fn check_history(p: &Params, sol: &Solution, out: &mut Outcome) {
    let v = &mut out.violations;
    let mut last = f64::NEG_INFINITY;
    let mut worst_gap = 0.0_f64;
    let mut gap_at = 0.0;
    let mut reported = [false; 4];
    for x in &sol.history {
        if x.t < last && !reported[0] {
            v.push(("samples in time order", format!("{} after {last}", x.t)));
            reported[0] = true;
        }
        last = x.t;
        for (k, on, lambda, g) in [
            (0, x.on.rear, x.lambda_1, x.g_1),
            (1, x.on.front, x.lambda_2, x.g_2),
        ] {
            let there = k < x.phase.contacts();
            if (!on || !there) && lambda != 0.0 && !reported[1] {
                v.push((
                    "lambda_k = 0 while off",
                    format!("t {} shoe {k}: {lambda} N ({:?})", x.t, x.on),
                ));
                reported[1] = true;
            }
            if there && !on {
                if g < worst_gap {
                    worst_gap = g;
                    gap_at = x.t;
                }
                if p.shoes.kind(k) == ShoeKind::Captive && !reported[2] {
                    v.push(("captive shoes stay on", format!("t {} shoe {k}", x.t)));
                    reported[2] = true;
                }
            }
            if there && on && p.shoes.kind(k) == ShoeKind::Resting && lambda < 0.0 && !reported[3] {
                v.push((
                    "history lambda >= 0 (resting)",
                    format!("t {} shoe {k}: {lambda:e} N", x.t),
                ));
                reported[3] = true;
            }
        }
    }
    out.min_gap = worst_gap;
    // The gap is resolved to the absolute tolerance of the positions (contact.rs).
    if worst_gap < -(p.solver.atol + 1e-8) {
        v.push((
            "gap >= -(atol + 1e-8) while off",
            format!("{worst_gap:e} m at t {gap_at}"),
        ));
    }
}

/// Launch one point captive and resting and check everything: the outcomes and their
/// messages, the event cap, `takeoff` against `simulate`, the contact log, quiet resting
/// shoes against captive ones, the histories. Every violation is tagged with the resting
/// launch's outcome.
fn probe(p0: &Params, shoes: Shoes) -> Outcome {
    let mut out = Outcome {
        method: Some(p0.solver.method),
        ..Outcome::default()
    };
    let rest = Params {
        shoes,
        ..p0.clone()
    };
    let Some(l) = Launches::run(p0, &rest, &mut out) else {
        return out;
    };
    l.record_outcomes(&mut out);
    l.check_cap(&rest, &mut out);
    l.check_agreement(&mut out);
    l.check_resting(&rest, &mut out);
    l.check_resting_history(&rest, &mut out);
    let status = out
        .outcomes
        .iter()
        .find(|o| o.0 == "resting")
        .map_or("?".into(), |o| o.1.clone());
    for v in &mut out.violations {
        v.1 = format!("[resting {status}] {}", v.1);
    }
    out
}

/// The three launches of a point: captive and resting `takeoff` (with their wall times, s)
/// and resting `simulate`.
struct Launches {
    captive: Result<Summary, SolveError>,
    resting: Result<Summary, SolveError>,
    sim: Result<Solution, SolveError>,
    t_captive: f64,
    t_resting: f64,
}

impl Launches {
    /// Run them, each under `catch_unwind`; `None` (the panics recorded in `out`) if any
    /// panicked.
    fn run(p0: &Params, rest: &Params, out: &mut Outcome) -> Option<Self> {
        let captive = p0.clone();
        let t0 = Instant::now();
        let c = guarded(|| takeoff(&captive));
        let tc = t0.elapsed().as_secs_f64();
        let t0 = Instant::now();
        let r = guarded(|| takeoff(rest));
        let tr = t0.elapsed().as_secs_f64();
        let sim = guarded(|| simulate(rest));
        match (c, r, sim) {
            (Ok(c), Ok(r), Ok(s)) => Some(Launches {
                captive: c,
                resting: r,
                sim: s,
                t_captive: tc,
                t_resting: tr,
            }),
            (c, r, s) => {
                for (what, x) in [
                    ("captive", c.err()),
                    ("takeoff", r.err()),
                    ("simulate", s.err()),
                ] {
                    if let Some(m) = x {
                        out.violations.push(("no panic", format!("{what}: {m}")));
                        out.outcomes.push((what, "PANIC".into()));
                    }
                }
                None
            }
        }
    }

    /// The outcome kinds of both `takeoff`s, and a sensible message of each error.
    fn record_outcomes(&self, out: &mut Outcome) {
        for (what, res) in [("captive", &self.captive), ("resting", &self.resting)] {
            out.outcomes
                .push((what, res.as_ref().map_or_else(kind, |_| "ok".into())));
            if let Err(e) = res {
                if let Some(m) = message_ok(e) {
                    out.violations.push(("sensible message", m));
                }
            }
        }
    }

    /// A resting launch at the default event cap: its message, and whether a cap of 50 ends
    /// within 1e-6 s of it (events stuck at one instant).
    fn check_cap(&self, rest: &Params, out: &mut Outcome) {
        if let Err(e @ SolveError::TooManyEvents { t, .. }) = &self.resting {
            if rest.solver.max_events == tipoff::DEFAULT_MAX_EVENTS {
                out.too_many = Some(e.to_string());
                let mut q = rest.clone();
                q.solver.max_events = 50;
                if let Ok(Err(SolveError::TooManyEvents { t: t50, .. })) = guarded(|| takeoff(&q)) {
                    out.stuck = (t - t50).abs() < 1e-6;
                }
            }
        }
    }

    /// `simulate` agrees with `takeoff`: the same outcome, the same summary.
    fn check_agreement(&self, out: &mut Outcome) {
        let r = &self.resting;
        let sim_summary: Result<Summary, SolveError> = self.sim.clone().map(|s| s.summary);
        let (a, b) = (summary_of(r), summary_of(&sim_summary));
        match (r, &sim_summary) {
            (Ok(_), Ok(_)) => {}
            (Err(x), Err(y)) if kind(x) == kind(y) => {}
            (x, y) => out.violations.push((
                "takeoff and simulate: same outcome",
                format!(
                    "takeoff {}, simulate {}",
                    x.as_ref().map_or_else(|e| e.to_string(), |_| "ok".into()),
                    y.as_ref().map_or_else(|e| e.to_string(), |_| "ok".into())
                ),
            )),
        }
        if let (Some(a), Some(b)) = (a, b) {
            if format!("{a:?}") != format!("{b:?}") {
                out.violations
                    .push(("takeoff summary = simulate summary", diff(a, b)));
            }
        }
    }

    /// The resting summary's contact log; quiet resting shoes are captive ones (and quiet
    /// only where the captive forces stay >= 0); the cost of resting against captive.
    fn check_resting(&self, rest: &Params, out: &mut Outcome) {
        let (c, r) = (&self.captive, &self.resting);
        let Some(s) = summary_of(r) else { return };
        check_log(rest, s, out);
        let Some(cs) = summary_of(c) else { return };
        if s.contact.is_quiet() {
            if format!("{s:?}") != format!("{cs:?}") {
                out.violations
                    .push(("quiet resting = captive", diff(cs, s)));
            }
            // Quiet although the captive launch loads a resting shoe negatively.
            for (k, m) in [(0, cs.min_lambda_1), (1, cs.min_lambda_2)] {
                if rest.shoes.kind(k) == ShoeKind::Resting && m.value < 0.0 {
                    out.violations.push((
                        "quiet only if the captive force stays >= 0",
                        format!("captive shoe {k} min {:e} N at t {}", m.value, m.t),
                    ));
                }
            }
        }
        if r.is_ok() && c.is_ok() {
            let steps = |s: &Summary| s.stats().steps as f64;
            let wall = self.t_resting / self.t_captive;
            out.cost = Some((steps(s) / steps(cs), wall, !s.contact.is_quiet()));
        }
    }

    /// The resting history (also of an out-of-regime launch that reached `t_R`).
    fn check_resting_history(&self, rest: &Params, out: &mut Outcome) {
        match &self.sim {
            Ok(sol) => check_history(rest, sol, out),
            Err(e) => {
                if let Some(o) = e.out_of_regime() {
                    if o.summary.is_some() {
                        let sol = Solution {
                            summary: o.summary.clone().unwrap(),
                            history: o.history.clone(),
                        };
                        check_history(rest, &sol, out);
                    }
                }
            }
        }
    }
}

/// The first differing line of two summaries' pretty Debug texts.
fn diff(a: &Summary, b: &Summary) -> String {
    let (x, y) = (format!("{a:#?}"), format!("{b:#?}"));
    let mut path = Vec::new();
    for (l, m) in x.lines().zip(y.lines()) {
        let t = l.trim();
        if t.ends_with('{') {
            path.push(t.trim_end_matches(" {").to_string());
        } else if t.starts_with('}') {
            path.pop();
        }
        if l != m {
            return format!("{}: {} | {}", path.join("."), t, m.trim());
        }
    }
    format!("lengths {} / {}", x.lines().count(), y.lines().count())
}

fn quantile(v: &mut [f64], q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

/// Hand-made corners: (name, parameters, shoes are part of them).
fn corners() -> Vec<(String, Params)> {
    [
        bounces(),
        event_caps(),
        thrust_offsets(),
        soft_guideways(),
        yao_zhang(),
        output_grids(),
        burnouts(),
        solver_corners(),
    ]
    .into_iter()
    .flatten()
    .collect()
}

/// Resting shoes on a point of the Figs. 17-18 grid: only the guideway changes.
fn base(m_r: f64, r_r: f64) -> Params {
    let mut p = Params {
        shoes: Shoes::RESTING,
        ..Params::default()
    };
    p.rho_g_a_g = p.m_v() / (m_r * p.l_g);
    p.e_g_i_g = p.e_v_i_v / r_r;
    p
}

/// Truly rigid R.R. (captive shoes).
fn rigid_rr() -> Params {
    Params::case3().with_model(Model::RigidRigid, Rigid::True)
}

/// Elastic and near-elastic bounces, with and without a chattering speed.
fn bounces() -> Vec<(String, Params)> {
    let mut v = Vec::new();
    for e in [1.0, 0.999, 0.5] {
        let mut p = base(0.1, 0.1);
        p.restitution = e;
        v.push((format!("M_r=R_r=0.1, e={e}"), p));
        let mut q = base(0.1, 0.1);
        q.restitution = e;
        q.solver.chatter_speed = 0.0;
        v.push((format!("M_r=R_r=0.1, e={e}, chatter_speed 0"), q));
    }
    v
}

/// No event allowed at all.
fn event_caps() -> Vec<(String, Params)> {
    let mut v = Vec::new();
    for e in [0.0, 0.5] {
        let mut p = base(0.1, 0.1);
        p.restitution = e;
        p.solver.max_events = 0;
        v.push((format!("max_events 0, e={e}"), p));
    }
    v
}

/// Thrust offsets both ways, plastic and elastic, on rigid and elastic bodies.
fn thrust_offsets() -> Vec<(String, Params)> {
    let mut v = Vec::new();
    let rigid = rigid_rr();
    for (off, e) in [
        (0.5, 0.0),
        (2.0, 0.0),
        (-2.0, 0.0),
        (-0.5, 0.0),
        (2.0, 1.0),
        (-2.0, 1.0),
        (0.5, 1.0),
    ] {
        let p = Params {
            thrust_offset: off,
            restitution: e,
            shoes: Shoes::RESTING,
            ..rigid.clone()
        };
        v.push((format!("rigid R.R., thrust_offset {off}, e={e}"), p));
        let mut q = Params {
            thrust_offset: off,
            restitution: e,
            ..base(1.0, 1.0)
        };
        q.shoes = Shoes::RESTING;
        v.push((format!("E.E., thrust_offset {off}, e={e}"), q));
    }
    v
}

/// A very soft, light guideway: both shoes may lose contact in the two-shoe phase.
fn soft_guideways() -> Vec<(String, Params)> {
    let mut v = Vec::new();
    for (m_r, r_r) in [(5.0, 100.0), (10.0, 1000.0), (0.05, 0.05)] {
        for e in [0.0, 0.8] {
            let mut p = base(m_r, r_r);
            p.restitution = e;
            p.regime = tipoff::Regime::unchecked();
            v.push((format!("M_r {m_r}, R_r {r_r}, e={e}, regime unchecked"), p));
        }
    }
    v
}

/// Yao & Zhang's R.R.: the rear shoe lifts off before t_R.
fn yao_zhang() -> Vec<(String, Params)> {
    let mut v = Vec::new();
    for e in [0.0, 0.5, 1.0] {
        let p = Params {
            shoes: Shoes::RESTING,
            restitution: e,
            ..Params::case3().with_model(Model::YaoZhang, Rigid::True)
        };
        v.push((format!("Yao-Zhang R.R., e={e}"), p));
    }
    v
}

/// Output grids from far finer than the steps to coarser than the launch.
fn output_grids() -> Vec<(String, Params)> {
    let mut v = Vec::new();
    for dt in [1e-7, 1e-6, 0.01, 0.2, 10.0] {
        let mut p = base(0.1, 0.1);
        p.restitution = 0.5;
        p.output_dt = dt;
        v.push((format!("M_r=R_r=0.1, e=0.5, output_dt {dt}"), p));
    }
    v
}

/// Thrust curves with burnout on the rail (coast), resting shoes.
fn burnouts() -> Vec<(String, Params)> {
    let mut v = Vec::new();
    let rigid = rigid_rr();
    for (burn, e) in [(0.3, 0.0), (0.45, 0.5), (0.55, 1.0)] {
        let mut p = base(0.1, 0.1);
        p.restitution = e;
        p.thrust_curve = Some(
            ThrustCurve {
                points: vec![[0.0, 0.0], [0.1, 7e4], [burn - 0.01, 7e4], [burn, 0.0]],
            }
            .into(),
        );
        let curve = p.thrust_curve.clone();
        v.push((format!("M_r=R_r=0.1 curve burnout {burn} s, e={e}"), p));
        let mut q = rigid.clone();
        q.shoes = Shoes::RESTING;
        q.thrust_offset = -0.5;
        q.restitution = e;
        q.thrust_curve = curve;
        v.push((
            format!("rigid R.R. offset -0.5, curve burnout {burn} s, e={e}"),
            q,
        ));
    }
    v
}

/// A tiny chatter speed with elastic bounces and a tight tolerance; every method on the
/// bouncing design.
fn solver_corners() -> Vec<(String, Params)> {
    let mut v = Vec::new();
    let mut p = base(0.1, 0.1);
    p.restitution = 0.9;
    p.solver.chatter_speed = 1e-12;
    p.solver.rtol = 1e-10;
    p.solver.atol = 1e-12;
    v.push(("e=0.9, chatter 1e-12, rtol 1e-10".into(), p));
    for m in [
        Method::Bdf,
        Method::TrBdf2,
        Method::Esdirk34,
        Method::Esdirk436,
        Method::Esdirk547,
        Method::Esdirk436Fresh,
        Method::Rodas5p,
    ] {
        let mut p = base(0.1, 0.1);
        p.restitution = 0.7;
        p.solver.method = m;
        v.push((format!("e=0.7, method {m:?}"), p));
    }
    v
}

fn run_corner(name: &str, p: &Params) {
    let t0 = Instant::now();
    let r = guarded(|| takeoff(p));
    let dt = t0.elapsed().as_secs_f64();
    let line = match &r {
        Err(m) => format!("PANIC: {m}"),
        Ok(Ok(s)) => {
            let c = &s.contact;
            let mut out = Outcome::default();
            check_log(p, s, &mut out);
            let sim = guarded(|| simulate(p));
            match &sim {
                Ok(Ok(sol)) => {
                    check_history(p, sol, &mut out);
                    if format!("{:?}", sol.summary) != format!("{s:?}") {
                        out.violations
                            .push(("takeoff summary = simulate summary", diff(s, &sol.summary)));
                    }
                }
                Ok(Err(e)) => out.violations.push(("simulate ok too", e.to_string())),
                Err(m) => out.violations.push(("no panic", format!("simulate: {m}"))),
            }
            let kinds = |k: EventKind| c.events.iter().filter(|x| x.kind == k).count();
            format!(
                "ok: {} lift-offs, {} impacts, {} closures, steps {}, min lambda {:.3e}/{:.3e} N, off {:.4}/{:.4} s, last event {:?}{}",
                kinds(EventKind::LiftOff),
                kinds(EventKind::Impact),
                kinds(EventKind::Closure),
                s.stats().steps,
                s.min_lambda_1.value,
                s.min_lambda_2.value,
                c.time_off[0],
                c.time_off[1],
                c.events.last().map(|x| (x.t, x.shoe, x.kind, x.velocity_before)),
                if out.violations.is_empty() {
                    String::new()
                } else {
                    format!("\n      VIOLATIONS: {:?}", out.violations)
                }
            )
        }
        Ok(Err(e)) => format!("{}: {e}", kind(e)),
    };
    println!("  [{dt:7.3} s] {name}: {line}");
}

/// One point in detail: its parameters, outcomes and events (`--point I`).
fn dump(seed: u64, i: u64) {
    let (p, shoes) = draw(seed, i);
    let rest = Params { shoes, ..p.clone() };
    println!("{}", literal(&rest));
    let c = takeoff(&p);
    let r = takeoff(&rest);
    println!(
        "captive: {}",
        c.as_ref().map_or_else(
            |e| e.to_string(),
            |s| format!("ok, min lambda {:?} / {:?}", s.min_lambda_1, s.min_lambda_2)
        )
    );
    println!(
        "resting: {}",
        r.as_ref().map_or_else(|e| e.to_string(), |_| "ok".into())
    );
    if let Some(s) = summary_of(&r) {
        let ev = &s.contact.events;
        println!(
            "t_F {} t_R {}, {} events, log {:?}",
            s.t_f,
            s.t_r,
            ev.len(),
            (
                s.contact.lift_offs,
                s.contact.impacts,
                s.contact.time_off,
                s.contact.max_gap
            )
        );
        for (j, x) in ev.iter().enumerate() {
            if j < 40 || j + 10 >= ev.len() {
                println!("  {j}: {x:?}");
            }
        }
    }
    if let Err(SolveError::TooManyEvents { .. }) = &r {
        for cap in [0, 1, 2, 3, 4, 5, 6, 7, 8, 20, 100] {
            let q = Params {
                solver: tipoff::SolverOptions {
                    max_events: cap,
                    ..rest.solver.clone()
                },
                ..rest.clone()
            };
            println!(
                "  cap {cap}: {}",
                takeoff(&q)
                    .map_or_else(|e| e.to_string(), |s| format!("ok {:?}", s.contact.events))
            );
        }
    }
    if std::env::var("GAPS").is_ok() {
        if let Ok(sol) = simulate(&rest) {
            for x in sol.history.iter().step_by(20) {
                println!(
                    "  t {:.4} {:?} on {:?} g {:.3e} {:.3e}",
                    x.t,
                    x.phase,
                    (x.on.rear, x.on.front),
                    x.g_1,
                    x.g_2
                );
            }
        }
    }
    let mut o = Outcome::default();
    if let Ok(sol) = simulate(&rest) {
        check_history(&rest, &sol, &mut o);
    } else if let Err(e) = simulate(&rest) {
        if let Some(x) = e.out_of_regime() {
            println!("violation {:?}", x.violation);
            if let Some(s) = &x.summary {
                let sol = Solution {
                    summary: s.clone(),
                    history: x.history.clone(),
                };
                check_history(&rest, &sol, &mut o);
                for x in sol
                    .history
                    .iter()
                    .filter(|x| {
                        (!x.on.rear && x.g_1 < -1e-8)
                            || (!x.on.front && x.phase.contacts() == 2 && x.g_2 < -1e-8)
                    })
                    .take(5)
                {
                    println!("  negative gap sample {x:?}");
                }
            }
        }
    }
    println!("history violations: {:?}", o.violations);
}

/// The command line (module docs).
struct Args {
    points: usize,
    seed: u64,
    jobs: usize,
    corners: bool,
    show: usize,
    only: Option<u64>,
    strict: bool,
}

impl Args {
    fn parse() -> Self {
        let mut a = Args {
            points: 2000,
            seed: 13,
            jobs: std::thread::available_parallelism().map_or(1, |n| n.get()),
            corners: true,
            show: 3,
            only: None,
            strict: false,
        };
        let args: Vec<String> = std::env::args().skip(1).collect();
        let mut i = 0;
        while i < args.len() {
            let val = || args.get(i + 1).expect("a value after the flag");
            match args[i].as_str() {
                "--points" => a.points = val().parse().expect("--points N"),
                "--seed" => a.seed = val().parse().expect("--seed S"),
                "--jobs" => a.jobs = val().parse().expect("--jobs J"),
                "--show" => a.show = val().parse().expect("--show K"),
                "--point" => a.only = Some(val().parse().expect("--point I")),
                "--no-corners" => {
                    a.corners = false;
                    i += 1;
                    continue;
                }
                "--strict" => {
                    a.strict = true;
                    i += 1;
                    continue;
                }
                other => panic!("unknown argument {other}; use --points N --seed S [--jobs J] [--show K] [--no-corners] [--strict]"),
            }
            i += 2;
        }
        a
    }
}

fn main() {
    let args = Args::parse();
    std::panic::set_hook(Box::new(|info| {
        let msg = info.to_string();
        PANIC.with(|m| *m.borrow_mut() = msg);
    }));

    if let Some(i) = args.only {
        dump(args.seed, i);
        return;
    }
    let (points, seed, jobs) = (args.points, args.seed, args.jobs);
    println!("shoe_probe: {points} points, seed {seed}, {jobs} threads");
    let start = Instant::now();
    let results = run_points(&args);
    println!("{:.1} s", start.elapsed().as_secs_f64());

    let report = Report {
        results: &results,
        seed,
        show: args.show,
    };
    report.outcomes();
    let by_inv = report.violations();
    report.events_and_extremes();
    report.costs();
    report.methods();
    report.costliest();
    let capped = report.too_many_events();

    if args.corners {
        println!("\nCorners:");
        for (name, p) in corners() {
            run_corner(&name, &p);
        }
    }
    if args.strict {
        strict_verdict(&by_inv, &results, capped);
    }
}

/// Probe every point on `args.jobs` threads; the outcomes in point order.
fn run_points(args: &Args) -> Vec<(usize, Outcome)> {
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<(usize, Outcome)>> = Mutex::new(Vec::new());
    std::thread::scope(|sc| {
        for _ in 0..args.jobs.max(1) {
            sc.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                if i >= args.points {
                    break;
                }
                let (p, shoes) = draw(args.seed, i as u64);
                let o = probe(&p, shoes);
                results.lock().unwrap().push((i, o));
            });
        }
    });
    let mut results = results.into_inner().unwrap();
    results.sort_by_key(|r| r.0);
    results
}

/// Invariant violations by invariant: (point, detail) each.
type ByInvariant = BTreeMap<&'static str, Vec<(usize, String)>>;

/// The resting launch reached `t_R` (`ok`).
fn ok_resting(o: &Outcome) -> bool {
    o.outcomes.iter().any(|x| x.0 == "resting" && x.1 == "ok")
}

/// The printed report of a probe's outcomes.
struct Report<'a> {
    results: &'a [(usize, Outcome)],
    seed: u64,
    /// How many examples to show of each kind.
    show: usize,
}

impl Report<'_> {
    /// The outcome table, captive against resting.
    fn outcomes(&self) {
        let mut table: BTreeMap<(String, &'static str), usize> = BTreeMap::new();
        for (_, o) in self.results {
            for (what, k) in &o.outcomes {
                *table.entry((k.clone(), what)).or_default() += 1;
            }
        }
        println!("\n| outcome | captive | resting |\n|---|---|---|");
        let keys: std::collections::BTreeSet<String> = table.keys().map(|k| k.0.clone()).collect();
        for k in keys {
            let c = table.get(&(k.clone(), "captive")).copied().unwrap_or(0);
            let r = table.get(&(k.clone(), "resting")).copied().unwrap_or(0);
            println!("| {k} | {c} | {r} |");
        }
    }

    /// The invariant violations by invariant, with examples as Rust expressions.
    fn violations(&self) -> ByInvariant {
        let mut by_inv = ByInvariant::new();
        for (i, o) in self.results {
            for (inv, d) in &o.violations {
                by_inv.entry(inv).or_default().push((*i, d.clone()));
            }
        }
        println!("\nInvariant violations: {} kinds", by_inv.len());
        for (inv, list) in &by_inv {
            let mut distinct: Vec<usize> = list.iter().map(|x| x.0).collect();
            distinct.dedup();
            let ok = list
                .iter()
                .filter(|x| x.1.starts_with("[resting ok]"))
                .map(|x| x.0)
                .collect::<std::collections::BTreeSet<_>>()
                .len();
            println!(
                "\n* {inv}: {} cases in {} points ({ok} of them ok resting launches)",
                list.len(),
                distinct.len()
            );
            for (i, d) in list.iter().take(self.show) {
                println!("  point {i}: {d}\n    {}", self.literal(*i));
            }
        }
        by_inv
    }

    /// Point `i` with its resting shoes, as a Rust expression.
    fn literal(&self, i: usize) -> String {
        let (p, shoes) = draw(self.seed, i as u64);
        literal(&Params { shoes, ..p })
    }

    /// The extreme of one number over every point: the smallest (from `inf`) or the largest
    /// (from 0).
    fn fold(&self, f: &dyn Fn(&Outcome) -> f64, min: bool) -> f64 {
        self.results.iter().map(|(_, o)| f(o)).fold(
            if min { f64::INFINITY } else { 0.0 },
            |a, b| {
                if min {
                    a.min(b)
                } else {
                    a.max(b)
                }
            },
        )
    }

    /// The events, the shoe forces, and the extremes of the impact laws and the gaps.
    fn events_and_extremes(&self) {
        let results = self.results;
        let with_events = results.iter().filter(|(_, o)| o.events > 0).count();
        let most = results.iter().map(|(_, o)| o.events).max().unwrap_or(0);
        println!("\nResting launches with events: {with_events} (most events in one: {most})");
        let mut forces: Vec<(f64, f64)> = results.iter().filter_map(|(_, o)| o.min_force).collect();
        forces.sort_by(|a, b| a.0.total_cmp(&b.0));
        if let Some(f) = forces.first() {
            println!(
                "most negative resting min_lambda: {:e} N (m_v g {:.0} N)",
                f.0, f.1
            );
        }
        println!(
            "largest restitution-law error (rel): {:e}",
            self.fold(&|o| o.restitution_err, false)
        );
        println!(
            "largest |velocity after| of a closure: {:e} m/s",
            self.fold(&|o| o.closure_v, false)
        );
        println!(
            "most negative energy lost in an impact: {:e} J",
            self.fold(&|o| o.energy_gain, true)
        );
        let ok_gain = results
            .iter()
            .filter(|(_, o)| ok_resting(o))
            .map(|(_, o)| o.energy_gain)
            .fold(0.0, f64::min);
        println!("  the same over ok resting launches only: {ok_gain:e} J");
        println!(
            "most negative gap while off in a history: {:e} m",
            self.fold(&|o| o.min_gap, true)
        );
        println!(
            "largest separating velocity before an impact: {:e} m/s",
            self.fold(&|o| o.separating, false)
        );
        println!(
            "most negative impact impulse / m_v: {:e} m/s",
            self.fold(&|o| o.pulling, true)
        );
        let neg_gap = |o: &Outcome, lim: f64| o.min_gap < lim;
        for lim in [-1e-8, -1e-6, -1e-4, -1e-2] {
            let all = results.iter().filter(|(_, o)| neg_gap(o, lim)).count();
            let ok = results
                .iter()
                .filter(|(_, o)| ok_resting(o) && neg_gap(o, lim))
                .count();
            println!(
                "  histories with a gap below {lim:e} m while off: {all} ({ok} of them ok launches)"
            );
        }
    }

    /// The cost of resting shoes against captive ones, in steps and wall time.
    fn costs(&self) {
        for (label, want) in [
            ("all", None),
            ("quiet", Some(false)),
            ("with events", Some(true)),
        ] {
            let sel: Vec<(f64, f64)> = self
                .results
                .iter()
                .filter_map(|(_, o)| o.cost)
                .filter(|c| want.is_none_or(|w| c.2 == w))
                .map(|c| (c.0, c.1))
                .collect();
            let (mut s, mut t): (Vec<f64>, Vec<f64>) = sel.iter().copied().unzip();
            println!(
                "cost resting/captive, {label} ({} launches): steps median {:.3} p90 {:.3} max {:.3}; wall median {:.3} p90 {:.3} max {:.3}",
                s.len(),
                quantile(&mut s, 0.5),
                quantile(&mut s, 0.9),
                quantile(&mut s, 1.0),
                quantile(&mut t, 0.5),
                quantile(&mut t, 0.9),
                quantile(&mut t, 1.0)
            );
        }
    }

    /// The resting outcomes by integrator.
    fn methods(&self) {
        println!("\nresting outcomes by method (ok / TooManyEvents incl. after leaving the regime / launches with events / all):");
        for m in [
            Method::Bdf,
            Method::TrBdf2,
            Method::Esdirk34,
            Method::Esdirk436,
            Method::Esdirk547,
            Method::Esdirk436Fresh,
            Method::Esdirk547Fresh,
            Method::Rodas5p,
        ] {
            let of: Vec<&Outcome> = self
                .results
                .iter()
                .map(|r| &r.1)
                .filter(|o| o.method == Some(m))
                .collect();
            let has = |o: &Outcome, f: &dyn Fn(&str) -> bool| {
                o.outcomes.iter().any(|x| x.0 == "resting" && f(&x.1))
            };
            println!(
                "  {m:?}: {} / {} / {} / {}",
                of.iter().filter(|o| has(o, &|k| k == "ok")).count(),
                of.iter()
                    .filter(|o| has(o, &|k| k.contains("TooManyEvents")))
                    .count(),
                of.iter().filter(|o| o.events > 0).count(),
                of.len()
            );
        }
    }

    /// The costliest resting launches, and the largest energy gained at an impact of an ok
    /// one.
    fn costliest(&self) {
        let mut costly: Vec<(usize, f64, usize)> = self
            .results
            .iter()
            .filter_map(|(i, o)| o.cost.map(|c| (*i, c.0, o.events)))
            .collect();
        costly.sort_by(|a, b| b.1.total_cmp(&a.1));
        for (i, ratio, events) in costly.iter().take(self.show) {
            println!("  costliest: point {i}, {ratio:.2}x the captive steps, {events} events");
        }
        let mut gains: Vec<(usize, f64)> = self
            .results
            .iter()
            .filter(|(_, o)| ok_resting(o))
            .map(|(i, o)| (*i, o.energy_gain))
            .collect();
        gains.sort_by(|a, b| a.1.total_cmp(&b.1));
        for (i, g) in gains.iter().take(self.show) {
            println!(
                "  largest energy gained at an impact of an ok launch: point {i}, {:e} J",
                -g
            );
        }
    }

    /// The launches that reached the default event cap (and how many were stuck at one
    /// instant); returns their number.
    fn too_many_events(&self) -> usize {
        let many: Vec<_> = self
            .results
            .iter()
            .filter(|(_, o)| o.too_many.is_some())
            .collect();
        let stuck = many.iter().filter(|(_, o)| o.stuck).count();
        println!("\nTooManyEvents at the default cap: {} ({stuck} stuck at one instant: a cap of 50 ends within 1e-6 s of it)", many.len());
        for (i, o) in many.iter().take(self.show) {
            println!(
                "  point {i}: {}\n    {}",
                o.too_many.as_ref().unwrap(),
                self.literal(*i)
            );
        }
        many.len()
    }
}

/// `--strict` (CI): every invariant is hard but the two that carry a tolerance of the
/// integration -- a lifted shoe's gap (resolved to the positions' tolerance; TR-BDF2's
/// dense output and rtol = 1e-3 go beyond `atol`) and the restitution law at a tiny `e`
/// (round-off of a velocity of 1e-7 m/s) -- and the event cap may be reached by at most
/// 1 % of the valid resting launches (measured: 0.4 % at seed 13). Exits 1 on a failure.
fn strict_verdict(by_inv: &ByInvariant, results: &[(usize, Outcome)], capped: usize) {
    let soft = [
        "gap >= -(atol + 1e-8) while off",
        "impact v_after = -e v_before",
    ];
    let hard: Vec<_> = by_inv.keys().filter(|k| !soft.contains(k)).collect();
    let valid = results
        .iter()
        .filter(|(_, o)| {
            o.outcomes
                .iter()
                .any(|(w, k)| *w == "resting" && !k.starts_with("Param"))
        })
        .count();
    if !hard.is_empty() || 100 * capped > valid {
        eprintln!("shoe_probe --strict: FAIL: invariants {hard:?}; TooManyEvents {capped} of {valid} valid resting launches");
        std::process::exit(1);
    }
    println!(
        "\nshoe_probe --strict: ok ({valid} valid resting launches, {capped} at the event cap)"
    );
}
