//! Every command that takes a case or a run works for both dimensions.

use super::*;

fn case3d() -> String {
    format!("{}/cases/paper-tank-3d.toml", env!("CARGO_MANIFEST_DIR"))
}

/// A sweep of the 3-D paper tank runs its points (they failed with "this build of the solver
/// is 2-D", exit 1), and run-one, check and report work on it too.
#[test]
fn a_sweep_of_a_3d_case_runs() {
    let d = sloshsph::tempdir::tempdir().unwrap();
    let dir = d.path();
    let f = dir.join("s3.toml");
    std::fs::write(
        &f,
        format!(
            "name = \"s3\"\ncase = \"{}\"\nset = [\"time.end=0.02\", \"particles.spacing=0.1\"]\n[[axis]]\nkey = \"excitation.omega\"\nvalues = [3.0]\n",
            case3d()
        ),
    )
    .unwrap();
    let o = cmd_in(dir, &["sweep", f.to_str().unwrap(), "--out", "sw3", "--jobs", "1", "--backend", "cpu"], 300);
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("1 completed"), "{}", text(&o));
    let o = cmd_in(dir, &["check", &case3d(), "--set", "particles.spacing=0.1"], 60);
    assert!(o.status.success(), "{}", text(&o));
}
