//! What `sweep check` says the user did not: the resolved design of the study (the vehicle's
//! mass, pitch inertia and centre of gravity, the guideway's mass, the thrust-to-weight ratio,
//! the take-off speed the axial kinematics give, each as a range over the valid points when
//! an axis varies it), the Table 1 defaults the study leaves in place, and warnings for a
//! design far from a launcher's (exit 0: advice, not an error).

use tipoff::{Kinematics, Params};
use tipoff_study::parameters;
use tipoff_study::text::num;
use tipoff_study::Plan;

/// The smallest and largest thrust-to-weight ratio (peak thrust over `m_v g`) a launch is
/// not warned about. The paper's vehicle has 70 kN / (1600 kg x 9.81 m/s^2) = 4.46; hobby and
/// sounding-rocket practice asks for about 5 at rail exit (the NAR's 5:1 rule of thumb), some
/// accept 3. Below 1.5 the vehicle climbs a vertical rail at under 0.5 g and leaves it slowly
/// (long on the rail, a low take-off speed); above 50 it launches at over 50 g, beyond any
/// crewed, payload or hobby launcher -- the case, the 1,600 kg vehicle's motors on an
/// 80 kg rocket, gives about 100. Either way the motor is probably not this vehicle's.
pub const THRUST_TO_WEIGHT: (f64, f64) = (1.5, 50.0);

/// A guideway heavier than this many vehicles is warned about: Table 1's is 0.75 of its
/// vehicle (1200 kg under 1600 kg) and the paper's mass-ratio study spans m_g = 0.1 to 10
/// vehicles (M_r = 0.1 to 10); ten is its heavy end, beyond which the rail is a building.
pub const GUIDEWAY_VEHICLES: f64 = 10.0;

/// The Table 1 keys a design is made of (the physical ones: not the integrator, the regime or
/// the model options), whose defaults `sweep check` lists when a study does not set them.
const DESIGN_KEYS: [&str; 15] = [
    "l_v",
    "rho_v_a_v",
    "e_v_i_v",
    "xi_v",
    "d",
    "r1_d",
    "l_g",
    "rho_g_a_g",
    "e_g_i_g",
    "xi_g",
    "theta_e",
    "zeta_r",
    "g",
    "t_b",
    "p_max",
];

/// The smallest and largest of `f` over the valid points, or over the first point if none is
/// valid.
fn range(plan: &Plan, f: impl Fn(&Params) -> f64) -> (f64, f64) {
    let mut valid = plan
        .points
        .iter()
        .filter(|p| p.invalid.is_none())
        .peekable();
    let values: Vec<f64> = match valid.peek() {
        Some(_) => valid.map(|p| f(&p.params)).collect(),
        None => vec![f(&plan.points[0].params)],
    };
    values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
            (lo.min(x), hi.max(x))
        })
}

/// `80 kg`, or `40 to 80 kg` over the plan.
fn span((lo, hi): (f64, f64), unit: &str) -> String {
    if lo == hi {
        format!("{} {unit}", short(lo))
    } else {
        format!("{} to {} {unit}", short(lo), short(hi))
    }
}

/// A number to 4 significant digits, for people (the table keeps every digit).
fn short(x: f64) -> String {
    match format!("{x:.3e}").parse::<f64>() {
        Ok(y) if y.abs() >= 1e5 => format!("{y:e}"),
        Ok(y) => num(y),
        Err(_) => num(x),
    }
}

/// The peak thrust of a parameter set (the curve's or the ramp's plateau, times the scale), N.
fn peak_thrust(p: &Params) -> f64 {
    let peak = match &p.thrust_curve {
        Some(c) => c.points.iter().map(|q| q[1]).fold(0.0, f64::max),
        None => p.p_max,
    };
    peak * p.thrust_scale
}

/// Thrust-to-weight: peak thrust over `m_v g`.
fn thrust_to_weight(p: &Params) -> f64 {
    peak_thrust(p) / (p.m_v() * p.g)
}

/// The take-off speed `zeta'(t_R)` the axial kinematics give (no launch), m/s.
fn takeoff_speed(p: &Params) -> f64 {
    let kin = Kinematics::new(p);
    kin.zeta(kin.t_r()).1
}

/// The resolved-design lines of `sweep check`: `(key, value)` pairs.
pub fn lines(plan: &Plan) -> Vec<(&'static str, String)> {
    let b = &plan.base;
    let mut out = Vec::new();
    out.push((
        "vehicle",
        format!(
            "m_v = {} ({} m x {} kg/m), J = {}{}, CG {} from the tail (d_r + r1_d), e_v_i_v = {}",
            span(range(plan, Params::m_v), "kg"),
            short(b.l_v),
            short(b.rho_v_a_v),
            span(range(plan, Params::j), "kg m^2"),
            if b.j.is_none() {
                " (m_v l_v^2 / 12)"
            } else {
                ""
            },
            span(range(plan, |p| p.d_r() + p.r1_d), "m"),
            span(range(plan, |p| p.e_v_i_v), "N m^2"),
        ),
    ));
    out.push((
        "guideway",
        format!(
            "m_g = {} (rho_g_a_g x l_g), {} vehicles; e_g_i_g = {}",
            span(range(plan, Params::m_g), "kg"),
            span(range(plan, |p| p.m_g() / p.m_v()), "").trim_end(),
            span(range(plan, |p| p.e_g_i_g), "N m^2"),
        ),
    ));
    let thrust = match &b.thrust_curve {
        Some(c) => format!(
            "a thrust curve, {} points, peak {} N",
            c.points.len(),
            short(peak_thrust(b) / b.thrust_scale)
        ),
        None => format!(
            "the ramp to p_max = {} in t_b = {} s",
            span(range(plan, |p| p.p_max), "N"),
            short(b.t_b)
        ),
    };
    out.push((
        "thrust",
        format!(
            "{thrust}; thrust-to-weight (peak / (m_v g)) {}",
            span(range(plan, thrust_to_weight), "").trim_end()
        ),
    ));
    out.push((
        "take-off",
        format!(
            "speed zeta'(t_R) {} over the valid points (the axial kinematics, no launch)",
            span(range(plan, takeoff_speed), "m/s")
        ),
    ));
    out.push(("defaults", defaults_text(plan)));
    out.extend(warnings(plan).into_iter().map(|w| ("warning", w)));
    out
}

/// The Table 1 values of [`DESIGN_KEYS`] that nothing in the study sets (not `[base]`, an
/// axis or an uncertain quantity; the ramp's with a thrust curve are not used, so not listed).
fn defaults_text(plan: &Plan) -> String {
    let set = |k: &str| {
        plan.base_fields.iter().any(|f| f == k)
            || plan.axis_setting(k).is_some()
            || plan.sampling.as_ref().is_some_and(|sm| {
                sm.uncertain
                    .iter()
                    .any(|u| tipoff_study::alternatives::field_of(&u.param) == k)
            })
            || (["t_b", "p_max"].contains(&k) && plan.base.thrust_curve.is_some())
    };
    let unset: Vec<String> = DESIGN_KEYS
        .iter()
        .filter(|k| !set(k))
        .map(|k| {
            let p = parameters::find(k).expect("a reference key");
            let unit = if p.unit == "-" { "" } else { p.unit };
            format!("{k} = {} {unit}", p.default_text())
                .trim_end()
                .to_string()
        })
        .collect();
    match unset.is_empty() {
        true => "every design parameter is set by the study".into(),
        false => format!(
            "Table 1's, not set by this study: {} (docs/PARAMETERS.md)",
            unset.join(", ")
        ),
    }
}

/// The warnings: a thrust-to-weight outside [`THRUST_TO_WEIGHT`] (with a thrust curve: the
/// vehicle mass the curve would suit), a guideway heavier than [`GUIDEWAY_VEHICLES`] vehicles.
fn warnings(plan: &Plan) -> Vec<String> {
    let mut out = Vec::new();
    let (lo, hi) = range(plan, thrust_to_weight);
    let (min_tw, max_tw) = THRUST_TO_WEIGHT;
    if lo < min_tw || hi > max_tw {
        let b = &plan.base;
        let what = match &b.thrust_curve {
            Some(_) => "the motor curve's peak",
            None => "p_max",
        };
        let peak = peak_thrust(b);
        out.push(format!(
            "thrust-to-weight {} is far from a launcher's ({} to {}): {what} = {} N suits a vehicle of {} to {} kg, not m_v = {} kg{}",
            span((lo, hi), "").trim_end(),
            num(min_tw),
            num(max_tw),
            short(peak),
            short(peak / (max_tw * b.g)),
            short(peak / (min_tw * b.g)),
            short(b.m_v()),
            match (&b.thrust_curve, plan.base_fields.iter().any(|f| f == "p_max")) {
                (None, false) => " (p_max is Table 1's default, sized for its 1600 kg vehicle: set p_max or a thrust_curve)",
                (Some(_), _) => " (check the motor file, or thrust_scale)",
                _ => "",
            }
        ));
    }
    let (_, heavy) = range(plan, |p| p.m_g() / p.m_v());
    if heavy > GUIDEWAY_VEHICLES {
        let defaults = !plan.base_fields.iter().any(|f| f == "rho_g_a_g")
            && plan.axis_setting("rho_g_a_g").is_none();
        out.push(format!(
            "the guideway weighs up to {} vehicles (m_g = {}, more than {}){}",
            short(heavy),
            span(range(plan, Params::m_g), "kg"),
            num(GUIDEWAY_VEHICLES),
            if defaults {
                ": rho_g_a_g = 150 kg/m is Table 1's default, set the rail's mass per length"
            } else {
                ""
            }
        ));
    }
    out
}
