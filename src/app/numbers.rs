//! Numbers as the reports print them: `Num(x)` formats like `x` (precision, `+` flag, width),
//! except that a value that is zero to the printed precision is printed as 0, never "-0.0000"
//! or "+0.0", and a value of 10⁶ or more as `short` says it (`1.23457e7`).

use std::fmt;

/// The one formatter of numbers and quoted inputs in messages (the case crate's, shared).
pub use sloshsph_case::numbers::{count, derived, excerpt, excerpt_quoted, short};

/// An `f64` that never prints as a negative (or signed) zero.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.0;
        // A table's fixed decimals would spell out every digit of a huge value (a blow-up's):
        // from 10⁶ on it is said as messages say it, with an exponent.
        if !v.is_finite() || v.abs() >= 1e6 {
            return pad(f, &short(v));
        }
        let digits = match f.precision() {
            Some(p) => format!("{:.*}", p, v.abs()),
            None => format!("{}", v.abs()),
        };
        let zero = digits.bytes().all(|b| b == b'0' || b == b'.');
        let sign = match (zero, v.is_sign_negative()) {
            (true, _) => "",
            (false, true) => "-",
            (false, false) if f.sign_plus() => "+",
            (false, false) => "",
        };
        pad(f, &format!("{sign}{digits}"))
    }
}

/// `s` right-aligned in the formatter's width (numbers are right-aligned by default).
fn pad(f: &mut fmt::Formatter<'_>, s: &str) -> fmt::Result {
    let width = f.width().unwrap_or(0);
    let n = s.chars().count();
    match f.align() {
        Some(fmt::Alignment::Left) => write!(f, "{s}{}", " ".repeat(width.saturating_sub(n))),
        _ => write!(f, "{}{s}", " ".repeat(width.saturating_sub(n))),
    }
}

#[cfg(test)]
mod tests {
    use super::Num;

    #[test]
    fn zero_to_the_printed_precision_prints_without_a_sign() {
        assert_eq!(format!("{:.4}", Num(-0.0)), "0.0000");
        assert_eq!(format!("{:.1}", Num(-0.00004)), "0.0");
        assert_eq!(format!("{:+.1}", Num(-0.04)), "0.0");
        assert_eq!(format!("{:+.1}", Num(0.0)), "0.0");
        assert_eq!(format!("{:.0}", Num(-0.3)), "0");
        assert_eq!(format!("{:+.2}", Num(1.5)), "+1.50");
        assert_eq!(format!("{:.3}", Num(-2.25)), "-2.250");
        assert_eq!(format!("{:8.1}", Num(-3.0)), "    -3.0");
        assert_eq!(format!("{:.2}", Num(f64::NAN)), "NaN");
        assert_eq!(format!("{}", Num(-0.0)), "0");
        assert_eq!(format!("{:.4}", Num(-1.00000006789e23)), "-1e23");
    }
}
