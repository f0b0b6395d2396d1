//! What a launch produces: samples of the response, the take-off summary, integrator
//! statistics.

use std::fmt;

/// Phase of the launch.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum Phase {
    /// Both shoes on the guideway, `0 <= t <= t_F` (Sec. 2.2).
    TwoShoe,
    /// Tip-off about the rear shoe, `t_F < t <= t_R` (Sec. 2.3).
    TipOff,
}

impl Phase {
    /// Number of active contact constraints.
    pub fn contacts(self) -> usize {
        match self {
            Phase::TwoShoe => 2,
            Phase::TipOff => 1,
        }
    }
}

impl fmt::Display for Phase {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Phase::TwoShoe => "two-shoe",
            Phase::TipOff => "tip-off",
        })
    }
}

/// Which shoes bear on the guideway at an instant: the active contact constraints. Captive
/// shoes are always on while on the guideway ([`Contacts::of`] the phase); a resting shoe is
/// off while it has lifted off.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Contacts {
    /// The rear shoe bears on the guideway.
    pub rear: bool,
    /// The front shoe bears on the guideway.
    pub front: bool,
}

impl Contacts {
    /// Every shoe the phase has on the guideway: both in the two-shoe phase, the rear in
    /// tip-off.
    pub fn of(phase: Phase) -> Self {
        Contacts {
            rear: true,
            front: phase == Phase::TwoShoe,
        }
    }

    /// Whether shoe `k` (0 rear, 1 front) bears.
    pub fn on(self, k: usize) -> bool {
        if k == 0 {
            self.rear
        } else {
            self.front
        }
    }

    /// The same set with shoe `k` on or off.
    pub fn with(self, k: usize, on: bool) -> Self {
        let mut c = self;
        if k == 0 {
            c.rear = on;
        } else {
            c.front = on;
        }
        c
    }

    /// The bearing shoes' indices, rear first, and how many.
    pub(crate) fn active(self) -> ([usize; 2], usize) {
        match (self.rear, self.front) {
            (true, true) => ([0, 1], 2),
            (true, false) => ([0, 0], 1),
            (false, true) => ([1, 0], 1),
            (false, false) => ([0, 0], 0),
        }
    }
}

/// A shoe: 0 rear, 1 front (as `lambda_1`, `lambda_2`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum Shoe {
    /// The rear shoe (`lambda_1`, `G_1`).
    Rear,
    /// The front shoe (`lambda_2`, `G_2`).
    Front,
}

impl Shoe {
    /// The shoe of index `k` (0 rear, 1 front).
    pub fn of(k: usize) -> Self {
        if k == 0 {
            Shoe::Rear
        } else {
            Shoe::Front
        }
    }

    /// Its index (0 rear, 1 front).
    pub fn index(self) -> usize {
        match self {
            Shoe::Rear => 0,
            Shoe::Front => 1,
        }
    }
}

impl fmt::Display for Shoe {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Shoe::Rear => "rear",
            Shoe::Front => "front",
        })
    }
}

/// What happened to a resting shoe.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum EventKind {
    /// The shoe force reached zero: the shoe leaves the guideway's surface.
    LiftOff,
    /// The gap closed: the shoe strikes the guideway and bounces (restitution > 0).
    Impact,
    /// The gap closed and the shoe stays on: a plastic impact (restitution 0), one slower
    /// than `solver.chatter_speed` (accumulating bounces treated as persistent contact), or
    /// a touch-down at zero speed (no impulse).
    Closure,
}

/// One contact event of a resting shoe.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ContactEvent {
    /// Time, s.
    pub t: f64,
    /// Which shoe.
    pub shoe: Shoe,
    /// What happened.
    pub kind: EventKind,
    /// The shoe's normal velocity relative to the guideway, `G'`, just before the event, m/s
    /// (negative: closing; at a lift-off where the force reached zero, the drift the held
    /// constraint left, ~1e-8 m/s; at a lift-off forced by the other shoe's impact, the speed
    /// it leaves with; at a touch-down, a closure without impulse, 0 up to the tolerance, of
    /// either sign).
    pub velocity_before: f64,
    /// The same just after, m/s (`-e` times the velocity before for an impact; 0 for a
    /// closure, the velocity before for a touch-down).
    pub velocity_after: f64,
    /// The impulse the guideway gave the shoe, N s (0 at a lift-off and a touch-down; > 0
    /// at an impact, and at a closure but one: the shoe a rocking-chatter closure keeps on
    /// takes a small pull, docs/MODEL.md).
    pub impulse: f64,
    /// Kinetic energy of the transverse motion lost in the event, J (0 at a lift-off; an
    /// impact that closes both shoes has all of it on the striking shoe's event). It can be
    /// negative: the moving contact point's work, docs/MODEL.md.
    pub energy_lost: f64,
}

/// What the resting shoes did over a launch (all zero, no events, for captive shoes).
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ContactLog {
    /// Every lift-off and impact, in time order.
    pub events: Vec<ContactEvent>,
    /// Number of lift-offs.
    pub lift_offs: usize,
    /// Number of impacts and closures (touch-downs without impulse included).
    pub impacts: usize,
    /// Time of the first lift-off, s (`None`: none).
    pub t_first_lift_off: Option<f64>,
    /// Time each shoe (rear, front) spent off the guideway's surface before it left the
    /// guideway (at `t_R`, `t_F`), s.
    pub time_off: [f64; 2],
    /// Largest gap between a lifted shoe and the guideway over the output grid and the
    /// events, m, and when (`None`: no positive gap seen: no shoe lifted, or one lifted for
    /// less than a grid step).
    pub max_gap: Option<Extremum>,
    /// Largest impact impulse, N s (0: none).
    pub max_impact_impulse: f64,
}

impl ContactLog {
    /// No event happened (what a captive launch, or a resting one that never lifts, gives).
    pub fn is_quiet(&self) -> bool {
        self.events.is_empty()
    }

    /// A log with no events (the `Default`).
    pub fn quiet() -> Self {
        Self::default()
    }
}

/// The response at one instant. Angles in rad, rates in rad/s, lengths in m, forces in N.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// Phase the sample belongs to (at `t_F` exactly: the two-shoe phase, just before release).
    pub phase: Phase,
    /// Rear-shoe position along the guideway `zeta`, m.
    pub zeta: f64,
    /// Axial speed `zeta'`, m/s.
    pub zeta_dot: f64,
    /// Rigid-body pitch `theta_r` (rad).
    pub theta_r: f64,
    /// Rigid-body pitch rate `theta_r'` (rad/s).
    pub theta_r_dot: f64,
    /// Pitch angle, vehicle formulation, Eq. 2.27 (rad).
    pub theta: f64,
    /// Pitch rate, vehicle formulation as printed, Eq. 2.28 (rad/s): includes
    /// `zeta' sum (phi_j'(d_F) - phi_j'(d_R)) Y_j / (d cos)`, a convective term that only
    /// makes sense for modes described in a guideway-fixed frame. Kept as the default for
    /// fidelity to the paper; [`Sample::theta_dot_plain`] is the rate consistent with the shoe
    /// constraints (material points `d_R`, `d_F`) and lies closer to the published rate.
    pub theta_dot: f64,
    /// Pitch rate as the plain time derivative of Eq. 2.27 (rad/s).
    pub theta_dot_plain: f64,
    /// Pitch angle, guideway formulation: chord of the deflected guideway between the contact
    /// points, `asin((w_g(zeta + d) - w_g(zeta)) / d)` (rad). Defined in the two-shoe phase
    /// only; `NaN` in tip-off (the paper never defines it there, docs/MODEL.md).
    pub theta_guideway: f64,
    /// Rate of [`Sample::theta_guideway`] (rad/s); `NaN` in tip-off.
    pub theta_guideway_dot: f64,
    /// Transverse displacement of the centre of gravity, Eq. 2.25 (m).
    pub w_cg: f64,
    /// Transverse velocity of the centre of gravity, Eq. 2.26 (m/s).
    pub w_cg_dot: f64,
    /// Rear-shoe normal force `lambda_1` (N); positive pushes the vehicle away from the
    /// guideway; 0 while a resting shoe is off.
    pub lambda_1: f64,
    /// Front-shoe normal force `lambda_2` (N); 0 in tip-off and while a resting shoe is off.
    pub lambda_2: f64,
    /// Constraint function of the rear shoe `G_1` (Eq. 2.15f), m: the drift while the shoe
    /// bears, the gap (>= 0) while a resting shoe is off.
    pub g_1: f64,
    /// Constraint function of the front shoe `G_2` (Eq. 2.15g), m, as `G_1`; 0 in tip-off.
    pub g_2: f64,
    /// Which shoes bear on the guideway ([`Contacts`]).
    pub on: Contacts,
}

/// Integrator statistics of one phase (or their sum).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Stats {
    /// Accepted steps.
    pub steps: usize,
    /// Local error test failures (rejected steps).
    pub error_test_failures: usize,
    /// Newton iterations.
    pub newton_iterations: usize,
    /// Newton convergence failures.
    pub newton_failures: usize,
    /// Jacobian/LU set-ups.
    pub linear_setups: usize,
    /// Right-hand-side evaluations (the Jacobian is analytic and not counted here).
    pub rhs_evals: usize,
}

impl std::ops::Add for Stats {
    type Output = Stats;
    fn add(self, o: Stats) -> Stats {
        Stats {
            steps: self.steps + o.steps,
            error_test_failures: self.error_test_failures + o.error_test_failures,
            newton_iterations: self.newton_iterations + o.newton_iterations,
            newton_failures: self.newton_failures + o.newton_failures,
            linear_setups: self.linear_setups + o.linear_setups,
            rhs_evals: self.rhs_evals + o.rhs_evals,
        }
    }
}

/// An extreme value and when it occurred.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Extremum {
    /// The value.
    pub value: f64,
    /// Time, s.
    pub t: f64,
}

/// The take-off summary of one launch: what a launcher designer looks at.
///
/// Values at `t_F` and `t_R` are exact (integrator stop times); the extrema are taken over
/// the output grid ([`crate::Params::output_dt`]) plus `t_F` and `t_R`, the same values
/// whether the history is kept ([`crate::simulate`]) or not ([`crate::takeoff`], which finds
/// the shoe-force extrema without evaluating every grid point; ARCHITECTURE.md).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Summary {
    /// `t_F`, s.
    pub t_f: f64,
    /// `t_R`, s.
    pub t_r: f64,
    /// The response at `t_F` (end of the two-shoe phase, before release).
    pub at_t_f: Sample,
    /// The response at `t_R` (take-off).
    pub at_t_r: Sample,
    /// Largest `|theta|` (vehicle formulation), rad, over the output grid and the switch times.
    pub max_abs_theta: Extremum,
    /// Smallest rear-shoe force `lambda_1`, N.
    ///
    /// With pseudo-rigid bodies (EI = 1.2e15) this is often set by a transient of the stiff
    /// modes in the first tens of microseconds after release, which the default tolerance
    /// does not resolve (ARCHITECTURE.md, "Integrator": 2 050 N at rtol 1e-6 against a
    /// converged 756 N in one case); use truly rigid bodies or rtol <= 1e-8 for it.
    pub min_lambda_1: Extremum,
    /// Largest rear-shoe force `lambda_1`, N.
    pub max_lambda_1: Extremum,
    /// Smallest front-shoe force `lambda_2` over the two-shoe phase, N.
    pub min_lambda_2: Extremum,
    /// Largest front-shoe force `lambda_2` over the two-shoe phase, N.
    pub max_lambda_2: Extremum,
    /// Largest constraint residual `max(|G_1|, |G_2|)` seen, m.
    pub max_drift: f64,
    /// Integrator statistics of the two-shoe phase.
    pub stats_two_shoe: Stats,
    /// Integrator statistics of the tip-off phase.
    pub stats_tip_off: Stats,
    /// What resting shoes did: lift-offs, impacts, gaps ([`ContactLog`]). Quiet for captive
    /// shoes (absent from the JSON then).
    #[cfg_attr(
        feature = "serde",
        serde(
            default = "ContactLog::quiet",
            skip_serializing_if = "ContactLog::is_quiet"
        )
    )]
    pub contact: ContactLog,
    /// What the wind did, with [`crate::Params::aero`] given ([`WindSummary`]); `None`
    /// without aerodynamics (absent from the JSON then).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub wind: Option<WindSummary>,
}

/// The aerodynamics of a launch at take-off, in both planes (docs/MODEL.md, "Wind at the
/// rail"). The yaw plane is solved beside the pitch plane when the wind has a crosswind
/// component; without one it stays at rest (its equations are then homogeneous and start
/// from rest) and its numbers are 0.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct WindSummary {
    /// The axial airspeed at take-off `U = zeta' - W_x`, m/s.
    pub airspeed: f64,
    /// The air's velocity across the vehicle at its centre of pressure at take-off,
    /// `w_n = W_n - y_cp' + U theta_cp`, in the pitch plane (away from the guideway
    /// positive), m/s.
    pub cross_flow_pitch: f64,
    /// The same in the yaw plane (to the right of the heading positive), m/s.
    pub cross_flow_yaw: f64,
    /// The aerodynamic normal force at take-off in the pitch plane, N (away from the
    /// guideway positive).
    pub normal_force_pitch: f64,
    /// The same in the yaw plane, N (to the right positive).
    pub normal_force_yaw: f64,
    /// The yaw angle at take-off `psi` (Eq. 2.27 in the yaw plane: positive to the right), rad.
    pub psi: f64,
    /// The yaw rate at take-off (Eq. 2.28 in the yaw plane), rad/s.
    pub psi_dot: f64,
    /// Largest `|psi|` over the launch, rad.
    pub max_abs_psi: Extremum,
    /// Smallest and largest lateral force of the rear shoe (to the right positive), N.
    pub min_lateral_1: Extremum,
    /// See [`WindSummary::min_lateral_1`].
    pub max_lateral_1: Extremum,
    /// Smallest and largest lateral force of the front shoe over the two-shoe phase, N.
    pub min_lateral_2: Extremum,
    /// See [`WindSummary::min_lateral_2`].
    pub max_lateral_2: Extremum,
    /// The yaw plane's response at take-off (its "pitch" the yaw, its `w_cg` the CG's
    /// displacement to the right): what a flight simulator's state needs. `None` without a
    /// crosswind (the yaw plane at rest; absent from the JSON then).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub yaw_at_t_r: Option<Sample>,
}

impl WindSummary {
    /// Everything 0: no wind, no motion in the yaw plane.
    pub const AT_REST: WindSummary = WindSummary {
        airspeed: 0.0,
        cross_flow_pitch: 0.0,
        cross_flow_yaw: 0.0,
        normal_force_pitch: 0.0,
        normal_force_yaw: 0.0,
        psi: 0.0,
        psi_dot: 0.0,
        max_abs_psi: Extremum { value: 0.0, t: 0.0 },
        min_lateral_1: Extremum { value: 0.0, t: 0.0 },
        max_lateral_1: Extremum { value: 0.0, t: 0.0 },
        min_lateral_2: Extremum { value: 0.0, t: 0.0 },
        max_lateral_2: Extremum { value: 0.0, t: 0.0 },
        yaw_at_t_r: None,
    };

    /// Take the yaw plane's values from its launch's summary (whose "pitch" is the yaw).
    pub(crate) fn add_yaw(&mut self, yaw: &Summary) {
        if let Some(w) = &yaw.wind {
            self.cross_flow_yaw = w.cross_flow_pitch;
            self.normal_force_yaw = w.normal_force_pitch;
        }
        self.psi = yaw.at_t_r.theta;
        self.psi_dot = yaw.at_t_r.theta_dot;
        self.max_abs_psi = yaw.max_abs_theta;
        self.min_lateral_1 = yaw.min_lambda_1;
        self.max_lateral_1 = yaw.max_lambda_1;
        self.min_lateral_2 = yaw.min_lambda_2;
        self.max_lateral_2 = yaw.max_lambda_2;
        self.yaw_at_t_r = Some(yaw.at_t_r);
    }

    /// Every number of the wind summary with its name (the finite-output check of
    /// [`crate::takeoff`] reads them), the yaw plane's sample aside.
    pub fn fields(&self) -> impl Iterator<Item = (&'static str, f64)> {
        [
            ("airspeed at t_R", self.airspeed),
            ("cross flow at t_R, pitch plane", self.cross_flow_pitch),
            ("cross flow at t_R, yaw plane", self.cross_flow_yaw),
            ("normal force at t_R, pitch plane", self.normal_force_pitch),
            ("normal force at t_R, yaw plane", self.normal_force_yaw),
            ("psi at t_R", self.psi),
            ("psi_dot at t_R", self.psi_dot),
            ("max |psi|", self.max_abs_psi.value),
            ("min lateral_1", self.min_lateral_1.value),
            ("max lateral_1", self.max_lateral_1.value),
            ("min lateral_2", self.min_lateral_2.value),
            ("max lateral_2", self.max_lateral_2.value),
        ]
        .into_iter()
    }

    /// The angle of attack at take-off in the pitch plane, `atan2(w_y, U)`, rad.
    pub fn aoa_pitch(&self) -> f64 {
        self.cross_flow_pitch.atan2(self.airspeed)
    }

    /// The angle of attack at take-off in the yaw plane, `atan2(w_z, U)`, rad.
    pub fn aoa_yaw(&self) -> f64 {
        self.cross_flow_yaw.atan2(self.airspeed)
    }

    /// The total angle of attack at take-off, between the vehicle's axis and the relative
    /// wind, `atan2(sqrt(w_y^2 + w_z^2), U)`, rad (in [0, pi]).
    pub fn aoa(&self) -> f64 {
        self.cross_flow_pitch
            .hypot(self.cross_flow_yaw)
            .atan2(self.airspeed)
    }
}

impl Summary {
    /// True if a shoe force went negative: the rigid contact pulled the vehicle onto the
    /// guideway, which a resting shoe cannot do (it would lift off). For captive shoes the
    /// model is a bilateral contact and this says the hook was loaded; resting shoes
    /// ([`crate::ShoeKind::Resting`]) lift off instead, and never pull.
    pub fn contact_pulled(&self) -> bool {
        self.min_lambda_1.value < 0.0 || self.min_lambda_2.value < 0.0
    }

    /// Pitch angle at take-off, vehicle formulation (Eq. 2.27), degrees.
    pub fn theta_deg(&self) -> f64 {
        self.at_t_r.theta.to_degrees()
    }

    /// Pitch rate at take-off, vehicle formulation (Eq. 2.28), degrees/s.
    pub fn theta_dot_deg(&self) -> f64 {
        self.at_t_r.theta_dot.to_degrees()
    }

    /// Statistics of both phases together.
    pub fn stats(&self) -> Stats {
        self.stats_two_shoe + self.stats_tip_off
    }
}

/// A full launch: the summary and the time history on the regular output grid, with `t_F` and
/// `t_R` inserted exactly, and the instants of contact events of resting shoes (the state
/// just after each: [`Sample::on`] tells which shoes bear).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Solution {
    /// Take-off summary.
    pub summary: Summary,
    /// Samples in time order.
    pub history: Vec<Sample>,
}
