//! The take-off quantities a sweep can tabulate, and their extraction from a
//! [`tipoff::Summary`].
//!
//! Every point record in `points.jsonl` carries all of them; the study's `[outputs]` table
//! selects which go into `table.csv`/`table.json` and which get contour matrices. A quantity
//! is either a field of the solver's own list ([`tipoff::fields::FIELDS`], angles converted to
//! degrees) or derived from the launch (integrator statistics, the take-off state in the
//! world, what resting shoes did).

use serde_json::{Map, Value as Json};
use tipoff::fields::{self as field, Field, Unit};
use tipoff::{Params, Stats, Summary};

/// One tabulated quantity.
#[derive(Clone, Copy, Debug)]
pub struct Output {
    /// Column name.
    pub name: &'static str,
    /// Unit (`-` for dimensionless, empty for flags).
    pub unit: &'static str,
    /// What it is.
    pub description: &'static str,
    /// Whether the value is a flag (true/false) rather than a number.
    pub flag: bool,
    /// Where the value comes from.
    pub source: Source,
}

impl PartialEq for Output {
    /// Quantities are equal when their names are (each name is in [`CATALOG`] once).
    fn eq(&self, other: &Self) -> bool {
        self.name == other.name
    }
}

/// Where a quantity's value comes from.
#[derive(Clone, Copy, Debug)]
pub enum Source {
    /// A field of the summary, in its SI unit, or in degrees (deg, deg/s) for an angle.
    Field(Field),
    /// Computed from the launch.
    Derived(fn(&Launch) -> Json),
}

/// What a derived quantity is computed from: one launch.
pub struct Launch<'a> {
    /// Its parameters.
    pub params: &'a Params,
    /// Its summary.
    pub summary: &'a Summary,
    /// The integrator statistics of both phases.
    pub stats: Stats,
    /// The take-off state in the world ([`crate::takeoff::initial_solution`]).
    pub world: [f64; 14],
}

/// The catalogue's unit of a field: degrees for angles, the SI symbol otherwise.
const fn unit_of(f: &Field) -> &'static str {
    match f.unit {
        Unit::Rad => "deg",
        Unit::RadPerS => "deg/s",
        u => u.symbol(),
    }
}

const fn summary(name: &'static str, f: Field, description: &'static str) -> Output {
    Output {
        name,
        unit: unit_of(&f),
        description,
        flag: false,
        source: Source::Field(f),
    }
}

const fn derived(
    name: &'static str,
    unit: &'static str,
    description: &'static str,
    get: fn(&Launch) -> Json,
) -> Output {
    Output {
        name,
        unit,
        description,
        flag: false,
        source: Source::Derived(get),
    }
}

/// Every quantity, in record order.
pub const CATALOG: &[Output] = &[
    summary("t_f", field::T_F, "end of the two-shoe phase t_F"),
    summary("t_r", field::T_R, "take-off time t_R (rear shoe leaves)"),
    summary("theta_deg", field::THETA_T_R, "pitch angle at t_R, vehicle formulation (Eq. 2.27)"),
    summary("theta_dot_deg", field::THETA_DOT_T_R, "pitch rate at t_R, Eq. 2.28 as printed"),
    summary("theta_dot_plain_deg", field::THETA_DOT_PLAIN_T_R, "pitch rate at t_R, plain time derivative of Eq. 2.27"),
    summary("theta_r_deg", field::THETA_R_T_R, "rigid-body pitch theta_r at t_R"),
    summary("theta_r_dot_deg", field::THETA_R_DOT_T_R, "rigid-body pitch rate at t_R"),
    summary("theta_t_f_deg", field::THETA_T_F, "pitch angle at t_F, vehicle formulation (Eq. 2.27)"),
    summary("theta_dot_t_f_deg", field::THETA_DOT_T_F, "pitch rate at t_F, Eq. 2.28"),
    summary(
        "theta_guideway_t_f_deg",
        field::THETA_GUIDEWAY_T_F,
        "pitch angle at t_F, guideway formulation (chord of the guideway between the shoes; undefined in tip-off, so taken at t_F)",
    ),
    summary("theta_guideway_dot_t_f_deg", field::THETA_GUIDEWAY_DOT_T_F, "rate of the guideway-formulation pitch angle at t_F"),
    summary("speed_t_f", field::ZETA_DOT_T_F, "axial speed zeta' at t_F"),
    summary("speed_t_r", field::ZETA_DOT_T_R, "axial speed zeta' at t_R (take-off speed)"),
    summary("w_cg_t_r", field::W_CG_T_R, "transverse displacement of the centre of gravity at t_R (Eq. 2.25)"),
    summary("w_cg_dot_t_r", field::W_CG_DOT_T_R, "transverse velocity of the centre of gravity at t_R (Eq. 2.26)"),
    summary("min_lambda_1", field::MIN_LAMBDA_1, "smallest rear-shoe force (negative: the contact pulled)"),
    summary("max_lambda_1", field::MAX_LAMBDA_1, "largest rear-shoe force"),
    summary("min_lambda_2", field::MIN_LAMBDA_2, "smallest front-shoe force over the two-shoe phase"),
    summary("max_lambda_2", field::MAX_LAMBDA_2, "largest front-shoe force over the two-shoe phase"),
    Output {
        name: "contact_pulled",
        unit: "",
        description: "a shoe force went negative: the rigid contact pulled, where a real shoe would lift off",
        flag: true,
        source: Source::Derived(|l| Json::Bool(l.summary.contact_pulled())),
    },
    summary("max_abs_theta_deg", field::MAX_ABS_THETA, "largest |pitch angle| over the launch"),
    derived("t_max_abs_theta", "s", "time of the largest |pitch angle|", |l| f(l.summary.max_abs_theta.t)),
    summary("max_drift", field::MAX_DRIFT, "largest constraint residual max(|G_1|, |G_2|)"),
    derived("steps", "-", "accepted integrator steps, both phases", |l| Json::from(l.stats.steps)),
    derived("error_test_failures", "-", "rejected steps, both phases", |l| Json::from(l.stats.error_test_failures)),
    derived("newton_iterations", "-", "Newton iterations, both phases", |l| Json::from(l.stats.newton_iterations)),
    derived("newton_failures", "-", "Newton convergence failures, both phases", |l| Json::from(l.stats.newton_failures)),
    derived("linear_setups", "-", "Jacobian/LU set-ups, both phases", |l| Json::from(l.stats.linear_setups)),
    derived("rhs_evals", "-", "right-hand-side evaluations, both phases", |l| Json::from(l.stats.rhs_evals)),
    // The take-off state in the world (`takeoff.json` and crate::takeoff): the CG in
    // east-north-up, origin at the guideway's lower support, the rail at theta_e towards
    // `heading`.
    derived("x_enu_t_r", "m", "CG east of the guideway's lower support at t_R", |l| f(l.world[1])),
    derived("y_enu_t_r", "m", "CG north of the guideway's lower support at t_R", |l| f(l.world[2])),
    derived("z_enu_t_r", "m", "CG height above the guideway's lower support at t_R", |l| f(l.world[3])),
    derived("vx_enu_t_r", "m/s", "CG velocity east at t_R", |l| f(l.world[4])),
    derived("vy_enu_t_r", "m/s", "CG velocity north at t_R", |l| f(l.world[5])),
    derived("vz_enu_t_r", "m/s", "CG velocity up at t_R", |l| f(l.world[6])),
    derived(
        "cg_speed_t_r",
        "m/s",
        "CG speed at t_R (axial and transverse motion, rigid-body rotation about the rear shoe)",
        |l| {
            let v = &l.world[4..7];
            f((v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt())
        },
    ),
    derived(
        "attitude_deg_t_r",
        "deg",
        "rigid-body attitude above the horizontal at t_R: theta_e + theta_r (RocketPy's inclination of the body axis)",
        |l| f((l.params.theta_e + l.summary.at_t_r.theta_r).to_degrees()),
    ),
    // Resting shoes (`tipoff::ContactLog`): all zero (t_first_lift_off empty) for
    // captive shoes and for resting shoes that never lift.
    derived("lift_offs", "-", "lift-offs of resting shoes (a shoe force reaching zero)", |l| Json::from(l.summary.contact.lift_offs)),
    derived("impacts", "-", "impacts and closures of resting shoes on the guideway", |l| Json::from(l.summary.contact.impacts)),
    derived("t_first_lift_off", "s", "time of the first lift-off (empty: none)", |l| {
        f(l.summary.contact.t_first_lift_off.unwrap_or(f64::NAN))
    }),
    derived("max_gap", "m", "largest gap between a lifted shoe and the guideway (0: none lifted)", |l| {
        f(l.summary.contact.max_gap.map_or(0.0, |g| g.value))
    }),
    derived("max_impact_impulse", "N s", "largest impact impulse of a resting shoe (0: none)", |l| {
        f(l.summary.contact.max_impact_impulse)
    }),
    derived("time_off_rear", "s", "time the rear shoe spent off the guideway's surface before t_R", |l| {
        f(l.summary.contact.time_off[0])
    }),
    derived("time_off_front", "s", "time the front shoe spent off the guideway's surface before t_F", |l| {
        f(l.summary.contact.time_off[1])
    }),
    // The wind at the rail (`tipoff::WindSummary`, docs/MODEL.md "Wind at the rail"): empty
    // without aerodynamics (`aero`); the yaw plane's values 0 without a crosswind.
    derived("psi_deg", "deg", "yaw angle at t_R (Eq. 2.27 in the yaw plane; to the right of the heading positive)", |l| {
        wind(l, |w| w.psi.to_degrees())
    }),
    derived("psi_dot_deg", "deg/s", "yaw rate at t_R (Eq. 2.28 in the yaw plane)", |l| {
        wind(l, |w| w.psi_dot.to_degrees())
    }),
    derived("max_abs_psi_deg", "deg", "largest |yaw angle| over the launch", |l| {
        wind(l, |w| w.max_abs_psi.value.to_degrees())
    }),
    derived("aoa_t_r_deg", "deg", "total angle of attack at t_R (the axis to the relative wind)", |l| {
        wind(l, |w| w.aoa().to_degrees())
    }),
    derived("aoa_pitch_t_r_deg", "deg", "angle of attack at t_R in the pitch plane", |l| {
        wind(l, |w| w.aoa_pitch().to_degrees())
    }),
    derived("aoa_yaw_t_r_deg", "deg", "angle of attack at t_R in the yaw plane", |l| {
        wind(l, |w| w.aoa_yaw().to_degrees())
    }),
    derived("airspeed_t_r", "m/s", "axial airspeed at t_R, zeta' minus the wind along the rail", |l| {
        wind(l, |w| w.airspeed)
    }),
    derived("normal_force_pitch_t_r", "N", "aerodynamic normal force at t_R in the pitch plane (away from the guideway positive)", |l| {
        wind(l, |w| w.normal_force_pitch)
    }),
    derived("normal_force_yaw_t_r", "N", "aerodynamic normal force at t_R in the yaw plane (to the right positive)", |l| {
        wind(l, |w| w.normal_force_yaw)
    }),
    derived("min_lateral_1", "N", "smallest lateral force of the rear shoe (yaw plane; to the right positive)", |l| {
        wind(l, |w| w.min_lateral_1.value)
    }),
    derived("max_lateral_1", "N", "largest lateral force of the rear shoe (yaw plane)", |l| {
        wind(l, |w| w.max_lateral_1.value)
    }),
    derived("min_lateral_2", "N", "smallest lateral force of the front shoe over the two-shoe phase (yaw plane)", |l| {
        wind(l, |w| w.min_lateral_2.value)
    }),
    derived("max_lateral_2", "N", "largest lateral force of the front shoe over the two-shoe phase (yaw plane)", |l| {
        wind(l, |w| w.max_lateral_2.value)
    }),
];

/// A wind quantity of the launch (`null` without aerodynamics).
fn wind(l: &Launch, get: fn(&tipoff::WindSummary) -> f64) -> Json {
    l.summary.wind.as_ref().map_or(Json::Null, |w| f(get(w)))
}

/// The summary fields no catalogue quantity tabulates, and why: the record keeps the
/// take-off values and the t_F pitch; the rest is in a launch's history (`sweep launch`).
pub const NOT_TABULATED: &[(Field, &str)] = &[
    (field::THETA_DOT_PLAIN_T_F, "t_F: the history has it"),
    (field::THETA_R_T_F, "t_F: the history has it"),
    (field::THETA_R_DOT_T_F, "t_F: the history has it"),
    (field::W_CG_T_F, "t_F: the history has it"),
    (field::W_CG_DOT_T_F, "t_F: the history has it"),
    (field::LAMBDA_1_T_F, "t_F: the history has it"),
    (field::LAMBDA_2_T_F, "t_F: the history has it"),
    (
        field::LAMBDA_1_T_R,
        "the shoe forces' extrema are tabulated",
    ),
    (field::LAMBDA_2_T_R, "zero: the front shoe has left at t_F"),
];

/// The default selection of `[outputs] columns`.
pub const DEFAULT_COLUMNS: &[&str] = &[
    "t_f",
    "t_r",
    "theta_deg",
    "theta_dot_deg",
    "theta_dot_plain_deg",
    "theta_guideway_t_f_deg",
    "theta_guideway_dot_t_f_deg",
    "speed_t_r",
    "w_cg_t_r",
    "min_lambda_1",
    "min_lambda_2",
    "max_abs_theta_deg",
    "contact_pulled",
    "steps",
];

/// Look a quantity up by name.
pub fn find(name: &str) -> Option<&'static Output> {
    CATALOG.iter().find(|o| o.name == name)
}

/// A number of the record ([`crate::cell::number`]: `null` when not finite).
fn f(v: f64) -> Json {
    crate::cell::number(v)
}

impl Output {
    /// This quantity's value in a launch.
    pub fn value(&self, launch: &Launch) -> Json {
        match self.source {
            Source::Field(fd) if fd.unit.is_angular() => f(fd.of(launch.summary).to_degrees()),
            Source::Field(fd) => f(fd.of(launch.summary)),
            Source::Derived(get) => get(launch),
        }
    }
}

/// All quantities of the summary of a launch with parameters `p`, in catalog order
/// (non-finite numbers become `null`).
pub fn extract(p: &Params, s: &Summary) -> Map<String, Json> {
    let launch = Launch {
        params: p,
        summary: s,
        stats: s.stats(),
        world: crate::takeoff::initial_solution(p, s),
    };
    CATALOG
        .iter()
        .map(|o| (o.name.to_string(), o.value(&launch)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn catalog_names_unique_and_defaults_known() {
        for (i, o) in CATALOG.iter().enumerate() {
            assert!(CATALOG[..i].iter().all(|p| p.name != o.name), "{}", o.name);
        }
        for n in DEFAULT_COLUMNS {
            assert!(find(n).is_some(), "{n}");
        }
    }

    /// The solver's list is the one home of the summary fields: each is tabulated by exactly
    /// one quantity or listed, with its reason, as not tabulated.
    #[test]
    fn every_summary_field_is_tabulated_once_or_said_not_to_be() {
        for fd in tipoff::fields::FIELDS {
            let uses = CATALOG
                .iter()
                .filter(|o| matches!(o.source, Source::Field(g) if g == fd))
                .count();
            let skipped = NOT_TABULATED.iter().any(|(g, _)| *g == fd);
            assert_eq!(
                (uses, skipped),
                if skipped { (0, true) } else { (1, false) },
                "{}: tabulated {uses} times, listed as not tabulated: {skipped}",
                fd.name
            );
        }
    }

    #[test]
    fn extracts_every_quantity() {
        let p = tipoff::Params::default().with_model(tipoff::Model::YaoZhang, tipoff::Rigid::True);
        let s = tipoff::takeoff(&p).unwrap();
        let m = extract(&p, &s);
        assert_eq!(m.len(), CATALOG.len());
        assert_eq!(m["theta_deg"], f(s.theta_deg()));
        assert_eq!(m["theta_dot_deg"], f(s.theta_dot_deg()));
        assert_eq!(m["t_r"], f(s.t_r));
        assert_eq!(m["steps"], Json::from(s.stats().steps));
    }

    /// The take-off state in ENU against the guideway frame by hand: heading 0 (north), so the
    /// CG has no east component; its distance from the lower support and its speed are the
    /// guideway frame's (a rotation keeps lengths); the attitude is theta_e + theta_r.
    #[test]
    fn the_take_off_state_in_enu_is_the_guideway_state_rotated() {
        let p = tipoff::Params::default().with_model(tipoff::Model::YaoZhang, tipoff::Rigid::True);
        let s = tipoff::takeoff(&p).unwrap();
        let m = extract(&p, &s);
        let g = |k: &str| m[k].as_f64().unwrap();
        let b = &s.at_t_r;
        let (sn, cs) = b.theta_r.sin_cos();
        let (x, y) = (b.zeta + p.r1_d * cs, b.w_cg);
        let (vx, vy) = (b.zeta_dot - p.r1_d * sn * b.theta_r_dot, b.w_cg_dot);
        assert!(
            g("x_enu_t_r").abs() < 1e-12 && g("vx_enu_t_r").abs() < 1e-12,
            "{m:?}"
        );
        let r = (g("y_enu_t_r").powi(2) + g("z_enu_t_r").powi(2)).sqrt();
        let tol = |v: f64| 1e-12 * v.abs().max(1.0);
        assert!((r - (x * x + y * y).sqrt()).abs() < tol(r), "{r}");
        let v = (vx * vx + vy * vy).sqrt();
        assert!(
            (g("cg_speed_t_r") - v).abs() < tol(v),
            "{} vs {v}",
            g("cg_speed_t_r")
        );
        // Up the rail: z = x sin(theta_e) + y cos(theta_e).
        let z = x * p.theta_e.sin() + y * p.theta_e.cos();
        assert!(
            (g("z_enu_t_r") - z).abs() < tol(z),
            "{} vs {z}",
            g("z_enu_t_r")
        );
        let att = (p.theta_e + b.theta_r).to_degrees();
        assert!(
            (g("attitude_deg_t_r") - att).abs() < 1e-12,
            "{}",
            g("attitude_deg_t_r")
        );
    }
}
