//! Numbers and quoted inputs in messages: short enough to read. Every number a message gives
//! goes through `sig` (4 to 6 significant digits, an exponent outside [10⁻³, 10⁶)): `short` says
//! an input with 6 at most, so a value typed as 1e300 is said as 1e300, not as its 301 digits,
//! and `derived` a computed quantity with 4; every input a message quotes goes through `excerpt`
//! (80 characters at most, then how long it is).

/// `v` as written for a person: plain from 10⁻³ up to 10⁶, with an exponent outside, with at
/// most `digits` significant digits and no trailing zeros (`0.5`, `22.14`, `1e300`, `8.421e17`).
pub fn sig(v: f64, digits: usize) -> String {
    if !v.is_finite() || v == 0.0 {
        return if v == 0.0 { "0".into() } else { format!("{v}") };
    }
    let digits = digits.clamp(1, 17);
    let a = v.abs();
    if (1e-3..1e6).contains(&a) {
        let decimals = (digits as i32 - 1 - a.log10().floor() as i32).max(0) as usize;
        let s = trim_zeros(&format!("{v:.decimals$}"));
        // Rounding may carry to 10⁶ (999999.7): that is said with an exponent.
        if s.trim_start_matches('-').split('.').next().is_some_and(|i| i.len() <= 6) {
            return s;
        }
    }
    let s = format!("{v:.*e}", digits - 1);
    let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
    format!("{}e{e}", trim_zeros(m))
}

/// An input value as a message repeats it: 6 significant digits at most.
pub fn short(v: f64) -> String {
    sig(v, 6)
}

/// A computed quantity (a speed of sound, a ratio, a Courant number): 4 significant digits.
pub fn derived(v: f64) -> String {
    sig(v, 4)
}

/// A count (steps, particles, sites) as a person reads it: the digits up to 10⁹, an exponent
/// beyond (a count no run reaches is not spelled out).
pub fn count(n: f64) -> String {
    match n {
        n if n.is_finite() && n.abs() < 1e9 => format!("{:.0}", n.round()),
        n if n.is_finite() => short(n),
        _ => "more than can be counted".into(),
    }
}

fn trim_zeros(s: &str) -> String {
    let t = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.') } else { s };
    if t == "-0" { "0".into() } else { t.into() }
}

/// The most characters of an input a message quotes.
pub const EXCERPT_CHARS: usize = 80;

/// An input as a message quotes it: whole when at most 80 characters, otherwise its first 80
/// and how long it is ("xxxx… (40163 bytes)").
pub fn excerpt(s: &str) -> String {
    match s.char_indices().nth(EXCERPT_CHARS) {
        None => s.to_string(),
        Some((cut, _)) => format!("{}… ({} bytes)", &s[..cut], s.len()),
    }
}

/// `message` with every double-quoted part longer than 80 characters cut to its excerpt (the
/// messages of the TOML parser quote the value they refuse, whatever its length).
pub fn excerpt_quoted(message: &str) -> String {
    let mut out = String::with_capacity(message.len().min(4096));
    let mut parts = message.split('"');
    if let Some(first) = parts.next() {
        out.push_str(first);
    }
    for (k, part) in parts.enumerate() {
        out.push('"');
        // Even parts (0, 2, …) after a quote are inside quotes.
        if k % 2 == 0 { out.push_str(&excerpt(part)) } else { out.push_str(part) }
    }
    out
}

/// Whether `v` survives the conversion to f32: finite, and 0 or at least the smallest normal.
pub fn f32_representable(v: f64) -> bool {
    v.is_finite() && (v == 0.0 || (v.abs() >= f32::MIN_POSITIVE as f64 && v.abs() <= f32::MAX as f64))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_numbers() {
        assert_eq!(short(1e300), "1e300");
        assert_eq!(short(1e-300), "1e-300");
        assert_eq!(short(0.5), "0.5");
        assert_eq!(short(12.0), "12");
        assert_eq!(short(22.135944), "22.1359");
        assert_eq!(short(0.0093), "0.0093");
        assert_eq!(short(0.000123456), "1.23456e-4");
        assert_eq!(short(999999.7), "1e6");
        assert_eq!(short(123456.4), "123456");
        assert_eq!(short(-1.00000006789e23), "-1e23");
        assert_eq!(short(8.420807562e17), "8.42081e17");
        assert_eq!(short(-0.0), "0");
        assert_eq!(short(f64::NAN), "NaN");
        assert_eq!(short(f64::NEG_INFINITY), "-inf");
        assert_eq!(derived(22.135944), "22.14");
        assert_eq!(derived(4.0966), "4.097");
        assert_eq!(derived(1e-3), "0.001");
        assert_eq!(derived(8.420807562e17), "8.421e17");
        assert_eq!(count(12000.0), "12000");
        assert_eq!(count(2.5e33), "2.5e33");
        assert_eq!(count(18446744073709551615.0), "1.84467e19");
    }

    #[test]
    fn long_inputs_are_quoted_as_excerpts() {
        let long = "x".repeat(40163);
        let e = excerpt(&long);
        assert!(e.starts_with(&"x".repeat(80)) && e.ends_with("… (40163 bytes)"), "{e}");
        assert_eq!(excerpt("short"), "short");
        let m = excerpt_quoted(&format!("invalid type: string \"{long}\", expected f64"));
        assert!(m.len() < 200 && m.ends_with("\", expected f64"), "{m}");
        assert_eq!(excerpt_quoted("a \"b\" c"), "a \"b\" c");
    }
}
