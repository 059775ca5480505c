// The shaders checked without a GPU, in both cores (included by tests/core/shader_layout.rs with
// `lib` = sloshsph2d, then sloshsph3d): every pass of every scheme of the core composes, parses
// and validates with naga as the engines compose it; each recording's bindings agree with the
// scheme's fields they bind (element type and size, no write to an input), so a binding swapped
// or retyped in a shader fails here where the twin's compiler does not see it (a field list is
// not generated). The parameter structs have the Rust layouts (offsets and sizes).

use lib::passes::PassDef;
use lib::schemes::recording::{Op, binding_errors};
use lib::shaders::{Binding, Shader, tables};
use lib::shared::params::{SimParams, StepUniform};
use naga::TypeInner;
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

#[test]
fn params_and_step_structs_match_rust() {
    let m = module(&lib::passes::leapfrog::PASS.compose(64).unwrap());
    let (wgsl, size) = layout(&m, "Params");
    let rust = rust_offsets!(SimParams;
        n_particles, grid_nx, grid_ny, clamp_negative, grid_origin_x, grid_origin_y, inv_cell, mass,
        h, inv_h, sigma, grad_sigma, support2, rho0, inv_rho0, eos_b, gamma, fs_beta, viscosity,
        alpha_pi, beta_pi, c_pi, phi2, dt, gravity, n_watched, n_columns, inv_column_width, epsilon,
        two_thirds, density_min, density_max, kernel, c0_sq, inv_c0_sq, delta_hc0, av_hc0, eta2,
        n_gauges, gauge_step, gauge_bottom, gauge_top, tank_width, tank_height, grid_nz, grid_origin_z,
        tank_depth_z, tank_shape, av_wall, walk_reach, pad1, pad2);
    assert_eq!(wgsl, rust);
    assert_eq!(size as usize, size_of::<SimParams>());
    let (wgsl, size) = layout(&m, "Step");
    assert_eq!(wgsl, rust_offsets!(StepUniform; body_x, body_y, first_step, slot, damping, body_z, pad1, pad2));
    assert_eq!(size as usize, size_of::<StepUniform>());
}

/// Every op of every scheme of this core: the pass composed as the engines compose it (with its
/// generic element's alias) validates with naga at two workgroup sizes and has the entry points
/// its table lists. (The tables themselves are naga's reflection, made by the build script:
/// tests/core/generator.rs checks the generator.)
#[test]
fn every_pass_of_every_scheme_composes_and_validates() {
    for scheme in lib::schemes::ALL {
        for op in scheme.recording.ops() {
            let Some(def) = op.pass() else { continue };
            for wg in [64, 256] {
                let src = match def.form {
                    lib::passes::GpuForm::Scan { .. } => def.shader.wgsl.to_string(),
                    lib::passes::GpuForm::Particle => def.compose(wg).unwrap(),
                };
                let m = module(&src);
                for e in def.entries {
                    assert!(m.entry_points.iter().any(|ep| ep.name == e.name), "{}: entry point {}", def.name, e.name);
                    assert!(def.shader.entry_points.contains(&e.name), "{}: {} is not in the table", def.name, e.name);
                }
            }
        }
    }
}

/// Each scheme's recording binds only declared fields, of their element types and sizes, writes
/// no input, sets its shaders' overrides and gathers each carried field once.
#[test]
fn every_recording_is_consistent_with_its_fields() {
    for scheme in lib::schemes::ALL {
        scheme.recording.check(scheme.fields).unwrap_or_else(|e| panic!("{}: {e}", scheme.name));
    }
}

/// Two bindings of δ-SPH's force pass swapped in its WGSL — the array it reads the kinds from
/// now named `rho` and the densities' array `kind` (the identifiers exchanged throughout, so that
/// the shader itself stays valid): the table the generator makes of it has the two names
/// exchanged (it reads names and types from the declarations: tests/core/generator.rs), and the
/// field check refuses it, each binding the other's field with the wrong element type. (The
/// twin, which takes `kind` as `&[u32]`, would not compile against it.)
#[test]
fn a_swapped_binding_is_caught() {
    let def = &lib::passes::delta_force::PASS;
    let swap = |b: &Binding| match b.name {
        "kind" => Binding { name: "rho", ..*b },
        "rho" => Binding { name: "kind", ..*b },
        _ => *b,
    };
    let bindings: Vec<Binding> = def.shader.bindings.iter().map(swap).collect();
    let shader = Box::leak(Box::new(Shader { bindings: Box::leak(bindings.into_boxed_slice()), ..*def.shader }));
    let pass: &'static PassDef = Box::leak(Box::new(PassDef { shader, ..*def }));
    let errors = binding_errors(&Op::Dispatch(pass), lib::schemes::delta_sph::FIELDS);
    assert_eq!(errors.len(), 2, "{errors:?}");
    assert!(errors.iter().any(|e| e.contains("`rho` of shaders/delta_force.wgsl is an array of Some(U32)")), "{errors:?}");
    assert!(errors.iter().any(|e| e.contains("`kind` of shaders/delta_force.wgsl is an array of Some(F32)")), "{errors:?}");
}

#[test]
fn an_unknown_import_is_an_error() {
    let shader = Box::leak(Box::new(lib::shaders::Shader {
        name: "bad",
        wgsl: "#import nosuch\n",
        imports: &["nosuch"],
        entry_points: &[],
        overrides: &[],
        bindings: &[],
    }));
    let bad = PassDef { shader, ..lib::passes::density_step::PASS };
    assert!(bad.compose(64).unwrap_err().contains("nosuch"));
}

/// Every shader of `shaders/` is recorded by a scheme of some core, and its twin is
/// `src/core/passes/<name>.rs`; every shared module's twin is `src/core/shared/<name>.rs`.
#[test]
fn every_shader_has_its_twin_and_a_recording() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    for s in tables::ALL {
        assert!(root.join(format!("src/core/passes/{}.rs", s.name)).is_file(), "no twin of shaders/{}.wgsl", s.name);
    }
    for (name, _) in tables::SHARED {
        let twin = if name.starts_with("dim") { "dim".to_string() } else { name.to_string() };
        assert!(root.join(format!("src/core/shared/{twin}.rs")).is_file(), "no twin of shaders/shared/{name}.wgsl");
    }
    let recorded: Vec<&str> = sloshsph2d::schemes::registry()
        .iter()
        .map(|p| p.shader.name)
        .chain(sloshsph3d::schemes::registry().iter().map(|p| p.shader.name))
        .collect();
    for s in tables::ALL {
        assert!(recorded.contains(&s.name), "shaders/{}.wgsl is recorded by no scheme", s.name);
    }
}
