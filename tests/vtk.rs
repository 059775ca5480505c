//! The VTK snapshots re-read with an independent parser (vtkio): counts and values match the
//! CSV snapshots written beside them, and the .pvd collections index every snapshot by time.

use std::process::Command;
use vtkio::model::{Attribute, DataSet, Piece};

/// Cells, point coordinates and the named point-data arrays of a .vtu file.
type Vtu = (usize, Vec<f32>, Vec<(String, Vec<f64>)>);

fn read_vtu(path: &std::path::Path) -> Vtu {
    let vtk = vtkio::Vtk::import(path).unwrap_or_else(|e| panic!("{}: {e:?}", path.display()));
    let DataSet::UnstructuredGrid { pieces, .. } = vtk.data else { panic!("not an unstructured grid") };
    let Piece::Inline(piece) = &pieces[0] else { panic!("piece not inline") };
    let pts: Vec<f32> = piece.points.clone().cast_into().unwrap();
    let arrays = piece
        .data
        .point
        .iter()
        .filter_map(|a| match a {
            Attribute::DataArray(d) => Some((d.name.clone(), d.data.clone().cast_into::<f64>().unwrap())),
            _ => None,
        })
        .collect();
    (piece.cells.num_cells(), pts, arrays)
}

#[test]
fn vtu_snapshots_reread_with_vtkio() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let st = Command::new(env!("CARGO_BIN_EXE_sloshsph"))
        .args(["run", "cases/ono2007-sloshing.toml", "--backend", "cpu", "--quiet", "--out"])
        .arg(&out)
        .args(["--set", "time.end=0.25", "--set", "time.settling=0.1", "--set", "output.snapshot_interval=0.1"])
        .status()
        .unwrap();
    assert!(st.success());
    let csv = std::fs::read_to_string(out.join("particles/000200.csv")).unwrap();
    let rows: Vec<Vec<String>> = csv.lines().skip(1).map(|l| l.split(',').map(str::to_string).collect()).collect();
    for (name, kind, count) in [("fluid", "fluid", 1250usize), ("walls", "wall", 636)] {
        let (cells, pts, arrays) = read_vtu(&out.join(format!("particles/{name}_000200.vtu")));
        assert_eq!(cells, count, "{name}: cells");
        assert_eq!(pts.len(), 3 * count, "{name}: points");
        let get = |n: &str| arrays.iter().find(|(a, _)| a == n).unwrap_or_else(|| panic!("{name}: no {n}")).1.clone();
        let (id, p, rho, vel) = (get("id"), get("p"), get("rho"), get("velocity"));
        assert_eq!(vel.len(), 3 * count);
        let mine: Vec<&Vec<String>> = rows.iter().filter(|r| r[7] == kind).collect();
        assert_eq!(mine.len(), count);
        for (k, r) in mine.iter().enumerate() {
            assert_eq!(id[k] as usize, r[0].parse::<usize>().unwrap());
            assert_eq!(pts[3 * k], r[1].parse::<f32>().unwrap(), "{name} x of particle {}", r[0]);
            assert_eq!(pts[3 * k + 1], r[2].parse::<f32>().unwrap());
            assert_eq!(vel[3 * k] as f32, r[3].parse::<f32>().unwrap());
            assert_eq!(rho[k] as f32, r[5].parse::<f32>().unwrap());
            assert_eq!(p[k] as f32, r[6].parse::<f32>().unwrap());
        }
    }
    let pvd = std::fs::read_to_string(out.join("fluid.pvd")).unwrap();
    for (t, f) in [
        ("0", "particles/fluid_000000.vtu"),
        ("0.1", "particles/fluid_000100.vtu"),
        ("0.2", "particles/fluid_000200.vtu"),
    ] {
        assert!(pvd.contains(&format!(r#"timestep="{t}" group="" part="0" file="{f}""#)), "{pvd}");
    }
    assert!(std::fs::read_to_string(out.join("walls.pvd")).unwrap().contains("particles/walls_000200.vtu"));
}
