//! Contact events of resting shoes (docs/MODEL.md, "Shoes that lift off"): what
//! a segment watches (a bearing shoe's force, a lifted shoe's gap), the location of the first
//! event in a step by bisection on the dense output, and what an event does (lift-off: the
//! constraint goes; impact: Newton's law through the mass matrix, [`System::impulse`];
//! chattering closed as persistent contact), with the log the summary reports.
//!
//! The integration itself is [`crate::solve`]'s: a phase runs as segments, each with one set
//! of bearing shoes, cut at the events found here.

use crate::error::SolveError;
use crate::model::{Scratch, Stage, System};
use crate::output::{ContactEvent, ContactLog, Contacts, EventKind, Phase, Shoe};
use crate::params::{Params, ShoeKind};

/// What is watched at a shoe: nothing (captive, or not on the guideway in this phase), the
/// force of a bearing resting shoe (it lifts off where `lambda_k` reaches 0), or the gap of a
/// lifted one (it strikes the guideway where `G_k` comes back to its reference).
///
/// The reference is set where the shoe lifted off (or bounced) and kept until it strikes: a
/// shoe lifts off with the `G`, `G'` the stabilised constraint held it at (|G| ~ 1e-9 m,
/// |G'| ~ 1e-8 m/s), and from a slightly negative `G` or `G'` the gap would "close" again
/// within 1e-10 s and the shoe strike with the drift's velocity. So the reference starts at
/// `min(G_0, 0)` less a margin and follows `min(G_0', 0)`: `r(t) = min(G_0, 0) - margin +
/// min(G_0', 0) (t - t_0)`, which moves by at most the drift rate times the time off (1e-9 m
/// over 0.1 s). The margin is 1e-4 `solver.atol` after a lift-off or a bounce, `solver.atol`
/// after a graze ([`ShoeLog::impact`]); a bounce and a graze do not follow `G'` (the shoe
/// moves away).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Watch {
    Nothing,
    Force,
    Gap { t0: f64, g0: f64, slope: f64 },
}

/// A contact event located in a step: its instant, the shoe, what was watched.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Found {
    pub(crate) t: f64,
    pub(crate) shoe: usize,
    pub(crate) watch: Watch,
}

/// The width (s) to which an event instant is bracketed by bisection on the step's dense
/// output: well inside the 1e-10 s asked of it; the event is placed at the bracket's upper
/// end, where the event function has its new sign.
const EVENT_BRACKET: f64 = 1e-12;

/// An event within this distance (s) of the phase end is left to the phase end (the next
/// phase's start settles the contacts).
const EVENT_END_GUARD: f64 = 1e-12;

/// A step's dense output and what evaluating the watched functions on it takes: the system,
/// the interpolant (the state at `t` into the buffer it is given) and the work space.
pub(crate) struct StepProbe<'a> {
    pub(crate) sys: &'a System,
    pub(crate) interp: &'a mut dyn FnMut(f64, &mut [f64]),
    /// Room for one state.
    pub(crate) buf: &'a mut [f64],
    pub(crate) scratch: &'a mut Scratch,
}

/// What the current segment watches: the function at each shoe, within a phase ending at
/// `t_end`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Watcher {
    pub(crate) stage: Stage,
    pub(crate) watch: [Watch; 2],
    pub(crate) t_end: f64,
}

impl Watcher {
    pub(crate) fn watching(&self) -> bool {
        self.watch != [Watch::Nothing; 2]
    }

    /// The first event in the step `(t0, t1]` (state `y1` at its end): the watched
    /// functions are looked at on the dense output at `t0 + h/4`, `h/2`, `3h/4` and at `t1`,
    /// and, where a function comes near zero (its smallest node value within twice its
    /// spread over the nodes), also at the output grid points inside the step (`grid`: what
    /// the summary and the history will show). The first node where one is negative
    /// brackets the event with the node before ([`Watcher::locate`]). The interior nodes
    /// catch a force that dips below zero and comes back within the step; a dip shorter
    /// than the nodes' spacing, between grid points, can still be missed (the steps follow
    /// the vibration that makes such dips, so they are short, and the output never shows
    /// it).
    pub(crate) fn scan(
        &self,
        p: &mut StepProbe<'_>,
        (t0, t1): (f64, f64),
        y1: &[f64],
        grid: impl Iterator<Item = f64>,
    ) -> Option<Found> {
        let h = t1 - t0;
        let mut nodes: Vec<(f64, [f64; 2])> = Vec::with_capacity(8);
        for s in [0.25, 0.5, 0.75] {
            let t = t0 + s * h;
            (p.interp)(t, p.buf);
            nodes.push((t, self.values(p.sys, t, p.buf, p.scratch)));
        }
        nodes.push((t1, self.values(p.sys, t1, y1, p.scratch)));
        let near_zero = (0..2).any(|k| {
            let (lo, hi) = nodes
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), n| {
                    (lo.min(n.1[k]), hi.max(n.1[k]))
                });
            lo.is_finite() && lo <= 2.0 * (hi - lo)
        });
        if near_zero {
            for t in grid.filter(|&t| t0 < t && t < t1) {
                (p.interp)(t, p.buf);
                nodes.push((t, self.values(p.sys, t, p.buf, p.scratch)));
            }
            nodes.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
        let mut before = t0;
        for (t, f) in nodes {
            if f.iter().any(|&v| v < 0.0) {
                return self.locate(p, (before, t), f);
            }
            before = t;
        }
        None
    }

    /// The watched event functions at a state (`+inf` where nothing is watched, or where the
    /// multipliers are undefined: the integrator reports that).
    pub(crate) fn values(
        &self,
        sys: &System,
        t: f64,
        z: &[f64],
        scratch: &mut Scratch,
    ) -> [f64; 2] {
        let Some((_, lambda, g)) = sys.sample_extrema(t, z, self.stage, scratch) else {
            return [f64::INFINITY; 2];
        };
        std::array::from_fn(|k| match self.watch[k] {
            Watch::Nothing => f64::INFINITY,
            Watch::Force => lambda[k],
            Watch::Gap { t0, g0, slope } => g[k] - (g0 + slope * (t - t0)),
        })
    }

    /// The first event in the bracket `(t0, t1]` whose end values are `f1`: every watched
    /// function that is negative at `t1` is bracketed by bisection on the dense output of
    /// `p` to [`EVENT_BRACKET`] (the caller's scan found them all non-negative at `t0`);
    /// the earliest wins.
    pub(crate) fn locate(
        &self,
        p: &mut StepProbe<'_>,
        (t0, t1): (f64, f64),
        f1: [f64; 2],
    ) -> Option<Found> {
        let mut first: Option<Found> = None;
        for (k, &f) in f1.iter().enumerate() {
            // Only a function that went negative (NaN and +inf are not events).
            if f.is_nan() || f >= 0.0 {
                continue;
            }
            let (mut lo, mut hi) = (t0, t1);
            while hi - lo > EVENT_BRACKET {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                (p.interp)(mid, p.buf);
                if self.values(p.sys, mid, p.buf, p.scratch)[k] < 0.0 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            if first.is_none_or(|f| hi < f.t) {
                first = Some(Found {
                    t: hi,
                    shoe: k,
                    watch: self.watch[k],
                });
            }
        }
        first.filter(|f| f.t < self.t_end - EVENT_END_GUARD)
    }
}

/// A shoe at an event: shoe `k` (0 rear, 1 front) at `t` in `phase`.
#[derive(Clone, Copy, Debug)]
struct ShoeAt {
    t: f64,
    k: usize,
    phase: Phase,
}

impl ShoeAt {
    /// The error of a singular contact matrix there.
    fn singular(&self) -> SolveError {
        SolveError::SingularContact {
            t: self.t,
            phase: self.phase,
        }
    }
}

/// How a lifted shoe's gap reference is set ([`Watch`]): after a lift-off it follows the
/// drift rate the held constraint left, after a bounce or a graze it stays put (the shoe
/// moves away); the margin below `min(G, 0)` is 1e-4 `solver.atol` after a lift-off or a
/// bounce, `solver.atol` after a graze ([`ShoeLog::impact`]).
#[derive(Clone, Copy, Debug)]
enum GapRule {
    LiftOff,
    Bounce,
    Graze,
}

/// A strike being resolved ([`ShoeLog::impact`]): where, the bearing shoes with the striking
/// one on, the constraint velocities before it, and whether it closes the gap (plastic, or
/// slower than the chattering speed) rather than bouncing.
struct Strike {
    at: ShoeAt,
    on: Contacts,
    before: [f64; 2],
    closure: bool,
}

impl Strike {
    /// The striking shoe's event (an impact, or a closure), with the constraint velocities
    /// `after` the strike and its impulses.
    fn event(&self, after: [f64; 2], imp: [f64; 2], energy_lost: f64) -> ContactEvent {
        let k = self.at.k;
        ContactEvent {
            t: self.at.t,
            shoe: Shoe::of(k),
            kind: if self.closure {
                EventKind::Closure
            } else {
                EventKind::Impact
            },
            velocity_before: self.before[k],
            velocity_after: after[k],
            impulse: imp[k],
            energy_lost,
        }
    }

    /// The closure of the other shoe `l` in rocking chatter ([`Partner::Rocks`]).
    fn rocking_closure(&self, l: usize, after: [f64; 2], imp: [f64; 2]) -> ContactEvent {
        ContactEvent {
            t: self.at.t,
            shoe: Shoe::of(l),
            kind: EventKind::Closure,
            velocity_before: self.before[l],
            velocity_after: after[l],
            impulse: imp[l],
            // The whole impact's loss is on the striking shoe's event.
            energy_lost: 0.0,
        }
    }
}

/// What the other shoe does at a strike.
#[derive(Clone, Copy, Debug)]
enum Partner {
    /// It keeps its velocity (or there is none bearing).
    Bears,
    /// Resting and pulled by the strike: it lifts off.
    LiftsOff(usize),
    /// Rocking chatter: it closes too, with a small pull.
    Rocks(usize),
}

/// What the resting shoes did so far, and the rules for what they do next.
pub(crate) struct ShoeLog {
    kinds: crate::params::Shoes,
    restitution: f64,
    chatter_speed: f64,
    max_events: usize,
    pub(crate) log: ContactLog,
    /// Since when each shoe has been off (`None`: bearing, or gone).
    off_since: [Option<f64>; 2],
    /// `solver.atol`, the accuracy the positions are integrated to. After a graze (below) a
    /// lifted shoe's gap must go this far below where it was to strike again: a shallower dip
    /// is integration noise (the dense output's positions and velocities agree only to the
    /// tolerance). After a lift-off or a bounce the margin is 1e-4 of it (1e-12 m by
    /// default): a real approach is never missed, and a falling shoe strikes at the speed
    /// it has at the guideway, not after falling through the noise margin (which, on
    /// pseudo-rigid bodies, starts chattering).
    gap_tolerance: f64,
    /// The gap reference `(t_0, g_0, slope)` of each lifted shoe, set where it lifted off or
    /// bounced and kept across segments (the other shoe's events and the phase change do not
    /// move it): `r(t) = g_0 + slope (t - t_0)`.
    gap_ref: [Option<(f64, f64, f64)>; 2],
    /// Gaps found closed while the shoe moved away (no event; counted against the cap).
    grazes: usize,
}

impl ShoeLog {
    pub(crate) fn new(params: &Params) -> Self {
        ShoeLog {
            kinds: params.shoes,
            restitution: params.restitution,
            chatter_speed: params.solver.chatter_speed,
            max_events: params.solver.max_events,
            log: ContactLog::quiet(),
            off_since: [None; 2],
            gap_tolerance: params.solver.atol,
            gap_ref: [None; 2],
            grazes: 0,
        }
    }

    pub(crate) fn any_resting(&self) -> bool {
        self.kinds.any_resting()
    }

    fn resting(&self, k: usize) -> bool {
        self.kinds.kind(k) == ShoeKind::Resting
    }

    /// The events to watch: each resting shoe's force while it bears, its gap (against the
    /// reference it lifted off or bounced with) while it is off.
    pub(crate) fn watch(&self, stage: Stage) -> [Watch; 2] {
        std::array::from_fn(|k| {
            if k >= stage.phase.contacts() || !self.resting(k) {
                Watch::Nothing
            } else if stage.on.on(k) {
                Watch::Force
            } else {
                let (t0, g0, slope) = self.gap_ref[k].expect("a lifted shoe has its reference");
                Watch::Gap { t0, g0, slope }
            }
        })
    }

    /// Shoe `at.k` is off from `at.t` on: its gap is watched against `min(G, 0)` less the
    /// margin of `rule`, following `min(G', 0)` after a lift-off ([`GapRule`]).
    fn set_gap_ref(
        &mut self,
        sys: &System,
        at: ShoeAt,
        z: &[f64],
        rule: GapRule,
        scratch: &mut Scratch,
    ) {
        let ShoeAt { t, k, phase } = at;
        let (follow, margin) = match rule {
            GapRule::LiftOff => (true, 1e-4 * self.gap_tolerance),
            GapRule::Bounce => (false, 1e-4 * self.gap_tolerance),
            GapRule::Graze => (false, self.gap_tolerance),
        };
        let mut psi = sys.psi_buffer();
        let g = sys.theta_and_g(t, &z[..sys.nq()], phase, &mut psi).1[k];
        let slope = if follow {
            sys.constraint_velocities(t, z, phase, scratch)[k].min(0.0)
        } else {
            0.0
        };
        self.gap_ref[k] = Some((t, g.min(0.0) - margin, slope));
    }

    /// Log an event; beyond the cap, the error.
    fn push(&mut self, e: ContactEvent, phase: Phase) -> Result<(), SolveError> {
        let k = e.shoe.index();
        match e.kind {
            EventKind::LiftOff => {
                self.log.lift_offs += 1;
                self.log.t_first_lift_off.get_or_insert(e.t);
                self.off_since[k] = Some(e.t);
            }
            EventKind::Impact => {
                self.log.impacts += 1;
            }
            EventKind::Closure => {
                self.log.impacts += 1;
                if let Some(since) = self.off_since[k].take() {
                    self.log.time_off[k] += e.t - since;
                }
            }
        }
        if e.kind != EventKind::LiftOff {
            self.log.max_impact_impulse = self.log.max_impact_impulse.max(e.impulse.abs());
        }
        self.log.events.push(e);
        if self.log.events.len() + self.grazes > self.max_events {
            return Err(SolveError::TooManyEvents {
                t: e.t,
                max_events: self.max_events,
                phase,
                last: describe(&e),
            });
        }
        Ok(())
    }

    /// Shoe `k` leaves the guideway at `t` (the phase end): the time it spent off ends.
    pub(crate) fn leaves(&mut self, k: usize, t: f64) {
        self.gap_ref[k] = None;
        if let Some(since) = self.off_since[k].take() {
            self.log.time_off[k] += t - since;
        }
    }

    /// At the start of a segment: every bearing resting shoe whose force is negative lifts
    /// off (the most negative first; the forces are recomputed after each).
    pub(crate) fn settle(
        &mut self,
        sys: &System,
        t: f64,
        z: &[f64],
        stage: &mut Stage,
        scratch: &mut Scratch,
    ) -> Result<(), SolveError> {
        loop {
            let (_, lambda, _) =
                sys.sample_extrema(t, z, *stage, scratch)
                    .ok_or(SolveError::SingularContact {
                        t,
                        phase: stage.phase,
                    })?;
            let pulled = (0..stage.phase.contacts())
                .filter(|&k| stage.on.on(k) && self.resting(k) && lambda[k] < 0.0)
                .min_by(|&a, &b| lambda[a].total_cmp(&lambda[b]));
            let Some(k) = pulled else { return Ok(()) };
            self.lift_off(sys, t, z, stage, k, scratch)?;
        }
    }

    /// Shoe `k` lifts off at `t`.
    pub(crate) fn lift_off(
        &mut self,
        sys: &System,
        t: f64,
        z: &[f64],
        stage: &mut Stage,
        k: usize,
        scratch: &mut Scratch,
    ) -> Result<(), SolveError> {
        stage.on = stage.on.with(k, false);
        let v = sys.constraint_velocities(t, z, stage.phase, scratch)[k];
        let at = ShoeAt {
            t,
            k,
            phase: stage.phase,
        };
        self.set_gap_ref(sys, at, z, GapRule::LiftOff, scratch);
        self.push(
            ContactEvent {
                t,
                shoe: Shoe::of(k),
                kind: EventKind::LiftOff,
                velocity_before: v,
                velocity_after: v,
                impulse: 0.0,
                energy_lost: 0.0,
            },
            stage.phase,
        )
    }

    /// Shoe `k`'s gap closed at `t`: Newton's impact law through the mass matrix
    /// ([`System::impulse`]). The impacting shoe's normal velocity becomes `-e` times what it
    /// was (0, and the shoe stays on, for a plastic impact or one slower than the chattering
    /// speed); a shoe that bears keeps its velocity, unless that would take a pulling impulse
    /// at a resting shoe: then only the impacting shoe takes one and the other leaves the
    /// guideway's surface (it lifts off), unless it would leave slower than the chattering
    /// speed too -- a rocking vehicle whose shoes strike in turn, ever slower -- and then
    /// both shoes close. A captive shoe that bears always keeps its velocity.
    ///
    /// A gap found closed while the shoe does not approach (`G' >= 0`: the dense output's
    /// positions and velocities agree only to the tolerance) is a touch-down at zero speed if
    /// the shoe would bear there (`lambda_k >= 0` with it on: a closure without impulse),
    /// else a graze: no event, and the gap must go `solver.atol` further down to strike.
    /// Returns whether an event was logged.
    pub(crate) fn impact(
        &mut self,
        sys: &System,
        t: f64,
        z: &mut [f64],
        stage: &mut Stage,
        k: usize,
        scratch: &mut Scratch,
    ) -> Result<bool, SolveError> {
        let at = ShoeAt {
            t,
            k,
            phase: stage.phase,
        };
        let before = sys.constraint_velocities(t, z, at.phase, scratch);
        let v = before[k];
        let with_k = Stage {
            phase: at.phase,
            on: stage.on.with(k, true),
        };
        if v.is_nan() || v >= 0.0 {
            let (_, lambda, _) = sys
                .sample_extrema(t, z, with_k, scratch)
                .ok_or(at.singular())?;
            if lambda[k] >= 0.0 {
                *stage = with_k;
                self.touch_down(at, v)?;
                return Ok(true);
            }
            self.graze(sys, at, z, v, scratch)?;
            return Ok(false);
        }
        let strike = Strike {
            at,
            on: with_k.on,
            before,
            closure: self.restitution == 0.0 || v.abs() < self.chatter_speed,
        };
        let energy = sys.kinetic_energy(z);
        let (imp, partner) = self.strike_impulse(sys, &strike, z, scratch)?;
        let after = sys.constraint_velocities(t, z, at.phase, scratch);
        if strike.closure {
            stage.on = stage.on.with(k, true);
            self.gap_ref[k] = None;
        } else {
            self.set_gap_ref(sys, at, z, GapRule::Bounce, scratch);
        }
        let energy_lost = energy - sys.kinetic_energy(z);
        self.push(strike.event(after, imp, energy_lost), at.phase)?;
        match partner {
            Partner::Bears => {}
            Partner::LiftsOff(l) => self.lift_off(sys, t, z, stage, l, scratch)?,
            Partner::Rocks(l) => self.push(strike.rocking_closure(l, after, imp), at.phase)?,
        }
        Ok(true)
    }

    /// A touch-down at zero speed `v` (a closure without impulse; the caller puts the shoe
    /// on).
    fn touch_down(&mut self, at: ShoeAt, v: f64) -> Result<(), SolveError> {
        self.gap_ref[at.k] = None;
        self.push(
            ContactEvent {
                t: at.t,
                shoe: Shoe::of(at.k),
                kind: EventKind::Closure,
                velocity_before: v,
                velocity_after: v,
                impulse: 0.0,
                energy_lost: 0.0,
            },
            at.phase,
        )
    }

    /// A graze (the gap closed while the shoe moves away at `v`, and it would not bear): no
    /// event, the gap reference moved down by `solver.atol`; it counts against the cap.
    fn graze(
        &mut self,
        sys: &System,
        at: ShoeAt,
        z: &[f64],
        v: f64,
        scratch: &mut Scratch,
    ) -> Result<(), SolveError> {
        self.set_gap_ref(sys, at, z, GapRule::Graze, scratch);
        // Grazes count against the cap too: each restarts the integrator.
        self.grazes += 1;
        if self.log.events.len() + self.grazes > self.max_events {
            return Err(SolveError::TooManyEvents {
                t: at.t,
                max_events: self.max_events,
                phase: at.phase,
                last: format!(
                    "a graze of the {} shoe (its gap at the guideway while it moves away, \
                     {v:e} m/s; {} grazes so far)",
                    Shoe::of(at.k),
                    self.grazes
                ),
            });
        }
        Ok(())
    }

    /// The impulses of a strike (the state `z` takes the velocity jump) and what the other
    /// shoe does: with both shoes bearing, unless that pulls at a bearing resting shoe; then
    /// with the striking shoe alone (the other lifts off), unless the strike is a closure and
    /// the other would leave slower than the chattering speed: then both close (rocking
    /// chatter).
    fn strike_impulse(
        &self,
        sys: &System,
        s: &Strike,
        z: &mut [f64],
        scratch: &mut Scratch,
    ) -> Result<([f64; 2], Partner), SolveError> {
        let ShoeAt { t, k, phase } = s.at;
        let singular = s.at.singular();
        let mut target = s.before;
        target[k] = if s.closure {
            0.0
        } else {
            -self.restitution * s.before[k]
        };
        let z_before = z.to_vec();
        let (mut imp, _) = sys
            .impulse(t, z, phase, s.on, target, scratch)
            .ok_or(singular.clone())?;
        let pulled = |l: usize| l != k && s.on.on(l) && self.resting(l) && imp[l] < 0.0;
        let Some(l) = (0..phase.contacts()).find(|&l| pulled(l)) else {
            return Ok((imp, Partner::Bears));
        };
        z.copy_from_slice(&z_before);
        let alone = Contacts {
            rear: false,
            front: false,
        }
        .with(k, true);
        imp = sys
            .impulse(t, z, phase, alone, target, scratch)
            .ok_or(singular.clone())?
            .0;
        let leaves = sys.constraint_velocities(t, z, phase, scratch)[l];
        if !(s.closure && leaves < self.chatter_speed) {
            return Ok((imp, Partner::LiftsOff(l)));
        }
        // Rocking chatter: both shoes close. The one impulse stands for the sequence of ever
        // slower strikes and the forces over its (vanishing) duration: the shoe the strike
        // would have lifted takes a small pull (|Lambda_l| <~ m_eff chatter_speed), logged
        // as its own closure.
        z.copy_from_slice(&z_before);
        target[l] = 0.0;
        imp = sys
            .impulse(t, z, phase, s.on, target, scratch)
            .ok_or(singular)?
            .0;
        Ok((imp, Partner::Rocks(l)))
    }
}

/// An event in words (for [`SolveError::TooManyEvents`]).
fn describe(e: &ContactEvent) -> String {
    let what = match e.kind {
        EventKind::LiftOff => "lift-off",
        EventKind::Impact => "impact",
        EventKind::Closure => "closure",
    };
    format!(
        "{what} of the {} shoe at t = {} s, normal velocity {:e} m/s",
        e.shoe, e.t, e.velocity_before
    )
}
