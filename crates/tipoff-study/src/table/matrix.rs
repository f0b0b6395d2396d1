//! The contour matrices of a two-dimensional study, `<output>.csv` (first axis down, second
//! across), and the removal of those an earlier run wrote that this one does not.
//!
//! `table.json`'s `metadata.matrices` lists the outputs written as matrices. Before writing, a
//! matrix the previous `table.json` listed and this run does not write is deleted, so a name
//! dropped from `[outputs] matrices` leaves no stale `<output>.csv` behind; only files listed
//! there are ever deleted.

use std::collections::HashMap;
use std::path::Path;

use serde_json::Value as Json;

use super::stream::TABLE_JSON;
use crate::atomic::remove_if_exists;
use crate::cell::cell;
use crate::error::RunError;
use crate::outputs::{self, Output};
use crate::record::{Kept, Status};
use crate::study::Plan;

/// The outputs written as contour matrices: those of `[outputs] matrices` for a
/// two-dimensional study, none otherwise.
pub(super) fn matrices(plan: &Plan) -> &[&'static Output] {
    if plan.dims.len() == 2 {
        &plan.matrices
    } else {
        &[]
    }
}

/// The file of the matrix of output `name`: `<name>.csv`.
pub(super) fn matrix_file(name: &str) -> String {
    format!("{name}.csv")
}

/// Every file a matrix may be written to: one per output of the catalogue.
pub(super) fn matrix_files() -> impl Iterator<Item = String> {
    outputs::CATALOG.iter().map(|o| matrix_file(o.name))
}

/// The outputs the previous `dir/table.json` lists in `metadata.matrices`: `None` when the
/// file is missing, unreadable or not JSON, or has no such list.
/// Only names of the output catalogue are returned, so the list can never name another file.
fn previous_matrices(dir: &Path) -> Option<Vec<&'static str>> {
    let text = std::fs::read_to_string(dir.join(TABLE_JSON)).ok()?;
    let doc: Json = serde_json::from_str(&text).ok()?;
    let list = doc.get("metadata")?.get("matrices")?.as_array()?;
    Some(
        list.iter()
            .filter_map(|v| v.as_str().and_then(outputs::find))
            .map(|o| o.name)
            .collect(),
    )
}

/// Delete `dir/<name>.csv` for every matrix the previous `table.json` listed that is not in
/// `current`. A missing or unreadable previous table means no cleanup; a listed file that is
/// already gone is fine; failing to delete one that exists is an error.
pub(super) fn remove_stale_matrices(dir: &Path, current: &[&str]) -> Result<(), RunError> {
    let Some(previous) = previous_matrices(dir) else {
        return Ok(());
    };
    for name in previous.iter().filter(|n| !current.contains(n)) {
        remove_if_exists(&dir.join(matrix_file(name)))?;
    }
    Ok(())
}

/// The contour matrix of output `o` of a two-dimensional study: first axis down, second
/// across, an empty cell where the point has no value or is not `ok`.
pub(super) fn matrix_csv(
    plan: &Plan,
    keys: &[String],
    records: &HashMap<String, Kept>,
    o: &Output,
) -> Vec<u8> {
    let (rd, cd) = (&plan.dims[0], &plan.dims[1]);
    let (ra, ca) = (&plan.axes[rd.axes[0]], &plan.axes[cd.axes[0]]);
    let mut bytes = Vec::new();
    let mut w = csv::Writer::from_writer(&mut bytes);
    let mut head = vec![format!("{}\\{}", ra.name, ca.name)];
    head.extend(ca.values.iter().map(|v| cell(&v.label())));
    w.write_record(&head).expect("write to memory");
    for r in 0..rd.len {
        let mut line = vec![cell(&ra.values[r].label())];
        for c in 0..cd.len {
            let key = &keys[r * cd.len + c];
            // Only an ok launch has results (as in table.csv): an out-of-regime one's values
            // stay in its record.
            let v = records
                .get(key)
                .filter(|rec| rec.status == Status::Ok)
                .and_then(|rec| rec.output(o.name))
                .map(cell)
                .unwrap_or_default();
            line.push(v);
        }
        w.write_record(&line).expect("write to memory");
    }
    w.flush().expect("write to memory");
    drop(w);
    bytes
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stale_matrices_are_only_the_listed_ones() {
        let t = tempfile::TempDir::new().unwrap();
        let dir = t.path();
        for f in [
            "theta_deg.csv",
            "t_r.csv",
            "theta_dot_deg.csv",
            "notes.csv",
            "x.csv",
        ] {
            std::fs::write(dir.join(f), "old\n").unwrap();
        }
        let exists = |f: &str| dir.join(f).exists();
        // No table.json, or one without `metadata.matrices`, or not JSON: nothing is deleted.
        remove_stale_matrices(dir, &[]).unwrap();
        std::fs::write(dir.join("table.json"), r#"{"metadata": {"study": "s"}}"#).unwrap();
        remove_stale_matrices(dir, &[]).unwrap();
        std::fs::write(dir.join("table.json"), "{ not json").unwrap();
        remove_stale_matrices(dir, &[]).unwrap();
        assert!(exists("theta_deg.csv") && exists("t_r.csv") && exists("theta_dot_deg.csv"));
        // Listed and no longer written: deleted; names outside the catalogue are ignored; a
        // listed file already gone is fine.
        std::fs::write(
            dir.join("table.json"),
            r#"{"metadata": {"matrices": ["theta_deg", "t_r", "x", "../notes", "w_cg_t_r"]}}"#,
        )
        .unwrap();
        remove_stale_matrices(dir, &["theta_deg"]).unwrap();
        assert!(exists("theta_deg.csv") && !exists("t_r.csv"));
        assert!(exists("theta_dot_deg.csv") && exists("notes.csv") && exists("x.csv"));
        // A listed file that cannot be deleted (here: a directory) is an error naming it.
        std::fs::create_dir(dir.join("t_r.csv")).unwrap();
        let e = remove_stale_matrices(dir, &[]).unwrap_err();
        assert!(e.to_string().contains("t_r.csv"), "{e}");
    }
}
