//! How a value becomes a cell of a results file: the one home of cell formatting.
//!
//! A number is a JSON number in its shortest round-trip form, or `null` when it is not finite
//! ([`number`]); the CSV files write each JSON value as the same digits, a string as it is and
//! `null` as an empty cell ([`cell`]). So `table.csv` and `table.json`, the matrices and the
//! statistics files all show one number with the same digits.

use serde_json::Value as Json;

/// A number as JSON: `null` for NaN and infinities.
pub fn number(x: f64) -> Json {
    serde_json::Number::from_f64(x).map_or(Json::Null, Json::Number)
}

/// A CSV cell: numbers in shortest round-trip form, strings as they are, `null` empty.
pub fn cell(v: &Json) -> String {
    match v {
        Json::Null => String::new(),
        Json::String(s) => s.clone(),
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_are_shortest_round_trip() {
        assert_eq!(cell(&Json::from(4.0)), "4.0");
        assert_eq!(cell(&Json::from(0.1)), "0.1");
        assert_eq!(cell(&Json::from(1.2e15)), "1200000000000000.0");
        assert_eq!(cell(&Json::from(1.2e16)), "1.2e+16");
        assert_eq!(cell(&Json::from(1e-8)), "1e-8");
        assert_eq!(cell(&Json::from(-2.3505123456789)), "-2.3505123456789");
        assert_eq!(cell(&Json::from(17u64)), "17");
        assert_eq!(cell(&Json::Null), "");
        assert_eq!(cell(&Json::from("EI01")), "EI01");
        assert_eq!(cell(&Json::Bool(true)), "true");
    }

    #[test]
    fn numbers_that_are_not_finite_are_null() {
        assert_eq!(number(0.1), Json::from(0.1));
        assert_eq!(number(f64::NAN), Json::Null);
        assert_eq!(number(f64::INFINITY), Json::Null);
        assert_eq!(cell(&number(f64::NEG_INFINITY)), "");
    }
}
