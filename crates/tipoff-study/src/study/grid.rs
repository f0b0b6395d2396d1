//! What a study's grid is made of: its axes ([`Axis`], what each varies and its values), the
//! dimensions they form ([`Dim`]: one axis, or zipped axes), the row-major order of the grid
//! points, and the text `sweep check` and the tables show of them (`81 (l_g) x 3 (ei)`,
//! `l_g = 6, d = 3`).

use serde_json::Value as Json;

use crate::overrides;
use crate::text::json_text;

/// What an axis varies.
#[derive(Clone, Debug, PartialEq)]
pub enum AxisKind {
    /// A `Params` field (dotted) or the `model` preset.
    Param(String),
    /// `M_r`: sets `rho_g_a_g = m_v / (M_r l_g)`.
    MassRatio,
    /// `R_r`: sets `e_g_i_g = e_v_i_v / R_r`.
    RigidityRatio,
    /// Named parameter sets.
    Sets,
}

/// One value of an axis.
#[derive(Clone, Debug, PartialEq)]
pub enum AxisValue {
    /// A parameter value.
    Value(toml::Value),
    /// A ratio of a derived axis.
    Ratio(f64),
    /// A named parameter set.
    Set {
        /// Its label.
        label: String,
        /// Its overrides (without `label`).
        table: toml::Table,
        /// The fields it sets.
        fields: Vec<String>,
    },
}

impl AxisValue {
    /// The value as it appears in the table (number, string, or the set's label; `inf`, a
    /// regime check switched off, as the string `inf`, the parameters' JSON form of it).
    pub fn label(&self) -> Json {
        match self {
            AxisValue::Value(toml::Value::Float(f)) if *f == f64::INFINITY => Json::from("inf"),
            AxisValue::Value(v) => overrides::toml_to_json(v, "").unwrap_or(Json::Null),
            AxisValue::Ratio(r) => {
                serde_json::Number::from_f64(*r).map_or(Json::Null, Json::Number)
            }
            AxisValue::Set { label, .. } => Json::String(label.clone()),
        }
    }
}

/// One axis of a study.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// Column name.
    pub name: String,
    /// What it varies.
    pub kind: AxisKind,
    /// Its values, in order.
    pub values: Vec<AxisValue>,
    /// How the values were given (for `sweep check`).
    pub spec: String,
    /// Dotted fields the axis sets (union over its values).
    pub fields: Vec<String>,
}

/// A dimension of the grid: one axis, or several zipped axes of equal length.
#[derive(Clone, Debug, PartialEq)]
pub struct Dim {
    /// Indices into [`Plan::axes`](super::Plan::axes).
    pub axes: Vec<usize>,
    /// Number of values.
    pub len: usize,
}

/// `81 (l_g) x 3 (ei)`: each dimension's length and axes.
pub(super) fn shape_text(axes: &[Axis], dims: &[Dim]) -> String {
    if dims.is_empty() {
        return "no axes".into();
    }
    dims.iter()
        .map(|d| {
            let names: Vec<&str> = d.axes.iter().map(|&a| axes[a].name.as_str()).collect();
            if names.len() == 1 {
                format!("{} ({})", d.len, names[0])
            } else {
                format!("{} ({} zipped)", d.len, names.join(", "))
            }
        })
        .collect::<Vec<_>>()
        .join(" x ")
}

/// The value index of every axis at grid point `index` (row-major, first dimension slowest).
pub(super) fn grid_coords(index: usize, dims: &[Dim], coords: &mut [usize]) {
    let mut rem = index;
    for d in dims.iter().rev() {
        let i = rem % d.len;
        rem /= d.len;
        for &a in &d.axes {
            coords[a] = i;
        }
    }
}

/// Whether `fields` holds `field`.
pub(super) fn has(fields: &[String], field: &str) -> bool {
    fields.iter().any(|f| f == field)
}

/// An axis's values as `sweep check` and the tables describe them: all of them up to 8, else
/// the first 4, `...` and the last 2.
pub(super) fn values_text(values: &[AxisValue]) -> String {
    let mut labels: Vec<String> = values.iter().map(|v| json_text(&v.label())).collect();
    if labels.len() > 8 {
        let tail = labels.split_off(labels.len() - 2);
        labels.truncate(4);
        labels.push("...".into());
        labels.extend(tail);
    }
    labels.join(", ")
}

/// `name = value, ...` of axis values.
pub(super) fn coords_text(axes: &[Axis], coords: &[usize]) -> String {
    if axes.is_empty() {
        return "no axes".into();
    }
    axes.iter()
        .zip(coords)
        .map(|(a, &i)| format!("{} = {}", a.name, json_text(&a.values[i].label())))
        .collect::<Vec<_>>()
        .join(", ")
}
