//! The error of a parameter set that breaks a rule of the model, and the way every message
//! of the crate writes numbers (shortest round-trip digits).
//!
//! A leaf module: the rules that produce the error ([`crate::Params::validate`],
//! [`crate::Regime::validate`]), the messages that write numbers ([`crate::regime`]) and
//! [`crate::error`] (whose [`crate::SolveError::Param`] wraps it, and which re-exports it)
//! all sit above it.

/// A parameter set that breaks a rule of the model.
///
/// Numbers, in `value` and in `rule`, are written in shortest round-trip form (the fewest
/// digits that parse back to the same `f64`; plain for `1e-5 <= |x| < 1e16`, else with an
/// exponent): `1e308`, not its 309 digits.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid parameter `{field}` = {value}: {rule}")]
pub struct ParamError {
    /// Name of the offending field as spelled in [`crate::Params`] (dotted for nested fields,
    /// e.g. `solver.rtol`).
    pub field: &'static str,
    /// The offending value, as given (a number in shortest round-trip form: parsing it gives
    /// the value back bit for bit).
    pub value: String,
    /// The rule it breaks, in words.
    pub rule: String,
}

impl ParamError {
    pub(crate) fn new(field: &'static str, value: impl Shown, rule: impl Into<String>) -> Self {
        Self {
            field,
            value: value.shown(),
            rule: rule.into(),
        }
    }
}

/// A value a [`ParamError`] can carry: `f64` through [`Num`], integers as they are.
pub(crate) trait Shown {
    /// The value as the error shows it.
    fn shown(self) -> String;
}

impl Shown for f64 {
    fn shown(self) -> String {
        Num(self).to_string()
    }
}

impl Shown for String {
    fn shown(self) -> String {
        self
    }
}

impl Shown for usize {
    fn shown(self) -> String {
        self.to_string()
    }
}

/// An `f64` written as the messages of [`ParamError`] write numbers: the shortest digits that
/// parse back to the same bits (Ryu), in plain decimal for `1e-5 <= |x| < 1e16` and with an
/// exponent otherwise (`1e308`, `5e-324`, `1.2e-14`), without a trailing `.0` (`4`, not
/// `4.0`: integers read as `Display` writes them); `NaN`, `inf`, `-inf` as `Display` does.
/// Rust's `Display` for `f64` never uses an exponent, so it writes 1e308 with 309 digits.
///
/// The one home of number-to-text in messages: the study engine's messages and `sweep check`
/// print numbers through it too.
///
/// ```
/// assert_eq!(tipoff::Num(2.5).to_string(), "2.5");
/// assert_eq!(tipoff::Num(1e308).to_string(), "1e308");
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Num(pub f64);

impl std::fmt::Display for Num {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let x = self.0;
        if !x.is_finite() {
            return write!(f, "{x}");
        }
        let mut buf = ryu::Buffer::new();
        let s = buf.format_finite(x);
        f.write_str(s.strip_suffix(".0").unwrap_or(s))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Expected strings: the shortest decimal that rounds to the value (the literal itself
    /// for these, by construction of f64 literals), placed by the rule of [`Num`].
    #[test]
    fn numbers_are_shortest_round_trip() {
        for (x, expected) in [
            (1e308, "1e308"),
            (5e-324, "5e-324"),
            (f64::MAX, "1.7976931348623157e308"),
            (f64::MIN_POSITIVE, "2.2250738585072014e-308"),
            (-1e300, "-1e300"),
            (1e-14, "1e-14"),
            (1.2e-14, "1.2e-14"),
            // The plain-decimal range 1e-5 <= |x| < 1e16, both ends.
            (1e-5, "0.00001"),
            (9.99e-6, "9.99e-6"),
            (1e16, "1e16"),
            (9999999999999998.0, "9999999999999998"),
            (1.2e15, "1200000000000000"),
            // Integers without ".0", as Display writes them.
            (4.0, "4"),
            (-1.0, "-1"),
            (0.0, "0"),
            (-0.0, "-0"),
            (15000.0, "15000"),
            (0.1, "0.1"),
            (0.1 + 0.2, "0.30000000000000004"),
            (-2.3505123456789, "-2.3505123456789"),
            (f64::NAN, "NaN"),
            (f64::INFINITY, "inf"),
            (f64::NEG_INFINITY, "-inf"),
        ] {
            assert_eq!(Num(x).to_string(), expected, "Num({x:e})");
        }
    }

    /// Every written number parses back to the same bits, over values spread across the whole
    /// range (powers of ten times a few mantissas, and the neighbours of each).
    #[test]
    fn numbers_round_trip() {
        for e in -324..=308 {
            for m in [1.0, 1.5, 2.5, 3.7, 9.999_999_999_999_999] {
                let x: f64 = format!("{m}e{e}").parse().unwrap();
                let next = f64::from_bits(x.to_bits() + 1);
                for y in [x, next, -x].into_iter().filter(|y| y.is_finite()) {
                    let s = Num(y).to_string();
                    let back: f64 = s.parse().unwrap();
                    assert_eq!(back.to_bits(), y.to_bits(), "{y:e} written as {s}");
                    // At most 17 significant digits and 4 zeros after the point (1e-5 plain).
                    assert!(s.len() <= 24, "{y:e} written as {s} ({} chars)", s.len());
                }
            }
        }
    }

    #[test]
    fn error_values() {
        let e = ParamError::new("xi_v", 1e308, "a damping ratio must lie in [0, 1)");
        assert_eq!(e.value, "1e308");
        assert_eq!(
            e.to_string(),
            "invalid parameter `xi_v` = 1e308: a damping ratio must lie in [0, 1)"
        );
        assert_eq!(ParamError::new("n_v", 201_usize, "r").value, "201");
    }
}
