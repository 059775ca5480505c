//! A command never writes where its inputs live: an output directory that is an input
//! directory (a run that `compare` reads), lies inside one, or holds an input file (the case, a
//! record, a sweep file) is refused before anything is touched, with or without `--force`
//! (docs/reliability.md, "The output directory").

use crate::exit::RunError;
use std::path::{Path, PathBuf};

/// The inputs of a loaded case: its file and the record files of its excitations.
pub fn of_case(loaded: &sloshsph_case::LoadedCase) -> Vec<PathBuf> {
    let c = &loaded.case;
    let records = std::iter::once(&c.excitation).chain(&c.excitation_y).chain(&c.excitation_z);
    std::iter::once(PathBuf::from(&loaded.file))
        .chain(records.filter_map(|e| e.file.as_ref().map(PathBuf::from)))
        .collect()
}

/// Refuses `out` (exit 2) when an input lives there: `out` is an input directory or lies
/// inside one, or an input (a file or a directory) lies inside `out`. Paths are compared
/// resolved (links followed), so another spelling or a link to the same place is caught too;
/// an `out` that does not exist yet holds nothing.
pub fn refuse_where_inputs_live(out: &Path, inputs: &[PathBuf]) -> Result<(), RunError> {
    let Ok(out_real) = std::fs::canonicalize(out) else { return Ok(()) };
    for input in inputs {
        let Ok(real) = std::fs::canonicalize(input) else { continue };
        let is_dir = real.is_dir();
        let clash = real.starts_with(&out_real) || (is_dir && out_real.starts_with(&real));
        if clash {
            let how = if real == out_real {
                "is"
            } else if real.starts_with(&out_real) {
                "holds"
            } else {
                "lies inside"
            };
            return Err(RunError::BadInput(format!(
                "output directory {} {how} the input {}: a command never writes where its inputs live (nothing was touched); choose another output directory",
                out.display(),
                input.display()
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_output_that_is_holds_or_lies_inside_an_input_is_refused() {
        let d = crate::tempdir::tempdir().unwrap();
        let run = d.path().join("run");
        std::fs::create_dir_all(run.join("sub")).unwrap();
        std::fs::write(run.join("case.toml"), "").unwrap();
        let other = d.path().join("other");
        std::fs::create_dir(&other).unwrap();
        for (out, input) in [(&run, &run), (&run.join("sub"), &run), (&run, &run.join("case.toml"))] {
            let e = refuse_where_inputs_live(out, std::slice::from_ref(input)).unwrap_err();
            assert!(e.to_string().contains("never writes where its inputs live"), "{e}");
        }
        assert!(refuse_where_inputs_live(&other, &[run.clone(), run.join("case.toml")]).is_ok());
        assert!(refuse_where_inputs_live(&d.path().join("missing"), &[run]).is_ok());
    }
}
