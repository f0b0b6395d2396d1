//! The parameter reference: every key a study's `[base]`, an axis, a set, an `[[uncertain]]`
//! quantity, an optimization variable, a `sweep launch` parameter file and the Python
//! `Params(...)` accept, with its meaning, unit, default, rule and the paper's symbol.
//!
//! One table, [`PARAMETERS`]; the defaults are not written in it but read from
//! `Params::default()` (through the engine's JSON form of it), so they cannot drift, and the
//! tests check that the table lists exactly the keys the engine accepts and that each unit is
//! the one the solver's own field docs give. `sweep params` prints it (`--json`, `--markdown`);
//! `docs/PARAMETERS.md` is [`markdown`], checked by a test (regenerate it with
//! `cargo run --release --bin sweep -- params --markdown > docs/PARAMETERS.md`).

use serde_json::{json, Value as Json};

use crate::alternatives;
use crate::overrides;
use crate::text::num;

/// One input key.
#[derive(Clone, Copy, Debug)]
pub struct Parameter {
    /// The key, dotted for the nested tables (`solver.rtol`, `regime.max_slope`).
    pub key: &'static str,
    /// The section of the reference it is listed in.
    pub group: &'static str,
    /// The paper's symbol (Chou, Cheng & Huang 2013), or empty.
    pub symbol: &'static str,
    /// Its unit (`-` dimensionless, empty for words and flags).
    pub unit: &'static str,
    /// What it is.
    pub meaning: &'static str,
    /// The rule a value must keep (checked before anything runs), or what it takes.
    pub rule: &'static str,
    /// The default where it is derived from other parameters (`Params::default()` leaves it
    /// unset); `None`: the default is `Params::default()`'s value.
    pub derived_default: Option<&'static str>,
}

/// The command that rewrites `docs/PARAMETERS.md`.
pub const REGENERATE: &str =
    "cargo run --release --bin sweep -- params --markdown > docs/PARAMETERS.md";

const VEHICLE: &str = "Vehicle";
const GUIDEWAY: &str = "Guideway";
const LAUNCH: &str = "Launch: inclination, start, thrust";
const SHOES: &str = "Shoes";
const WIND: &str = "Wind and aerodynamics (docs/MODEL.md, \"Wind at the rail\")";
const MODEL: &str = "Model options";
const SOLVER: &str = "Integrator (`solver.*`)";
const REGIME: &str = "Validity regime (`regime.*`, docs/REGIME.md)";

/// A row of [`PARAMETERS`] with the default read from `Params::default()`.
const fn p(
    key: &'static str,
    group: &'static str,
    symbol: &'static str,
    unit: &'static str,
    meaning: &'static str,
    rule: &'static str,
) -> Parameter {
    Parameter {
        key,
        group,
        symbol,
        unit,
        meaning,
        rule,
        derived_default: None,
    }
}

/// A row of [`PARAMETERS`] whose default is derived from other parameters.
const fn derived(
    key: &'static str,
    group: &'static str,
    symbol: &'static str,
    unit: &'static str,
    meaning: &'static str,
    rule: &'static str,
    default: &'static str,
) -> Parameter {
    Parameter {
        key,
        group,
        symbol,
        unit,
        meaning,
        rule,
        derived_default: Some(default),
    }
}

/// Every input key, in the order of the reference.
#[rustfmt::skip]
pub const PARAMETERS: &[Parameter] = &[
    p("model", MODEL, "", "", "preset: one of the paper's models, applied before the table's other keys", "`elastic_elastic` (E.E., Case 3), `rigid_elastic` (R.E., Case 2), `rigid_rigid` (R.R., Case 1), `yao_zhang` (truly rigid bodies, full pivot term)"),
    p("rigid", MODEL, "", "", "preset: how the model's rigid bodies are represented (with `model` only)", "`pseudo` (EI = 1.2e15 N m^2, as the paper does it; default) or `true` (no elastic modes)"),
    p("l_v", VEHICLE, "L_v", "m", "vehicle length", "> 0"),
    p("rho_v_a_v", VEHICLE, "rho_v A_v", "kg/m", "vehicle mass per unit length (or give `m_v`)", "> 0"),
    p("m_v", VEHICLE, "m_v", "kg", "vehicle total mass, in place of `rho_v_a_v` (rho_v_a_v = m_v / l_v, with the point's own l_v: the mass stays as given when l_v varies)", "> 0; not with `rho_v_a_v` in the same table"),
    p("e_v_i_v", VEHICLE, "E_v I_v", "N m^2", "flexural rigidity of the vehicle", "> 0 (ignored with `rigid_vehicle`)"),
    p("xi_v", VEHICLE, "xi_v", "-", "modal damping ratio of the vehicle", "in [0, 1)"),
    p("d", VEHICLE, "d", "m", "distance between the shoes", "0 < d <= l_v"),
    p("r1_d", VEHICLE, "r_1 d", "m", "distance from the rear shoe to the centre of gravity (`[couplings] r1_d = \"follows_d\"` keeps r1_d / d as d varies)", "0 <= r1_d <= d"),
    derived("d_r", VEHICLE, "d_R", "m", "distance from the vehicle's rear end to the rear shoe", "d_r >= 0 and d_r + d <= l_v (both shoes on the vehicle); not fixed in [base] while an axis varies d or l_v", "(l_v - d) / 2, the symmetric overhang"),
    derived("j", VEHICLE, "J", "kg m^2", "pitch moment of inertia of the vehicle about its centre of gravity", "> 0; not fixed in [base] while an axis varies rho_v_a_v or l_v", "m_v l_v^2 / 12, the uniform beam"),
    p("n_v", VEHICLE, "N_v", "-", "number of free-free vehicle modes", "integer, 1 to 200 (unless `rigid_vehicle`)"),
    p("rigid_vehicle", VEHICLE, "", "", "a truly rigid vehicle: no elastic modes (`n_v`, `e_v_i_v` ignored)", "true or false"),
    p("l_g", GUIDEWAY, "L_g", "m", "guideway length", "> 0; zeta_r + d < l_g (both shoes start on it)"),
    p("rho_g_a_g", GUIDEWAY, "rho_g A_g", "kg/m", "guideway mass per unit length (m_g = rho_g_a_g l_g; an axis `param = \"mass_ratio\"` sets it from M_r = m_v / m_g)", "> 0"),
    p("e_g_i_g", GUIDEWAY, "E_g I_g", "N m^2", "flexural rigidity of the guideway (an axis `param = \"rigidity_ratio\"` sets it from R_r = e_v_i_v / e_g_i_g)", "> 0 (ignored with `rigid_guideway`)"),
    p("xi_g", GUIDEWAY, "xi_g", "-", "modal damping ratio of the guideway", "in [0, 1)"),
    p("n_g", GUIDEWAY, "N_g", "-", "number of simply-supported guideway modes", "integer, 1 to 200 (unless `rigid_guideway`)"),
    p("rigid_guideway", GUIDEWAY, "", "", "a truly rigid guideway: no elastic modes (`n_g`, `e_g_i_g` ignored)", "true or false"),
    p("theta_e", LAUNCH, "theta_E", "rad", "inclination of the guideway above the horizontal (or give `theta_e_deg`)", "in [0, pi/2)"),
    p("theta_e_deg", LAUNCH, "theta_E", "deg", "the inclination in degrees, in place of `theta_e` (theta_e = theta_e_deg in radians)", "in [0, 90); not with `theta_e` in the same table"),
    p("heading", LAUNCH, "", "rad", "azimuth of the guideway's upward direction, clockwise from north; places the take-off state in east-north-up, not in the dynamics (or give `heading_deg`)", "in [0, 2 pi)"),
    p("heading_deg", LAUNCH, "", "deg", "the heading in degrees, in place of `heading`", "in [0, 360); not with `heading` in the same table"),
    p("zeta_r", LAUNCH, "zeta_R", "m", "initial distance from the guideway's lower end to the rear shoe", ">= 0; the vehicle must not slide off the lower end while the thrust builds up"),
    derived("zeta_f", LAUNCH, "zeta_F", "m", "initial distance from the front shoe to the guideway's upper end", "derived: a study refuses it; a parameter file may give it only equal to l_g - d - zeta_r", "l_g - d - zeta_r"),
    p("g", LAUNCH, "g", "m/s^2", "gravitational acceleration", ">= 0"),
    p("t_b", LAUNCH, "t_b", "s", "thrust build-up time of the paper's ramp (0 to p_max)", "> 0; not used with a thrust curve"),
    p("p_max", LAUNCH, "P_max", "N", "plateau thrust of the paper's ramp", "> m_v g sin(theta_e) (the vehicle leaves); not used with a thrust curve"),
    derived("thrust_curve", LAUNCH, "P(t)", "s, N", "a thrust curve in place of the ramp: a motor file (`.eng` RASP or `.csv`, relative to the TOML file) or `{ points = [[t, P], ...] }`", "at least 2 points from t = 0, times increasing, thrusts >= 0, a peak above m_v g sin(theta_e); not with t_b or p_max set", "none: the ramp t_b, p_max"),
    p("thrust_scale", LAUNCH, "", "-", "factor on the thrust (the curve's or the ramp's), for dispersion studies", "> 0"),
    p("thrust_offset", LAUNCH, "e", "m", "offset of the thrust line from the centre of gravity, positive on the guideway's side (a misalignment: moment P e on the rigid vehicle)", "finite"),
    p("rail_stop", LAUNCH, "", "", "hold the vehicle at zeta_r until the thrust exceeds m_v g sin(theta_e) (a launcher's detent), instead of letting it slide back", "true or false"),
    p("shoes", SHOES, "", "", "how the shoes hold the vehicle: one word for both, or `{ rear = ..., front = ... }`", "`captive` (two-sided, the paper's model) or `resting` (one-sided: lift-off, free motion, impact)"),
    p("restitution", SHOES, "e", "-", "Newton's coefficient of restitution of a resting shoe's impact (0 plastic)", "in [0, 1]"),
    p("wind_speed", WIND, "W", "m/s", "horizontal wind speed at the rail (uniform, steady); acts through `aero.*`, which it needs", ">= 0"),
    p("wind_from", WIND, "", "rad", "direction the wind blows from, clockwise from north (as weather reports give it); with `heading` it sets the head, tail and cross components (or give `wind_from_deg`)", "in [0, 2 pi)"),
    p("wind_from_deg", WIND, "", "deg", "the wind's direction in degrees, in place of `wind_from`", "in [0, 360); not with `wind_from` in the same table"),
    p("air_density", WIND, "rho", "kg/m^3", "density of the air", ">= 0"),
    derived("aero.ref_area", WIND, "S", "m^2", "reference area of the normal-force coefficient (usually the body's cross-section); `aero.*` together give the vehicle aerodynamics: the normal force at the centre of pressure in the pitch and the yaw plane", "> 0; all three aero.* or none", "none: no aerodynamics"),
    derived("aero.c_n_alpha", WIND, "C_N_alpha", "1/rad", "normal-force slope of the whole vehicle, referred to aero.ref_area (Barrowman's method gives it; a finned sounding rocket has about 8-12)", ">= 0; all three aero.* or none", "none: no aerodynamics"),
    derived("aero.cp_from_nose", WIND, "x_cp", "m", "centre of pressure, measured from the nose (behind the centre of gravity: statically stable)", "in [0, l_v]; all three aero.* or none", "none: no aerodynamics"),
    derived("e_g_i_g_lateral", WIND, "E_g I_g", "N m^2", "flexural rigidity of the guideway sideways (the yaw plane)", "> 0", "e_g_i_g"),
    p("roots", MODEL, "beta_j L_v", "", "free-free roots of the vehicle modes", "`paper` ((j + 1/2) pi, Eq. 2.10 as printed) or `exact` (cos cosh = 1)"),
    p("times", MODEL, "t_F, t_R", "", "switch-time convention (Eqs. 2.4-2.5)", "`paper` (as printed, reproduces 0.5136 / 0.6876 s) or `geometric` (the shoes reach the guideway end)"),
    p("vehicle_form", MODEL, "", "", "form of the vehicle's modal equation", "`galerkin` (Eq. 2.17a as printed) or `lagrangian`"),
    p("pivot", MODEL, "", "", "gravity/thrust term of the pitch equation (Eq. 2.15c)", "`printed` or `full` (-P r_1 d sin theta)"),
    p("output_dt", SOLVER, "", "s", "spacing of the output grid (the histories and the summary's extrema; not the integration, which is adaptive)", "> 0; at most 20 000 000 samples up to t_R"),
    p("solver.method", SOLVER, "", "", "time integrator (adaptive; `_fresh`: ours, a Newton matrix per stage; `rodas5p`: ours, Rosenbrock; else diffsol's)", "`bdf`, `tr_bdf2`, `esdirk34`, `esdirk436`, `esdirk547`, `esdirk436_fresh`, `esdirk547_fresh`, `rodas5p`"),
    p("solver.rtol", SOLVER, "", "-", "relative tolerance of the local error test", "in [1e-13, 1)"),
    p("solver.atol", SOLVER, "", "m, rad, m/s, rad/s", "absolute tolerance of the local error test, in state units", "> 0"),
    p("solver.max_steps", SOLVER, "", "-", "step budget per phase", "integer >= 1"),
    p("solver.baumgarte", SOLVER, "alpha", "1/s", "Baumgarte stabilisation rate of the shoe constraints (0 disables it)", ">= 0"),
    p("solver.damped_mode_horizon", SOLVER, "T", "s", "horizon over which a modal coordinate's error matters, for per-mode absolute tolerances (0: the same atol for every state)", ">= 0"),
    p("solver.max_events", SOLVER, "", "-", "largest number of contact events (lift-offs, impacts) of resting shoes", "integer"),
    p("solver.chatter_speed", SOLVER, "", "m/s", "impact speed below which a resting shoe's contact closes for good (chattering)", ">= 0"),
    p("regime.max_deflection_ratio", REGIME, "|w| / L", "-", "largest elastic deflection of either beam relative to its length", "> 0, or inf (check off)"),
    p("regime.max_slope", REGIME, "|dw/dx|", "rad", "largest elastic slope of either beam (or give `regime.max_slope_deg`)", "> 0, or inf (check off)"),
    p("regime.max_slope_deg", REGIME, "|dw/dx|", "deg", "the slope limit in degrees, in place of `regime.max_slope`", "> 0, or inf; not with `max_slope` in the same table"),
    p("regime.max_asin_argument", REGIME, "", "-", "largest argument of the arcsines of the pitch formulations (Eq. 2.27, the guideway chord)", "in (0, 1]"),
    p("regime.max_abs_theta", REGIME, "|theta|", "rad", "largest pitch angle (Eq. 2.27) over the launch (or give `regime.max_abs_theta_deg`)", "> 0, or inf (check off)"),
    p("regime.max_abs_theta_deg", REGIME, "|theta|", "deg", "the pitch limit in degrees, in place of `regime.max_abs_theta`", "> 0, or inf; not with `max_abs_theta` in the same table"),
    p("regime.max_aoa", REGIME, "alpha", "rad", "largest total angle of attack at take-off, with aero.* (or give `regime.max_aoa_deg`)", "> 0, or inf (check off)"),
    p("regime.max_aoa_deg", REGIME, "alpha", "deg", "the angle-of-attack limit in degrees, in place of `regime.max_aoa`", "> 0, or inf; not with `max_aoa` in the same table"),
];

/// The sections, in order.
const GROUPS: [&str; 8] = [
    VEHICLE, GUIDEWAY, LAUNCH, SHOES, WIND, MODEL, SOLVER, REGIME,
];

/// The reference row of `key`, if it is an input.
pub fn find(key: &str) -> Option<&'static Parameter> {
    PARAMETERS.iter().find(|p| p.key == key)
}

impl Parameter {
    /// The default as the reference shows it: `Params::default()`'s value (an alternative
    /// input: its field's default in the alternative's unit, to 7 significant digits), or
    /// the derived default.
    pub fn default_text(&self) -> String {
        if let Some(d) = self.derived_default {
            return d.to_string();
        }
        if let Some(a) = alternatives::by_key(self.key) {
            let x = a.value_of(&tipoff::Params::default());
            let shown: f64 = format!("{x:.7e}").parse().expect("a number");
            return num(shown);
        }
        match self.key {
            overrides::MODEL_KEY => return "none (Table 1, elastic_elastic)".into(),
            overrides::RIGID_KEY => return "pseudo".into(),
            _ => {}
        }
        match overrides::default_at(self.key) {
            // Large numbers as powers of ten (1.2e7, as Table 1 writes them).
            Some(Json::Number(n)) if n.is_f64() => match n.as_f64().expect("a number") {
                x if x.abs() >= 1e5 => format!("{x:e}"),
                x => num(x),
            },
            Some(Json::String(s)) => s.clone(),
            Some(v) => v.to_string(),
            None => unreachable!("every reference key has a default (test)"),
        }
    }
}

/// Why a field a study or parameter file did not set has its value, for the message of a
/// rule it breaks: `` `r1_d` = 2.5 is Table 1's default, not set in this study `` or, for a
/// derived one, `` `d_r` is derived ((l_v - d) / 2, the symmetric overhang), not set in this
/// study ``. `where_` names the file kind (`this study`, `this file`).
pub fn default_note(field: &str, where_: &str) -> String {
    match find(field) {
        Some(p) if p.derived_default.is_some() => format!(
            "`{field}` is derived ({}), not set in {where_}",
            p.default_text()
        ),
        Some(p) => format!(
            "`{field}` = {} is Table 1's default, not set in {where_}",
            p.default_text()
        ),
        None => format!("`{field}` is not set in {where_} (a default)"),
    }
}

/// The reference as JSON: one object per key (`key`, `group`, `symbol`, `unit`, `meaning`,
/// `default`, `rule`), in the reference's order.
pub fn json() -> Json {
    Json::Array(
        PARAMETERS
            .iter()
            .map(|p| {
                json!({
                    "key": p.key,
                    "group": p.group,
                    "symbol": p.symbol,
                    "unit": p.unit,
                    "meaning": p.meaning,
                    "default": p.default_text(),
                    "rule": p.rule,
                })
            })
            .collect(),
    )
}

/// The reference as plain text, one block per key, for a terminal.
pub fn text() -> String {
    let mut s = String::from(
        "Input parameters (SI units unless the key ends in _deg; defaults are Table 1 of Chou, Cheng & Huang 2013).\nThe same keys in [base], axes, sets, [[uncertain]], variables, parameter files and Python Params(...).\n",
    );
    for g in GROUPS {
        s.push_str(&format!("\n{g}\n"));
        for p in PARAMETERS.iter().filter(|p| p.group == g) {
            let unit = if p.unit.is_empty() {
                String::new()
            } else {
                format!(" [{}]", p.unit)
            };
            let symbol = if p.symbol.is_empty() {
                String::new()
            } else {
                format!(" ({})", p.symbol)
            };
            s.push_str(&format!("  {}{unit}{symbol}: {}\n", p.key, p.meaning));
            s.push_str(&format!(
                "      default {}; rule: {}\n",
                p.default_text(),
                p.rule
            ));
        }
    }
    s
}

/// `|` in a Markdown table cell.
fn cell(s: &str) -> String {
    s.replace('|', "\\|")
}

/// The reference as Markdown: `docs/PARAMETERS.md`.
pub fn markdown() -> String {
    let mut s = String::from(
        "# Input parameters\n\n\
         <!-- Generated by `sweep params --markdown` from crates/tipoff-study/src/parameters.rs; \
         a test fails when this file is stale. Regenerate it with:\n     \
         cargo run --release --bin sweep -- params --markdown > docs/PARAMETERS.md -->\n\n\
         Every key a study's `[base]`, an `[[axis]]` (`param = \"...\"` or a set), an \
         `[[uncertain]]` quantity, an optimization `[[variable]]`, a `sweep launch` parameter file \
         and Python's `tipoff.Params(...)` accept. Nested keys are written dotted \
         (`solver.rtol = 1e-8`) or as tables (`[base.solver]`). Units are SI; keys ending in `_deg` \
         are degrees, an alternative to the radian key beside them, and `m_v` (kg) an alternative \
         to `rho_v_a_v`: give one of the two, never both in one table (the table's parameter \
         columns show the radian and per-length keys; an axis over an alternative is a column \
         named after it). Defaults are Table 1 of Chou, Cheng & Huang (2013) and \
         docs/MODEL.md; they apply to every key a study does not set (`sweep check` lists which). \
         Symbols are the paper's. `sweep params` prints this list, `sweep params --json` as JSON.\n\n\
         Not inputs: `m_g` (= rho_g_a_g l_g), `mass_ratio` (= m_v / m_g) and `rigidity_ratio` \
         (= e_v_i_v / e_g_i_g) are derived, but an axis or an `[[uncertain]]` quantity may vary \
         the two ratios (`param = \"mass_ratio\"` sets rho_g_a_g, `param = \"rigidity_ratio\"` \
         e_g_i_g); the outputs of a launch (`theta_deg`, `speed_t_r`, ...) are listed in \
         studies/README.md.\n",
    );
    for g in GROUPS {
        s.push_str(&format!("\n## {g}\n\n| key | symbol | unit | meaning | default | rule |\n|---|---|---|---|---|---|\n"));
        for p in PARAMETERS.iter().filter(|p| p.group == g) {
            let symbol = if p.symbol.is_empty() {
                String::new()
            } else {
                format!("`{}`", p.symbol)
            };
            s.push_str(&format!(
                "| `{}` | {} | {} | {} | {} | {} |\n",
                p.key,
                cell(&symbol),
                cell(p.unit),
                cell(p.meaning),
                cell(&p.default_text()),
                cell(p.rule)
            ));
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeSet;

    use super::*;

    /// The reference lists exactly the keys the engine accepts: every parameter name (the
    /// alternatives included) and the two presets, each once, each in a section.
    #[test]
    fn the_reference_lists_every_key_once() {
        let mut accepted: BTreeSet<String> = overrides::parameter_names().into_iter().collect();
        accepted.extend([
            overrides::MODEL_KEY.to_string(),
            overrides::RIGID_KEY.to_string(),
        ]);
        let listed: Vec<&str> = PARAMETERS.iter().map(|p| p.key).collect();
        let set: BTreeSet<String> = listed.iter().map(|s| s.to_string()).collect();
        assert_eq!(set.len(), listed.len(), "a key listed twice");
        assert_eq!(
            set, accepted,
            "docs/PARAMETERS.md's table and the engine's keys differ"
        );
        for p in PARAMETERS {
            assert!(GROUPS.contains(&p.group), "{}", p.key);
            assert!(!p.default_text().is_empty(), "{}", p.key);
            // A default derived in the text only where Params::default() leaves it unset.
            let unset = overrides::default_at(p.key).is_some_and(Json::is_null);
            assert_eq!(p.derived_default.is_some(), unset, "{}", p.key);
        }
        // Read from Params::default(): Table 1's numbers (paper, Table 1) and 15 deg.
        assert_eq!(find("rho_v_a_v").unwrap().default_text(), "400");
        assert_eq!(find("m_v").unwrap().default_text(), "1600");
        assert_eq!(find("e_g_i_g").unwrap().default_text(), "1.2e7");
        assert_eq!(
            find("regime.max_abs_theta_deg").unwrap().default_text(),
            "15"
        );
        assert_eq!(find("theta_e_deg").unwrap().default_text(), "28.64789");
        assert_eq!(
            find("solver.method").unwrap().default_text(),
            "esdirk547_fresh"
        );
    }

    /// Each unit is the one the solver's own field docs state (crates/tipoff/src/params.rs and
    /// regime.rs): the doc comment of the field names the unit (the alternatives, which have
    /// no field, say their unit in the key: `_deg`, and `m_v` is kg by `Params::m_v`'s doc).
    #[test]
    fn units_agree_with_the_field_docs() {
        let sources = [
            include_str!("../../tipoff/src/params.rs"),
            include_str!("../../tipoff/src/regime.rs"),
            include_str!("../../tipoff/src/aero.rs"),
        ];
        let mut docs: Vec<(String, String)> = Vec::new();
        for src in sources {
            let mut doc = String::new();
            // Inside an attribute written over several lines (`#[cfg_attr(` ... `)]`).
            let mut in_attribute = false;
            for line in src.lines().map(str::trim) {
                if in_attribute {
                    in_attribute = line != ")]";
                    continue;
                }
                if line.starts_with("#[") && !line.ends_with(']') {
                    in_attribute = true;
                } else if let Some(d) = line.strip_prefix("///") {
                    doc.push_str(d);
                    doc.push(' ');
                } else if let Some(rest) = line.strip_prefix("pub ") {
                    if let Some((name, _)) = rest.split_once(':') {
                        if !name.contains(' ') && !name.contains('(') {
                            docs.push((name.to_string(), doc.clone()));
                        }
                    }
                    doc.clear();
                } else if !line.starts_with("#[") {
                    doc.clear();
                }
            }
        }
        let mut checked = 0;
        for p in PARAMETERS {
            let leaf = p.key.rsplit('.').next().unwrap();
            if alternatives::by_key(p.key).is_some() || ["", "-", "s, N"].contains(&p.unit) {
                continue;
            }
            let doc = &docs
                .iter()
                .find(|(n, _)| n == leaf)
                .unwrap_or_else(|| panic!("no doc of {leaf}"))
                .1;
            let unit_in = |u: &str| {
                doc.match_indices(u).any(|(i, _)| {
                    let before = doc[..i].chars().last().unwrap_or(' ');
                    let after = doc[i + u.len()..].chars().next().unwrap_or(' ');
                    !before.is_alphanumeric()
                        && !after.is_alphanumeric()
                        && after != '^'
                        && after != '/'
                })
            };
            assert!(
                unit_in(p.unit),
                "{}: unit `{}` not in its field doc: {doc}",
                p.key,
                p.unit
            );
            checked += 1;
        }
        assert!(checked >= 25, "{checked} units checked");
    }

    /// docs/PARAMETERS.md is [`markdown`]: regenerate it with [`REGENERATE`] when this fails.
    #[test]
    fn the_parameter_page_is_current() {
        let page = include_str!("../../../docs/PARAMETERS.md");
        assert!(
            page == markdown(),
            "docs/PARAMETERS.md is stale; regenerate it with `{REGENERATE}`"
        );
    }
}
