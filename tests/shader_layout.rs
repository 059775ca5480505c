//! The WGSL side checked without a GPU: every shader parses and validates with naga, the
//! parameter structs have the Rust layouts (offsets and sizes), and each pass declares exactly the
//! storage bindings (and read-only flags) that the Rust side binds.

use naga::{AddressSpace, StorageAccess, TypeInner};
use sloshsph::gpu::pipelines::{self, PassSpec, compose};
use sloshsph::params::{SimParams, StepUniform};
use std::mem::{offset_of, size_of};

fn module(src: &str) -> naga::Module {
    let m = naga::front::wgsl::parse_str(src).unwrap_or_else(|e| panic!("{}", e.emit_to_string(src)));
    naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::empty())
        .validate(&m)
        .unwrap_or_else(|e| panic!("{e:?}"));
    m
}

/// (member name, offset) and size of a named struct.
fn layout(m: &naga::Module, name: &str) -> (Vec<(String, u32)>, u32) {
    for (_, ty) in m.types.iter() {
        if ty.name.as_deref() == Some(name)
            && let TypeInner::Struct { members, span } = &ty.inner
        {
            return (members.iter().map(|mb| (mb.name.clone().unwrap(), mb.offset)).collect(), *span);
        }
    }
    panic!("struct {name} not found");
}

macro_rules! rust_offsets {
    ($t:ty; $($f:ident),* $(,)?) => {
        vec![$((stringify!($f).to_string(), offset_of!($t, $f) as u32)),*]
    };
}

const PASSES: [&PassSpec; 9] = [
    &pipelines::GRID_COUNT,
    &pipelines::GRID_SCATTER,
    &pipelines::CELL_SORT,
    &pipelines::REORDER,
    &pipelines::DENSITY,
    &pipelines::SURFACE_EOS_STRAIN,
    &pipelines::FORCE,
    &pipelines::LEAPFROG,
    &pipelines::PROBES,
];

#[test]
fn params_and_step_structs_match_rust() {
    let m = module(&compose(&pipelines::DENSITY, 64));
    let (wgsl, size) = layout(&m, "Params");
    let rust = rust_offsets!(SimParams;
        n_particles, grid_nx, grid_ny, clamp_negative, grid_origin_x, grid_origin_y, inv_cell, mass,
        h, inv_h, sigma, grad_sigma, support2, rho0, inv_rho0, eos_b, gamma, fs_beta, viscosity,
        alpha_pi, beta_pi, c_pi, phi2, dt, gravity, n_watched, n_columns, inv_column_width, epsilon,
        two_thirds, density_min, density_max);
    assert_eq!(wgsl, rust);
    assert_eq!(size as usize, size_of::<SimParams>());
    let (wgsl, size) = layout(&m, "Step");
    assert_eq!(wgsl, rust_offsets!(StepUniform; body_x, body_y, first_step, slot));
    assert_eq!(size as usize, size_of::<StepUniform>());
}

#[test]
fn every_pass_validates_and_declares_the_bindings_rust_binds() {
    for spec in PASSES {
        for wg in [64, 256] {
            let m = module(&compose(spec, wg));
            let mut storage: Vec<(u32, bool)> = m
                .global_variables
                .iter()
                .filter_map(|(_, g)| match (g.space, &g.binding) {
                    (AddressSpace::Storage { access }, Some(b)) => {
                        Some((b.binding, !access.contains(StorageAccess::STORE)))
                    }
                    _ => None,
                })
                .collect();
            storage.sort();
            let want: Vec<(u32, bool)> = spec.storage.iter().enumerate().map(|(k, &ro)| (2 + k as u32, ro)).collect();
            assert_eq!(storage, want, "{}: storage bindings (binding, read-only)", spec.name);
        }
    }
    module(pipelines::SCAN_SOURCE);
}
