// The shaders checked without a GPU, in both cores (included by tests/core/shader_layout.rs with
// `lib` = sloshsph2d, then sloshsph3d): every pass of every scheme of the core composes, parses
// and validates with naga; the tables the build script generated from each shader agree with
// naga's own reflection of it; and each binding agrees with the scheme's field it binds — the
// element type, and no write to an input — so a binding renamed, swapped or retyped in a shader
// fails here. The parameter structs have the Rust layouts (offsets and sizes).

use lib::fields::{Elem, FieldDecl, Life};
use lib::passes::PassDef;
use lib::schemes::recording::Op;
use lib::shaders::{Space, WgslElem, tables};
use lib::shared::params::{SimParams, StepUniform};
use naga::{AddressSpace, Scalar, StorageAccess, TypeInner, VectorSize};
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

/// A storage binding as naga reflects it: number, name, whether it writes, element type.
#[derive(Debug, PartialEq)]
struct Reflected {
    binding: u32,
    name: String,
    writes: bool,
    elem: Option<Elem>,
}

/// The element type of a storage array, as a field type (a vector of the dimension, a stress).
fn elem_of(m: &naga::Module, ty: naga::Handle<naga::Type>) -> Option<Elem> {
    let TypeInner::Array { base, .. } = m.types[ty].inner else { return None };
    let dim = lib::shared::dim::DIM as u32;
    match &m.types[base].inner {
        TypeInner::Scalar(Scalar::U32) | TypeInner::Atomic(Scalar::U32) => Some(Elem::U32),
        TypeInner::Scalar(Scalar::F32) => Some(Elem::F32),
        TypeInner::Vector { size: VectorSize::Bi, scalar: Scalar::F32 } if dim == 2 => Some(Elem::Vector),
        TypeInner::Vector { size: VectorSize::Quad, scalar: Scalar::F32 } => Some(Elem::Stress),
        // `Packed` in 3-D: a struct of three f32.
        TypeInner::Struct { members, span: 12 } if dim == 3 && members.len() == 3 => Some(Elem::Vector),
        _ => None,
    }
}

/// Every storage binding of group 0 of a module, by number.
fn reflect(m: &naga::Module) -> Vec<Reflected> {
    let mut v: Vec<Reflected> = m
        .global_variables
        .iter()
        .filter_map(|(_, g)| match (g.space, &g.binding) {
            (AddressSpace::Storage { access }, Some(b)) if b.group == 0 => Some(Reflected {
                binding: b.binding,
                name: g.name.clone().unwrap_or_default(),
                writes: access.contains(StorageAccess::STORE),
                elem: elem_of(m, g.ty),
            }),
            _ => None,
        })
        .collect();
    v.sort_by_key(|r| r.binding);
    v
}

/// What the generated table of a pass says that naga's reflection of its composed WGSL does not.
fn table_mismatches(def: &PassDef, reflected: &[Reflected]) -> Vec<String> {
    let table: Vec<(u32, &str, bool)> = def.bindings().map(|b| (b.binding, b.name, b.writes())).collect();
    let naga: Vec<(u32, &str, bool)> = reflected.iter().map(|r| (r.binding, r.name.as_str(), r.writes)).collect();
    if table == naga { Vec::new() } else { vec![format!("{}: the table {table:?}, naga {naga:?}", def.name)] }
}

/// The field type an element of a pass's binding has: the binding's own, or for the generic
/// `Elem` of the gathers the type the pass's defines alias it to.
fn wgsl_elem(def: &PassDef, elem: WgslElem) -> Option<Elem> {
    match elem {
        WgslElem::U32 | WgslElem::AtomicU32 => Some(Elem::U32),
        WgslElem::F32 => Some(Elem::F32),
        WgslElem::Vector | WgslElem::Packed => Some(Elem::Vector),
        WgslElem::Stress => Some(Elem::Stress),
        WgslElem::Generic => match def.defines.trim() {
            "alias Elem = u32;" => Some(Elem::U32),
            "alias Elem = f32;" => Some(Elem::F32),
            "alias Elem = Packed;" | "alias Elem = Vector;" => Some(Elem::Vector),
            _ => None,
        },
        WgslElem::Struct => None,
    }
}

/// What a recorded op binds that its scheme's fields do not allow: a binding whose element type
/// (as naga reflects it) is not the field's, or a write to a field set once at the start.
fn field_mismatches(op: &Op, reflected: &[Reflected], fields: &[FieldDecl]) -> Vec<String> {
    let def = op.pass().expect("a pass");
    let mut out = Vec::new();
    for r in reflected {
        let Some(b) = def.shader.binding(&r.name) else {
            out.push(format!("{}: `{}` is not in the generated table", op.label(), r.name));
            continue;
        };
        let Some(field) = op.field_of(b.name) else { continue };
        let Some(d) = fields.iter().find(|d| d.name == field) else {
            out.push(format!("{}: `{}` binds {field}, which the scheme does not declare", op.label(), r.name));
            continue;
        };
        let declared = if b.elem == WgslElem::Generic { wgsl_elem(def, b.elem) } else { r.elem };
        if declared != Some(d.elem) {
            out.push(format!(
                "{}: `{}` is an array of {declared:?} in shaders/{}.wgsl, the field {field} is {:?}",
                op.label(),
                r.name,
                def.shader.name,
                d.elem
            ));
        }
        if r.writes && d.life == Life::Input {
            out.push(format!("{}: `{}` writes {field}, an input set once at the start", op.label(), r.name));
        }
    }
    out
}

/// Every op of every scheme of this core: the composed WGSL validates at two workgroup sizes,
/// the table matches naga, the bindings match the fields, the entry points exist.
#[test]
fn every_pass_of_every_scheme_validates_and_binds_its_fields_by_type_and_access() {
    for scheme in lib::schemes::ALL {
        for op in scheme.recording.ops() {
            let Some(def) = op.pass() else { continue };
            for wg in [64, 256] {
                let src = match def.form {
                    lib::passes::GpuForm::Scan { .. } => def.shader.wgsl.to_string(),
                    lib::passes::GpuForm::Particle => def.compose(wg).unwrap(),
                };
                let m = module(&src);
                let r = reflect(&m);
                assert_eq!(table_mismatches(def, &r), Vec::<String>::new(), "{}", scheme.name);
                assert_eq!(field_mismatches(op, &r, scheme.fields), Vec::<String>::new(), "{}", scheme.name);
                for e in def.entries {
                    assert!(m.entry_points.iter().any(|ep| ep.name == e.name), "{}: entry point {}", def.name, e.name);
                    assert!(def.shader.entry_points.contains(&e.name), "{}: {} is not in the table", def.name, e.name);
                }
            }
        }
    }
}

/// Each scheme's recording binds only declared fields and gathers each carried field once.
#[test]
fn every_recording_is_consistent_with_its_fields() {
    for scheme in lib::schemes::ALL {
        scheme.recording.check(scheme.fields).unwrap_or_else(|e| panic!("{}: {e}", scheme.name));
    }
}

/// Two bindings of δ-SPH's force pass swapped in its WGSL — the array it reads the kinds from
/// now binds the field `rho` and the densities' array binds `kind` (the identifiers exchanged
/// throughout, so that the shader itself stays valid) — are caught by the field check: each binds
/// the other's field with the wrong element type. (A swap of two bindings of one type, `p_rho2`
/// and `vol`, is caught by the twin tests, where the GPU no longer equals the CPU.)
#[test]
fn a_swapped_binding_is_caught() {
    let def = &lib::passes::delta_force::PASS;
    let src = def.compose(64).unwrap();
    let swap = |s: &str, a: &str, b: &str| {
        s.split_inclusive(|c: char| !(c.is_alphanumeric() || c == '_'))
            .map(|t| {
                let (w, rest) = regex_free_word(t);
                if w == a { format!("{b}{rest}") } else if w == b { format!("{a}{rest}") } else { t.to_string() }
            })
            .collect::<String>()
    };
    let swapped = swap(&src, "kind", "rho");
    assert_ne!(src, swapped);
    let r = reflect(&module(&swapped));
    let op = lib::schemes::delta_sph::RECORDING
        .ops()
        .find(|op| op.pass().is_some_and(|p| p.name == "delta_force"))
        .expect("δ-SPH records delta_force");
    let errors = field_mismatches(op, &r, lib::schemes::delta_sph::FIELDS);
    assert_eq!(errors.len(), 2, "{errors:?}");
    assert!(errors.iter().any(|e| e.contains("`rho` is an array of Some(U32)")), "{errors:?}");
    assert!(errors.iter().any(|e| e.contains("`kind` is an array of Some(F32)")), "{errors:?}");
}

/// A token split off at its first non-identifier character: (the identifier, the rest).
fn regex_free_word(t: &str) -> (&str, &str) {
    let end = t.find(|c: char| !(c.is_alphanumeric() || c == '_')).unwrap_or(t.len());
    t.split_at(end)
}

#[test]
fn an_unknown_import_is_an_error() {
    let shader = Box::leak(Box::new(lib::shaders::Shader {
        name: "bad",
        wgsl: "#import nosuch\n",
        imports: &["nosuch"],
        entry_points: &[],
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
    let _ = Space::Read;
}
