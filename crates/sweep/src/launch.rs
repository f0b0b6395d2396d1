//! `sweep launch`: one launch from a parameter file, with its full time history.
//!
//! A parameter file is a `[base]` table on its own: `Params` fields and the `model`/`rigid`
//! presets at the top level. The history goes to a CSV file (one row per sample: the
//! `tipoff::Sample` fields in SI units, angles in rad, `NaN` where undefined) and a JSON file
//! beside it (parameters, summary, and the history as one array per field).

use std::path::{Path, PathBuf};

use serde_json::{json, Map, Value as Json};
use tipoff::{Params, Solution};

use crate::error::{RunError, StudyError};
use crate::overrides;
use crate::record::{self, solver_id};
use crate::study::sha256_hex;
use crate::table::write_atomic;

/// A parsed parameter file.
#[derive(Clone, Debug)]
pub struct LaunchInput {
    /// The file.
    pub path: PathBuf,
    /// SHA-256 of its bytes.
    pub sha256: String,
    /// The resolved, validated parameters.
    pub params: Params,
}

/// Read, resolve and validate a parameter file.
pub fn load(path: &Path) -> Result<LaunchInput, StudyError> {
    let text = std::fs::read_to_string(path).map_err(|source| StudyError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    parse(&text, path)
}

/// Resolve and validate a parameter file given as text.
pub fn parse(text: &str, path: &Path) -> Result<LaunchInput, StudyError> {
    let table: toml::Table = toml::from_str(text).map_err(|source| StudyError::Toml {
        path: path.to_path_buf(),
        what: "parameter file",
        source: Box::new(source),
    })?;
    if let Some(k) = ["study", "base", "axis", "couplings", "outputs"]
        .iter()
        .find(|k| table.contains_key(**k))
    {
        return Err(StudyError::key(
            path,
            *k,
            "a study table: this is a study file (for `sweep run` or `sweep check`); a parameter file holds the parameters at its top level",
        ));
    }
    let mut params = Params::default();
    overrides::apply_table(&mut params, &table, "", &[])
        .map_err(|e| StudyError::key(path, e.key, e.reason))?;
    if let Err(e) = params.validate() {
        let set = overrides::fields_set_by(&table, &[]).contains(&e.field.to_string());
        return Err(StudyError::key(
            path,
            e.field,
            format!(
                "{e}{}",
                if set {
                    ""
                } else {
                    " (a Table 1 default, or derived from the values set)"
                }
            ),
        ));
    }
    Ok(LaunchInput {
        path: path.to_path_buf(),
        sha256: sha256_hex(text.as_bytes()),
        params,
    })
}

/// Where the CSV and JSON go for `--out FILE` (extension replaced by `csv` / `json`), or by
/// default `results/<file stem>/history.{csv,json}`.
pub fn out_paths(input: &Path, out: Option<&Path>) -> (PathBuf, PathBuf) {
    match out {
        Some(f) => (f.with_extension("csv"), f.with_extension("json")),
        None => {
            let stem = input
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "launch".into());
            let dir = Path::new("results").join(stem);
            (dir.join("history.csv"), dir.join("history.json"))
        }
    }
}

/// Write the history as CSV and JSON.
pub fn write(
    input: &LaunchInput,
    sol: &Solution,
    csv_path: &Path,
    json_path: &Path,
) -> Result<(), RunError> {
    for p in [csv_path, json_path] {
        if let Some(d) = p.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(d).map_err(RunError::io("create", d))?;
        }
    }
    let mut csv_bytes = Vec::new();
    {
        let mut w = csv::Writer::from_writer(&mut csv_bytes);
        for s in &sol.history {
            w.serialize(s).map_err(|e| RunError::Io {
                action: "format",
                path: csv_path.to_path_buf(),
                source: std::io::Error::other(e),
            })?;
        }
        w.flush().map_err(RunError::io("write", csv_path))?;
    }
    write_atomic(csv_path, &csv_bytes)?;

    // The history as one array per Sample field, in field order.
    let mut columns: Map<String, Json> = Map::new();
    for s in &sol.history {
        let v = serde_json::to_value(s).map_err(|source| RunError::Serialise {
            what: "a sample",
            source,
        })?;
        for (k, x) in v.as_object().expect("Sample is an object") {
            match columns.get_mut(k) {
                Some(Json::Array(a)) => a.push(x.clone()),
                _ => {
                    columns.insert(k.clone(), Json::Array(vec![x.clone()]));
                }
            }
        }
    }
    let doc = json!({
        "format": "tipoff-launch/1",
        "metadata": {
            "params_file": input.path.file_name().map(|s| s.to_string_lossy().into_owned()),
            "params_sha256": input.sha256,
            "solver": solver_id(),
            "sweep_version": env!("CARGO_PKG_VERSION"),
            "samples": sol.history.len(),
            "units": "SI: s, m, m/s, rad, rad/s, N; NaN is null (theta_guideway in tip-off)",
        },
        "params": overrides::to_json(&input.params),
        "derived": record::derived(&input.params),
        "summary": sol.summary,
        "history": columns,
    });
    let mut bytes = serde_json::to_vec(&doc).map_err(|source| RunError::Serialise {
        what: "the launch",
        source,
    })?;
    bytes.push(b'\n');
    write_atomic(json_path, &bytes)
}

/// A short text summary of a launch, as `sweep launch` prints it.
pub fn summary_text(sol: &Solution) -> String {
    let s = &sol.summary;
    let (f, r) = (&s.at_t_f, &s.at_t_r);
    let st = s.stats();
    let mut out = String::new();
    let mut line = |k: &str, v: String| out.push_str(&format!("{k:<44} {v}\n"));
    line("t_F, t_R", format!("{:.6} s, {:.6} s", s.t_f, s.t_r));
    line(
        "pitch angle at t_R (Eq. 2.27)",
        format!("{:.4} deg", s.theta_deg()),
    );
    line(
        "pitch rate at t_R (Eq. 2.28)",
        format!("{:.3} deg/s", s.theta_dot_deg()),
    );
    line(
        "pitch rate at t_R (plain derivative)",
        format!("{:.3} deg/s", r.theta_dot_plain.to_degrees()),
    );
    line(
        "guideway-formulation angle, rate at t_F",
        format!(
            "{:.4} deg, {:.3} deg/s",
            f.theta_guideway.to_degrees(),
            f.theta_guideway_dot.to_degrees()
        ),
    );
    line("speed at t_R", format!("{:.4} m/s", r.zeta_dot));
    line(
        "CG displacement, velocity at t_R",
        format!("{:.6} m, {:.5} m/s", r.w_cg, r.w_cg_dot),
    );
    line(
        "min shoe forces lambda_1, lambda_2",
        format!(
            "{:.1} N, {:.1} N{}",
            s.min_lambda_1.value,
            s.min_lambda_2.value,
            if s.contact_pulled() {
                " (negative: the rigid contact pulled)"
            } else {
                ""
            }
        ),
    );
    line(
        "max |theta|",
        format!(
            "{:.4} deg at t = {:.4} s",
            s.max_abs_theta.value.to_degrees(),
            s.max_abs_theta.t
        ),
    );
    line("max constraint drift", format!("{:.3e} m", s.max_drift));
    line(
        "integrator",
        format!(
            "{} steps, {} rejected, {} LU set-ups",
            st.steps, st.error_test_failures, st.linear_setups
        ),
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parameter_files_resolve_and_name_bad_keys() {
        let p = Path::new("case.toml");
        let i = parse("model = \"rigid_rigid\"\nrigid = \"pseudo\"\n", p).unwrap();
        assert_eq!(i.params, Params::case1());
        let i = parse("", p).unwrap();
        assert_eq!(i.params, Params::case3());
        match parse("l_gg = 3", p).unwrap_err() {
            StudyError::Key { key, .. } => assert_eq!(key, "l_gg"),
            e => panic!("{e:?}"),
        }
        match parse("l_g = 3.5", p).unwrap_err() {
            StudyError::Key { key, reason, .. } => {
                assert_eq!(key, "zeta_r");
                assert!(reason.contains("l_g = 3.5"), "{reason}");
            }
            e => panic!("{e:?}"),
        }
        match parse("[base]\nl_g = 3", p).unwrap_err() {
            StudyError::Key { key, .. } => assert_eq!(key, "base"),
            e => panic!("{e:?}"),
        }
    }

    #[test]
    fn output_paths() {
        let (c, j) = out_paths(Path::new("studies/case3.toml"), None);
        assert_eq!(c, Path::new("results/case3/history.csv"));
        assert_eq!(j, Path::new("results/case3/history.json"));
        let (c, j) = out_paths(Path::new("x.toml"), Some(Path::new("/tmp/a/c3.csv")));
        assert_eq!(
            (c.as_path(), j.as_path()),
            (Path::new("/tmp/a/c3.csv"), Path::new("/tmp/a/c3.json"))
        );
    }
}
