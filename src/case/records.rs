//! Ground-acceleration records: CSV, PEER NGA `.AT2` and K-NET/KiK-net ASCII, read into a
//! uniformly or non-uniformly sampled history in m/s², interpolated linearly in time.
//!
//! Every error names the file and the line and says what was expected. Record lengths are capped
//! (`MAX_SAMPLES`) so that a small file cannot ask for a huge allocation.

use std::fmt;
use std::path::Path;

/// Standard gravity used to convert records given in g, m/s².
pub const G0: f64 = 9.80665;
/// The most samples a record may hold.
pub const MAX_SAMPLES: usize = 10_000_000;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RecordFormat {
    Csv,
    At2,
    Knet,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Units {
    MetresPerSecond2,
    G,
    Gal,
}

impl Units {
    pub fn to_si(self) -> f64 {
        match self {
            Units::MetresPerSecond2 => 1.0,
            Units::G => G0,
            Units::Gal => 0.01,
        }
    }
}

/// A record error: file, 1-based line (when one applies) and what is wrong.
#[derive(Clone, Debug, PartialEq)]
pub struct RecordError {
    pub file: String,
    pub line: Option<usize>,
    pub message: String,
}

impl fmt::Display for RecordError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(l) => write!(f, "{}:{}: {}", self.file, l, self.message),
            None => write!(f, "{}: {}", self.file, self.message),
        }
    }
}

/// Acceleration samples (m/s²) at times t (s, ascending, from 0 at the first sample).
#[derive(Clone, Debug, PartialEq)]
pub struct Record {
    pub t: Vec<f64>,
    pub a: Vec<f64>,
}

impl Record {
    /// Linear interpolation; 0 before the first and after the last sample.
    pub fn at(&self, t: f64) -> f64 {
        if self.t.is_empty() || t < self.t[0] || t > *self.t.last().unwrap() {
            return 0.0;
        }
        let k = self.t.partition_point(|&x| x <= t);
        if k == 0 {
            return self.a[0];
        }
        if k >= self.t.len() {
            return *self.a.last().unwrap();
        }
        let (t0, t1) = (self.t[k - 1], self.t[k]);
        let w = if t1 > t0 { (t - t0) / (t1 - t0) } else { 0.0 };
        self.a[k - 1] * (1.0 - w) + self.a[k] * w
    }

    pub fn duration(&self) -> f64 {
        self.t.last().copied().unwrap_or(0.0)
    }

    /// Reads a record. `column` (CSV only): a header name or a 1-based column number of the
    /// acceleration; the time is the first column. `units` applies to CSV (AT2 and K-NET say theirs).
    pub fn read(path: &Path, format: RecordFormat, column: Option<&str>, units: Units) -> Result<Record, RecordError> {
        let file = path.display().to_string();
        let text = read_regular_text(path, crate::bounded::MAX_RECORD_BYTES).map_err(|message| RecordError {
            file: file.clone(),
            line: None,
            message,
        })?;
        match format {
            RecordFormat::Csv => parse_csv(&file, &text, column, units),
            RecordFormat::At2 => parse_at2(&file, &text),
            RecordFormat::Knet => parse_knet(&file, &text),
        }
    }
}

/// Reads a text file of at most `cap` bytes (see `crate::bounded`).
pub fn read_regular_text(path: &Path, cap: u64) -> Result<String, String> {
    crate::bounded::read_text(path, cap)
}

fn err(file: &str, line: usize, message: impl Into<String>) -> RecordError {
    RecordError { file: file.to_string(), line: Some(line), message: message.into() }
}

fn number(file: &str, line: usize, s: &str, what: &str) -> Result<f64, RecordError> {
    let v: f64 = s.trim().parse().map_err(|_| err(file, line, format!("{what} {:?} is not a number", s.trim())))?;
    if v.is_finite() { Ok(v) } else { Err(err(file, line, format!("{what} {v} is not finite"))) }
}

/// CSV: a header line, then `time, …` rows; comma, semicolon or whitespace separated.
pub fn parse_csv(file: &str, text: &str, column: Option<&str>, units: Units) -> Result<Record, RecordError> {
    let split = |l: &str| -> Vec<String> {
        l.split(|c: char| c == ',' || c == ';' || c.is_whitespace())
            .filter(|s| !s.is_empty())
            .map(str::to_string)
            .collect()
    };
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let (hl, header) = lines.next().ok_or_else(|| RecordError {
        file: file.into(),
        line: None,
        message: "no header line and no data".into(),
    })?;
    let names = split(header);
    // A first line of numbers is data, not a header: reading it as names would drop a sample.
    if names.iter().all(|n| n.parse::<f64>().is_ok()) {
        return Err(err(
            file,
            hl + 1,
            "the first line holds numbers: a CSV record starts with a header line naming its columns (e.g. `time,acc`)",
        ));
    }
    if names.len() < 2 {
        return Err(err(file, hl + 1, "the header must name a time column and at least one acceleration column"));
    }
    let col = match column {
        None => 1,
        Some(c) => match c.parse::<usize>() {
            Ok(k) if k >= 2 && k <= names.len() => k - 1,
            Ok(k) => {
                return Err(err(
                    file,
                    hl + 1,
                    format!("column {k} is not an acceleration column: choose 2 to {}", names.len()),
                ));
            }
            Err(_) => names.iter().position(|n| n == c).filter(|&k| k > 0).ok_or_else(|| {
                err(file, hl + 1, format!("no acceleration column named {c:?}; the header has {}", names.join(", ")))
            })?,
        },
    };
    let scale = units.to_si();
    let mut rec = Record { t: vec![], a: vec![] };
    for (i, l) in lines {
        let f = split(l);
        if f.len() != names.len() {
            return Err(err(file, i + 1, format!("{} fields where the header has {}", f.len(), names.len())));
        }
        let t = number(file, i + 1, &f[0], "time")?;
        if let Some(&last) = rec.t.last()
            && t <= last
        {
            return Err(err(file, i + 1, format!("time {t} does not increase (previous {last})")));
        }
        if rec.t.len() >= MAX_SAMPLES {
            return Err(err(file, i + 1, format!("more than {MAX_SAMPLES} samples")));
        }
        rec.t.push(t);
        rec.a.push(number(file, i + 1, &f[col], "acceleration")? * scale);
    }
    if rec.t.len() < 2 {
        return Err(RecordError { file: file.into(), line: None, message: "fewer than two samples".into() });
    }
    let t0 = rec.t[0];
    for t in &mut rec.t {
        *t -= t0;
    }
    Ok(rec)
}

/// PEER NGA `.AT2`: three header lines (the third names the units), a fourth with NPTS and DT,
/// then NPTS values.
pub fn parse_at2(file: &str, text: &str) -> Result<Record, RecordError> {
    let lines: Vec<&str> = text.lines().collect();
    if lines.len() < 5 {
        return Err(RecordError {
            file: file.into(),
            line: None,
            message: "an AT2 file has four header lines and then data".into(),
        });
    }
    let scale = at2_units(lines[2]).map_err(|m| err(file, 3, m))?;
    let h = lines[3].to_uppercase().replace(',', " ");
    let (npts, dt) = if h.contains("NPTS=") && h.contains("DT=") {
        let after = |key: &str| h.split(key).nth(1).and_then(|s| s.split_whitespace().next()).unwrap_or("").to_string();
        (after("NPTS="), after("DT="))
    } else {
        let nums: Vec<&str> = h.split_whitespace().collect();
        if nums.len() >= 2 { (nums[0].to_string(), nums[1].to_string()) } else { (String::new(), String::new()) }
    };
    let npts =
        npts.parse::<usize>().map_err(|_| err(file, 4, format!("cannot read NPTS from {:?}", lines[3].trim())))?;
    let dt = number(file, 4, &dt, "DT")?;
    if dt <= 0.0 {
        return Err(err(file, 4, format!("DT = {dt} must be positive")));
    }
    if !(2..=MAX_SAMPLES).contains(&npts) {
        return Err(err(file, 4, format!("NPTS = {npts} must be from 2 to {MAX_SAMPLES}")));
    }
    let mut a = Vec::with_capacity(npts);
    for (i, l) in lines.iter().enumerate().skip(4) {
        for tok in l.split_whitespace() {
            if a.len() == npts {
                return Err(err(file, i + 1, format!("more values than NPTS = {npts}")));
            }
            a.push(number(file, i + 1, tok, "value")? * scale);
        }
    }
    if a.len() != npts {
        return Err(RecordError {
            file: file.into(),
            line: Some(lines.len()),
            message: format!("{} values where NPTS = {npts}", a.len()),
        });
    }
    Ok(Record { t: (0..npts).map(|k| k as f64 * dt).collect(), a })
}

/// The factor to m/s² of an AT2 units line: an acceleration in g or in cm/s² (`CM/S/S`,
/// `CM/S2`, `CM/S^2`, `CM/SEC/SEC`, `GAL`). A velocity or displacement series (`CM/S`, `CM`) is
/// refused: the words are matched whole, not as substrings.
fn at2_units(line: &str) -> Result<f64, String> {
    let u = line.to_uppercase();
    let words: Vec<&str> =
        u.split(|c: char| c.is_whitespace() || c == ',' || c == '(' || c == ')').filter(|w| !w.is_empty()).collect();
    let has = |w: &str| words.contains(&w);
    if has("VELOCITY") || has("DISPLACEMENT") {
        return Err(format!(
            "the units line {:?} is of a velocity or displacement series: an AT2 record must be an acceleration (g or cm/s²)",
            line.trim()
        ));
    }
    let cm_s2 = ["CM/S/S", "CM/S2", "CM/S^2", "CM/S**2", "CM/SEC/SEC", "CM/SEC2", "CM/SEC^2", "CM/SEC**2", "GAL"];
    if has("G") && (has("OF") || has("UNITS")) {
        Ok(G0)
    } else if words.iter().any(|w| cm_s2.contains(w)) {
        Ok(0.01)
    } else {
        Err(format!("the units line {:?} names neither g nor cm/s² (e.g. CM/S/S)", line.trim()))
    }
}

/// K-NET / KiK-net ASCII: `Key  value` header lines up to `Memo.`, with `Sampling Freq(Hz)` and
/// `Scale Factor  A(gal)/B`; then integer counts. Acceleration = count · A/B gal, with the
/// record's mean removed (the counts carry an offset).
pub fn parse_knet(file: &str, text: &str) -> Result<Record, RecordError> {
    let mut freq = None;
    let mut factor = None;
    let mut data_from = None;
    for (i, l) in text.lines().enumerate() {
        if let Some(rest) = l.strip_prefix("Sampling Freq(Hz)") {
            let v = rest.trim().trim_end_matches("Hz");
            freq = Some(number(file, i + 1, v, "sampling frequency")?);
        } else if let Some(rest) = l.strip_prefix("Scale Factor") {
            let v = rest.trim();
            let (num, den) = v
                .split_once("(gal)/")
                .ok_or_else(|| err(file, i + 1, format!("scale factor {v:?} is not A(gal)/B")))?;
            let (num, den) =
                (number(file, i + 1, num, "scale numerator")?, number(file, i + 1, den, "scale denominator")?);
            if den == 0.0 {
                return Err(err(file, i + 1, "scale denominator is 0"));
            }
            // A factor that overflows (1e300/1e-300) or vanishes turns every sample into ∞, NaN or 0.
            let f = num / den;
            if !(f.is_finite() && f != 0.0 && crate::numbers::f32_representable(f * 0.01)) {
                return Err(err(
                    file,
                    i + 1,
                    format!(
                        "scale factor {v:?} = {} gal per count is not usable: it must be a finite, non-zero number the solver's single precision holds",
                        crate::numbers::short(f)
                    ),
                ));
            }
            factor = Some(f);
        } else if l.starts_with("Memo.") {
            data_from = Some(i + 1);
            break;
        }
    }
    let start = data_from.ok_or_else(|| RecordError {
        file: file.into(),
        line: None,
        message: "no `Memo.` line ends the header".into(),
    })?;
    let freq = freq.ok_or_else(|| RecordError {
        file: file.into(),
        line: None,
        message: "no `Sampling Freq(Hz)` line".into(),
    })?;
    let factor = factor.ok_or_else(|| RecordError {
        file: file.into(),
        line: None,
        message: "no `Scale Factor` line".into(),
    })?;
    if freq <= 0.0 {
        return Err(RecordError {
            file: file.into(),
            line: None,
            message: format!("sampling frequency {freq} must be positive"),
        });
    }
    let mut a = Vec::new();
    for (i, l) in text.lines().enumerate().skip(start) {
        for tok in l.split_whitespace() {
            if a.len() >= MAX_SAMPLES {
                return Err(err(file, i + 1, format!("more than {MAX_SAMPLES} samples")));
            }
            let c: i64 = tok.parse().map_err(|_| err(file, i + 1, format!("count {tok:?} is not an integer")))?;
            a.push(c as f64 * factor * 0.01);
        }
    }
    if a.len() < 2 {
        return Err(RecordError { file: file.into(), line: None, message: "fewer than two samples".into() });
    }
    let mean = a.iter().sum::<f64>() / a.len() as f64;
    for x in &mut a {
        *x -= mean;
    }
    let dt = 1.0 / freq;
    Ok(Record { t: (0..a.len()).map(|k| k as f64 * dt).collect(), a })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_by_name_and_number_in_g() {
        let text = "time,ew,ns\n0.0,0.0,0.1\n0.01,0.5,0.2\n0.02,-0.5,0.3\n";
        let r = parse_csv("r.csv", text, Some("ew"), Units::G).unwrap();
        assert_eq!(r.t, vec![0.0, 0.01, 0.02]);
        assert!((r.a[1] - 0.5 * G0).abs() < 1e-12);
        let r = parse_csv("r.csv", text, Some("3"), Units::MetresPerSecond2).unwrap();
        assert_eq!(r.a, vec![0.1, 0.2, 0.3]);
        // Interpolation halfway between samples, and zero outside.
        assert!((r.at(0.005) - 0.15).abs() < 1e-12);
        assert_eq!(r.at(0.05), 0.0);
    }

    #[test]
    fn csv_errors_name_the_line() {
        let e = parse_csv("r.csv", "t,a\n0,1\n0.01,x\n", None, Units::G).unwrap_err();
        assert_eq!(e.line, Some(3));
        assert!(e.to_string().starts_with("r.csv:3:"), "{e}");
        let e = parse_csv("r.csv", "t,a\n0,1\n0,2\n", None, Units::G).unwrap_err();
        assert!(e.message.contains("does not increase"));
        let e = parse_csv("r.csv", "t,a\n0,1\n", Some("z"), Units::G).unwrap_err();
        assert!(e.message.contains("no acceleration column named"));
    }

    const AT2: &str = "PEER NGA STRONG MOTION DATABASE RECORD\nTest record, component 000\nACCELERATION TIME SERIES IN UNITS OF G\nNPTS=    5, DT=   .0100 SEC\n  .1000E-01  .2000E-01 -.1000E-01\n  .0000E+00  .5000E-02\n";

    #[test]
    fn at2_reads_npts_dt_and_units() {
        let r = parse_at2("r.AT2", AT2).unwrap();
        assert_eq!(r.t.len(), 5);
        assert!((r.t[4] - 0.04).abs() < 1e-12);
        assert!((r.a[1] - 0.02 * G0).abs() < 1e-12);
        // The older header layout: "5  0.0100  NPTS, DT".
        let old = AT2.replace("NPTS=    5, DT=   .0100 SEC", "    5    0.0100    NPTS, DT");
        assert_eq!(parse_at2("r.AT2", &old).unwrap(), r);
    }

    #[test]
    fn at2_malformed() {
        let short = AT2.replace("  .0000E+00  .5000E-02\n", "  .0000E+00\n");
        let e = parse_at2("r.AT2", &short).unwrap_err();
        assert!(e.message.contains("4 values where NPTS = 5"), "{e}");
        let bad = AT2.replace("-.1000E-01", "-.1000X-01");
        let e = parse_at2("r.AT2", &bad).unwrap_err();
        assert_eq!(e.line, Some(5));
        let e = parse_at2("r.AT2", &AT2.replace("UNITS OF G", "UNITS OF FURLONGS")).unwrap_err();
        assert_eq!(e.line, Some(3));
    }

    const KNET: &str = "Origin Time       2011/03/11 14:46:00\nLat.              38.103\nStation Code      TST001\nSampling Freq(Hz) 100Hz\nDuration Time(s)  0.05\nDir.              N-S\nScale Factor      7845(gal)/8223790\nMax. Acc. (gal)   1.000\nMemo.\n  100  200  300  400  500\n";

    #[test]
    fn knet_applies_scale_and_removes_the_mean() {
        let r = parse_knet("r.NS", KNET).unwrap();
        assert_eq!(r.a.len(), 5);
        assert!((r.t[1] - 0.01).abs() < 1e-12);
        let f = 7845.0 / 8223790.0 * 0.01;
        // Counts 100…500 have mean 300: the first sample is −200 counts.
        assert!((r.a[0] + 200.0 * f).abs() < 1e-15);
        assert!((r.a[4] - 200.0 * f).abs() < 1e-15);
    }

    #[test]
    fn knet_malformed() {
        let e = parse_knet("r.NS", &KNET.replace("7845(gal)/8223790", "7845/8223790")).unwrap_err();
        assert_eq!(e.line, Some(7));
        let e = parse_knet("r.NS", &KNET.replace("  300 ", "  3.5 ")).unwrap_err();
        assert_eq!(e.line, Some(10));
        let e = parse_knet("r.NS", &KNET.replace("Memo.\n", "")).unwrap_err();
        assert!(e.message.contains("Memo."));
    }
}
