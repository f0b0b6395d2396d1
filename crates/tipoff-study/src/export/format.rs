//! The formatting the statistics files share: intervals, percent keys, and their CSV and JSON
//! bytes (cells as [`crate::cell`] writes them).

use serde_json::Value as Json;

use crate::cell::{cell, number};
use crate::error::RunError;
use crate::text::num;

/// `[lo, hi]` as JSON.
pub(crate) fn pair(lo: f64, hi: f64) -> Json {
    Json::Array(vec![number(lo), number(hi)])
}

/// A percent level as a key: `0.1`, `1`, `99.9`.
pub(crate) fn percent_key(p: f64) -> String {
    num(p)
}

/// Pretty JSON with a final newline.
pub(crate) fn json_bytes(doc: &Json, what: &'static str) -> Result<Vec<u8>, RunError> {
    let mut bytes =
        serde_json::to_vec_pretty(doc).map_err(|source| RunError::Serialise { what, source })?;
    bytes.push(b'\n');
    Ok(bytes)
}

/// CSV bytes of a header and rows of JSON cells ([`cell`]).
pub(crate) fn csv_bytes(header: &[String], rows: &[Vec<Json>]) -> Vec<u8> {
    let mut bytes = Vec::new();
    let mut w = csv::Writer::from_writer(&mut bytes);
    w.write_record(header).expect("write to memory");
    for row in rows {
        w.write_record(row.iter().map(cell))
            .expect("write to memory");
    }
    w.flush().expect("write to memory");
    drop(w);
    bytes
}
