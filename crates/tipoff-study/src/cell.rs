//! How a value becomes a cell of a results file: the one home of cell formatting.
//!
//! A number is a JSON number in its shortest round-trip form, or `null` when it is not finite
//! ([`number`]); the CSV files write each JSON value as the same digits, a string as it is and
//! `null` as an empty cell ([`cell`]). So `table.csv` and `table.json`, the matrices and the
//! statistics files all show one number with the same digits.
//!
//! A string cell that a spreadsheet would read as a formula -- one starting with `=`, `+`,
//! `-`, `@`, a tab or a carriage return, such as a set label `=HYPERLINK(...)` -- is written
//! with a `'` before it, as OWASP's "CSV Injection" page recommends for CSV export: the
//! spreadsheet shows the text, it runs nothing. Only strings: numbers (`-2.35`) are never
//! touched, and the JSON files keep every string as given.

use serde_json::Value as Json;

/// A number as JSON: `null` for NaN and infinities.
pub fn number(x: f64) -> Json {
    serde_json::Number::from_f64(x).map_or(Json::Null, Json::Number)
}

/// A CSV cell: numbers in shortest round-trip form, strings as they are (a formula's first
/// character neutralised, [module docs](self)), `null` empty.
pub fn cell(v: &Json) -> String {
    match v {
        Json::Null => String::new(),
        Json::String(s) if s.starts_with(FORMULA_STARTS) => format!("'{s}"),
        Json::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// The first characters that make a spreadsheet read a cell as a formula (OWASP).
const FORMULA_STARTS: [char; 6] = ['=', '+', '-', '@', '\t', '\r'];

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
    fn formulas_in_strings_are_neutralised_numbers_untouched() {
        for s in ["=HYPERLINK(\"x\")", "+1", "-1", "@SUM(A1)", "\tx", "\rx"] {
            assert_eq!(cell(&Json::from(s)), format!("'{s}"), "{s:?}");
        }
        assert_eq!(cell(&Json::from("a=b")), "a=b");
        assert_eq!(cell(&Json::from(-2.5)), "-2.5");
    }

    #[test]
    fn numbers_that_are_not_finite_are_null() {
        assert_eq!(number(0.1), Json::from(0.1));
        assert_eq!(number(f64::NAN), Json::Null);
        assert_eq!(number(f64::INFINITY), Json::Null);
        assert_eq!(cell(&number(f64::NEG_INFINITY)), "");
    }
}
