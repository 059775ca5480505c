//! The shaders' reflection with naga: what the build script (src/core/build.rs) generates the
//! tables and the twins' binding structs from, and what the generator's tests check
//! (tests/core/generator.rs). Compiled into the build script and into those tests, never into
//! the solver core itself.
//!
//! A pass shader is composed as the engines compose it (`crate::shaders::compose`): the workgroup
//! size, the dimension's module, then the shader with each `#import` replaced by its shared
//! module. Where the engines put a pass's defines (the gathers' `alias Elem = …;`), reflection
//! puts a struct named `Elem`, so that an array of `Elem` stays recognisable as the generic
//! element of the pass. naga parses and validates the result; every `@group @binding` variable
//! declared in the pass's own file is one binding, however it is written (attributes in either
//! order, a declaration over several lines).

pub use super::kinds::{Role, Space, WgslElem as Elem};
use naga::{AddressSpace, Scalar, StorageAccess, TypeInner, VectorSize};

/// One binding of a shader.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Binding {
    pub group: u32,
    pub binding: u32,
    pub name: String,
    pub space: Space,
    pub elem: Elem,
    /// Bytes from one element to the next (0 for a uniform).
    pub stride: u32,
    pub role: Role,
}

/// A shader as naga reflects it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Reflection {
    pub imports: Vec<String>,
    pub entry_points: Vec<String>,
    /// The pipeline-overridable constants (`override NAME: T;`), which each pass sets.
    pub overrides: Vec<String>,
    /// By binding number.
    pub bindings: Vec<Binding>,
}

/// What reflection needs besides the shader: the shared modules by name and the dimension.
pub struct Sources<'a> {
    pub shared: &'a dyn Fn(&str) -> Option<String>,
    pub dim: u32,
}

/// The composed source and, for each of its lines, the file and line it came from.
struct Composed {
    src: String,
    origin: Vec<(String, usize)>,
}

impl Composed {
    fn push(&mut self, file: &str, line_no: usize, line: &str) {
        self.src.push_str(line);
        self.src.push('\n');
        self.origin.push((file.to_string(), line_no));
    }

    fn push_module(&mut self, file: &str, text: &str) {
        for (k, line) in text.lines().enumerate() {
            self.push(file, k + 1, line);
        }
    }

    /// `file:line` of a 1-based line of the composed source.
    fn origin_of(&self, line: u32) -> String {
        self.origin.get(line as usize - 1).map_or_else(|| "?".into(), |(f, l)| format!("{f}:{l}"))
    }
}

fn compose(file: &str, src: &str, s: &Sources) -> Result<Composed, String> {
    let dim = format!("dim{}", s.dim);
    let dim_src = (s.shared)(&dim).ok_or_else(|| format!("shaders/shared/{dim}.wgsl is missing"))?;
    let mut c = Composed { src: String::new(), origin: Vec::new() };
    c.push("(composition)", 1, "const WORKGROUP: u32 = 64u;");
    c.push_module(&format!("shaders/shared/{dim}.wgsl"), &dim_src);
    c.push("(reflection's stand-in for a pass's Elem alias)", 1, "struct Elem { generic_element: u32 }");
    let mut included = Vec::new();
    expand(file, src, s, &mut included, &mut c)?;
    Ok(c)
}

fn expand(file: &str, src: &str, s: &Sources, included: &mut Vec<String>, c: &mut Composed) -> Result<(), String> {
    for (k, line) in src.lines().enumerate() {
        if line.trim().starts_with("#dimensions") {
            continue;
        }
        match line.trim().strip_prefix("#import ") {
            Some(name) => {
                let name = name.trim();
                let module = (s.shared)(name)
                    .ok_or_else(|| format!("{file}:{}: #import {name}: no shaders/shared/{name}.wgsl", k + 1))?;
                if !included.iter().any(|m| m == name) {
                    included.push(name.to_string());
                    expand(&format!("shaders/shared/{name}.wgsl"), &module, s, included, c)?;
                }
            }
            None => c.push(file, k + 1, line),
        }
    }
    Ok(())
}

/// The dimensions a shader is written for: its `#dimensions 2` (or `3`, or `2 3`) line, else both.
pub fn dimensions(file: &str, src: &str) -> Result<Vec<u32>, String> {
    let Some((k, line)) = src.lines().enumerate().find(|(_, l)| l.trim().starts_with("#dimensions")) else {
        return Ok(vec![2, 3]);
    };
    let dims: Option<Vec<u32>> =
        line.trim()["#dimensions".len()..].split_whitespace().map(|d| d.parse().ok()).collect();
    match dims {
        Some(d) if !d.is_empty() && d.iter().all(|x| *x == 2 || *x == 3) => Ok(d),
        _ => Err(format!(
            "{file}:{}: `{}` is not `#dimensions 2`, `#dimensions 3` or `#dimensions 2 3`",
            k + 1,
            line.trim()
        )),
    }
}

/// Reflects the pass shader `file` (its path for messages, `shaders/NAME.wgsl`) with source `src`.
pub fn reflect(file: &str, src: &str, s: &Sources) -> Result<Reflection, String> {
    let c = compose(file, src, s)?;
    let module = naga::front::wgsl::parse_str(&c.src).map_err(|e| {
        let at = e.location(&c.src).map_or_else(|| file.to_string(), |l| c.origin_of(l.line_number));
        format!("{at}: {}", e.emit_to_string(&c.src))
    })?;
    naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::empty())
        .validate(&module)
        .map_err(|e| format!("{file}: naga does not validate it: {}", e.emit_to_string(&c.src)))?;
    let mut bindings = Vec::new();
    for (h, g) in module.global_variables.iter() {
        let Some(rb) = &g.binding else { continue };
        let line = module.global_variables.get_span(h).location(&c.src).line_number;
        if c.origin.get(line as usize - 1).is_none_or(|(f, _)| f != file) {
            continue; // declared by a shared module (the parameters' uniforms)
        }
        let name = g.name.clone().unwrap_or_default();
        let at = format!("{}: binding `{name}`", c.origin_of(line));
        let (space, elem, stride) = match g.space {
            AddressSpace::Uniform => (Space::Uniform, Elem::Struct, 0),
            AddressSpace::Storage { access } => {
                let space = if access.contains(StorageAccess::STORE) { Space::ReadWrite } else { Space::Read };
                let (elem, stride) = storage_elem(&module, g.ty, s.dim).map_err(|e| format!("{at}: {e}"))?;
                (space, elem, stride)
            }
            other => return Err(format!("{at}: the address space {other:?} is neither storage nor uniform")),
        };
        let role = Role::of(&name);
        bindings.push(Binding { group: rb.group, binding: rb.binding, name, space, elem, stride, role });
    }
    bindings.sort_by_key(|b| (b.group, b.binding));
    let entry_points =
        module.entry_points.iter().filter(|e| e.stage == naga::ShaderStage::Compute).map(|e| e.name.clone()).collect();
    let overrides = module.overrides.iter().filter_map(|(_, o)| o.name.clone()).collect();
    let imports = src.lines().filter_map(|l| l.trim().strip_prefix("#import ")).map(|m| m.trim().to_string()).collect();
    Ok(Reflection { imports, entry_points, overrides, bindings })
}

/// The element type and stride of a storage array.
fn storage_elem(m: &naga::Module, ty: naga::Handle<naga::Type>, dim: u32) -> Result<(Elem, u32), String> {
    let TypeInner::Array { base, stride, .. } = m.types[ty].inner else {
        return Err("a storage binding must be an array (the twins see every binding as a slice)".into());
    };
    let vector = if dim == 2 { VectorSize::Bi } else { VectorSize::Tri };
    let base_ty = &m.types[base];
    let elem = match &base_ty.inner {
        TypeInner::Scalar(Scalar::U32) => Elem::U32,
        TypeInner::Atomic(Scalar::U32) => Elem::AtomicU32,
        TypeInner::Scalar(Scalar::F32) => Elem::F32,
        TypeInner::Vector { size, scalar: Scalar::F32 } if *size == vector => Elem::Vector,
        TypeInner::Vector { size: VectorSize::Quad, scalar: Scalar::F32 } => Elem::Stress,
        TypeInner::Struct { .. } if base_ty.name.as_deref() == Some("Packed") => Elem::Vector,
        TypeInner::Struct { .. } if base_ty.name.as_deref() == Some("Elem") => Elem::Generic,
        _ => {
            let named = base_ty.name.as_deref().map_or_else(|| format!("{:?}", base_ty.inner), |n| n.to_string());
            return Err(format!(
                "an array of {named} has no twin type (the generator knows u32, atomic<u32>, f32, Vector, Packed, \
                 Stress and the generic Elem)"
            ));
        }
    };
    Ok((elem, stride))
}
