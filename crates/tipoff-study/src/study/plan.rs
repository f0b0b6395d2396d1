//! The checked, expanded study: a [`Plan`] of [`Point`]s, every one resolved to
//! `tipoff::Params` and validated, and what the run, the tables and `sweep check` ask of it.
//! [`Plan::from_file`] and [`Plan::from_str`] build one (`build.rs`).

use std::path::PathBuf;

use tipoff::{ParamError, Params};

use super::grid::{coords_text, has, shape_text, Axis, Dim};
use super::names::results_dir;
use super::optimization::Optimization;
use super::sampled::{DesignKind, Limit, Sampling};
use super::schema::{Combine, Couplings, OnInvalid};
use crate::outputs::Output;

/// One expanded point.
#[derive(Clone, Debug)]
pub struct Point {
    /// Point index: grid-major, then the sample row (`grid index * rows + row`; the grid
    /// index alone for a grid study).
    pub index: usize,
    /// The sample row at this grid point (sampled designs).
    pub sample: Option<usize>,
    /// Value index of each axis.
    pub coords: Vec<usize>,
    /// The resolved parameters.
    pub params: Params,
    /// Their canonical JSON: the solver's serde form, a thrust curve as its reference
    /// (`"thrust_curve": "sha256:<64 hex>"`, module [`crate::curves`]).
    pub params_json: String,
    /// SHA-256 of `params_json` (hex): the input of the plan hash and the point key.
    pub params_sha256: String,
    /// Why the point is invalid (only with `on_invalid = "record"`).
    pub invalid: Option<ParamError>,
}

/// A checked, expanded study.
#[derive(Clone, Debug)]
pub struct Plan {
    /// The study file.
    pub path: PathBuf,
    /// Its file name (what the tables record, so that they do not depend on the cwd).
    pub file_name: String,
    /// Study name (`[study] name` or the file stem).
    pub name: String,
    /// `[study] description`.
    pub description: Option<String>,
    /// SHA-256 of the study file's bytes.
    pub study_sha256: String,
    /// SHA-256 of the plan: the resolved parameters of every point in grid order. Edits that
    /// change no launch (comments, `[outputs]`) keep it.
    pub plan_sha256: String,
    /// What the records of a results directory must carry to be resumed (their `plan`):
    /// [`Plan::plan_sha256`], except for an extendable sampled design, whose sample count
    /// may grow -- there, the hash of the design (kind, seed, the uncertain quantities'
    /// distributions) and of its first row at every grid point, which any sample count
    /// shares.
    pub resume_sha256: String,
    /// `[base]` applied to the defaults.
    pub base: Params,
    /// The `[base]` table as given (motor files resolved): its alternative inputs (`m_v`,
    /// `theta_e_deg`, ...) are applied at every point after the axes, so that `m_v` holds the
    /// mass while an axis varies `l_v` (`tipoff_study::alternatives`).
    pub base_table: toml::Table,
    /// The dotted fields `[base]` sets (an alternative input as its field, `m_v` as
    /// `rho_v_a_v`; presets as the fields they change): every other field is Table 1's default
    /// or derived (what `sweep check` marks).
    pub base_fields: Vec<String>,
    /// The axes, in file order.
    pub axes: Vec<Axis>,
    /// The grid's dimensions.
    pub dims: Vec<Dim>,
    /// `[study] combine`.
    pub combine: Combine,
    /// `[couplings]`.
    pub couplings: Couplings,
    /// `[study] on_invalid`.
    pub on_invalid: OnInvalid,
    /// Selected table columns.
    pub columns: Vec<&'static Output>,
    /// Outputs that get contour matrices (two-dimensional studies).
    pub matrices: Vec<&'static Output>,
    /// The sampled design (`None`: a grid study); for an optimization, its inner samples.
    pub sampling: Option<Sampling>,
    /// `[limits]`, in output-name order: counted by a sampled design, drawn on a
    /// two-dimensional study's contour maps (none in an optimization).
    pub limits: Vec<Limit>,
    /// The optimization problem (`design = "optimize"`); its variables are the plan's axes,
    /// each with two values, `low` and `high`, zipped: the points are the box's two corners
    /// (`sweep check` validates them); the designs a search proposes are
    /// [`Plan::design`]'s.
    pub optimization: Option<Optimization>,
    /// The thrust curves of the motor files the study names, each once, in file order: what
    /// the points' parameters share, the tables name (`file (sha256:...)`) and a run writes
    /// to `curves.json` (module [`crate::curves`]).
    pub curves: Vec<crate::curves::Curve>,
    /// Every point, in grid order (the sample rows of a grid point together).
    pub points: Vec<Point>,
}

impl Plan {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether the plan has no points (never: a study without axes has one).
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// `name = value, ...` of a point's axis values.
    pub fn coords_text(&self, coords: &[usize]) -> String {
        coords_text(&self.axes, coords)
    }

    /// Number of points that are invalid (recorded, `on_invalid = "record"`).
    pub fn invalid_count(&self) -> usize {
        self.points.iter().filter(|p| p.invalid.is_some()).count()
    }

    /// `81 (l_g) x 3 (ei)`; a sampled design adds its rows: `3 (l_g) x 1000 samples (monte_carlo)`,
    /// or `1000 samples (monte_carlo)` without axes.
    pub fn shape_text(&self) -> String {
        let Some(s) = &self.sampling else {
            return shape_text(&self.axes, &self.dims);
        };
        let rows = match s.kind {
            DesignKind::Saltelli => format!(
                "{} base samples x (k + 2 = {}) (saltelli)",
                s.samples,
                s.uncertain.len() + 2
            ),
            kind => format!("{} samples ({})", s.rows(), kind.as_str()),
        };
        if self.axes.is_empty() {
            rows
        } else {
            format!("{} x {rows}", shape_text(&self.axes, &self.dims))
        }
    }

    /// The grid's shape alone (`no axes` for a purely sampled study).
    pub fn grid_shape_text(&self) -> String {
        shape_text(&self.axes, &self.dims)
    }

    /// Where `sweep run` writes when `--out` is not given: [`results_dir`] of the name.
    pub fn results_dir(&self) -> PathBuf {
        results_dir(&self.name)
    }

    /// The axis that sets a dotted field (at most one does), if any.
    pub fn axis_setting(&self, field: &str) -> Option<&Axis> {
        self.axes.iter().find(|a| has(&a.fields, field))
    }
}
