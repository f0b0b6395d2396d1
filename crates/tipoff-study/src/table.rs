//! The result tables: `table.csv`, `table.json` and, for two-dimensional studies, the contour
//! matrices `<output>.csv`.
//!
//! They hold only what the study and the solver determine: rows in grid order, numbers in their
//! shortest round-trip form (the same digits in CSV and JSON, [`crate::cell`]), metadata without
//! dates, wall times or thread counts (those go to `run.json` and `points.jsonl`). So the bytes
//! are the same for any `--jobs` and for every rerun with the same study file and solver build.
//!
//! Columns ([`columns`]): `index`, one per axis, one per other quantity that varies across the
//! points ([`quantities`]: parameters by their `Params` names, plus the derived `d_r`, `j`,
//! `zeta_f`, `m_v`, `m_g`, `mass_ratio`, `rigidity_ratio`), `status`, the selected outputs,
//! `error`. `table.json` adds the metadata and a description of every column ([`metadata`]);
//! both are streamed row by row ([`stream`]); the matrices are [`matrix`]'s.

mod columns;
mod matrix;
mod metadata;
mod quantities;
mod stream;

use std::collections::HashMap;
use std::path::Path;

use crate::atomic::{write_atomic, write_atomic_with};
use crate::error::RunError;
use crate::record::{Kept, SolverId, Totals};
use crate::study::Plan;
use columns::{columns, Rows};
use matrix::{matrices, matrix_csv, matrix_file, matrix_files, remove_stale_matrices};
pub use metadata::unit as quantity_unit;
use quantities::Quantities;
use stream::{table_json_head, write_table_csv, write_table_json};
pub use stream::{TABLE_CSV, TABLE_JSON};

/// Every file the table writer may write: `table.csv`, `table.json` and a matrix of every
/// output of the catalogue.
pub fn files() -> impl Iterator<Item = String> {
    [TABLE_CSV, TABLE_JSON]
        .into_iter()
        .map(String::from)
        .chain(matrix_files())
}

/// Write `table.csv`, `table.json` and the matrices into `dir`, first deleting the matrices the
/// previous `table.json` listed that this run no longer writes. `keys[i]` is the record key of
/// grid point `i`. Per-point work runs on the current rayon pool.
///
/// The steps: find which quantities vary ([`Quantities`]), choose the columns, count the
/// statuses, drop the stale matrices, then write `table.csv`, `table.json` and the matrices,
/// each streamed row by row from the same [`Rows`] (no table is ever held in memory whole: a
/// 10^6-point `table.json` is ~1 GB).
pub fn write_tables(
    plan: &Plan,
    keys: &[String],
    records: &HashMap<String, Kept>,
    dir: &Path,
    id: &SolverId,
) -> Result<Totals, RunError> {
    let quantities = Quantities::of(plan);
    let columns = columns(plan, &quantities);
    let rows = Rows {
        plan,
        keys,
        records,
        columns: &columns,
        quantities: &quantities,
    };
    let totals = rows.totals();
    let matrices = matrices(plan);
    let matrix_names: Vec<&str> = matrices.iter().map(|o| o.name).collect();
    remove_stale_matrices(dir, &matrix_names)?;

    write_atomic_with(&dir.join(TABLE_CSV), |f| write_table_csv(f, &rows))?;
    let metadata = metadata::metadata(plan, id, &quantities, &totals, &matrix_names);
    let head = table_json_head(metadata, plan, &columns)?;
    write_atomic_with(&dir.join(TABLE_JSON), |f| write_table_json(f, &head, &rows))?;
    for o in matrices {
        write_atomic(
            &dir.join(matrix_file(o.name)),
            &matrix_csv(plan, keys, records, o),
        )?;
    }
    Ok(totals)
}
