//! `[outputs]`: the table's columns and the outputs that get contour matrices, checked
//! against the output catalogue ([`crate::outputs`]).

use std::collections::BTreeSet;

use super::check::Builder;
use crate::error::StudyError;
use crate::outputs::{self, Output};
use crate::overrides;

impl Builder<'_> {
    /// The outputs `[outputs] columns` or `matrices` (at `key`) lists: `None` gives the
    /// default (the default columns; for matrices: the columns that are not flags), `"all"`
    /// all of them; a matrix must be among the columns and not a flag.
    pub(super) fn output_list(
        &self,
        key: &str,
        v: Option<&toml::Value>,
        default: Option<&[&'static Output]>,
    ) -> Result<Vec<&'static Output>, StudyError> {
        let names: Vec<String> = match v {
            None => {
                return Ok(match default {
                    Some(d) => d.iter().copied().filter(|o| !o.flag).collect(),
                    None => outputs::DEFAULT_COLUMNS
                        .iter()
                        .map(|n| outputs::find(n).expect("default outputs exist"))
                        .collect(),
                })
            }
            Some(toml::Value::String(s)) if s == "all" => {
                return Ok(match default {
                    Some(d) => d.iter().copied().filter(|o| !o.flag).collect(),
                    None => outputs::CATALOG.iter().collect(),
                })
            }
            Some(toml::Value::Array(a)) => a
                .iter()
                .enumerate()
                .map(|(i, x)| {
                    x.as_str().map(str::to_string).ok_or_else(|| {
                        self.err(format!("{key}[{i}]"), "expected an output name (a string)")
                    })
                })
                .collect::<Result<_, _>>()?,
            Some(_) => return Err(self.err(key, "expected \"all\" or an array of output names")),
        };
        let mut out: Vec<&'static Output> = Vec::new();
        let mut seen = BTreeSet::new();
        for (i, n) in names.iter().enumerate() {
            let k = format!("{key}[{i}]");
            let o = outputs::find(n).ok_or_else(|| {
                self.err(
                    &k,
                    format!(
                        "unknown output `{n}`{}; the outputs are: {}",
                        overrides::suggest(n, outputs::CATALOG.iter().map(|o| o.name)),
                        outputs::CATALOG
                            .iter()
                            .map(|o| o.name)
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                )
            })?;
            if !seen.insert(o.name) {
                return Err(self.err(&k, format!("`{n}` is listed twice")));
            }
            if let Some(d) = default {
                if o.flag {
                    return Err(self.err(
                        &k,
                        format!("`{n}` is a flag, not a number; it has no matrix"),
                    ));
                }
                if !d.contains(&o) {
                    return Err(self.err(&k, format!("`{n}` is not among outputs.columns")));
                }
            }
            out.push(o);
        }
        Ok(out)
    }

    /// `[outputs] matrices`: a sampled study writes none (many rows per grid point; its
    /// statistics per grid point are in stats.csv), and may not ask for them.
    pub(super) fn matrices(
        &self,
        spec: Option<&toml::Value>,
        columns: &[&'static Output],
        sampled: bool,
    ) -> Result<Vec<&'static Output>, StudyError> {
        let matrices = match sampled {
            true => Vec::new(),
            false => self.output_list("outputs.matrices", spec, Some(columns))?,
        };
        if sampled && spec.is_some() {
            return Err(self.err(
                "outputs.matrices",
                "a sampled design writes no contour matrices (many launches per grid point); its statistics per grid point are in stats.csv",
            ));
        }
        Ok(matrices)
    }
}
