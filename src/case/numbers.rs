//! Numbers in messages: short enough to read. A value typed as 1e300 is said as 1e300, not as
//! its 301 digits, and a count of steps that no run could reach is not printed at all.

/// `v` as written for a person: plain between 10⁻⁴ and 10⁶, with an exponent outside, with at
/// most 6 significant digits.
pub fn short(v: f64) -> String {
    let a = v.abs();
    if !v.is_finite() || v == 0.0 || (1e-4..1e6).contains(&a) {
        let s = format!("{v:.6}");
        let s = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s };
        if s == "-0" { "0".into() } else { s }
    } else {
        let s = format!("{v:.5e}");
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        let m = if m.contains('.') { m.trim_end_matches('0').trim_end_matches('.') } else { m };
        format!("{m}e{e}")
    }
}

/// Whether `v` survives the conversion to f32: finite, and 0 or at least the smallest normal.
pub fn f32_representable(v: f64) -> bool {
    v.is_finite() && (v == 0.0 || (v.abs() >= f32::MIN_POSITIVE as f64 && v.abs() <= f32::MAX as f64))
}

#[cfg(test)]
mod tests {
    use super::short;

    #[test]
    fn short_numbers() {
        assert_eq!(short(1e300), "1e300");
        assert_eq!(short(1e-300), "1e-300");
        assert_eq!(short(0.5), "0.5");
        assert_eq!(short(12.0), "12");
        assert_eq!(short(8.420807562e17), "8.42081e17");
        assert_eq!(short(f64::NAN), "NaN");
    }
}
