//! The take-off quantities a sweep can tabulate, and their extraction from a
//! [`tipoff::Summary`].
//!
//! Every point record in `points.jsonl` carries all of them; the study's `[outputs]` table
//! selects which go into `table.csv`/`table.json` and which get contour matrices.

use serde_json::{Map, Value as Json};
use tipoff::{Params, Summary};

/// One tabulated quantity.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Output {
    /// Column name.
    pub name: &'static str,
    /// Unit (`-` for dimensionless, empty for flags).
    pub unit: &'static str,
    /// What it is.
    pub description: &'static str,
    /// Whether the value is a flag (true/false) rather than a number.
    pub flag: bool,
}

const fn quantity(name: &'static str, unit: &'static str, description: &'static str) -> Output {
    Output {
        name,
        unit,
        description,
        flag: false,
    }
}

/// Every quantity, in record order.
pub const CATALOG: &[Output] = &[
    quantity("t_f", "s", "end of the two-shoe phase t_F"),
    quantity("t_r", "s", "take-off time t_R (rear shoe leaves)"),
    quantity("theta_deg", "deg", "pitch angle at t_R, vehicle formulation (Eq. 2.27)"),
    quantity("theta_dot_deg", "deg/s", "pitch rate at t_R, Eq. 2.28 as printed"),
    quantity("theta_dot_plain_deg", "deg/s", "pitch rate at t_R, plain time derivative of Eq. 2.27"),
    quantity("theta_r_deg", "deg", "rigid-body pitch theta_r at t_R"),
    quantity("theta_r_dot_deg", "deg/s", "rigid-body pitch rate at t_R"),
    quantity("theta_t_f_deg", "deg", "pitch angle at t_F, vehicle formulation (Eq. 2.27)"),
    quantity("theta_dot_t_f_deg", "deg/s", "pitch rate at t_F, Eq. 2.28"),
    quantity(
        "theta_guideway_t_f_deg",
        "deg",
        "pitch angle at t_F, guideway formulation (chord of the guideway between the shoes; undefined in tip-off, so taken at t_F)",
    ),
    quantity("theta_guideway_dot_t_f_deg", "deg/s", "rate of the guideway-formulation pitch angle at t_F"),
    quantity("speed_t_f", "m/s", "axial speed zeta' at t_F"),
    quantity("speed_t_r", "m/s", "axial speed zeta' at t_R (take-off speed)"),
    quantity("w_cg_t_r", "m", "transverse displacement of the centre of gravity at t_R (Eq. 2.25)"),
    quantity("w_cg_dot_t_r", "m/s", "transverse velocity of the centre of gravity at t_R (Eq. 2.26)"),
    quantity("min_lambda_1", "N", "smallest rear-shoe force (negative: the contact pulled)"),
    quantity("max_lambda_1", "N", "largest rear-shoe force"),
    quantity("min_lambda_2", "N", "smallest front-shoe force over the two-shoe phase"),
    quantity("max_lambda_2", "N", "largest front-shoe force over the two-shoe phase"),
    Output {
        name: "contact_pulled",
        unit: "",
        description: "a shoe force went negative: the rigid contact pulled, where a real shoe would lift off",
        flag: true,
    },
    quantity("max_abs_theta_deg", "deg", "largest |pitch angle| over the launch"),
    quantity("t_max_abs_theta", "s", "time of the largest |pitch angle|"),
    quantity("max_drift", "m", "largest constraint residual max(|G_1|, |G_2|)"),
    quantity("steps", "-", "accepted integrator steps, both phases"),
    quantity("error_test_failures", "-", "rejected steps, both phases"),
    quantity("newton_iterations", "-", "Newton iterations, both phases"),
    quantity("newton_failures", "-", "Newton convergence failures, both phases"),
    quantity("linear_setups", "-", "Jacobian/LU set-ups, both phases"),
    quantity("rhs_evals", "-", "right-hand-side evaluations, both phases"),
    // The take-off state in the world (`takeoff.json` and crate::takeoff): the CG in
    // east-north-up, origin at the guideway's lower support, the rail at theta_e towards
    // `heading`.
    quantity("x_enu_t_r", "m", "CG east of the guideway's lower support at t_R"),
    quantity("y_enu_t_r", "m", "CG north of the guideway's lower support at t_R"),
    quantity("z_enu_t_r", "m", "CG height above the guideway's lower support at t_R"),
    quantity("vx_enu_t_r", "m/s", "CG velocity east at t_R"),
    quantity("vy_enu_t_r", "m/s", "CG velocity north at t_R"),
    quantity("vz_enu_t_r", "m/s", "CG velocity up at t_R"),
    quantity("cg_speed_t_r", "m/s", "CG speed at t_R (axial and transverse motion, rigid-body rotation about the rear shoe)"),
    quantity("attitude_deg_t_r", "deg", "rigid-body attitude above the horizontal at t_R: theta_e + theta_r (RocketPy's inclination of the body axis)"),
    // Resting shoes (`tipoff::ContactLog`): all zero (t_first_lift_off empty) for
    // captive shoes and for resting shoes that never lift.
    quantity("lift_offs", "-", "lift-offs of resting shoes (a shoe force reaching zero)"),
    quantity("impacts", "-", "impacts and closures of resting shoes on the guideway"),
    quantity("t_first_lift_off", "s", "time of the first lift-off (empty: none)"),
    quantity("max_gap", "m", "largest gap between a lifted shoe and the guideway (0: none lifted)"),
    quantity("max_impact_impulse", "N s", "largest impact impulse of a resting shoe (0: none)"),
    quantity("time_off_rear", "s", "time the rear shoe spent off the guideway's surface before t_R"),
    quantity("time_off_front", "s", "time the front shoe spent off the guideway's surface before t_F"),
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

/// All quantities of the summary of a launch with parameters `p`, in catalog order
/// (non-finite numbers become `null`).
pub fn extract(p: &Params, s: &Summary) -> Map<String, Json> {
    let st = s.stats();
    let (a, b) = (&s.at_t_f, &s.at_t_r);
    let sol = crate::takeoff::initial_solution(p, b);
    let speed = (sol[4] * sol[4] + sol[5] * sol[5] + sol[6] * sol[6]).sqrt();
    let c = &s.contact;
    let values: [Json; 44] = [
        f(s.t_f),
        f(s.t_r),
        f(b.theta.to_degrees()),
        f(b.theta_dot.to_degrees()),
        f(b.theta_dot_plain.to_degrees()),
        f(b.theta_r.to_degrees()),
        f(b.theta_r_dot.to_degrees()),
        f(a.theta.to_degrees()),
        f(a.theta_dot.to_degrees()),
        f(a.theta_guideway.to_degrees()),
        f(a.theta_guideway_dot.to_degrees()),
        f(a.zeta_dot),
        f(b.zeta_dot),
        f(b.w_cg),
        f(b.w_cg_dot),
        f(s.min_lambda_1.value),
        f(s.max_lambda_1.value),
        f(s.min_lambda_2.value),
        f(s.max_lambda_2.value),
        Json::Bool(s.contact_pulled()),
        f(s.max_abs_theta.value.to_degrees()),
        f(s.max_abs_theta.t),
        f(s.max_drift),
        Json::from(st.steps),
        Json::from(st.error_test_failures),
        Json::from(st.newton_iterations),
        Json::from(st.newton_failures),
        Json::from(st.linear_setups),
        Json::from(st.rhs_evals),
        f(sol[1]),
        f(sol[2]),
        f(sol[3]),
        f(sol[4]),
        f(sol[5]),
        f(sol[6]),
        f(speed),
        f((p.theta_e + b.theta_r).to_degrees()),
        Json::from(c.lift_offs),
        Json::from(c.impacts),
        f(c.t_first_lift_off.unwrap_or(f64::NAN)),
        f(c.max_gap.map_or(0.0, |g| g.value)),
        f(c.max_impact_impulse),
        f(c.time_off[0]),
        f(c.time_off[1]),
    ];
    debug_assert_eq!(values.len(), CATALOG.len());
    CATALOG
        .iter()
        .zip(values)
        .map(|(o, v)| (o.name.to_string(), v))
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
