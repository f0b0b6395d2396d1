//! The `sweep check` report: what a study's plan is (or what a launch of a parameter file
//! would be), checked as `sweep run` (or `sweep launch`) checks it, without running anything.
//!
//! One `key       value` line per fact ([`Lines`]); [`report`] is the whole text, which
//! [`crate::commands`] prints.

use std::path::Path;

mod resolved;

use anyhow::Result;
use tipoff_study::study::{AxisKind, AxisValue, R1Coupling, StiffnessCoupling};
use tipoff_study::text::num;
use tipoff_study::{launch, Plan, Sampling};

/// The text of `sweep check STUDY`: the plan as [`describe`] prints it, with `list` every
/// point's axis values; a parameter file (no study table) as [`parameter_file`] prints it.
/// The plan is the one `sweep run` builds (`Plan::from_file`), so check refuses what run does.
pub fn report(study: &Path, list: bool) -> Result<String> {
    if is_parameter_file(study) {
        return parameter_file(study);
    }
    let plan = Plan::from_file(study)?;
    crate::optimize::refuse_unavailable(&plan)?;
    let mut text = describe(&plan);
    if list {
        text.push_str(&point_list(&plan));
    }
    Ok(text)
}

/// The lines of the report: the key left-aligned in 10 columns, then the value.
#[derive(Default)]
struct Lines(String);

impl Lines {
    /// Append the line `key value`.
    fn line(&mut self, key: &str, value: String) {
        self.0.push_str(&format!("{key:<10} {value}\n"));
    }
}

/// A TOML file without any study table (`[study]`, `[base]`, `[[axis]]`, `[couplings]`,
/// `[outputs]`): a parameter file for `sweep launch`. Unreadable or malformed files are left
/// to the study reader, whose errors name the problem.
fn is_parameter_file(path: &Path) -> bool {
    let Ok(text) = tipoff_study::input::read_text(path, tipoff_study::input::MAX_STUDY_BYTES)
    else {
        return false;
    };
    let Ok(table) = text.parse::<toml::Table>() else {
        return false;
    };
    !["study", "base", "axis", "couplings", "outputs"]
        .iter()
        .any(|k| table.contains_key(*k))
}

/// `sweep check` of a parameter file: resolve and validate it as `sweep launch` does, and say
/// what a launch of it would be.
fn parameter_file(path: &Path) -> Result<String> {
    let input = launch::load(path)?;
    let p = &input.params;
    let kin = tipoff::Kinematics::new(p);
    let (csv, _) = launch::out_paths(path, None);
    let mut s = Lines::default();
    s.line(
        "launch",
        format!(
            "{}: a parameter file for `sweep launch` (no [study], [base] or [[axis]])",
            path.display()
        ),
    );
    s.line(
        "modes",
        format!("N_v = {}, N_g = {}", p.vehicle_modes(), p.guideway_modes()),
    );
    s.line(
        "times",
        format!("t_F = {} s, t_R = {} s", num(kin.t_f()), num(kin.t_r())),
    );
    s.line("regime", regime_of(p));
    s.line("check", "valid".into());
    s.line("results", format!("{} and .json (or --out)", csv.display()));
    Ok(s.0)
}

/// The plan as `sweep check` prints it.
fn describe(plan: &Plan) -> String {
    let mut s = Lines::default();
    s.line(
        "study",
        format!(
            "{} ({}, sha256 {})",
            plan.name,
            plan.path.display(),
            &plan.study_sha256[..16]
        ),
    );
    if let Some(d) = &plan.description {
        s.line("about", d.replace('\n', " "));
    }
    match &plan.optimization {
        Some(o) => search_lines(&mut s, o, plan.len()),
        None => {
            s.line("points", format!("{} = {}", plan.len(), plan.shape_text()));
            for a in &plan.axes {
                let what = axis_varies(&a.name, &a.kind);
                s.line("axis", format!("{}{what}: {}", a.name, a.spec));
            }
        }
    }
    if let Some(sm) = &plan.sampling {
        design_lines(&mut s, sm, plan.axes.is_empty());
    }
    limit_lines(&mut s, plan);
    s.line("couplings", couplings_text(plan));
    for (k, v) in resolved::lines(plan) {
        s.line(k, v);
    }
    s.line("outputs", names(plan.columns.iter().map(|o| o.name)));
    if plan.dims.len() == 2 {
        s.line("matrices", names(plan.matrices.iter().map(|o| o.name)));
    }
    s.line("regime", regime_text(plan));
    s.line("check", validity_text(plan));
    s.line(
        "results",
        format!("{}/ (or --out)", plan.results_dir().display()),
    );
    s.0
}

/// An optimization's lines: the search, each variable, the objective and the constraints;
/// the points checked are the box's corners.
fn search_lines(s: &mut Lines, o: &tipoff_study::study::Optimization, corners: usize) {
    s.line(
        "search",
        format!(
            "{}, at most {} designs, batch {}, seed {}",
            o.method, o.max_evaluations, o.batch, o.seed
        ),
    );
    for v in &o.variables {
        let start = v
            .start
            .map_or("the middle".to_string(), |x| format!("{} ([base])", num(x)));
        s.line("variable", format!("{}, from {start}", v.text()));
    }
    s.line("objective", o.objective.text(&o.variables));
    for c in &o.constraints {
        s.line("constraint", c.text());
    }
    s.line(
        "points",
        format!(
            "{corners} checked: the box's corners (all low, all high), each a design's launches"
        ),
    );
}

/// What an axis named `name` varies, when its name does not say it: ` [field]`, or the
/// coupling of a ratio axis; empty for a parameter axis named after its field and for sets.
fn axis_varies(name: &str, kind: &AxisKind) -> String {
    match kind {
        AxisKind::Param(p) if p == name => String::new(),
        AxisKind::Param(p) => format!(" [{p}]"),
        AxisKind::MassRatio => " [rho_g_a_g = m_v / (M_r l_g)]".into(),
        AxisKind::RigidityRatio => " [e_g_i_g = e_v_i_v / R_r]".into(),
        AxisKind::Sets => String::new(),
    }
}

/// The `design` and `uncertain` lines of a sampled study (`grid_free`: no grid axes,
/// the sample is the whole study).
fn design_lines(s: &mut Lines, sm: &Sampling, grid_free: bool) {
    let extend = if sm.kind.extendable() {
        "extendable: more samples keep these"
    } else {
        "a new set for another sample count"
    };
    let per_point = match grid_free {
        true => format!("{} launches", sm.rows()),
        false => format!("{} launches at every grid point, the same rows", sm.rows()),
    };
    s.line(
        "design",
        format!(
            "{}, {} samples, seed {} ({per_point}; {extend})",
            sm.kind.as_str(),
            sm.samples,
            sm.seed,
        ),
    );
    for u in &sm.uncertain {
        s.line(
            "uncertain",
            match (u.about_design, u.relative) {
                (false, _) => format!("{}: {} (nominal {})", u.param, u.spec, num(u.nominal)),
                (true, true) => format!("{}: {} (nominal {}), a design variable: each sample the design's value times sample / nominal", u.param, u.spec, num(u.nominal)),
                (true, false) => format!("{}: {} (nominal {}), a design variable: each sample the design's value plus (sample - nominal)", u.param, u.spec, num(u.nominal)),
            },
        );
    }
}

/// The `limit` lines: counted by a sampled design, drawn on a two-dimensional grid's maps.
fn limit_lines(s: &mut Lines, plan: &Plan) {
    for l in &plan.limits {
        match plan.sampling.is_some() {
            true => s.line("limit", format!("P({}) in stats.csv", l.text())),
            false => s.line(
                "limit",
                format!(
                    "{} greyed on the contour maps (two-dimensional studies)",
                    l.text()
                ),
            ),
        }
    }
}

/// The `couplings` line: the fixed zeta_f rule, and where d_r and r1_d come from.
fn couplings_text(plan: &Plan) -> String {
    let d_r = match plan.base.d_r {
        Some(v) => format!("fixed at {} in [base]", num(v)),
        None => "= (l_v - d)/2".into(),
    };
    let r1_d = match plan.couplings.r1_d {
        R1Coupling::Fixed => format!("fixed at {}", num(plan.base.r1_d)),
        R1Coupling::FollowsD => format!(
            "follows d (r1_d / d = {} / {})",
            num(plan.base.r1_d),
            num(plan.base.d)
        ),
    };
    let stiffness = match plan.couplings.e_g_i_g {
        StiffnessCoupling::Fixed => String::new(),
        StiffnessCoupling::FollowsRhoGAG => format!(
            "; e_g_i_g follows rho_g_a_g (e_g_i_g / rho_g_a_g = {} / {})",
            num(plan.base.e_g_i_g),
            num(plan.base.rho_g_a_g)
        ),
    };
    format!(
        "zeta_f = l_g - d - zeta_r; d_r {}; r1_d {}{stiffness}",
        field_source(plan, "d_r", d_r),
        field_source(plan, "r1_d", r1_d)
    )
}

/// Output names, comma-separated.
fn names<'a>(outputs: impl Iterator<Item = &'a str>) -> String {
    outputs.collect::<Vec<_>>().join(", ")
}

/// The `check` line: all points valid, or how many are not.
fn validity_text(plan: &Plan) -> String {
    let invalid = plan.invalid_count();
    if invalid == 0 {
        format!("all {} points valid", plan.len())
    } else {
        format!(
            "{invalid} of {} points invalid (recorded as rows, on_invalid = \"record\")",
            plan.len()
        )
    }
}

/// Where a field of the plan comes from, as [`describe`] says it: the axis that sets it (at
/// most one does), else `otherwise` (`= (l_v - d)/2`, `fixed at 2.5`).
fn field_source(plan: &Plan, field: &str, otherwise: String) -> String {
    let Some(ax) = plan.axis_setting(field) else {
        return otherwise;
    };
    let some_sets_only = ax
        .values
        .iter()
        .any(|v| matches!(v, AxisValue::Set { fields, .. } if !fields.iter().any(|f| f == field)));
    if some_sets_only {
        format!("set by axis `{}` in some sets, else {otherwise}", ax.name)
    } else {
        format!("set by axis `{}`", ax.name)
    }
}

/// The validity limits the points are checked against (docs/REGIME.md): those of the first
/// point, or "varies" when an axis changes them.
fn regime_text(plan: &Plan) -> String {
    let r = &plan.points[0].params.regime;
    if plan.points.iter().any(|p| p.params.regime != *r) {
        return "varies across the points (docs/REGIME.md)".into();
    }
    regime_of(&plan.points[0].params)
}

/// The validity limits of one parameter set, as `sweep check` prints them.
fn regime_of(p: &tipoff::Params) -> String {
    let r = &p.regime;
    format!(
        "|w|/L <= {}, |dw/dx| <= {}, arcsine arguments <= {}, |theta| <= {}{} (docs/REGIME.md)",
        num(r.max_deflection_ratio),
        degrees(r.max_slope),
        num(r.max_asin_argument),
        degrees(r.max_abs_theta),
        if *r == tipoff::Regime::default() {
            ", the defaults"
        } else {
            ""
        }
    )
}

/// An angle limit in degrees to 7 significant digits (`15 deg`, `8.594367 deg`; the radians
/// are in docs/PARAMETERS.md), or `inf` (the check off).
fn degrees(rad: f64) -> String {
    if rad.is_infinite() {
        return "inf (off)".into();
    }
    let deg: f64 = format!("{:.6e}", rad.to_degrees())
        .parse()
        .expect("a number");
    format!("{} deg", num(deg))
}

/// `--list`: one line per point, its index and axis values (and sample row), with why it is
/// invalid if it is.
fn point_list(plan: &Plan) -> String {
    let mut text = String::new();
    for p in &plan.points {
        let note = p
            .invalid
            .as_ref()
            .map(|e| format!("  INVALID: {e}"))
            .unwrap_or_default();
        let role = |sm: &Sampling, r: usize| {
            sm.saltelli_role(r)
                .map(|x| format!(" ({x})"))
                .unwrap_or_default()
        };
        let at = match (&plan.sampling, p.sample) {
            (Some(sm), Some(r)) if plan.axes.is_empty() => {
                format!("sample {r}{}: {}", role(sm, r), sm.values_text(&p.params))
            }
            (Some(sm), Some(r)) => format!(
                "{}; sample {r}{}: {}",
                plan.coords_text(&p.coords),
                role(sm, r),
                sm.values_text(&p.params)
            ),
            _ => plan.coords_text(&p.coords),
        };
        text.push_str(&format!("{:>6}  {at}{note}\n", p.index));
    }
    text
}
