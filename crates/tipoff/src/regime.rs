//! The validity regime of the linear model: the limits a launch must stay within for its
//! numbers to mean something, and the checks that watch them over the whole launch.
//!
//! The model is linear where it matters most: Euler-Bernoulli beams with small deflections
//! and slopes (curvature `w''` for `w'' / (1 + w'^2)^{3/2}`, assumed modes), pitch angles
//! whose axial coupling is kept to first order (the shoes and the centre of gravity move
//! along the guideway by the prescribed `zeta(t)`, the rotation does not shorten their
//! axial positions by `1 - cos(theta)`), and pitch formulations through an arcsine. Outside
//! these assumptions it still produces numbers -- a guideway sagging 21 m under a 13 m span,
//! a pitch of 130 deg, an arcsine of 1.3 (NaN) -- that mean nothing. [`Regime`] states the
//! limits (configurable, [`crate::Params::regime`]); a launch that leaves them anywhere in its
//! history is reported as [`crate::SolveError::OutOfRegime`], never as a result.
//!
//! # The defaults, and why
//! One accuracy target for every neglected term: the second-order terms the model drops stay
//! below about 3.5 % of the first-order terms it keeps.
//! - Elastic slope `|w'| <= 0.15` rad: the small-slope curvature is off by
//!   `1 - (1 + w'^2)^{-3/2}` = 3.3 % at 0.15 (and the arc length by `w'^2 / 2` = 1.1 %).
//! - Deflection `|w| / L <= 0.05` of either beam: the deflection at which a simply supported
//!   beam under a central load reaches that slope at its supports (`w' = 3 w_max / L` for
//!   that load: `P L^2 / (16 E I)` against `P L^3 / (48 E I)`). A measured check of the slope
//!   limit against the exact elastica is the unit test `elastica_error_at_the_limits`: the
//!   linear tip deflection of a cantilever under the end load whose linear tip slope is
//!   0.15 rad is 1.02 % above the elastica's (well inside the 3.5 % target).
//! - Arcsine arguments `<= 0.15` (Eq. 2.27's `(w_F - w_R) / d` and the guideway chord
//!   `(w_g(zeta + d) - w_g(zeta)) / d`): each is the mean elastic slope between the shoes,
//!   so the slope limit applies; checked separately and exactly, since the arcsine is
//!   undefined past 1.
//! - Pitch `|theta| <= 15 deg`: `1 - cos(theta)` = 3.4 % there, the relative size of the
//!   axial terms the model drops (and `sin(theta)` vs `theta`: 1.1 %).
//!
//! # How the launch is watched
//! At the static equilibrium (before any integration: a launch that starts outside is not
//! integrated) and at the end of every accepted integrator step: the deflection and slope
//! of each beam at stations along it (8 per half-wave of its highest mode, so a sampled
//! peak is at most ~2 % below the continuous one, `1 - cos(pi / 16)`), the two arcsine
//! arguments and the pitch exactly. The station sums are skipped when the triangle bound
//! `sum_j |Y_j| max_s |phi_j(x_s)|` already lies within the limit (nearly always). As the
//! launch goes, every output-grid sample's `|theta|` is checked too (a NaN pitch there is a
//! violation), and at the end every number of the summary must be finite. The first
//! violation in time is the one reported (among simultaneous ones, the largest excess).

use std::fmt;

use crate::modes::{FreeFreeModes, SimplySupportedModes};
use crate::output::Phase;
use crate::param_error::{Num, ParamError};

/// Limits of the model's validity, checked over the whole launch ([module docs](self) for
/// the defaults' derivation). Each limit may be `inf` to switch its check off.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct Regime {
    /// Largest elastic deflection of either beam relative to its length, `|w| / L` (-).
    /// Default 0.05.
    #[cfg_attr(feature = "serde", serde(with = "limit"))]
    pub max_deflection_ratio: f64,
    /// Largest elastic slope `|dw/dx|` of either beam (rad). Default 0.15.
    #[cfg_attr(feature = "serde", serde(with = "limit"))]
    pub max_slope: f64,
    /// Largest `|argument|` of the arcsines of the pitch formulations (-), in (0, 1] (1: only
    /// the arcsine's domain). Default 0.15.
    #[cfg_attr(feature = "serde", serde(with = "limit"))]
    pub max_asin_argument: f64,
    /// Largest `|theta|`, the pitch angle of Eq. 2.27 (rad). Default 15 deg (0.2618 rad).
    #[cfg_attr(feature = "serde", serde(with = "limit"))]
    pub max_abs_theta: f64,
    /// Largest total angle of attack at take-off (rad), with aerodynamics
    /// ([`crate::Params::aero`]): the normal force is linear in the angle (`sin alpha ~ alpha`,
    /// `|V| ~ U`), as the pitch is, so the same 15 deg (`sin`: 1.1 %, `tan`: 2.3 % off the
    /// angle). Default 15 deg (absent from the JSON then).
    #[cfg_attr(
        feature = "serde",
        serde(with = "limit", skip_serializing_if = "is_aoa")
    )]
    pub max_aoa: f64,
}

/// Default [`Regime::max_aoa`], rad.
pub const DEFAULT_MAX_AOA: f64 = 0.2617993877991494;

#[cfg(feature = "serde")]
fn is_aoa(x: &f64) -> bool {
    *x == DEFAULT_MAX_AOA
}

/// A regime limit in serde formats without infinity (JSON): a finite limit is its number
/// (so the JSON, and every resume key, of a finite limit is what it always was); `+inf`, the
/// check switched off, is the string `"inf"` (JSON has no infinity: `serde_json` would write
/// `null`, which reads back as no number). Reads a number or `"inf"`.
#[cfg(feature = "serde")]
mod limit {
    use serde::{de, Deserializer, Serializer};
    use std::fmt;

    /// The string of an infinite limit.
    pub(super) const INF: &str = "inf";

    pub(super) fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        if *v == f64::INFINITY {
            s.serialize_str(INF)
        } else {
            s.serialize_f64(*v)
        }
    }

    struct Limit;

    impl de::Visitor<'_> for Limit {
        type Value = f64;
        fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
            f.write_str("a number or \"inf\" (the check switched off)")
        }
        fn visit_f64<E: de::Error>(self, v: f64) -> Result<f64, E> {
            Ok(v)
        }
        fn visit_i64<E: de::Error>(self, v: i64) -> Result<f64, E> {
            Ok(v as f64)
        }
        fn visit_u64<E: de::Error>(self, v: u64) -> Result<f64, E> {
            Ok(v as f64)
        }
        fn visit_str<E: de::Error>(self, v: &str) -> Result<f64, E> {
            if v == INF {
                Ok(f64::INFINITY)
            } else {
                Err(E::invalid_value(de::Unexpected::Str(v), &self))
            }
        }
    }

    pub(super) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        d.deserialize_any(Limit)
    }
}

impl Default for Regime {
    fn default() -> Self {
        Self {
            max_deflection_ratio: 0.05,
            max_slope: 0.15,
            max_asin_argument: 0.15,
            max_abs_theta: 15f64.to_radians(),
            max_aoa: DEFAULT_MAX_AOA,
        }
    }
}

impl Regime {
    /// No physical limits, only what keeps the numbers defined: arcsine arguments within
    /// +-1 and finite outputs. For numerical tests and for a deliberate look outside the
    /// model's validity, never for results.
    pub fn unchecked() -> Self {
        Self {
            max_deflection_ratio: f64::INFINITY,
            max_slope: f64::INFINITY,
            max_asin_argument: 1.0,
            max_abs_theta: f64::INFINITY,
            max_aoa: f64::INFINITY,
        }
    }

    /// Check the limits themselves: each `> 0` (and not NaN), the arcsine limit `<= 1`.
    pub fn validate(&self) -> Result<(), ParamError> {
        let positive = [
            ("regime.max_deflection_ratio", self.max_deflection_ratio),
            ("regime.max_slope", self.max_slope),
            ("regime.max_asin_argument", self.max_asin_argument),
            ("regime.max_abs_theta", self.max_abs_theta),
            ("regime.max_aoa", self.max_aoa),
        ];
        for (field, v) in positive {
            if v.is_nan() || v <= 0.0 {
                return Err(ParamError::new(
                    field,
                    v,
                    "a regime limit must be > 0 (inf switches the check off)",
                ));
            }
        }
        if self.max_asin_argument > 1.0 {
            return Err(ParamError::new(
                "regime.max_asin_argument",
                self.max_asin_argument,
                "the arcsine is defined up to 1: the limit must be <= 1",
            ));
        }
        Ok(())
    }
}

/// The vehicle or the guideway.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum Beam {
    /// The free-free vehicle beam (elastic deflection about its rigid-body line).
    Vehicle,
    /// The simply supported guideway.
    Guideway,
}

impl Beam {
    fn name(self) -> &'static str {
        match self {
            Beam::Vehicle => "vehicle",
            Beam::Guideway => "guideway",
        }
    }

    fn length_symbol(self) -> &'static str {
        match self {
            Beam::Vehicle => "l_v",
            Beam::Guideway => "l_g",
        }
    }
}

/// Which limit a launch broke.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum Check {
    /// `|w| / L` of a beam ([`Regime::max_deflection_ratio`]).
    Deflection(Beam),
    /// `|dw/dx|` of a beam ([`Regime::max_slope`]).
    Slope(Beam),
    /// The arcsine argument `(w_F - w_R) / d` of Eq. 2.27 ([`Regime::max_asin_argument`]).
    PitchArcsine,
    /// The arcsine argument of the guideway chord between the shoes
    /// ([`Regime::max_asin_argument`]).
    GuidewayArcsine,
    /// `|theta|` ([`Regime::max_abs_theta`]).
    Pitch,
    /// The static equilibrium needs `|sin(theta_r)| > 1`: the shoes' static deflections differ
    /// by more than the shoe spacing (no small-deflection equilibrium exists).
    StaticPitch,
    /// An output of the launch is not finite.
    NonFinite,
    /// The total angle of attack at take-off ([`Regime::max_aoa`]).
    AngleOfAttack,
}

impl Check {
    /// The [`Regime`] field that sets the limit (`None` for checks without a setting).
    pub fn field(self) -> Option<&'static str> {
        match self {
            Check::Deflection(_) => Some("regime.max_deflection_ratio"),
            Check::Slope(_) => Some("regime.max_slope"),
            Check::PitchArcsine | Check::GuidewayArcsine => Some("regime.max_asin_argument"),
            Check::Pitch => Some("regime.max_abs_theta"),
            Check::AngleOfAttack => Some("regime.max_aoa"),
            Check::StaticPitch | Check::NonFinite => None,
        }
    }
}

/// When a violation was seen.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum Instant {
    /// In the static initial equilibrium, `t = 0`, before any integration.
    StaticEquilibrium,
    /// At the end of an accepted integrator step (or an output sample), time `t` (s).
    Step {
        /// Time, s.
        t: f64,
        /// Phase of the launch.
        phase: Phase,
    },
    /// In the take-off summary (output-grid extrema, values at `t_F`, `t_R`).
    Summary,
}

/// The first limit a launch broke: which check, the value, the limit, where and when.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Violation {
    /// The check that failed.
    pub check: Check,
    /// The value found (in the check's own measure: `|w| / L`, rad, the arcsine argument,
    /// `|sin(theta_r)|`; NaN for [`Check::NonFinite`]).
    pub value: f64,
    /// The limit it broke (1 for [`Check::StaticPitch`], NaN for [`Check::NonFinite`]).
    pub limit: f64,
    /// When.
    pub at: Instant,
    /// Where along the beam (m from its rear/lower end), for deflection and slope checks.
    pub x: Option<f64>,
    /// The length of the beam (m) for deflection checks, or the name of the non-finite output.
    pub detail: Detail,
    /// True for a violation of the yaw plane's launch (a crosswind, [`crate::Params::aero`]):
    /// its "pitch" is the yaw angle `psi`, its beams bend sideways. False (absent from the
    /// JSON then): the pitch plane.
    #[cfg_attr(feature = "serde", serde(default, skip_serializing_if = "is_false"))]
    pub yaw: bool,
}

#[cfg(feature = "serde")]
fn is_false(b: &bool) -> bool {
    !*b
}

/// Extra context of a [`Violation`].
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Detail {
    /// Nothing more.
    None,
    /// The beam length, m (deflection checks: `|w| = value * length`).
    Length(f64),
    /// The output that is not finite.
    Output(String),
}

/// A time to the picosecond, without the binary artifacts of a grid time `i dt`
/// (`0.46900000000000003` reads `0.469`): `{:.12}` with the trailing zeros cut.
fn time_text(t: f64) -> String {
    if !t.is_finite() {
        return format!("{t}");
    }
    let s = format!("{t:.12}");
    let s = s.trim_end_matches('0');
    s.strip_suffix('.').unwrap_or(s).to_string()
}

/// A value with 4 significant digits (messages only).
fn sig(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let e = v.abs().log10().floor() as i32;
    if (-4..6).contains(&e) {
        let decimals = (3 - e).max(0) as usize;
        format!("{v:.decimals$}")
    } else {
        format!("{v:.3e}")
    }
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let over = |f: &mut fmt::Formatter<'_>| {
            if self.limit.is_finite() && self.limit > 0.0 {
                write!(f, " ({}x the limit)", sig(self.value / self.limit))
            } else {
                Ok(())
            }
        };
        let field = self.check.field().unwrap_or("");
        if self.yaw {
            write!(f, "yaw plane: ")?;
        }
        match (self.check, &self.detail) {
            (Check::Deflection(b), detail) => {
                let len = match detail {
                    Detail::Length(l) => format!(" = {} m", sig(self.value * l)),
                    _ => String::new(),
                };
                write!(
                    f,
                    "{} deflection |w|{len} = {} {} exceeds {field} = {}",
                    b.name(),
                    sig(self.value),
                    b.length_symbol(),
                    Num(self.limit),
                )?;
                over(f)?;
            }
            (Check::Slope(b), _) => {
                write!(
                    f,
                    "{} elastic slope |dw/dx| = {} rad exceeds {field} = {}",
                    b.name(),
                    sig(self.value),
                    Num(self.limit)
                )?;
                over(f)?;
            }
            (Check::PitchArcsine, _) => {
                write!(
                    f,
                    "the arcsine argument of the pitch (Eq. 2.27, (w_F - w_R) / d) = {} exceeds {field} = {}",
                    sig(self.value),
                    Num(self.limit)
                )?;
                over(f)?;
            }
            (Check::GuidewayArcsine, _) => {
                write!(
                    f,
                    "the arcsine argument of the guideway chord between the shoes = {} exceeds {field} = {}",
                    sig(self.value),
                    Num(self.limit)
                )?;
                over(f)?;
            }
            (Check::Pitch, _) => {
                write!(
                    f,
                    "|theta| = {} deg exceeds {field} = {} rad = {} deg",
                    sig(self.value.to_degrees()),
                    Num(self.limit),
                    sig(self.limit.to_degrees())
                )?;
                over(f)?;
            }
            (Check::AngleOfAttack, _) => {
                write!(
                    f,
                    "the angle of attack = {} deg exceeds {field} = {} rad = {} deg",
                    sig(self.value.to_degrees()),
                    Num(self.limit),
                    sig(self.limit.to_degrees())
                )?;
                over(f)?;
            }
            (Check::StaticPitch, _) => write!(
                f,
                "the shoes' static deflections differ by more than the shoe spacing: the balance needs |sin(theta_r)| = {} > 1",
                sig(self.value)
            )?,
            (Check::NonFinite, detail) => {
                let name = match detail {
                    Detail::Output(n) => n.as_str(),
                    _ => "an output",
                };
                write!(f, "{name} is not finite")?;
            }
        }
        if let Some(x) = self.x {
            write!(f, " at x = {} m", sig(x))?;
        }
        match self.at {
            Instant::StaticEquilibrium => write!(f, " in the static equilibrium (t = 0 s)"),
            Instant::Step { t, phase } => {
                write!(f, " at t = {} s in the {phase} phase", time_text(t))
            }
            Instant::Summary => write!(f, " in the take-off summary"),
        }
    }
}

/// Stations along one beam: the mode values and slopes there, and each mode's largest
/// `|value|`, `|slope|` over them (for the triangle bound).
#[derive(Clone, Debug)]
struct Stations {
    beam: Beam,
    length: f64,
    /// Station positions, m.
    x: Vec<f64>,
    /// `f[s * n + j]`, `d1[s * n + j]`: mode `j` at station `s`.
    f: Vec<f64>,
    d1: Vec<f64>,
    max_f: Vec<f64>,
    max_d1: Vec<f64>,
}

impl Stations {
    fn new(
        beam: Beam,
        length: f64,
        half_waves: f64,
        n: usize,
        eval: impl Fn(f64, usize) -> (f64, f64),
    ) -> Self {
        let count = (STATIONS_PER_HALF_WAVE * half_waves).ceil() as usize + 1;
        let x: Vec<f64> = (0..count)
            .map(|s| length * s as f64 / (count - 1) as f64)
            .collect();
        let mut f = vec![0.0; count * n];
        let mut d1 = vec![0.0; count * n];
        let mut max_f = vec![0.0_f64; n];
        let mut max_d1 = vec![0.0_f64; n];
        for (s, &xs) in x.iter().enumerate() {
            for j in 0..n {
                let (v, d) = eval(xs, j);
                f[s * n + j] = v;
                d1[s * n + j] = d;
                max_f[j] = max_f[j].max(v.abs());
                max_d1[j] = max_d1[j].max(d.abs());
            }
        }
        Self {
            beam,
            length,
            x,
            f,
            d1,
            max_f,
            max_d1,
        }
    }

    /// The first station where `|deflection| / L` or `|slope|` exceeds its limit.
    fn check(&self, y: &[f64], regime: &Regime) -> Option<(Check, f64, f64, f64)> {
        let n = self.max_f.len();
        if n == 0 {
            return None;
        }
        let bound = |max: &[f64]| -> f64 { max.iter().zip(y).map(|(m, q)| m * q.abs()).sum() };
        let defl_limit = regime.max_deflection_ratio * self.length;
        let check_defl = !within(bound(&self.max_f), defl_limit);
        let check_slope = !within(bound(&self.max_d1), regime.max_slope);
        if !check_defl && !check_slope {
            return None;
        }
        // The largest excess over the stations.
        let mut worst: Option<(Check, f64, f64, f64)> = None;
        let mut keep = |check: Check, value: f64, limit: f64, x: f64| {
            let ratio = value / limit;
            if !within(value, limit)
                && worst.is_none_or(|(_, v, l, _)| ratio > v / l || ratio.is_nan())
            {
                worst = Some((check, value, limit, x));
            }
        };
        for (s, &xs) in self.x.iter().enumerate() {
            let row = s * n..(s + 1) * n;
            if check_defl {
                let w: f64 = self.f[row.clone()].iter().zip(y).map(|(a, b)| a * b).sum();
                keep(
                    Check::Deflection(self.beam),
                    w.abs() / self.length,
                    regime.max_deflection_ratio,
                    xs,
                );
            }
            if check_slope {
                let w1: f64 = self.d1[row].iter().zip(y).map(|(a, b)| a * b).sum();
                keep(Check::Slope(self.beam), w1.abs(), regime.max_slope, xs);
            }
        }
        worst
    }
}

/// `value <= limit`, false for NaN (a NaN is never within a limit).
pub(crate) fn within(value: f64, limit: f64) -> bool {
    value <= limit
}

/// Stations per half-wave of a beam's highest mode: a sampled sinusoid's peak is at most
/// `1 - cos(pi / 16)` = 1.9 % below its true peak at this spacing.
const STATIONS_PER_HALF_WAVE: f64 = 8.0;

/// The regime limits of one launch with the beams' station tables, ready to check states.
#[derive(Clone, Debug)]
pub(crate) struct Monitor {
    pub(crate) regime: Regime,
    vehicle: Stations,
    guideway: Stations,
}

impl Monitor {
    pub(crate) fn new(
        regime: &Regime,
        vehicle: &FreeFreeModes,
        guideway: &SimplySupportedModes,
    ) -> Self {
        let nv = vehicle.len();
        // Free-free mode j (0-based) has root beta_j L ~ (j + 3/2) pi: that many half-waves.
        let half_v = if nv == 0 {
            0.0
        } else {
            vehicle.beta(nv - 1) * vehicle.length() / std::f64::consts::PI
        };
        let ng = guideway.len();
        Self {
            regime: regime.clone(),
            vehicle: Stations::new(Beam::Vehicle, vehicle.length(), half_v, nv, |x, j| {
                let m = vehicle.eval(j, x);
                (m.f, m.d1)
            }),
            guideway: Stations::new(Beam::Guideway, guideway.length(), ng as f64, ng, |x, j| {
                let m = guideway.eval(j, x);
                (m.f, m.d1)
            }),
        }
    }

    /// Deflection and slope of both beams for the modal amplitudes `y_v`, `y_g`.
    pub(crate) fn check_beams(&self, y_v: &[f64], y_g: &[f64], at: Instant) -> Option<Violation> {
        let worst = [
            self.vehicle.check(y_v, &self.regime),
            self.guideway.check(y_g, &self.regime),
        ];
        let (check, value, limit, x) = worst
            .into_iter()
            .flatten()
            .max_by(|a, b| (a.1 / a.2).total_cmp(&(b.1 / b.2)))?;
        let length = match check {
            Check::Deflection(Beam::Vehicle) => self.vehicle.length,
            Check::Deflection(Beam::Guideway) => self.guideway.length,
            _ => f64::NAN,
        };
        Some(Violation {
            check,
            value,
            limit,
            at,
            x: Some(x),
            detail: if length.is_nan() {
                Detail::None
            } else {
                Detail::Length(length)
            },
            yaw: false,
        })
    }

    /// A scalar check: `|value| <= limit` (NaN fails).
    pub(crate) fn check_scalar(
        &self,
        check: Check,
        value: f64,
        limit: f64,
        at: Instant,
    ) -> Option<Violation> {
        (!within(value.abs(), limit)).then_some(Violation {
            check,
            value: value.abs(),
            limit,
            at,
            x: None,
            detail: Detail::None,
            yaw: false,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_angle_of_attack_limit_is_15_degrees() {
        assert_eq!(DEFAULT_MAX_AOA.to_bits(), 15f64.to_radians().to_bits());
    }

    #[test]
    fn times_read_as_decimals() {
        assert_eq!(time_text(469.0 * 1e-3), "0.469");
        assert_eq!(time_text(0.46900000000000003), "0.469");
        assert_eq!(time_text(0.6425802384615), "0.642580238462");
        assert_eq!(time_text(0.0), "0");
        assert_eq!(time_text(2.5), "2.5");
    }

    #[test]
    fn defaults_are_valid_and_bad_limits_name_the_field() {
        Regime::default().validate().unwrap();
        let inf = Regime {
            max_slope: f64::INFINITY,
            ..Regime::default()
        };
        inf.validate().unwrap();
        Regime::unchecked().validate().unwrap();
        for (r, field) in [
            (
                Regime {
                    max_slope: 0.0,
                    ..Regime::default()
                },
                "regime.max_slope",
            ),
            (
                Regime {
                    max_deflection_ratio: f64::NAN,
                    ..Regime::default()
                },
                "regime.max_deflection_ratio",
            ),
            (
                Regime {
                    max_asin_argument: 1.5,
                    ..Regime::default()
                },
                "regime.max_asin_argument",
            ),
            (
                Regime {
                    max_abs_theta: -1.0,
                    ..Regime::default()
                },
                "regime.max_abs_theta",
            ),
        ] {
            let e = r.validate().unwrap_err();
            assert_eq!(e.field, field, "{e}");
        }
    }

    /// The station check finds a single guideway mode's peak: mode 1 with amplitude
    /// `0.06 L` peaks at mid-span, `|w| / L = 0.06` (> 0.05); its slope `0.06 pi` = 0.188 rad
    /// at the supports (> 0.15). The deflection is 1.2x its limit, the slope 1.26x: the slope
    /// is reported (the larger excess), at a support.
    #[test]
    fn stations_find_the_peak_of_a_mode() {
        let l = 8.0;
        let g = SimplySupportedModes::new(l, 3);
        let v = FreeFreeModes::new(4.0, 0, crate::RootChoice::Paper);
        let m = Monitor::new(&Regime::default(), &v, &g);
        let v = m
            .check_beams(&[], &[0.06 * l, 0.0, 0.0], Instant::StaticEquilibrium)
            .expect("out of regime");
        assert_eq!(v.check, Check::Slope(Beam::Guideway));
        let expected = 0.06 * std::f64::consts::PI;
        assert!(
            (v.value - expected).abs() < 1e-12,
            "{} vs {expected}",
            v.value
        );
        assert!(v.x == Some(0.0) || v.x == Some(l), "{:?}", v.x);
        // Within the limits: nothing.
        assert!(m
            .check_beams(&[], &[0.04 * l, 0.0, 0.0], Instant::StaticEquilibrium)
            .is_none());
        // Deflection alone (slope check off): the mid-span peak, 0.06 within the station
        // sampling (mode 1 has a station at mid-span: exact).
        let r = Regime {
            max_slope: f64::INFINITY,
            ..Regime::default()
        };
        let m = Monitor::new(
            &r,
            &FreeFreeModes::new(4.0, 0, crate::RootChoice::Paper),
            &g,
        );
        let v = m
            .check_beams(&[], &[0.06 * l, 0.0, 0.0], Instant::StaticEquilibrium)
            .unwrap();
        assert_eq!(v.check, Check::Deflection(Beam::Guideway));
        assert!((v.value - 0.06).abs() < 1e-12, "{}", v.value);
        assert_eq!(v.x, Some(l / 2.0));
        let text = v.to_string();
        assert!(
            text.contains("guideway deflection |w| = 0.4800 m = 0.06000 l_g exceeds regime.max_deflection_ratio = 0.05 (1.200x the limit) at x = 4.000 m in the static equilibrium"),
            "{text}"
        );
    }

    /// The default slope and deflection limits against the exact elastica of a cantilever of
    /// length 1 with a vertical end load `P` (`theta'(s) = (P / EI) (x_tip - x(s))` along the
    /// arc length, clamped at `s = 0`; RK4 along the arc, 20 000 steps, with a fixed-point iteration on the
    /// tip's axial position): at the load whose linear tip slope `P L^2 / (2 EI)` is the slope
    /// limit 0.15 rad, the linear tip deflection `P L^3 / (3 EI)` = 0.1 L exceeds the
    /// elastica's by 1.02 % (measured), inside the regime's 3.5 % target (module docs). The
    /// classical table of Bisshopp & Drucker (1945) gives 0.3017 against 0.3333 at
    /// `P L^2 / EI = 1`, the same error scaling with the load squared (10.5 % x 0.09 = 0.95 %).
    #[test]
    fn elastica_error_at_the_limits() {
        let slope = Regime::default().max_slope;
        let k = 2.0 * slope; // P L^2 / EI, L = 1
                             // Along the arc length s from the root: theta' = M / EI = k (x_tip - x(s)), the moment
                             // of the vertical tip load about the point (x, y); x' = cos(theta), y' = sin(theta);
                             // theta(0) = x(0) = y(0) = 0. Returns (x, y) at s = 1 for an assumed tip position.
        let deflect = |x_tip: f64| -> (f64, f64) {
            let n = 20_000;
            let h = 1.0 / n as f64;
            let f = |st: [f64; 3]| [k * (x_tip - st[1]), st[0].cos(), st[0].sin()];
            let mut st = [0.0, 0.0, 0.0];
            for _ in 0..n {
                let a = f(st);
                let b = f(std::array::from_fn(|i| st[i] + 0.5 * h * a[i]));
                let c = f(std::array::from_fn(|i| st[i] + 0.5 * h * b[i]));
                let d = f(std::array::from_fn(|i| st[i] + h * c[i]));
                for i in 0..3 {
                    st[i] += h / 6.0 * (a[i] + 2.0 * b[i] + 2.0 * c[i] + d[i]);
                }
            }
            (st[1], st[2])
        };
        // Fixed point on the tip's axial position.
        let mut x_tip = 1.0;
        for _ in 0..60 {
            x_tip = deflect(x_tip).0;
        }
        let (_, y_tip) = deflect(x_tip);
        let linear = k / 3.0;
        let err = (linear - y_tip) / y_tip;
        println!(
            "linear {linear}, elastica {y_tip}: linear theory {:.3} % high",
            100.0 * err
        );
        assert!(
            err > 0.0 && err < 0.035,
            "linear {linear} vs elastica {y_tip}: {err}"
        );
        // And the deflection limit is the linear deflection at which a simply supported beam
        // under a central load reaches the slope limit at its supports (module docs).
        assert!((Regime::default().max_deflection_ratio - slope / 3.0).abs() < 1e-15);
    }
}
