//! The sweep file (TOML) and its expansion into points: a base case, overrides applied to every
//! point, and axes (any case key with a list or a range of values, or a list of records), combined
//! as a grid or zipped. Every point is validated as `--set` would validate it. Field by field in
//! docs/sweeps.md.

use crate::theory::linear::LinearTank;
use serde::Deserialize;
use sloshsph_case::Case;
use std::path::{Path, PathBuf};

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    pub name: String,
    /// The base case, relative to the sweep file.
    pub case: String,
    /// Overrides applied to every point (`KEY=VALUE`, as `--set`).
    #[serde(default)]
    pub set: Vec<String>,
    #[serde(default)]
    pub combine: Combine,
    #[serde(default, rename = "axis")]
    pub axes: Vec<Axis>,
    /// Refinement factors: every point runs at each level dx/k, as `study spacing` runs a case,
    /// and `collect` gives each design quantity with its discretisation error.
    #[serde(default)]
    pub levels: Option<Vec<u32>>,
}

#[derive(Clone, Copy, Debug, Deserialize, Default, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Combine {
    /// Every combination (the first axis varies slowest).
    #[default]
    Grid,
    /// The i-th values of all axes together (equal lengths).
    Zip,
}

#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
pub enum Unit {
    /// Values are multiples of the tank's first linear sloshing frequency ω₁ = √(g k tanh kH).
    #[serde(rename = "omega1")]
    Omega1,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    /// The case key, as for `--set` (not with `records`).
    pub key: Option<String>,
    pub values: Option<Vec<toml::Value>>,
    pub from: Option<f64>,
    pub to: Option<f64>,
    pub points: Option<usize>,
    pub unit: Option<Unit>,
    /// A suite of ground-motion records (sets excitation.kind = "record" and its fields).
    pub records: Option<Vec<RecordEntry>>,
    /// Scale every record so that its peak |ground acceleration| is this, m/s².
    pub pga: Option<f64>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordEntry {
    /// Relative to the sweep file.
    pub file: String,
    pub format: String,
    pub label: Option<String>,
    pub units: Option<String>,
    pub column: Option<String>,
    /// Multiplies the record (not with the axis' `pga`).
    pub scale: Option<f64>,
}

/// One expanded point.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Point {
    pub index: usize,
    pub label: String,
    /// The run directory, relative to the sweep directory: `runs/NNN-label`.
    pub dir: String,
    /// This point's overrides (after the sweep's `set`).
    pub overrides: Vec<String>,
    /// The axis values: (name, value); an ω₁ axis also gives `KEY/omega1`, a level `level`.
    pub parameters: Vec<(String, f64)>,
    /// The refinement factor k of a sweep with `levels` (its overrides then hold the level's
    /// spacing and step, which replace the sweep's `set` of the same keys).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub level: Option<u32>,
}

/// The `--set` values of a point: the sweep's `set`, then the point's own; a level's refined
/// keys (`study::levels::refined`) replace the `set`'s.
pub fn point_overrides(set: &[String], point: &Point) -> Vec<String> {
    let replaced = |o: &&String| point.level.is_some() && crate::study::levels::is_refined_key(o);
    set.iter().filter(|o| !replaced(o)).chain(&point.overrides).cloned().collect()
}

/// A sweep error: the file, the line when known, and what is wrong.
#[derive(Clone, Debug)]
pub struct SpecError(pub String);

impl std::fmt::Display for SpecError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

/// One value of one axis: overrides, a label and the parameters it stands for.
#[derive(Clone, Debug)]
struct AxisValue {
    label: String,
    overrides: Vec<String>,
    parameters: Vec<(String, f64)>,
    /// A value still to multiply by ω₁ of the point's tank: (key, ratio).
    omega1: Option<(String, f64)>,
}

/// The parsed sweep with its paths resolved.
#[derive(Clone, Debug)]
pub struct Sweep {
    pub file: PathBuf,
    pub text: String,
    pub spec: SweepFile,
    pub case_file: PathBuf,
}

/// The most points a sweep may have (each is a run directory and a validated case).
pub const MAX_POINTS: usize = 10_000;
/// The longest label of a point: its run directory `runs/NNNNN-LABEL` and log `NNNNN-LABEL.log`
/// must fit the 255 bytes of a file name.
pub const MAX_LABEL: usize = 200;

impl Sweep {
    pub fn load(path: &Path) -> Result<Sweep, SpecError> {
        let name = path.display().to_string();
        let text = sloshsph_case::bounded::read_text(path, sloshsph_case::validate::MAX_CASE_BYTES)
            .map_err(|e| SpecError(format!("{name}: cannot read the sweep file: {e}")))?;
        let spec: SweepFile = toml::from_str(&text).map_err(|e| {
            let line = e.span().map(|s| text[..s.start.min(text.len())].matches('\n').count() + 1);
            let line = line.map(|l| format!(":{l}")).unwrap_or_default();
            SpecError(format!("{name}{line}: {}", crate::numbers::excerpt_quoted(e.message())))
        })?;
        let base = path.parent().unwrap_or(Path::new("."));
        let case_file = absolute(&base.join(&spec.case));
        let file = absolute(path);
        Ok(Sweep { file, text, spec, case_file })
    }

    /// Adds command-line overrides (`sweep --set KEY=VALUE`) to every point: each replaces the
    /// file's `set` entry of the same key, the rest come after the file's `set`; validated as
    /// `run --set` validates them, against the base case. A key an axis varies is refused (the
    /// axis would override it at every point).
    pub fn with_overrides(mut self, extra: &[String]) -> Result<Sweep, SpecError> {
        let key_of = |spec: &str| spec.split_once('=').map_or(spec, |(k, _)| k).trim().to_string();
        for spec in extra {
            let key = key_of(spec);
            let key = key.as_str();
            let varied = self.spec.axes.iter().enumerate().find(|(_, a)| match &a.records {
                Some(_) => key.starts_with("excitation."),
                None => a.key.as_deref().map(str::trim) == Some(key),
            });
            if let Some((i, _)) = varied {
                return Err(SpecError(format!(
                    "--set {spec}: axis {i} of {} varies {key} (a record axis sets the excitation.* fields): remove this --set or that axis",
                    self.file.display()
                )));
            }
        }
        let replaced: Vec<String> = extra.iter().map(|s| key_of(s)).collect();
        let kept = self.spec.set.iter().filter(|s| !replaced.contains(&key_of(s)));
        let set: Vec<String> = kept.chain(extra).cloned().collect();
        Case::load(&self.case_file, &set).map_err(|e| SpecError(e.to_string()))?;
        self.spec.set = set;
        Ok(self)
    }

    /// `file:line: axis[i].field: message`, pointing at the field's line in the i-th `[[axis]]`.
    fn axis_error(&self, i: usize, field: &str, msg: String) -> SpecError {
        let line = axis_line(&self.text, i, field).map(|l| format!(":{l}")).unwrap_or_default();
        SpecError(format!("{}{line}: field `axis[{i}].{field}`: {msg}", self.file.display()))
    }

    /// The points, in order (deterministic for a given file), each validated as a case.
    pub fn expand(&self) -> Result<Vec<Point>, SpecError> {
        let s = &self.spec;
        if s.name.trim().is_empty() {
            return Err(SpecError(format!("{}: field `name`: must not be empty", self.file.display())));
        }
        let axes: Vec<Vec<AxisValue>> =
            s.axes.iter().enumerate().map(|(i, a)| self.axis_values(i, a)).collect::<Result<_, _>>()?;
        // The size before anything is combined: a grid of a few long axes would not fit in memory.
        let size = match s.combine {
            Combine::Grid => axes.iter().try_fold(1usize, |n, a| n.checked_mul(a.len())),
            Combine::Zip => axes.first().map_or(Some(1), |a| Some(a.len())),
        };
        if size.is_none_or(|n| n > MAX_POINTS) {
            let lens: Vec<String> = axes.iter().map(|a| a.len().to_string()).collect();
            return Err(SpecError(format!(
                "{}: field `axis`: the sweep has {} points (axes of {}), more than the {MAX_POINTS} allowed: split it into several sweeps",
                self.file.display(),
                size.map_or("too many".to_string(), |n| n.to_string()),
                lens.join(" × ")
            )));
        }
        let combos = combine(&axes, s.combine)
            .map_err(|m| SpecError(format!("{}: field `combine`: {m}", self.file.display())))?;
        let mut points = Vec::with_capacity(combos.len());
        for (index, combo) in combos.into_iter().enumerate() {
            points.push(self.point(index, &combo)?);
        }
        match &s.levels {
            Some(levels) => self.at_levels(&points, levels),
            None => Ok(points),
        }
    }

    /// Every point at each level dx/k, in order (a point's levels together), each validated.
    fn at_levels(&self, points: &[Point], levels: &[u32]) -> Result<Vec<Point>, SpecError> {
        let field = |m: String| SpecError(format!("{}: field `levels`: {m}", self.file.display()));
        crate::study::levels::check_factors(levels).map_err(field)?;
        if points.len().saturating_mul(levels.len()) > MAX_POINTS {
            return Err(field(format!(
                "{} points at {} levels are more than the {MAX_POINTS} points allowed",
                points.len(),
                levels.len()
            )));
        }
        let mut out = Vec::with_capacity(points.len() * levels.len());
        for p in points {
            let base =
                Case::load(&self.case_file, &point_overrides(&self.spec.set, p)).map_err(|e| field(e.to_string()))?;
            for &k in levels {
                let index = out.len();
                let label = format!("{}_k{k}", p.label);
                let kept = p.overrides.iter().filter(|o| !crate::study::levels::is_refined_key(o)).cloned();
                let overrides = kept.chain(crate::study::levels::refined(&base.case, k)).collect();
                let mut parameters = p.parameters.clone();
                parameters.push(("level".into(), k as f64));
                let point = Point {
                    index,
                    dir: format!("runs/{index:03}-{label}"),
                    label,
                    overrides,
                    parameters,
                    level: Some(k),
                };
                Case::load(&self.case_file, &point_overrides(&self.spec.set, &point))
                    .map_err(|e| field(format!("point {index} ({}), factor {k}: {e}", point.label)))?;
                out.push(point);
            }
        }
        Ok(out)
    }

    fn point(&self, index: usize, combo: &[&AxisValue]) -> Result<Point, SpecError> {
        let mut overrides: Vec<String> = combo.iter().flat_map(|v| v.overrides.clone()).collect();
        let mut parameters: Vec<(String, f64)> = combo.iter().flat_map(|v| v.parameters.clone()).collect();
        let labels: Vec<&str> = combo.iter().map(|v| v.label.as_str()).collect();
        let label = if labels.is_empty() { "base".to_string() } else { labels.join("_") };
        let quoted = crate::numbers::excerpt(&label);
        let what =
            |e: &dyn std::fmt::Display| SpecError(format!("{}: point {index} ({quoted}): {e}", self.file.display()));
        // ω₁ of this point's tank (its other overrides applied), for the axes given in ω₁.
        if combo.iter().any(|v| v.omega1.is_some()) {
            let set: Vec<String> = self.spec.set.iter().chain(&overrides).cloned().collect();
            let case = Case::load(&self.case_file, &set).map_err(|e| what(&e))?.case;
            let w1 = first_mode(&case);
            for (key, ratio) in combo.iter().filter_map(|v| v.omega1.clone()) {
                overrides.push(format!("{key}={}", ratio * w1));
                parameters.push((key, ratio * w1));
            }
        }
        if label.len() > MAX_LABEL {
            return Err(what(&format!(
                "its label has {} characters, more than the {MAX_LABEL} a run directory's name allows: use shorter values or record labels",
                label.len()
            )));
        }
        let set: Vec<String> = self.spec.set.iter().chain(&overrides).cloned().collect();
        Case::load(&self.case_file, &set).map_err(|e| what(&e))?;
        Ok(Point { index, dir: format!("runs/{index:03}-{label}"), label, overrides, parameters, level: None })
    }

    fn axis_values(&self, i: usize, a: &Axis) -> Result<Vec<AxisValue>, SpecError> {
        if a.values.as_ref().is_some_and(|v| v.len() > MAX_POINTS) {
            return Err(self.axis_error(i, "values", format!("more than the {MAX_POINTS} points a sweep may have")));
        }
        if let Some(records) = &a.records {
            if a.key.is_some() || a.values.is_some() || a.from.is_some() || a.unit.is_some() {
                return Err(self.axis_error(i, "records", "a record axis takes `records` and `pga` only".into()));
            }
            return self.record_values(i, records, a.pga);
        }
        let key = a.key.as_deref().filter(|k| !k.trim().is_empty()).ok_or_else(|| {
            self.axis_error(i, "key", "is required: the case key the axis varies, e.g. \"excitation.omega\"".into())
        })?;
        if a.pga.is_some() {
            return Err(self.axis_error(i, "pga", "applies to record axes only".into()));
        }
        let values: Vec<toml::Value> = match (&a.values, a.from, a.to, a.points) {
            (Some(v), None, None, None) => v.clone(),
            (None, Some(from), Some(to), Some(n)) => {
                if n > MAX_POINTS {
                    return Err(self.axis_error(
                        i,
                        "points",
                        format!("{n} is more than the {MAX_POINTS} points a sweep may have"),
                    ));
                }
                if n < 2 || !from.is_finite() || !to.is_finite() {
                    return Err(self.axis_error(
                        i,
                        "points",
                        format!("{n} is not allowed: a range needs at least 2 points and finite ends"),
                    ));
                }
                (0..n).map(|k| toml::Value::Float(from + (to - from) * k as f64 / (n - 1) as f64)).collect()
            }
            _ => {
                return Err(self.axis_error(
                    i,
                    "values",
                    "give either `values = [...]` or `from`, `to` and `points`".into(),
                ));
            }
        };
        if values.is_empty() {
            return Err(self.axis_error(i, "values", "is empty".into()));
        }
        let short = key.rsplit('.').next().unwrap_or(key);
        values
            .iter()
            .map(|v| {
                let num = v.as_float().or_else(|| v.as_integer().map(|x| x as f64));
                match a.unit {
                    Some(Unit::Omega1) => {
                        let r = num.ok_or_else(|| {
                            let v = crate::numbers::excerpt(&v.to_string());
                            self.axis_error(i, "values", format!("{v} is not a number (unit = \"omega1\")"))
                        })?;
                        Ok(AxisValue {
                            label: format!("{short}-{}w1", tidy(r)),
                            overrides: vec![],
                            parameters: vec![(format!("{key}/omega1"), r)],
                            omega1: Some((key.to_string(), r)),
                        })
                    }
                    None => Ok(AxisValue {
                        label: format!("{short}-{}", sanitize(&value_text(v))),
                        overrides: vec![format!("{key}={v}")],
                        parameters: num.map(|x| vec![(key.to_string(), x)]).unwrap_or_default(),
                        omega1: None,
                    }),
                }
            })
            .collect()
    }

    fn record_values(&self, i: usize, records: &[RecordEntry], pga: Option<f64>) -> Result<Vec<AxisValue>, SpecError> {
        if records.is_empty() {
            return Err(self.axis_error(i, "records", "is empty".into()));
        }
        if let Some(p) = pga
            && !(p.is_finite() && p > 0.0)
        {
            return Err(self.axis_error(
                i,
                "pga",
                format!("{} is not allowed: a positive peak ground acceleration (m/s²)", crate::numbers::short(p)),
            ));
        }
        let base = self.file.parent().unwrap_or(Path::new("."));
        let mut out = Vec::new();
        for (k, r) in records.iter().enumerate() {
            let path = absolute(&base.join(&r.file));
            let mut o = vec![
                "excitation.kind=\"record\"".to_string(),
                format!("excitation.file={}", toml::Value::String(path.display().to_string())),
                format!("excitation.format={}", toml::Value::String(r.format.clone())),
            ];
            if let Some(u) = &r.units {
                o.push(format!("excitation.units={}", toml::Value::String(u.clone())));
            }
            if let Some(c) = &r.column {
                o.push(format!("excitation.column={}", toml::Value::String(c.clone())));
            }
            let scale = match (pga, r.scale) {
                (Some(_), Some(_)) => {
                    return Err(self.axis_error(
                        i,
                        "pga",
                        format!("record {k} also gives `scale`: use one or the other"),
                    ));
                }
                (Some(p), None) => {
                    let peak = record_peak(&self.case_file, &self.spec.set, &o)
                        .map_err(|m| self.axis_error(i, "records", format!("record {k}: {m}")))?;
                    p / peak
                }
                (None, s) => s.unwrap_or(1.0),
            };
            o.push(format!("excitation.scale={scale}"));
            let stem = path.file_stem().map(|s| s.to_string_lossy().to_string()).unwrap_or_default();
            let label = sanitize(r.label.as_deref().unwrap_or(&stem));
            out.push(AxisValue {
                label: format!("rec-{label}"),
                overrides: o,
                parameters: vec![("record".into(), k as f64), ("excitation.scale".into(), scale)],
                omega1: None,
            });
        }
        Ok(out)
    }
}

/// Peak |ground acceleration| of a record (m/s², unscaled), read through the case's own reader.
fn record_peak(case_file: &Path, set: &[String], overrides: &[String]) -> Result<f64, String> {
    let all: Vec<String> = set.iter().chain(overrides).cloned().collect();
    let case = Case::load(case_file, &all).map_err(|e| e.to_string())?.case;
    match sloshsph_case::excitation::Forcing::from_case(&case).map_err(|e| e.to_string())? {
        sloshsph_case::excitation::Forcing::Record { record, .. } => {
            let peak = record.a.iter().fold(0.0f64, |m, a| m.max(a.abs()));
            if peak > 0.0 {
                Ok(peak)
            } else {
                Err("the record is zero throughout: it cannot be scaled to a PGA".into())
            }
        }
        _ => Err("not a record excitation".into()),
    }
}

/// ω₁ = √(g k tanh kH), k = π / width: the tank's first linear sloshing frequency.
pub fn first_mode(case: &Case) -> f64 {
    LinearTank { rho: case.fluid.density, g: case.gravity, depth: case.fluid.depth, width: case.tank.width, modes: 1 }
        .omega2(1)
        .sqrt()
}

fn combine(axes: &[Vec<AxisValue>], how: Combine) -> Result<Vec<Vec<&AxisValue>>, String> {
    if axes.is_empty() {
        return Ok(vec![vec![]]);
    }
    match how {
        Combine::Zip => {
            let n = axes[0].len();
            if let Some(bad) = axes.iter().find(|a| a.len() != n) {
                return Err(format!("\"zip\" needs axes of equal length: {n} and {}", bad.len()));
            }
            Ok((0..n).map(|k| axes.iter().map(|a| &a[k]).collect()).collect())
        }
        Combine::Grid => {
            let mut out: Vec<Vec<&AxisValue>> = vec![vec![]];
            for a in axes {
                out = out.iter().flat_map(|c| a.iter().map(move |v| [c.clone(), vec![v]].concat())).collect();
            }
            Ok(out)
        }
    }
}

/// A number with at most 4 decimals, trailing zeros dropped: 0.5 → "0.5", 0.55 → "0.55".
fn tidy(x: f64) -> String {
    let s = format!("{x:.4}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

fn value_text(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        toml::Value::Float(f) => tidy(*f),
        other => other.to_string(),
    }
}

/// Letters, digits, '.', '_' and '-'; anything else becomes '-'.
fn sanitize(s: &str) -> String {
    let t: String = s.chars().map(|c| if c.is_ascii_alphanumeric() || "._-".contains(c) { c } else { '-' }).collect();
    if t.is_empty() { "x".into() } else { t }
}

/// The canonical path when the file exists (no `..`), else the absolute one.
fn absolute(p: &Path) -> PathBuf {
    std::fs::canonicalize(p).or_else(|_| std::path::absolute(p)).unwrap_or_else(|_| p.to_path_buf())
}

/// The 1-based line of `field` inside the i-th `[[axis]]` table, or of that header.
fn axis_line(text: &str, i: usize, field: &str) -> Option<usize> {
    let mut seen = 0usize;
    let mut header = None;
    for (n, l) in text.lines().enumerate() {
        let t = l.trim();
        if t.starts_with("[[axis]]") {
            if header.is_some() {
                break;
            }
            if seen == i {
                header = Some(n + 1);
            }
            seen += 1;
            continue;
        }
        if header.is_some() {
            if t.starts_with('[') {
                break;
            }
            if t.split_once('=').is_some_and(|(k, _)| k.trim() == field) {
                return Some(n + 1);
            }
        }
    }
    header
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sweep(text: &str) -> (crate::tempdir::TempDir, Sweep) {
        let dir = crate::tempdir::tempdir().unwrap();
        let case = include_str!("../../../cases/ono2007-sloshing.toml");
        std::fs::write(dir.path().join("case.toml"), case).unwrap();
        std::fs::write(dir.path().join("s.toml"), text).unwrap();
        let s = Sweep::load(&dir.path().join("s.toml")).unwrap();
        (dir, s)
    }

    #[test]
    fn grid_of_an_omega1_range_and_a_depth_list() {
        let (_d, s) = sweep(
            "name = \"t\"\ncase = \"case.toml\"\nset = [\"time.end=3.0\"]\n[[axis]]\nkey = \"fluid.depth\"\nvalues = [0.3, 0.5]\n[[axis]]\nkey = \"excitation.omega\"\nfrom = 0.5\nto = 1.5\npoints = 3\nunit = \"omega1\"\n",
        );
        let p = s.expand().unwrap();
        assert_eq!(p.len(), 6);
        assert_eq!(p[0].dir, "runs/000-depth-0.3_omega-0.5w1");
        assert_eq!(p[5].dir, "runs/005-depth-0.5_omega-1.5w1");
        // ω₁ of each point's own depth: the 0.5 m fill gives 5.3138 rad/s.
        let w = p[4].parameters.iter().find(|(k, _)| k == "excitation.omega").unwrap().1;
        assert!((w - 5.3138).abs() < 1e-4, "{w}");
        let w_shallow = p[1].parameters.iter().find(|(k, _)| k == "excitation.omega").unwrap().1;
        assert!(w_shallow < w);
        assert_eq!(s.expand().unwrap(), p, "the expansion is deterministic");
    }

    #[test]
    fn zip_needs_equal_lengths_and_bad_points_name_the_field() {
        let (_d, s) = sweep(
            "name = \"t\"\ncase = \"case.toml\"\ncombine = \"zip\"\n[[axis]]\nkey = \"fluid.depth\"\nvalues = [0.3, 0.5]\n[[axis]]\nkey = \"time.end\"\nvalues = [1.0]\n",
        );
        assert!(s.expand().unwrap_err().0.contains("equal length"));
        let (_d, s) =
            sweep("name = \"t\"\ncase = \"case.toml\"\n[[axis]]\nkey = \"fluid.depth\"\nvalues = [0.3, -1.0]\n");
        let e = s.expand().unwrap_err().0;
        assert!(e.contains("point 1") && e.contains("fluid.depth"), "{e}");
        let (_d, s) = sweep(
            "name = \"t\"\ncase = \"case.toml\"\n\n[[axis]]\nkey = \"time.end\"\nfrom = 1.0\nto = 2.0\npoints = 1\n",
        );
        let e = s.expand().unwrap_err().0;
        assert!(e.contains(":8: field `axis[0].points`"), "{e}");
    }
}
