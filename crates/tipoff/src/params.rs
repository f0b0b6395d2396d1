//! Parameters of one launch: Table 1 of the paper, the inputs it leaves unstated, the model
//! options that select between the printed and the re-derived equations, and the integrator
//! settings.
//!
//! `Params::default()` is Table 1 with the defaults of `docs/MODEL.md`: pitch inertia of
//! the uniform beam `J = m_v L_v^2 / 12`, symmetric overhang `d_R = (L_v - d)/2`,
//! `zeta_F = L_g - d - zeta_R`, `g = 9.81 m/s^2` (which reproduces the published
//! `t_F = 0.5136 s`, `t_R = 0.6876 s`), `N = 10` modes for both beams and the printed forms of
//! every equation. All quantities are SI. The rules a parameter set must keep are checked by
//! [`Params::validate`] (module `validate`).

use std::sync::Arc;

use crate::aero::{Aero, WindComponents, DEFAULT_AIR_DENSITY};
use crate::modes::RootChoice;
use crate::regime::Regime;

/// Flexural rigidity the paper uses to make a body "pseudo-rigid" (Sec. 3.1, Table 2), N m^2.
pub const PSEUDO_RIGID_EI: f64 = 1.2e15;

/// Largest number of modes per beam accepted by [`Params::validate`].
pub const MAX_MODES: usize = 200;

/// Largest number of output-grid samples a full history may hold (contact events of resting
/// shoes add at most `solver.max_events` more): [`Params::validate`] refuses an
/// [`Params::output_dt`] that gives more up to `t_R`.
pub const MAX_SAMPLES: usize = 20_000_000;

/// How far, relative to `L_v`, the front shoe `d_R + d` may lie beyond the vehicle's front end
/// and still count as on it: round-off only, `2 eps` (`2^-51` = 4.4e-16; 1.8e-15 m for `L_v` =
/// 4 m). Inputs given as decimals that add up to `L_v` (`d_r = 0.1`, `d = 0.2`, `l_v = 0.3`) are
/// each the nearest `f64` (relative error `eps/2`), and their sum rounds once more: `d_R + d`
/// comes out at most `1.5 eps L_v` above `L_v`. Over that distance the shoe is where the end
/// is (the mode shapes are evaluated by the same formula, `|phi_j'| 2 eps L_v` away from their
/// end values). Larger excesses are refused; `d` itself gets no slack (`d <= L_v`: equal
/// decimals give equal `f64`). The default `d_R = (L_v - d)/2` never needs the slack: for
/// `L_v/2 <= d <= L_v`, `L_v - d` is exact and `d_R + d = (L_v + d)/2 <= L_v` rounds to at most
/// `L_v` (`d_R = 0` at `d = L_v`); for smaller `d` the sum stays far below `L_v`.
pub const FRONT_SHOE_SLACK: f64 = 2.0 * f64::EPSILON;

/// Which switch times `t_F`, `t_R` to use (Eqs. 2.4, 2.5; docs/MODEL.md).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum TimeConvention {
    /// Eqs. 2.4-2.5 as printed: `zeta(t_F) = zeta_F`, `zeta(t_R) = zeta_F + d`. Reproduces the
    /// published 0.5136 / 0.6876 s; the front shoe is released `zeta_R` before the guideway end.
    #[default]
    Paper,
    /// The front shoe (then the rear shoe) reaches the guideway end:
    /// `zeta(t_F) = L_g - d`, `zeta(t_R) = L_g` (0.5192 / 0.6917 s for Table 1).
    Geometric,
}

/// Which form of the vehicle's modal equation to use (docs/MODEL.md).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum VehicleForm {
    /// Eq. 2.17a as printed (Galerkin projection of the convected beam equation):
    /// `Ha Y'' + (2 zeta' Hb + 2 xi w Ha) Y' + (w^2 Ha + L_v zeta'' Hc + zeta'^2 Hc + zeta'' Hb) Y`.
    #[default]
    Galerkin,
    /// Lagrange's equations applied to Eq. 2.13 as written (diagonal terms):
    /// `Ha Y'' + 2 xi w Ha Y' + (E_v I_v D / (rho_v A_v) + zeta'' Hb - (zeta'^2 + P / (rho_v A_v)) C) Y`,
    /// with `C = int phi'^2`, `D = int phi''^2` (`E_v I_v D / (rho_v A_v) = w^2 Ha` for exact
    /// roots; the damping stays the modal `2 xi w`).
    Lagrangian,
}

/// The gravity/thrust term of the pitch equation 2.15c / 2.21c (docs/MODEL.md).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum PivotTerm {
    /// As printed: `- m_v g r_1 d sin(theta_E) sin(theta)`, from `x_r` in the potential only.
    #[default]
    Printed,
    /// `- P(t) r_1 d sin(theta)`: `x_r = zeta + r_1 d cos(theta)` kept in the kinetic energy as
    /// well (first order in theta). With rigid bodies this is the Yao & Zhang R.R. model.
    Full,
}

/// Time integrator (all from diffsol, adaptive, with error control).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum Method {
    /// Variable-order (1-5) BDF/NDF, the ode15s lineage. Not A-stable above order 2: it loses
    /// its step on the pseudo-rigid cases (docs/MODEL.md).
    Bdf,
    /// TR-BDF2, L-stable, order 2.
    TrBdf2,
    /// ESDIRK34, L-stable, order 3.
    Esdirk34,
    /// ESDIRK4(3)6L\[2\]SA2 (Kennedy & Carpenter 2019), L-stable, stiffly accurate, order 4
    /// (6 stages, embedded order 3), by diffsol's SDIRK driver (modified Newton).
    Esdirk436,
    /// ESDIRK5(4)7L\[2\]SA2 (Kennedy & Carpenter 2019), L-stable, stiffly accurate, order 5
    /// (7 stages, embedded order 4).
    Esdirk547,
    /// [`Method::Esdirk436`] by our own integrator (module `esdirk`): every stage solved with
    /// a Newton matrix formed at that stage from the model's low-rank Jacobian.
    Esdirk436Fresh,
    /// [`Method::Esdirk547`] by our own integrator, as [`Method::Esdirk436Fresh`]. Default:
    /// chosen by measurement (crates/tipoff/benches/README.md, "Our own ESDIRK").
    #[default]
    Esdirk547Fresh,
    /// Rodas5P (Steinebach 2023), a Rosenbrock method: order 5, embedded order 4, stiffly
    /// accurate, L-stable; one Jacobian and one factorisation a step, no Newton iteration
    /// (module `rosenbrock`).
    Rodas5p,
}

/// Integrator settings.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct SolverOptions {
    /// Integration method. Default [`Method::Esdirk547Fresh`].
    pub method: Method,
    /// Relative tolerance of the local error test (-). Default 1e-6.
    pub rtol: f64,
    /// Absolute tolerance of the local error test, in state units (m, rad, m/s, rad/s).
    /// Default 1e-8.
    pub atol: f64,
    /// Step budget per phase; exceeding it is a [`crate::SolveError::StepBudget`]. It caps the
    /// work of a launch the method cannot do (BDF on the pseudo-rigid cases stalls at ~6e-9 s
    /// steps right after `t_F`). Default 50 000 (normal launches take < 6 000).
    pub max_steps: usize,
    /// Baumgarte stabilisation rate `alpha` (1/s) of the constraints: the index-reduced condition
    /// `G'' = 0` becomes `G'' + 2 alpha G' + alpha^2 G = 0`, which pulls numerical drift of the
    /// shoe constraints back at rate `alpha` and is inert on the exact solution. 0 disables it.
    /// Default 200 (measured, ARCHITECTURE.md "Constraint drift": with ESDIRK436 it cuts the
    /// drift 130-390x on the elastic cases, little on the pseudo-rigid R.R.; with ESDIRK34 it
    /// cut that case's take-off error 80x, at no cost in steps).
    pub baumgarte: f64,
    /// Horizon `T` (s) over which a modal coordinate's error matters, for per-mode absolute
    /// tolerances; 0 (default) gives every state the same `atol`.
    ///
    /// A local error committed in a mode with decay rate `xi w` is forgotten within
    /// `1 / (xi w)`: the errors of all steps add up at a later instant to about
    /// `err / (xi w h)`, against `err T / h` for a coordinate that keeps its errors over `T`.
    /// So a mode may carry `max(1, xi w T)` times the absolute tolerance (displacement and
    /// velocity) for the same effect on the pitch `T` later, and error control stops
    /// following the ringing of high modes that has died out by then (measured with
    /// `T = t_R - t_F` = 0.174 s on Case 3, `crates/tipoff/benches/README.md`: ESDIRK436
    /// takes 390 instead of 568 steps, 0.85x the work, at the same take-off error). The cost:
    /// quantities that depend on that ringing *while* it rings, above all the smallest
    /// rear-shoe force right after `t_F` (`Summary::min_lambda_1`), are computed less
    /// accurately (measured: 3.8 % instead of 0.2 % off). Off by default for that reason.
    pub damped_mode_horizon: f64,
    /// Largest number of contact events (lift-offs and impacts of resting shoes) a launch may
    /// have; one more is a [`crate::SolveError::TooManyEvents`]. Default 1000 (absent from the
    /// JSON then).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "is_default_events"))]
    pub max_events: usize,
    /// Impact speed (m/s) below which a resting shoe's impact closes the contact for good
    /// (chattering: the bounces of an impact with restitution accumulate in finite time, as
    /// event-driven nonsmooth integrators treat them). Default [`DEFAULT_CHATTER_SPEED`],
    /// 1e-3 m/s (derivation there; absent from the JSON then).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "is_default_chatter"))]
    pub chatter_speed: f64,
}

impl Default for SolverOptions {
    fn default() -> Self {
        Self {
            method: Method::default(),
            rtol: 1e-6,
            atol: 1e-8,
            max_steps: 50_000,
            baumgarte: 200.0,
            damped_mode_horizon: 0.0,
            max_events: DEFAULT_MAX_EVENTS,
            chatter_speed: DEFAULT_CHATTER_SPEED,
        }
    }
}

/// Which of the paper's models a parameter set represents (Sec. 3).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum Model {
    /// E.E.: elastic vehicle on an elastic guideway (Case 3, Table 1).
    ElasticElastic,
    /// R.E.: rigid vehicle on an elastic guideway (Case 2).
    RigidElastic,
    /// R.R.: rigid vehicle on a rigid guideway (Case 1).
    RigidRigid,
    /// The R.R. model of Yao & Zhang: truly rigid bodies with the full pivot term.
    YaoZhang,
}

/// How a "rigid" body is represented.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum Rigid {
    /// As the paper does it: the elastic model with `EI = 1.2e15 N m^2`.
    Pseudo,
    /// A truly rigid body: no elastic modes at all.
    True,
}

/// A thrust curve: the thrust `P(t)` linear between `(t, P)` points (s, N) and zero after the
/// last one (the motor's burnout), module [`crate::kinematics`]. Rules
/// ([`Params::validate`]): at least two points, the first at `t = 0`, times strictly
/// increasing, thrusts `>= 0`, finite numbers, and a thrust that somewhere exceeds the weight
/// component `m_v g sin(theta_E)`. [`Params::thrust_curve`] holds it behind an [`Arc`], so
/// that the parameter sets of a study share one curve instead of a copy each. The points are
/// the curve itself: the parameters' JSON carries them (the study engine's records name the
/// curve by the SHA-256 of that JSON instead, `tipoff_study::curves`).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct ThrustCurve {
    /// `[t_i, P_i]`: time (s) and thrust (N), from `t_0 = 0`, times increasing.
    pub points: Vec<[f64; 2]>,
}

impl ThrustCurve {
    /// The paper's ramp as a curve: `(0, 0)`, `(t_b, P_max)`, and `P_max` held to `t_hold`
    /// (pick `t_hold` beyond `t_R`; after it the thrust stops).
    pub fn ramp(t_b: f64, p_max: f64, t_hold: f64) -> Self {
        Self {
            points: vec![[0.0, 0.0], [t_b, p_max], [t_hold, p_max]],
        }
    }

    /// Total impulse `int P dt` over the curve, N s (trapezoids: exact for the linear pieces).
    pub fn impulse(&self) -> f64 {
        self.impulse_until(f64::INFINITY)
    }

    /// Impulse delivered up to time `t`, N s (exact for the piecewise-linear thrust).
    pub fn impulse_until(&self, t: f64) -> f64 {
        let mut sum = 0.0;
        for w in self.points.windows(2) {
            let ([t0, p0], [t1, p1]) = (w[0], w[1]);
            if t <= t0 {
                break;
            }
            let te = t.min(t1);
            let pe = p0 + (p1 - p0) * (te - t0) / (t1 - t0);
            sum += 0.5 * (p0 + pe) * (te - t0);
        }
        sum
    }
}

/// How one shoe holds the vehicle on the guideway (docs/MODEL.md "Shoes that lift off").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum ShoeKind {
    /// Two-sided: the guideway holds the shoe in both directions (a rail button in a T-slot, a
    /// slipper under a hooked rail). The paper's model; a negative shoe force is the rail
    /// pulling the vehicle down ([`crate::Summary::contact_pulled`]).
    #[default]
    Captive,
    /// One-sided: the shoe rests on the guideway (a sled on a rail, a cradle, a loose lug).
    /// It lifts off where its force reaches zero, moves freely while the gap is open and
    /// strikes the guideway again when the gap closes ([`Params::restitution`]).
    Resting,
}

/// The kind of each shoe. In a study or parameter file either one word for both shoes,
/// `shoes = "resting"`, or one per shoe, `shoes = { rear = "captive", front = "resting" }`.
/// Default both [`ShoeKind::Captive`] (the paper's model; absent from the JSON then).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(from = "ShoesRepr", into = "ShoesRepr")
)]
pub struct Shoes {
    /// The rear shoe (at `d_R` on the vehicle, the tip-off pivot).
    pub rear: ShoeKind,
    /// The front shoe (at `d_R + d`).
    pub front: ShoeKind,
}

impl Shoes {
    /// Both shoes captive: the paper's two-sided contacts.
    pub const CAPTIVE: Shoes = Shoes {
        rear: ShoeKind::Captive,
        front: ShoeKind::Captive,
    };
    /// Both shoes resting on the guideway.
    pub const RESTING: Shoes = Shoes {
        rear: ShoeKind::Resting,
        front: ShoeKind::Resting,
    };

    /// The kind of shoe `k` (0 rear, 1 front).
    pub fn kind(&self, k: usize) -> ShoeKind {
        if k == 0 {
            self.rear
        } else {
            self.front
        }
    }

    /// True if any shoe can lift off.
    pub fn any_resting(&self) -> bool {
        self.rear == ShoeKind::Resting || self.front == ShoeKind::Resting
    }
}

/// The serde form of [`Shoes`]: one word for both, or a table per shoe.
#[cfg(feature = "serde")]
#[derive(Clone, serde::Serialize, serde::Deserialize)]
#[serde(untagged)]
enum ShoesRepr {
    Both(ShoeKind),
    Each(EachShoe),
}

/// The per-shoe table of [`ShoesRepr`]: both keys, no other.
#[cfg(feature = "serde")]
#[derive(Clone, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct EachShoe {
    rear: ShoeKind,
    front: ShoeKind,
}

#[cfg(feature = "serde")]
impl From<ShoesRepr> for Shoes {
    fn from(r: ShoesRepr) -> Self {
        match r {
            ShoesRepr::Both(k) => Shoes { rear: k, front: k },
            ShoesRepr::Each(EachShoe { rear, front }) => Shoes { rear, front },
        }
    }
}

#[cfg(feature = "serde")]
impl From<Shoes> for ShoesRepr {
    fn from(s: Shoes) -> Self {
        if s.rear == s.front {
            ShoesRepr::Both(s.rear)
        } else {
            ShoesRepr::Each(EachShoe {
                rear: s.rear,
                front: s.front,
            })
        }
    }
}

/// The serde form of [`Params::thrust_curve`]: the curve itself (serde's own `Arc` support
/// needs its `rc` feature, which the workspace does not enable).
#[cfg(feature = "serde")]
mod shared_curve {
    use std::sync::Arc;

    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    use super::ThrustCurve;

    pub(super) fn serialize<S: Serializer>(
        c: &Option<Arc<ThrustCurve>>,
        s: S,
    ) -> Result<S::Ok, S::Error> {
        c.as_deref().serialize(s)
    }

    pub(super) fn deserialize<'de, D: Deserializer<'de>>(
        d: D,
    ) -> Result<Option<Arc<ThrustCurve>>, D::Error> {
        Ok(Option::<ThrustCurve>::deserialize(d)?.map(Arc::new))
    }
}

#[cfg(feature = "serde")]
fn is_captive(s: &Shoes) -> bool {
    *s == Shoes::CAPTIVE
}

#[cfg(feature = "serde")]
fn is_default_events(n: &usize) -> bool {
    *n == DEFAULT_MAX_EVENTS
}

#[cfg(feature = "serde")]
fn is_default_chatter(v: &f64) -> bool {
    *v == DEFAULT_CHATTER_SPEED
}

/// Default [`SolverOptions::max_events`].
pub const DEFAULT_MAX_EVENTS: usize = 1000;

/// Default [`SolverOptions::chatter_speed`], m/s. An impact slower than this closes the
/// contact for good (plastic, whatever the restitution): the bounce it would start rises at
/// most `(e v)^2 / (2 a)` above the guideway; against gravity's normal component (`a` ~ 8.6
/// m/s^2 for Table 1) that is 5.8e-8 m at `v` = 1e-3 m/s and `e` = 1, below the constraint
/// drift the integrator tolerates (`Summary::max_drift`, test bound 1e-6 m), and its duration
/// `2 e v / a` = 2.3e-4 s is two output steps. Faster impacts are resolved one by one.
pub const DEFAULT_CHATTER_SPEED: f64 = 1e-3;

#[cfg(feature = "serde")]
fn is_one(x: &f64) -> bool {
    *x == 1.0
}

#[cfg(feature = "serde")]
fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

#[cfg(feature = "serde")]
fn is_sea_level(x: &f64) -> bool {
    *x == DEFAULT_AIR_DENSITY
}

#[cfg(feature = "serde")]
fn is_false(b: &bool) -> bool {
    !*b
}

/// All inputs of one launch. Field docs give meaning, unit and default (Table 1 unless noted).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct Params {
    /// `E_v I_v`: flexural rigidity of the vehicle, N m^2. Default 1.2e7.
    pub e_v_i_v: f64,
    /// `rho_v A_v`: mass per unit length of the vehicle, kg/m. Default 400.
    pub rho_v_a_v: f64,
    /// `xi_v`: modal damping ratio of the vehicle, in [0, 1). Default 0.03.
    pub xi_v: f64,
    /// `L_v`: vehicle length, m. Default 4.0.
    pub l_v: f64,
    /// `E_g I_g`: flexural rigidity of the guideway, N m^2. Default 1.2e7.
    pub e_g_i_g: f64,
    /// `rho_g A_g`: mass per unit length of the guideway, kg/m. Default 150.
    pub rho_g_a_g: f64,
    /// `xi_g`: modal damping ratio of the guideway, in [0, 1). Default 0.03.
    pub xi_g: f64,
    /// `L_g`: guideway length, m. Default 8.0.
    pub l_g: f64,
    /// `theta_E`: inclination of the guideway, rad, in [0, pi/2). Default 0.5.
    pub theta_e: f64,
    /// `d`: distance between the shoes, m, `0 < d <= L_v`. `d = L_v` puts the shoes at the
    /// vehicle's two ends (with the default `d_R = 0`), the upper end of the paper's d study
    /// (Sec. 4.2, 2 to 4 m with `L_v` = 4 m). Default 3.7.
    pub d: f64,
    /// `r_1 d`: distance from the rear shoe to the centre of gravity, m, in `[0, d]`.
    /// Default 2.5.
    pub r1_d: f64,
    /// `d_R`: distance from the vehicle's rear end to the rear shoe, m. `None` (default): the
    /// symmetric overhang `(L_v - d)/2` = 0.15 m (not stated in the paper, docs/MODEL.md). Both shoes
    /// must be on the vehicle: `d_R >= 0` and `d_R + d <= L_v`, the latter up to round-off
    /// (an excess of at most `2 eps L_v`, which decimal inputs adding up to `L_v` can leave, is
    /// accepted and the shoe taken as at the end, [`FRONT_SHOE_SLACK`]).
    pub d_r: Option<f64>,
    /// `J`: pitch moment of inertia of the vehicle about its centre of gravity, kg m^2. `None`
    /// (default): the uniform beam `m_v L_v^2 / 12` = 2133.33 (not stated in the paper, docs/MODEL.md).
    /// That is the inertia about the beam's midpoint (2.0 m), not about the paper's CG at
    /// `d_R + r_1 d` = 2.65 m: the paper's data are inconsistent there, and this is the value
    /// that reproduces its published R.R. numbers (docs/MODEL.md).
    pub j: Option<f64>,
    /// `zeta_R`: initial distance from the guideway's lower end to the rear shoe, m. Default 0.1.
    pub zeta_r: f64,
    /// `zeta_F`: initial distance from the front shoe to the guideway's upper end, m. `None`
    /// (default): `L_g - d - zeta_R` (4.2 m for Table 1). If given it must equal that value.
    pub zeta_f: Option<f64>,
    /// `t_b`: thrust build-up time (linear ramp from 0 to `P_max`), s. Default 0.1.
    pub t_b: f64,
    /// `P_max`: plateau thrust, N. Must exceed `m_v g sin(theta_E)`. Default 7.0e4.
    pub p_max: f64,
    /// A thrust curve in place of the ramp ([`ThrustCurve`]), shared: cloning the parameters
    /// clones the [`Arc`], not the points (`Some(curve.into())` makes one from a
    /// `ThrustCurve`). `None` (default): the paper's ramp `t_b`, `p_max`. With a curve `t_b`
    /// and `p_max` are not used (the sweep refuses them set together with one). In the JSON
    /// the curve itself, `{ "points": [[t, P], ...] }`; absent when `None`.
    #[cfg_attr(
        feature = "serde",
        serde(skip_serializing_if = "Option::is_none", with = "shared_curve")
    )]
    pub thrust_curve: Option<Arc<ThrustCurve>>,
    /// A factor on the thrust (the curve's or the ramp's), > 0, for dispersion studies.
    /// Default 1 (absent from the JSON then).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "is_one"))]
    pub thrust_scale: f64,
    /// The rail stop: hold the vehicle at `zeta_R` until the thrust first exceeds
    /// `m_v g sin(theta_E)`, as a launcher's detent does, instead of letting it slide back
    /// while the thrust builds up (Eq. 2.1 as printed). Default false (absent from the JSON
    /// then). Module [`crate::kinematics`].
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "is_false"))]
    pub rail_stop: bool,
    /// The guideway's heading: the azimuth of its upward direction, rad, clockwise from north
    /// (0 north, pi/2 east), in [0, 2 pi). It does not enter the dynamics; it places the
    /// take-off state in an east-north-up frame. Default 0 (absent from the JSON then).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "is_zero"))]
    pub heading: f64,
    /// `e`: offset of the thrust line from the centre of gravity, m, positive on the
    /// guideway's side (below the CG), so that the thrust pitches the nose away from the
    /// guideway: a moment `P(t) e` on the rigid vehicle (the pitch equation), which unloads
    /// the front shoe. A thrust misalignment; the bending modes do not see it. Default 0
    /// (absent from the JSON then).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "is_zero"))]
    pub thrust_offset: f64,
    /// The vehicle's aerodynamics ([`Aero`]): the normal force at its centre of pressure
    /// from the relative wind, in the pitch and the yaw plane (docs/MODEL.md, "Wind at the
    /// rail"). `None` (default, absent from the JSON then): no aerodynamic force, the paper's
    /// model.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub aero: Option<Aero>,
    /// The wind's horizontal speed at the rail, m/s, >= 0 (uniform and steady). It acts
    /// through [`Params::aero`], which it needs when > 0. Default 0 (absent from the JSON
    /// then).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "is_zero"))]
    pub wind_speed: f64,
    /// The direction the wind blows from, rad, clockwise from north as weather reports give
    /// it, in [0, 2 pi); against [`Params::heading`] it sets the head, tail and cross
    /// components ([`Params::wind`]). Default 0 (absent from the JSON then).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "is_zero"))]
    pub wind_from: f64,
    /// The air's density `rho`, kg/m^3, >= 0. Default 1.225 (ISA sea level; absent from the
    /// JSON then).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "is_sea_level"))]
    pub air_density: f64,
    /// The guideway's bending stiffness in the yaw plane (sideways), N m^2, > 0. `None`
    /// (default, absent from the JSON then): [`Params::e_g_i_g`], a rail as stiff sideways as
    /// up and down.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub e_g_i_g_lateral: Option<f64>,
    /// How the shoes hold the vehicle ([`Shoes`]): captive (two-sided, the paper's model) or
    /// resting (one-sided: lift-off, free motion, impact). Default both captive (absent from
    /// the JSON then).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "is_captive"))]
    pub shoes: Shoes,
    /// Newton's coefficient of restitution of a resting shoe's impact on the guideway, in
    /// [0, 1]: the shoe's normal velocity relative to the guideway after the impact is `-e`
    /// times the one before. 0 (default, absent from the JSON then): plastic, the shoe stays
    /// on. Not used by captive shoes.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "is_zero"))]
    pub restitution: f64,
    /// `g`: gravitational acceleration, m/s^2. Default 9.81 (reproduces the published `t_F`).
    pub g: f64,
    /// Number of free-free vehicle modes `N_v` (>= 1 unless `rigid_vehicle`). Default 10.
    pub n_v: usize,
    /// Number of simply-supported guideway modes `N_g` (>= 1 unless `rigid_guideway`).
    /// Default 10.
    pub n_g: usize,
    /// A truly rigid vehicle: no elastic modes (`n_v` and `e_v_i_v` ignored). Default false.
    pub rigid_vehicle: bool,
    /// A truly rigid guideway: no elastic modes (`n_g` and `e_g_i_g` ignored). Default false.
    pub rigid_guideway: bool,
    /// Free-free roots `beta_j L_v`. Default [`RootChoice::Paper`] (`(j + 1/2) pi`).
    pub roots: RootChoice,
    /// Switch-time convention. Default [`TimeConvention::Paper`].
    pub times: TimeConvention,
    /// Form of the vehicle equation. Default [`VehicleForm::Galerkin`] (printed).
    pub vehicle_form: VehicleForm,
    /// Pivot term of the pitch equation. Default [`PivotTerm::Printed`].
    pub pivot: PivotTerm,
    /// Spacing of the regular output grid, s. Default 1e-4 (the paper's time increment). It
    /// spaces the full time history of [`crate::simulate`] and also the samples the summary's
    /// extrema are taken over (also in [`crate::takeoff`]): a coarse grid can miss a shoe-force
    /// minimum (1e-4 s agrees with 1e-6 s to 0.6 N on Case 3). It does not affect the
    /// integration, which is adaptive. It must give at most [`MAX_SAMPLES`] samples up
    /// to `t_R`.
    pub output_dt: f64,
    /// Integrator settings.
    pub solver: SolverOptions,
    /// Limits of the model's validity ([`crate::regime`]): a launch that leaves them is
    /// [`crate::SolveError::OutOfRegime`]. Default [`Regime::default`] (deflection 0.05 L,
    /// slope 0.15 rad, arcsine argument 0.15, |theta| 15 deg).
    pub regime: Regime,
}

impl Default for Params {
    fn default() -> Self {
        Self {
            e_v_i_v: 1.2e7,
            rho_v_a_v: 4.0e2,
            xi_v: 0.03,
            l_v: 4.0,
            e_g_i_g: 1.2e7,
            rho_g_a_g: 1.5e2,
            xi_g: 0.03,
            l_g: 8.0,
            theta_e: 0.5,
            d: 3.7,
            r1_d: 2.5,
            d_r: None,
            j: None,
            zeta_r: 0.1,
            zeta_f: None,
            t_b: 0.1,
            p_max: 7.0e4,
            thrust_curve: None,
            thrust_scale: 1.0,
            rail_stop: false,
            heading: 0.0,
            thrust_offset: 0.0,
            aero: None,
            wind_speed: 0.0,
            wind_from: 0.0,
            air_density: DEFAULT_AIR_DENSITY,
            e_g_i_g_lateral: None,
            shoes: Shoes::CAPTIVE,
            restitution: 0.0,
            g: 9.81,
            n_v: 10,
            n_g: 10,
            rigid_vehicle: false,
            rigid_guideway: false,
            roots: RootChoice::default(),
            times: TimeConvention::default(),
            vehicle_form: VehicleForm::default(),
            pivot: PivotTerm::default(),
            output_dt: 1e-4,
            solver: SolverOptions::default(),
            regime: Regime::default(),
        }
    }
}

impl Params {
    /// Case 3 of the paper: E.E. with Table 1 (same as `default()`).
    pub fn case3() -> Self {
        Self::default()
    }

    /// Case 2 of the paper: R.E., pseudo-rigid vehicle (`E_v I_v = 1.2e15`), Table 1 otherwise.
    pub fn case2() -> Self {
        Self::default().with_model(Model::RigidElastic, Rigid::Pseudo)
    }

    /// Case 1 of the paper: R.R., both pseudo-rigid (`EI = 1.2e15`), Table 1 otherwise.
    pub fn case1() -> Self {
        Self::default().with_model(Model::RigidRigid, Rigid::Pseudo)
    }

    /// The same launch under another of the paper's models. `rigid` says how the rigid bodies
    /// of R.E. and R.R. are represented; [`Model::YaoZhang`] is always truly rigid with the full
    /// pivot term, and [`Model::ElasticElastic`] ignores `rigid`.
    pub fn with_model(mut self, model: Model, rigid: Rigid) -> Self {
        let (vehicle_rigid, guideway_rigid) = match model {
            Model::ElasticElastic => (false, false),
            Model::RigidElastic => (true, false),
            Model::RigidRigid | Model::YaoZhang => (true, true),
        };
        let rigid = if model == Model::YaoZhang {
            self.pivot = PivotTerm::Full;
            Rigid::True
        } else {
            rigid
        };
        let apply = |is_rigid: bool, ei: &mut f64, flag: &mut bool| {
            if is_rigid {
                match rigid {
                    Rigid::Pseudo => *ei = PSEUDO_RIGID_EI,
                    Rigid::True => *flag = true,
                }
            }
        };
        apply(vehicle_rigid, &mut self.e_v_i_v, &mut self.rigid_vehicle);
        apply(guideway_rigid, &mut self.e_g_i_g, &mut self.rigid_guideway);
        self
    }

    /// The wind's components in the launcher's axes ([`WindComponents::new`]), m/s.
    pub fn wind(&self) -> WindComponents {
        WindComponents::new(self.wind_speed, self.wind_from, self.heading, self.theta_e)
    }

    /// Vehicle mass `m_v = rho_v A_v L_v`, kg.
    pub fn m_v(&self) -> f64 {
        self.rho_v_a_v * self.l_v
    }

    /// Guideway mass `m_g = rho_g A_g L_g`, kg.
    pub fn m_g(&self) -> f64 {
        self.rho_g_a_g * self.l_g
    }

    /// Rear-shoe position on the vehicle `d_R`, m (resolved default).
    pub fn d_r(&self) -> f64 {
        self.d_r.unwrap_or(0.5 * (self.l_v - self.d))
    }

    /// Pitch inertia `J`, kg m^2 (resolved default).
    pub fn j(&self) -> f64 {
        self.j.unwrap_or(self.m_v() * self.l_v * self.l_v / 12.0)
    }

    /// `zeta_F`, m (resolved default `L_g - d - zeta_R`).
    pub fn zeta_f(&self) -> f64 {
        self.zeta_f.unwrap_or(self.l_g - self.d - self.zeta_r)
    }

    /// Number of vehicle modes actually used (0 for a rigid vehicle).
    pub fn vehicle_modes(&self) -> usize {
        if self.rigid_vehicle {
            0
        } else {
            self.n_v
        }
    }

    /// Number of guideway modes actually used (0 for a rigid guideway).
    pub fn guideway_modes(&self) -> usize {
        if self.rigid_guideway {
            0
        } else {
            self.n_g
        }
    }

    /// Mass ratio `M_r = rho_v A_v L_v / (rho_g A_g L_g)` (Sec. 4).
    pub fn mass_ratio(&self) -> f64 {
        self.m_v() / self.m_g()
    }

    /// Rigidity ratio `R_r = E_v I_v / (E_g I_g)` (Sec. 4).
    pub fn rigidity_ratio(&self) -> f64 {
        self.e_v_i_v / self.e_g_i_g
    }
}
