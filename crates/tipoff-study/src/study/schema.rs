//! The study file as serde reads it: one type per table of the TOML (`[study]`, `[[axis]]`,
//! `[couplings]`, `[outputs]`, `[[uncertain]]`, and an optimization's `[[variable]]`,
//! `[objective]`, `[[constraint]]`), unknown keys refused. No rule beyond the
//! types is checked here; the checks are the builder's (`build.rs` and the modules it calls).

use serde::Deserialize;

use crate::axis::Scale;

/// A whole study file.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct StudyFile {
    #[serde(default)]
    pub(super) study: StudySection,
    #[serde(default)]
    pub(super) base: toml::Table,
    #[serde(default)]
    pub(super) axis: Vec<AxisSpec>,
    #[serde(default)]
    pub(super) couplings: Couplings,
    #[serde(default)]
    pub(super) outputs: OutputsSpec,
    #[serde(default)]
    pub(super) uncertain: Vec<UncertainSpec>,
    #[serde(default)]
    pub(super) limits: toml::Table,
    #[serde(default)]
    pub(super) variable: Vec<VariableSpec>,
    pub(super) objective: Option<ObjectiveSpec>,
    #[serde(default)]
    pub(super) constraint: Vec<ConstraintSpec>,
}

/// `[study]`.
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct StudySection {
    pub(super) name: Option<String>,
    pub(super) description: Option<String>,
    #[serde(default)]
    pub(super) combine: Combine,
    pub(super) max_points: Option<usize>,
    pub(super) on_invalid: Option<OnInvalid>,
    pub(super) design: Option<String>,
    pub(super) samples: Option<i64>,
    pub(super) seed: Option<u64>,
    pub(super) method: Option<String>,
    pub(super) max_evaluations: Option<i64>,
    pub(super) batch: Option<i64>,
}

/// How axes without a `group` combine.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Combine {
    /// Cartesian product, first axis slowest (default).
    #[default]
    Product,
    /// All axes zipped: point `i` takes value `i` of every axis.
    Zip,
}

/// What to do with expanded points that fail `Params::validate`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum OnInvalid {
    /// Refuse the study (exit 2) before anything runs (default).
    #[default]
    Error,
    /// Run the valid points; the invalid ones are rows with status `invalid` (exit 1).
    Record,
}

/// One `[[axis]]` table.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct AxisSpec {
    pub(super) param: Option<String>,
    pub(super) name: Option<String>,
    pub(super) values: Option<toml::Value>,
    pub(super) from: Option<f64>,
    pub(super) to: Option<f64>,
    pub(super) steps: Option<usize>,
    pub(super) points: Option<usize>,
    pub(super) scale: Option<Scale>,
    pub(super) sets: Option<Vec<toml::Table>>,
    pub(super) group: Option<String>,
}

/// A range: an `[[axis]]`'s own keys, or its `values = { from, to, ... }` table.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RangeSpec {
    pub(super) from: Option<f64>,
    pub(super) to: Option<f64>,
    pub(super) steps: Option<usize>,
    pub(super) points: Option<usize>,
    pub(super) scale: Option<Scale>,
}

/// The study's `[couplings]`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct Couplings {
    /// How `r1_d` (rear shoe to centre of gravity) behaves when `d` varies.
    #[serde(default)]
    pub r1_d: R1Coupling,
    /// How `e_g_i_g` (the guideway's bending stiffness) behaves when `rho_g_a_g` varies
    /// (written in the tables' metadata only when it follows, so older tables read alike).
    #[serde(default, skip_serializing_if = "StiffnessCoupling::is_fixed")]
    pub e_g_i_g: StiffnessCoupling,
}

/// See [`Couplings::e_g_i_g`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, serde::Serialize)]
pub enum StiffnessCoupling {
    /// `e_g_i_g` keeps its value (default).
    #[default]
    #[serde(rename = "fixed")]
    Fixed,
    /// `e_g_i_g = e_g_i_g * (rho_g_a_g / rho_g_a_g of [base])`: the guideway's section keeps
    /// its shape and depth while its walls thicken or thin, so its bending stiffness goes
    /// with its mass per length (a thin-walled section: both proportional to the wall
    /// thickness). A sampled `e_g_i_g` is the stiffness at `[base]`'s mass, scaled alike.
    #[serde(rename = "follows_rho_g_a_g")]
    FollowsRhoGAG,
}

impl StiffnessCoupling {
    /// The default: no coupling.
    pub fn is_fixed(&self) -> bool {
        *self == StiffnessCoupling::Fixed
    }
}

/// See [`Couplings::r1_d`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum R1Coupling {
    /// `r1_d` keeps its value (default).
    #[default]
    Fixed,
    /// `r1_d = d * (r1_d / d)` of `[base]`: the ratio `r_1` is kept (Section 4 d study).
    FollowsD,
}

/// `[outputs]`.
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct OutputsSpec {
    pub(super) columns: Option<toml::Value>,
    pub(super) matrices: Option<toml::Value>,
}

/// One `[[uncertain]]` table as the file gives it.
#[derive(Deserialize, Clone, Debug)]
#[serde(deny_unknown_fields)]
pub(super) struct UncertainSpec {
    pub(super) param: Option<String>,
    pub(super) distribution: Option<String>,
    pub(super) mean: Option<f64>,
    pub(super) sd: Option<f64>,
    pub(super) low: Option<f64>,
    pub(super) high: Option<f64>,
    pub(super) mode: Option<f64>,
    pub(super) tolerance: Option<f64>,
}

/// One `[[variable]]` of an optimization.
#[derive(Deserialize, Clone, Debug)]
#[serde(deny_unknown_fields)]
pub(super) struct VariableSpec {
    pub(super) param: Option<String>,
    pub(super) low: Option<toml::Value>,
    pub(super) high: Option<toml::Value>,
    pub(super) scale: Option<Scale>,
    pub(super) integer: Option<bool>,
}

/// An optimization's `[objective]`.
#[derive(Deserialize, Clone, Debug)]
#[serde(deny_unknown_fields)]
pub(super) struct ObjectiveSpec {
    pub(super) minimize: Option<String>,
    pub(super) maximize: Option<String>,
    pub(super) statistic: Option<String>,
}

/// One `[[constraint]]` of an optimization.
#[derive(Deserialize, Clone, Debug)]
#[serde(deny_unknown_fields)]
pub(super) struct ConstraintSpec {
    pub(super) output: Option<String>,
    pub(super) max: Option<f64>,
    pub(super) min: Option<f64>,
    pub(super) abs_max: Option<f64>,
    pub(super) probability_max: Option<f64>,
    pub(super) statistic: Option<String>,
}
