//! Reading a case: the file (bounded), its `--set` overrides, validation, and errors that name
//! the file, the line and the field.

use crate::error::CaseError;
use crate::lines::{line_of_key, toml_error};
use crate::overrides::apply_override;
use crate::resolved::Resolved;
use crate::schema::{Case, Excitation, ExcitationKind};
use crate::validate::{MAX_CASE_BYTES, f32_representable};
use serde::Deserialize;
use std::path::Path;

/// A valid case together with its source, so later errors can point at lines. Its parameters
/// are derived from the case wherever they are needed (`resolved`): nothing stores parameters
/// that could belong to another case.
#[derive(Clone, Debug)]
pub struct LoadedCase {
    pub case: Case,
    pub file: String,
    pub text: String,
    /// The `--set` overrides applied, as given.
    pub overrides: Vec<String>,
    /// The directory of the case file, which its record paths are relative to (None: a text of
    /// no file).
    dir: Option<std::path::PathBuf>,
}

impl Case {
    /// Reads, overrides and validates a case file.
    pub fn load(path: &Path, overrides: &[String]) -> Result<LoadedCase, CaseError> {
        let file = path.display().to_string();
        let text = crate::records::read_regular_text(path, MAX_CASE_BYTES).map_err(|e| CaseError {
            file: file.clone(),
            line: None,
            field: String::new(),
            message: format!("cannot read the case file: {e}"),
        })?;
        Self::from_source(&file, &text, overrides, Some(path.parent().unwrap_or(Path::new("."))))
    }

    /// Parses, overrides and validates `text`, read from `file` in directory `dir` (None: a
    /// text of no file, whose record paths stay as written); reads its records.
    fn from_source(file: &str, text: &str, overrides: &[String], dir: Option<&Path>) -> Result<LoadedCase, CaseError> {
        let mut case = Self::valid(file, text, overrides)?;
        if let Some(dir) = dir {
            absolute_records(&mut case, dir);
        }
        let mut loaded = LoadedCase::new(case, file, text, overrides);
        loaded.dir = dir.map(Path::to_path_buf);
        loaded.check_record()?;
        Ok(loaded)
    }

    /// Parses `text` (named `file` in messages), applies `KEY=VALUE` overrides, validates.
    pub fn from_text(file: &str, text: &str, overrides: &[String]) -> Result<LoadedCase, CaseError> {
        Ok(LoadedCase::new(Self::valid(file, text, overrides)?, file, text, overrides))
    }

    /// The case `text` with the overrides applied, validated; errors name the file and line.
    fn valid(file: &str, text: &str, overrides: &[String]) -> Result<Case, CaseError> {
        let case = Self::parse(file, text, overrides)?;
        let named = Named { file, text, overrides };
        case.validate().map_err(|(field, message): (String, String)| named.error(&field, message))?;
        Ok(case)
    }

    /// Deserialises `text` and applies the overrides one by one, each checked against the schema.
    fn parse(file: &str, text: &str, overrides: &[String]) -> Result<Case, CaseError> {
        // First deserialise the text itself, so that schema errors carry its line numbers.
        let case: Case = toml::from_str(text).map_err(|e| toml_error(file, text, &e))?;
        let case = if overrides.is_empty() {
            case
        } else {
            let mut table: toml::Table = toml::from_str(text).map_err(|e| toml_error(file, text, &e))?;
            let mut seen = std::collections::BTreeSet::new();
            let mut case = case;
            for o in overrides {
                let set_err = |field: String, message: String| CaseError {
                    file: format!("--set {}", crate::numbers::excerpt(o)),
                    line: None,
                    field,
                    message,
                };
                let key = o.split_once('=').map_or(o.as_str(), |(k, _)| k).trim().to_string();
                if !seen.insert(key.clone()) {
                    return Err(set_err(key, "is given twice with --set: give each key once".into()));
                }
                apply_override(&mut table, o).map_err(|(field, message)| set_err(field, message))?;
                // Each override is checked on its own, so that an error names it and its field.
                case = Case::deserialize(table.clone()).map_err(|e| set_err(key.clone(), e.message().to_string()))?;
            }
            case
        };
        Ok(case)
    }
}

/// A record path is relative to the case file's directory `dir`; kept absolute from here on,
/// so that a checkpoint resumed from another directory finds the same file.
fn absolute_records(c: &mut Case, dir: &Path) {
    for e in std::iter::once(&mut c.excitation).chain(c.excitation_y.as_mut()).chain(c.excitation_z.as_mut()) {
        if let Some(f) = e.file.clone() {
            let p = Path::new(&f);
            if p.is_relative() {
                let joined = dir.join(p);
                let abs = std::path::absolute(&joined).unwrap_or(joined);
                e.file = Some(abs.display().to_string());
            }
        }
    }
}

impl LoadedCase {
    /// A valid case with its source (the text its errors point into) and overrides.
    pub fn new(case: Case, file: &str, text: &str, overrides: &[String]) -> Self {
        let (file, text, overrides) = (file.to_string(), text.to_string(), overrides.to_vec());
        LoadedCase { case, file, text, overrides, dir: None }
    }

    /// What the case resolves to (dt, h, the step counts, …), derived from it (`Resolved::of`).
    pub fn resolved(&self) -> Resolved {
        Resolved::of(&self.case)
    }

    /// The same file and text loaded with `overrides` instead of this case's: validated, its
    /// records read and its parameters resolved afresh, as `Case::load` would.
    pub fn with_overrides(&self, overrides: &[String]) -> Result<LoadedCase, CaseError> {
        Case::from_source(&self.file, &self.text, overrides, self.dir.as_deref())
    }

    /// Reads the record of every `kind = "record"` component, turning its errors into case errors.
    pub fn check_record(&self) -> Result<(), CaseError> {
        for (prefix, e) in self.case.excitations() {
            self.check_axis_record(prefix, e)?;
        }
        Ok(())
    }

    fn check_axis_record(&self, prefix: &str, e: &Excitation) -> Result<(), CaseError> {
        if e.kind != ExcitationKind::Record {
            return Ok(());
        }
        let record = e.read_record().map_err(|er| CaseError {
            file: er.file.clone(),
            line: er.line,
            field: format!("{prefix}.file"),
            message: format!("{} (the record named in {})", er.message, self.file),
        })?;
        let scale = e.scale.unwrap_or(1.0);
        let peak = record.a.iter().fold(0.0f64, |m, a| m.max(a.abs()));
        if !f32_representable(peak * scale) || !f32_representable(peak) {
            return Err(self.error(
                &format!("{prefix}.scale"),
                format!(
                    "the record's peak acceleration {peak:e} m/s² times scale {scale} is {:e} m/s²: not a single-precision number (at most {:e})",
                    peak * scale,
                    f32::MAX
                ),
            ));
        }
        Ok(())
    }

    /// An error about `field`, pointing at its line when the file writes it.
    pub fn error(&self, field: &str, message: String) -> CaseError {
        Named { file: &self.file, text: &self.text, overrides: &self.overrides }.error(field, message)
    }
}

/// Where a case's fields come from: its file and text, and the overrides.
struct Named<'a> {
    file: &'a str,
    text: &'a str,
    overrides: &'a [String],
}

impl Named<'_> {
    /// An error about `field`, pointing at its line when the file writes it.
    fn error(&self, field: &str, message: String) -> CaseError {
        let set_by_override = self.overrides.iter().any(|o| o.split('=').next().map(str::trim) == Some(field));
        if set_by_override {
            return CaseError {
                file: format!("{} (value from --set)", self.file),
                line: None,
                field: field.into(),
                message,
            };
        }
        CaseError { file: self.file.to_string(), line: line_of_key(self.text, field), field: field.into(), message }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lines::line_of_key;

    const PAPER: &str = include_str!("../../cases/ono2007-sloshing.toml");

    #[test]
    fn paper_case_loads() {
        let l = Case::from_text("paper", PAPER, &[]).unwrap();
        let c = &l.case;
        assert!((l.resolved().h - 0.026).abs() < 1e-12);
        assert_eq!(c.tank.width, 1.0);
        assert_eq!(c.fluid.depth, 0.5);
        assert_eq!(c.particles.spacing, 0.02);
    }

    #[test]
    fn override_changes_value_and_is_validated() {
        let c = Case::from_text("paper", PAPER, &["time.end=3.0".into()]).unwrap().case.clone();
        assert_eq!(c.time.end, 3.0);
        let e = Case::from_text("paper", PAPER, &["particles.spacing=-1".into()]).unwrap_err();
        assert_eq!(e.field, "particles.spacing");
        let e = Case::from_text("paper", PAPER, &["tank.colour=3".into()]).unwrap_err();
        assert!(e.message.contains("unknown field"), "{e}");
    }

    /// δ-SPH's default h/dx follows the tank's dimensions (2.5 in 2-D, 2 in 3-D, the wall layers
    /// with it: five in 2-D, ⌈2h/dx⌉; three in 3-D, ⌈2h/dx − 1⌉), and `pinned` writes the defaults
    /// out unchanged, so a checkpoint's case keeps them whatever a later build's defaults.
    #[test]
    fn delta_sph_defaults_follow_the_dimensions_and_pin() {
        let delta = include_str!("../../cases/paper-tank-delta-sph.toml");
        let cylinder = include_str!("../../cases/cylinder-lab.toml");
        for (text, h, layers) in [(delta, 2.5, 5), (cylinder, 2.0, 3)] {
            let l = Case::from_text("case", text, &[]).unwrap();
            let (c, p) = (&l.case, l.case.pinned());
            assert_eq!((c.h_over_dx(), c.wall_layers()), (h, layers));
            assert_eq!((p.scheme.h_over_dx, p.tank.wall_layers, p.scheme.alpha_pi), (Some(h), Some(layers), Some(0.0)));
            assert_eq!(Resolved::of(&p).dt.to_bits(), l.resolved().dt.to_bits());
        }
    }

    #[test]
    fn line_numbers_point_at_the_key() {
        let l = line_of_key(PAPER, "particles.spacing").unwrap();
        assert!(PAPER.lines().nth(l - 1).unwrap().trim_start().starts_with("spacing"));
    }
}
