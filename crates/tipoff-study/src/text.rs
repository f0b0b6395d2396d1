//! The text of messages and tables: numbers in shortest round-trip form, user-given strings
//! shortened to a readable excerpt, TOML and JSON values as a reader writes them, dotted keys.

use serde_json::Value as Json;

/// A number as messages (and `sweep check`) print it: [`tipoff::Num`], the solver's form of
/// the numbers in its parameter errors -- the shortest decimal that reads back as the same
/// `f64`, plain for moderate magnitudes (`2.5`, `12`, `0.001`), in exponent form outside
/// `1e-5 <= |x| < 1e16` (`1e308`, `5e-324`, `1.2e-7`), where the plain form runs to hundreds
/// of digits. The switch points are those of the JSON numbers of the tables (serde_json's);
/// unlike JSON, a whole number has no `.0` (`12`, as it is written) and a positive exponent
/// no `+` (`1e308`, where JSON writes `1e+308`).
pub fn num(x: f64) -> String {
    tipoff::Num(x).to_string()
}

/// A TOML value as messages print it: numbers through [`num`], strings quoted and shortened
/// by [`excerpt`], anything else in TOML syntax.
pub fn toml_text(v: &toml::Value) -> String {
    match v {
        toml::Value::Float(f) => num(*f),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::String(s) => format!("\"{}\"", excerpt(s)),
        other => excerpt(&other.to_string()),
    }
}

/// Most characters of a user-given string that a message repeats (see [`excerpt`]).
pub const EXCERPT_CHARS: usize = 60;

/// A user-given string as a message repeats it: whole if it has at most [`EXCERPT_CHARS`]
/// characters, else its start, `...` and its length in bytes (a 10 MB name is not repeated).
pub fn excerpt(s: &str) -> String {
    if s.chars().count() <= EXCERPT_CHARS {
        return s.to_string();
    }
    let head: String = s.chars().take(EXCERPT_CHARS - 20).collect();
    format!("{head}... ({} bytes)", s.len())
}

/// `prefix.key`, or `key` for an empty prefix.
pub fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_string()
    } else {
        format!("{prefix}.{key}")
    }
}

/// A JSON value as plain text (strings unquoted).
pub fn json_text(v: &Json) -> String {
    match v {
        Json::String(s) => s.clone(),
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_in_shortest_round_trip_form() {
        let cases = [
            (2.5, "2.5"),
            (12.0, "12"),
            (4.0, "4"),
            (3.95, "3.95"),
            (0.1, "0.1"),
            (0.30000000000000004, "0.30000000000000004"),
            (1.2e7, "12000000"),
            (1.2e15, "1200000000000000"),
            (1e16, "1e16"),
            (1e308, "1e308"),
            (f64::MAX, "1.7976931348623157e308"),
            (-1e300, "-1e300"),
            (1e-5, "0.00001"),
            (9.9e-6, "9.9e-6"),
            (5e-324, "5e-324"),
            (2.2250738585072014e-308, "2.2250738585072014e-308"),
            (0.0, "0"),
            (f64::INFINITY, "inf"),
            (f64::NEG_INFINITY, "-inf"),
        ];
        for (x, text) in cases {
            assert_eq!(num(x), text, "{x:?}");
            assert_eq!(num(x).parse::<f64>().unwrap(), x, "{text} round-trips");
        }
        assert_eq!(num(f64::NAN), "NaN");
    }

    #[test]
    fn long_strings_are_excerpted() {
        assert_eq!(excerpt("guideway_length"), "guideway_length");
        let long = "x".repeat(10 << 20);
        let e = excerpt(&long);
        assert_eq!(e, format!("{}... (10485760 bytes)", "x".repeat(40)));
        assert_eq!(
            excerpt(&"é".repeat(61)),
            format!("{}... (122 bytes)", "é".repeat(40))
        );
        assert_eq!(toml_text(&toml::Value::Float(5e-324)), "5e-324");
        assert_eq!(toml_text(&toml::Value::String("a".into())), "\"a\"");
        assert_eq!(toml_text(&toml::Value::Integer(-3)), "-3");
    }
}
