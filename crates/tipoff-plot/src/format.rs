//! Numbers as figures write them, each function for one kind of text:
//!
//! - [`Fixed`]: tick and contour-level labels, with the decimals their step needs (`0.3`,
//!   never `0.30000000000000004`), so every label of an axis has as many;
//! - [`shortest`]: a value rounded to 10 significant digits in its shortest form (log-axis
//!   ticks, and the scientific labels of [`Fixed`]);
//! - [`typeset_number`]: a number for a legend, powers of ten as `×10ⁿ` (`1.2×10⁶`);
//! - [`four_digits`]: four significant digits, for the notes and marker labels of the charts
//!   of sampled studies (`P50 = -27.88`).
//!
//! The text of messages and tables is the study engine's, not this.

/// `v` rounded to 10 significant digits, printed in shortest form: plain for
/// `1e-4 <= |v| < 1e6` (`0.3`, `12`), exponent form outside (`1.2e6`, `5e-7`); `-0` as `0`.
pub fn shortest(v: f64) -> String {
    let r: f64 = format!("{v:.9e}").parse().unwrap_or(v);
    let a = r.abs();
    if a != 0.0 && !(1e-4..1e6).contains(&a) {
        return format!("{r:e}");
    }
    let s = format!("{r}");
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

/// A number for a legend: [`shortest`], powers of ten as `×10ⁿ` with a superscript exponent
/// (1.2e6 -> `1.2×10⁶`, 1e15 -> `10¹⁵`, 2.5e-5 -> `2.5×10⁻⁵`).
pub fn typeset_number(v: f64) -> String {
    let s = shortest(v);
    let Some((mant, exp)) = s.split_once('e') else {
        return s;
    };
    let sup: String = exp.chars().map(superscript).collect();
    match mant {
        "1" => format!("10{sup}"),
        "-1" => format!("-10{sup}"),
        m => format!("{m}×10{sup}"),
    }
}

/// The superscript of a digit or a minus sign; any other character as it is.
fn superscript(c: char) -> char {
    match c {
        '-' => '⁻',
        '0' => '⁰',
        '1' => '¹',
        '2' => '²',
        '3' => '³',
        '4' => '⁴',
        '5' => '⁵',
        '6' => '⁶',
        '7' => '⁷',
        '8' => '⁸',
        '9' => '⁹',
        c => c,
    }
}

/// Four significant digits, for the notes and marker labels of a chart (percentiles, limits,
/// means): fixed decimals for magnitudes from 1e-4 to about 1e7 (`-27.88`, `0.0001000`,
/// `12345`), exponent form beyond (`1.500e-7`); zero and non-finite values as Rust prints
/// them (`0`, `NaN`, `inf`).
pub fn four_digits(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let digits = 4 - 1 - x.abs().log10().floor() as i32;
    if (-4..=8).contains(&digits) {
        format!("{:.*}", digits.max(0) as usize, x)
    } else {
        format!("{x:.3e}")
    }
}

/// Decimals needed to print multiples of `step` exactly (at most 12).
fn decimals(step: f64) -> usize {
    (0..12)
        .find(|&d| {
            let s = step * 10f64.powi(d as i32);
            (s - s.round()).abs() < 1e-6 * s.abs().max(1.0)
        })
        .unwrap_or(12)
}

/// The labels of values that are multiples of one step (the ticks of a linear axis, the levels
/// of a contour map): every label with the decimals the step needs, or, for large values or
/// tiny steps, [`shortest`]'s exponent form.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Fixed {
    decimals: usize,
    scientific: bool,
}

impl Fixed {
    /// For values `step` apart, up to `max_abs` in magnitude.
    pub fn new(step: f64, max_abs: f64) -> Self {
        Fixed {
            decimals: decimals(step),
            scientific: max_abs >= 1e6 || (step < 1e-4 && step > 0.0),
        }
    }

    /// The label of `v` (`-0.00` as `0.00`).
    pub fn text(&self, v: f64) -> String {
        if self.scientific {
            return shortest(v);
        }
        let s = format!("{v:.*}", self.decimals);
        if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
            s[1..].to_string()
        } else {
            s
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed_labels_have_the_decimals_of_their_step() {
        let f = Fixed::new(0.1, 0.7);
        let labels: Vec<String> = [0.0, 0.1, 0.30000000000000004, 0.7]
            .iter()
            .map(|v| f.text(*v))
            .collect();
        assert_eq!(labels, ["0.0", "0.1", "0.3", "0.7"]);
        assert_eq!(Fixed::new(2.5, 10.0).text(7.5), "7.5");
        assert_eq!(Fixed::new(5.0, 10.0).text(-0.0), "0");
        assert_eq!(Fixed::new(2e4, 1e5).text(60000.0), "60000");
        assert_eq!(Fixed::new(2e5, 2e6).text(1.2e6), "1.2e6");
        assert_eq!(decimals(0.25), 2);
    }

    #[test]
    fn shortest_rounds_to_ten_digits() {
        assert_eq!(shortest(0.30000000000000004), "0.3");
        assert_eq!(shortest(-0.0), "0");
        assert_eq!(shortest(1.2e6), "1.2e6");
        assert_eq!(shortest(5e-7), "5e-7");
        assert_eq!(shortest(12.0), "12");
    }

    #[test]
    fn legend_numbers_write_powers_of_ten() {
        assert_eq!(typeset_number(1.2e6), "1.2×10⁶");
        assert_eq!(typeset_number(1.2e15), "1.2×10¹⁵");
        assert_eq!(typeset_number(1e15), "10¹⁵");
        assert_eq!(typeset_number(-1e15), "-10¹⁵");
        assert_eq!(typeset_number(3.7), "3.7");
        assert_eq!(typeset_number(2.5e-5), "2.5×10⁻⁵");
    }

    #[test]
    fn four_digits_keep_four_significant_digits() {
        assert_eq!(four_digits(-27.8787), "-27.88");
        assert_eq!(four_digits(0.0001), "0.0001000");
        assert_eq!(four_digits(12345.0), "12345");
        assert_eq!(four_digits(1.5e-7), "1.500e-7");
        assert_eq!(four_digits(0.0), "0");
        assert_eq!(four_digits(f64::NAN), "NaN");
    }
}
