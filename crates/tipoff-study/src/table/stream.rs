//! `table.csv` and `table.json`, streamed row by row (a 10^6-point `table.json` is ~1 GB, never
//! held in memory): the bytes `serde_json::to_vec_pretty` and the `csv` writer give the whole
//! document.

use std::io::Write;

use serde_json::{json, Value as Json};

use super::columns::{Column, Rows};
use super::metadata::column_metadata;
use crate::cell::cell;
use crate::error::RunError;
use crate::study::Plan;

/// The file name of the CSV table.
pub const TABLE_CSV: &str = "table.csv";
/// The file name of the JSON table.
pub const TABLE_JSON: &str = "table.json";

/// `table.csv`: a plain CSV, the header on line 1, then one row per point. Everything else
/// (study, solver, grid, model options, totals, units) is in `table.json`, so any CSV reader
/// takes the file with no options.
pub(super) fn write_table_csv(out: impl Write, rows: &Rows) -> std::io::Result<()> {
    let mut w = csv::Writer::from_writer(std::io::BufWriter::with_capacity(1 << 20, out));
    w.write_record(rows.columns.iter().map(|c| c.name.as_str()))?;
    for i in 0..rows.len() {
        w.write_record(rows.row(i).iter().map(cell))?;
    }
    w.flush()
}

/// The indentation of `serde_json::to_vec_pretty`, which `table.json` is written in.
const INDENT: &[u8] = b"  ";

/// `table.json` up to its rows: format, metadata and column descriptions, pretty-printed, and
/// `"rows": ` (the rows follow, [`write_table_json`]).
pub(super) fn table_json_head(
    metadata: Json,
    plan: &Plan,
    columns: &[Column],
) -> Result<Vec<u8>, RunError> {
    let doc = json!({
        "format": "tipoff-sweep-table/1",
        "metadata": metadata,
        "columns": columns.iter().map(|c| column_metadata(plan, c)).collect::<Vec<_>>(),
        "rows": [],
    });
    let mut bytes = serde_json::to_vec_pretty(&doc).map_err(|source| RunError::Serialise {
        what: "table.json",
        source,
    })?;
    let tail = b"[]\n}";
    assert!(
        bytes.ends_with(tail),
        "the document ends with its empty rows"
    );
    bytes.truncate(bytes.len() - tail.len());
    Ok(bytes)
}

/// `table.json`: `head` ([`table_json_head`]), then the rows as objects, one at a time, in the
/// bytes `serde_json::to_vec_pretty` gives the whole document: each row pretty-printed on its
/// own and indented two levels deeper (a JSON text has no newline but those the formatter
/// writes, strings escape theirs), then a newline.
pub(super) fn write_table_json(out: impl Write, head: &[u8], rows: &Rows) -> std::io::Result<()> {
    let mut w = std::io::BufWriter::with_capacity(1 << 20, out);
    let deeper = [b"\n".as_slice(), INDENT, INDENT].concat();
    w.write_all(head)?;
    w.write_all(b"[")?;
    let mut text = Vec::new();
    for i in 0..rows.len() {
        w.write_all(if i == 0 { b"" } else { b"," })?;
        w.write_all(&deeper)?;
        text.clear();
        let formatter = serde_json::ser::PrettyFormatter::with_indent(INDENT);
        let mut ser = serde_json::Serializer::with_formatter(&mut text, formatter);
        serde::Serialize::serialize(&rows.object(i), &mut ser)?;
        for line in text.split(|b| *b == b'\n').enumerate() {
            if line.0 > 0 {
                w.write_all(&deeper)?;
            }
            w.write_all(line.1)?;
        }
    }
    if rows.len() > 0 {
        w.write_all(b"\n")?;
        w.write_all(INDENT)?;
    }
    w.write_all(b"]\n}\n")?;
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::super::columns::columns;
    use super::super::quantities::Quantities;
    use super::*;
    use crate::record::{self, Kept, PointRecord, Status};
    use serde_json::Map;
    use std::collections::HashMap;
    use std::path::Path;

    /// `table.csv` written whole, in memory: the reference [`write_table_csv`] must equal.
    fn table_csv_in_memory(columns: &[Column], rows: &[Vec<Json>]) -> Vec<u8> {
        let mut bytes = Vec::new();
        let mut w = csv::Writer::from_writer(&mut bytes);
        w.write_record(columns.iter().map(|c| c.name.as_str()))
            .expect("write to memory");
        for row in rows {
            w.write_record(row.iter().map(cell))
                .expect("write to memory");
        }
        w.flush().expect("write to memory");
        drop(w);
        bytes
    }

    /// `table.json` as one `serde_json::Value` document, pretty-printed whole: the reference
    /// [`write_table_json`] must equal.
    fn table_json_in_memory(
        metadata: Json,
        plan: &Plan,
        columns: &[Column],
        rows: &[Vec<Json>],
    ) -> Vec<u8> {
        let json_rows: Vec<Json> = rows
            .iter()
            .map(|row| {
                Json::Object(
                    columns
                        .iter()
                        .zip(row)
                        .map(|(c, v)| (c.name.clone(), v.clone()))
                        .collect(),
                )
            })
            .collect();
        let doc = json!({
            "format": "tipoff-sweep-table/1",
            "metadata": metadata,
            "columns": columns.iter().map(|c| column_metadata(plan, c)).collect::<Vec<_>>(),
            "rows": json_rows,
        });
        let mut bytes = serde_json::to_vec_pretty(&doc).unwrap();
        bytes.push(b'\n');
        bytes
    }

    /// A record of point `i` with `status`, `error` and, if `ok`-like, every output of the
    /// plan's columns (one missing, one a flag).
    fn kept(plan: &Plan, i: usize, status: Status, error: Option<&str>) -> Kept {
        let outputs: Map<String, Json> = plan
            .columns
            .iter()
            .skip(1)
            .enumerate()
            .map(|(j, o)| {
                let v = if o.flag {
                    Json::Bool(j % 2 == 0)
                } else {
                    Json::from(0.1 + 0.2 * (i * 7 + j) as f64 - 1e-9)
                };
                (o.name.to_string(), v)
            })
            .collect();
        let rec = PointRecord {
            study: plan.name.clone(),
            plan: plan.resume_sha256.clone(),
            key: format!("k{i}"),
            index: i,
            axes: Map::new(),
            status,
            error: error.map(String::from),
            wall_ms: 1.0,
            outputs: (status != Status::Invalid).then_some(outputs),
            params: serde_json::value::RawValue::from_string("{}".into()).unwrap(),
            derived: Map::new(),
            sum: None,
        };
        let at = record::LineAt {
            file: std::sync::Arc::from(Path::new("points.jsonl")),
            offset: 0,
            len: 0,
        };
        Kept::of(rec, plan, at)
    }

    /// The streamed `table.csv` and `table.json` equal, byte for byte, the documents written
    /// whole: rows of every status, a missing record, errors with quotes, a newline
    /// and non-ASCII text, nested metadata with empty objects and arrays; and for a study of
    /// one point.
    #[test]
    fn streamed_tables_equal_the_in_memory_ones() {
        let two_axes = r#"
            [[axis]]
            param = "mass_ratio"
            from = 0.5
            to = 2.0
            steps = 2
            scale = "log"

            [[axis]]
            param = "l_g"
            from = 7.5
            to = 8.0
            steps = 1

            [outputs]
            columns = ["theta_deg", "t_r", "contact_pulled", "min_lambda_1", "steps"]
        "#;
        let one_point = "[base]\nl_g = 7.0\n";
        for text in [two_axes, one_point] {
            let plan = Plan::from_str(text, Path::new("s.toml")).unwrap();
            let keys: Vec<String> = (0..plan.len()).map(|i| format!("k{i}")).collect();
            let errors = [
                (Status::Ok, None),
                (
                    Status::OutOfRegime,
                    Some("|theta| = 0.3 \"rad\" > 0.26\nline two, \u{3b8}"),
                ),
                (Status::Failed, Some("step budget, \\ backslash")),
                (Status::Invalid, Some("l_g: must exceed l_v")),
                (Status::Ok, None),
            ];
            let records: HashMap<String, Kept> = (0..plan.len())
                .filter(|i| i % 6 != 5)
                .map(|i| {
                    let (status, error) = errors[i % 6];
                    (keys[i].clone(), kept(&plan, i, status, error))
                })
                .collect();
            let quantities = Quantities::of(&plan);
            let columns = columns(&plan, &quantities);
            let rows = Rows {
                plan: &plan,
                keys: &keys,
                records: &records,
                columns: &columns,
                quantities: &quantities,
            };
            let all: Vec<Vec<Json>> = (0..rows.len()).map(|i| rows.row(i)).collect();
            let metadata = json!({
                "study": "s",
                "nested": {"a": [1, {"b": null, "c": []}], "d": {}},
                "totals": rows.totals(),
                "fixed": quantities.fixed(),
            });

            let mut csv = Vec::new();
            write_table_csv(&mut csv, &rows).unwrap();
            let expected = table_csv_in_memory(&columns, &all);
            assert_eq!(
                String::from_utf8(csv).unwrap(),
                String::from_utf8(expected).unwrap()
            );

            let head = table_json_head(metadata.clone(), &plan, &columns).unwrap();
            let mut streamed = Vec::new();
            write_table_json(&mut streamed, &head, &rows).unwrap();
            let expected = table_json_in_memory(metadata, &plan, &columns, &all);
            assert_eq!(
                String::from_utf8(streamed).unwrap(),
                String::from_utf8(expected).unwrap()
            );
        }
    }
}
