//! `table.json`'s `metadata` (the study, the solver, the grid and its axes, the model options,
//! the fixed quantities, the totals, the matrices, the design) and its column descriptions,
//! with the unit of each quantity.

use serde_json::{json, Map, Value as Json};

use super::columns::{Column, Kind};
use super::quantities::Quantities;
use crate::design;
use crate::overrides::toml_to_json;
use crate::record::{SolverId, Status, Totals};
use crate::study::{Axis, AxisKind, AxisValue, Limit, Plan};

/// The unit of a parameter or derived quantity: `-` for a dimensionless number (the one
/// convention of every table and history file), `None` for what is not a number (flags,
/// choices such as `roots`, set labels), which `table.json` writes as `null`.
pub fn unit(name: &str) -> Option<&'static str> {
    Some(match name {
        "e_v_i_v" | "e_g_i_g" => "N m^2",
        "rho_v_a_v" | "rho_g_a_g" => "kg/m",
        "l_v" | "l_g" | "d" | "r1_d" | "d_r" | "zeta_r" | "zeta_f" | "thrust_offset" => "m",
        "solver.chatter_speed" | "wind_speed" => "m/s",
        "theta_e" | "regime.max_slope" | "regime.max_abs_theta" => "rad",
        "wind_from" | "regime.max_aoa" => "rad",
        "air_density" => "kg/m^3",
        "aero.ref_area" => "m^2",
        "aero.c_n_alpha" => "1/rad",
        "aero.cp_from_nose" => "m",
        "e_g_i_g_lateral" => "N m^2",
        "j" => "kg m^2",
        "t_b" | "output_dt" | "solver.damped_mode_horizon" => "s",
        "p_max" => "N",
        "g" => "m/s^2",
        "m_v" | "m_g" => "kg",
        // solver.atol applies to every state component in its own unit (m, m/s, rad, rad/s).
        "xi_v"
        | "xi_g"
        | "mass_ratio"
        | "rigidity_ratio"
        | "n_v"
        | "n_g"
        | "solver.rtol"
        | "solver.atol"
        | "solver.max_steps"
        | "solver.max_events"
        | "restitution"
        | "regime.max_deflection_ratio"
        | "regime.max_asin_argument" => "-",
        "solver.baumgarte" => "1/s",
        _ => return None,
    })
}

/// A unit as `table.json` writes it: the text, or `null` for a column that is not a number.
fn unit_json(unit: Option<&str>) -> Json {
    unit.map_or(Json::Null, Json::from)
}

/// The model options (formulation, integrator settings), each its fixed value or `varies`.
fn model_options(fixed: &Map<String, Json>) -> Map<String, Json> {
    const MODEL_KEYS: [&str; 13] = [
        "roots",
        "times",
        "vehicle_form",
        "pivot",
        "rigid_vehicle",
        "rigid_guideway",
        "output_dt",
        "solver.method",
        "solver.rtol",
        "solver.atol",
        "solver.max_steps",
        "solver.baumgarte",
        "solver.damped_mode_horizon",
    ];
    MODEL_KEYS
        .iter()
        .map(|k| {
            (
                k.to_string(),
                fixed
                    .get(*k)
                    .cloned()
                    .unwrap_or_else(|| Json::from("varies")),
            )
        })
        .collect()
}

/// `table.json`'s `metadata`: the study, the solver, the grid and its axes, the model options,
/// the fixed quantities, the totals and the matrices written.
pub(super) fn metadata(
    plan: &Plan,
    id: &SolverId,
    quantities: &Quantities,
    totals: &Totals,
    matrix_names: &[&str],
) -> Json {
    let model_options = model_options(&quantities.fixed());
    let mut m = json!({
        "study": plan.name,
        "description": plan.description,
        "study_file": plan.file_name,
        "study_sha256": plan.study_sha256,
        "plan_sha256": plan.plan_sha256,
        "solver": id,
        "sweep_version": env!("CARGO_PKG_VERSION"),
        "grid": plan.shape_text(),
        "combine": plan.combine,
        "axes": plan.axes.iter().map(axis_metadata).collect::<Vec<_>>(),
        "couplings": plan.couplings,
        "model_options": model_options,
        "fixed": quantities.fixed(),
        "totals": totals,
        "matrices": matrix_names,
        "design": match &plan.sampling {
            Some(_) => design::metadata(plan, id),
            None => json!("grid"),
        },
    });
    if !plan.limits.is_empty() {
        let limits: Vec<Json> = plan.limits.iter().map(limit_metadata).collect();
        m["limits"] = Json::Array(limits);
    }
    m
}

/// One entry of `metadata.limits` (a study with `[limits]`): the output and its bounds, and
/// the event beyond them as text.
fn limit_metadata(l: &Limit) -> Json {
    json!({
        "output": l.output.name,
        "min": l.min,
        "max": l.max,
        "abs_max": l.abs_max,
        "event": l.text(),
    })
}

/// One entry of `metadata.axes`: name, kind, what it sets, its values (and a set axis's
/// override tables).
fn axis_metadata(a: &Axis) -> Json {
    let (kind, param) = match &a.kind {
        AxisKind::Param(p) => ("parameter", Json::from(p.as_str())),
        AxisKind::MassRatio => (
            "mass_ratio",
            Json::from("rho_g_a_g = m_v / (mass_ratio l_g)"),
        ),
        AxisKind::RigidityRatio => (
            "rigidity_ratio",
            Json::from("e_g_i_g = e_v_i_v / rigidity_ratio"),
        ),
        AxisKind::Sets => ("sets", Json::Null),
    };
    let mut m = Map::new();
    m.insert("name".into(), Json::from(a.name.as_str()));
    m.insert("kind".into(), Json::from(kind));
    m.insert("param".into(), param);
    m.insert(
        "values".into(),
        Json::Array(a.values.iter().map(AxisValue::label).collect()),
    );
    if a.kind == AxisKind::Sets {
        let sets: Map<String, Json> = a
            .values
            .iter()
            .filter_map(|v| match v {
                AxisValue::Set { label, table, .. } => Some((
                    label.clone(),
                    toml_to_json(&toml::Value::Table(table.clone()), "").unwrap_or(Json::Null),
                )),
                _ => None,
            })
            .collect();
        m.insert("sets".into(), Json::Object(sets));
    }
    Json::Object(m)
}

/// One entry of `table.json`'s `columns`: name, kind, unit (`-` dimensionless, `null` for
/// what is not a number), description.
pub(super) fn column_metadata(plan: &Plan, c: &Column) -> Json {
    let (kind, unit, desc) = match &c.kind {
        Kind::Index => (
            "index",
            Some("-"),
            "grid index (row-major, first axis slowest)".to_string(),
        ),
        Kind::Sample => (
            "sample",
            Some("-"),
            match plan.sampling.as_ref().and_then(|s| s.saltelli_role(0)) {
                Some(_) => {
                    let k = plan.sampling.as_ref().map_or(0, |s| s.uncertain.len());
                    format!("sample row at this grid point; Saltelli blocks of k + 2 = {} rows: A, AB1..AB{k} (A with quantity j's column from B), B", k + 2)
                }
                None => {
                    "sample row at this grid point (the same rows at every grid point)".to_string()
                }
            },
        ),
        Kind::Axis(a) => {
            let u = match &plan.axes[*a].kind {
                AxisKind::Param(p) => unit(p),
                AxisKind::MassRatio | AxisKind::RigidityRatio => Some("-"),
                AxisKind::Sets => None,
            };
            ("axis", u, plan.axes[*a].spec.clone())
        }
        Kind::Quantity(_) => (
            "parameter",
            unit(&c.name),
            "varies with the axes".to_string(),
        ),
        Kind::Status => ("status", None, Status::choices_text()),
        Kind::Output(o) => (
            "output",
            (!o.flag).then_some(o.unit),
            o.description.to_string(),
        ),
        Kind::Error => (
            "error",
            None,
            "why the point is not ok (failed, out of regime: which check and by how much, invalid)"
                .to_string(),
        ),
    };
    json!({ "name": c.name, "kind": kind, "unit": unit_json(unit), "description": desc })
}

#[cfg(test)]
mod tests {
    use super::super::quantities::quantities;
    use super::*;
    use tipoff::Params;

    /// Every numeric quantity of a parameter set has a unit (`-` when dimensionless), and
    /// nothing that is not a number has one: the one convention of `table.json`.
    #[test]
    fn every_number_has_a_unit_and_only_numbers_do() {
        let q = quantities(&Params::default());
        assert!(q.len() > 30, "{} quantities", q.len());
        for (name, v) in &q {
            assert_eq!(
                unit(name).is_some(),
                v.is_number(),
                "{name} = {v}: unit {:?}",
                unit(name)
            );
            assert_ne!(unit(name), Some(""), "{name}: dimensionless is `-`");
        }
    }
}
