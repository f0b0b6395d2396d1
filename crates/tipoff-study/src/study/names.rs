//! The names of a study: the study's own (it names its results directory, so it must be a
//! portable file name), the derived ratio axes', the column names the table keeps for itself,
//! and `zeta_f`, a field no study may name (the solver derives it).

use std::path::{Path, PathBuf};

/// Names of the derived ratio axes.
pub const MASS_RATIO: &str = "mass_ratio";
/// See [`MASS_RATIO`].
pub const RIGIDITY_RATIO: &str = "rigidity_ratio";

/// Column names the table reserves.
pub(super) const RESERVED: &[&str] = &["index", "status", "error"];

/// Why a study may not set `zeta_f` (in `[base]`, a set, an axis or as an uncertain quantity).
pub(super) const ZETA_F_DERIVED: &str = "zeta_f is always derived as l_g - d - zeta_r (Fig. 1 geometry, docs/MODEL.md Section 4); remove it so that it follows l_g and d";

/// Most bytes of a study name: it names the results directory, and file systems allow 255
/// bytes a file name (`NAME_MAX`).
pub const MAX_NAME_BYTES: usize = 255;

/// The rule a study name breaks, if any. The name names the results directory
/// ([`results_dir`]), so it must be one visible, portable file name.
pub fn name_rule_broken(name: &str) -> Option<String> {
    let portable = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '-' || c == '.';
    let why = "it names the results directory";
    #[rustfmt::skip]
    let rules = [
        (name.is_empty(), format!("must not be empty ({why})")),
        (!name.chars().all(portable), format!("must be letters, digits, `_`, `-`, `.` ({why})")),
        (name.starts_with('.'), format!("must not start with `.` ({why}: `.`, `..` or hidden)")),
        (name.starts_with('-'), format!("must not start with `-` ({why}, which a command line would read as an option: `results/--force`)")),
        (name.len() > MAX_NAME_BYTES, format!("has {} bytes, at most {MAX_NAME_BYTES} are allowed ({why}, and a file name has at most {MAX_NAME_BYTES} bytes)", name.len())),
    ];
    rules
        .into_iter()
        .find_map(|(broken, rule)| broken.then_some(rule))
}

/// The results directory of a study named `name` when `sweep run` is given no `--out`:
/// `results/<name>`, relative to the current directory. `sweep check` shows the same.
pub fn results_dir(name: &str) -> PathBuf {
    Path::new("results").join(name)
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;
    use crate::study::testing::{key_of, plan};

    #[test]
    fn a_study_name_must_fit_a_file_name() {
        let named = |n: &str| plan(&format!("[study]\nname = \"{n}\"\n"));
        assert_eq!(named(&"a".repeat(MAX_NAME_BYTES)).unwrap().name.len(), 255);
        let (k, r) = key_of(named(&"a".repeat(10 << 20)).unwrap_err());
        assert_eq!(k, "study.name");
        assert!(
            r.contains("has 10485760 bytes, at most 255 are allowed"),
            "{r}"
        );
        assert!(
            r.len() < 400,
            "the name is not repeated in full: {} bytes",
            r.len()
        );
        for (n, rule) in [
            ("", "must not be empty"),
            ("a/b", "must be letters, digits"),
            ("..", "must not start with `.`"),
            ("--force", "must not start with `-`"),
        ] {
            let (k, r) = key_of(named(n).unwrap_err());
            assert_eq!(k, "study.name");
            assert!(r.contains(rule), "{n}: {r}");
        }
        let p = named("my_study").unwrap();
        assert_eq!(p.results_dir(), Path::new("results/my_study"));
    }
}
