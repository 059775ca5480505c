//! The shaders of `shaders/`, as the build script reflected them with naga (src/core/build.rs):
//! each pass shader's source, imports, entry points and bindings, declared once in its WGSL, and
//! the typed struct of its bindings that its twin takes (`tables::NAME::Bindings`, made on the CPU
//! engine's arrays by `bind`); and `compose`, which makes the full WGSL of a pass from it and the
//! shared modules.

#[path = "generate/kinds.rs"]
mod kinds;
use crate::fields::{Array, Arrays, ElemType, Place};
pub use kinds::{Role, Space, WgslElem};

/// One binding of a shader.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Binding {
    pub group: u32,
    pub binding: u32,
    /// The resource it is bound to: a field of the scheme (or a slot a recording op maps to one).
    pub name: &'static str,
    pub space: Space,
    pub elem: WgslElem,
    /// Bytes from one element to the next in the shader's array (0 for a uniform).
    pub stride: u32,
    pub role: Role,
}

impl Binding {
    pub fn is_storage(&self) -> bool {
        self.space != Space::Uniform
    }

    pub fn writes(&self) -> bool {
        self.space == Space::ReadWrite
    }
}

/// One shader file of `shaders/`.
#[derive(Debug)]
pub struct Shader {
    /// The file name without `.wgsl`: the twin is `src/core/passes/<name>.rs`.
    pub name: &'static str,
    pub wgsl: &'static str,
    pub imports: &'static [&'static str],
    pub entry_points: &'static [&'static str],
    /// Its pipeline-overridable constants, which every pass of the shader sets.
    pub overrides: &'static [&'static str],
    /// Every `@group @binding` declaration, by binding number.
    pub bindings: &'static [Binding],
}

impl Shader {
    /// The storage bindings, by binding number.
    pub fn storage(&self) -> impl Iterator<Item = &'static Binding> {
        self.bindings.iter().filter(|b| b.is_storage())
    }

    /// The binding of a name.
    pub fn binding(&self, name: &str) -> Option<&'static Binding> {
        self.bindings.iter().find(|b| b.name == name)
    }
}

/// One binding of a pass on the CPU engine's arrays, before the generated struct types it: the
/// array of its field (none for the scan's scratch, which the twin does not use).
pub struct Bound<'a> {
    array: Option<&'a mut Array>,
    shader: &'static str,
    binding: &'static str,
}

impl<'a> Bound<'a> {
    /// The binding as the shader reads it.
    pub fn read<T: ElemType>(self) -> &'a [T] {
        let Bound { array, shader, binding } = self;
        let Some(a) = array else { return &[] };
        let a: &'a Array = a;
        T::of(a).map_or_else(|| mismatch::<T>(shader, binding), Vec::as_slice)
    }

    /// The binding as the shader writes it.
    pub fn write<T: ElemType>(self) -> &'a mut [T] {
        let Bound { array, shader, binding } = self;
        let Some(a) = array else { return &mut [] };
        match T::of_mut(a) {
            Some(v) => v.as_mut_slice(),
            None => mismatch::<T>(shader, binding),
        }
    }
}

/// A field of another element type than its binding's: `Recording::check` refuses such a
/// recording before an engine runs it, so this is a registration error.
fn mismatch<T>(shader: &str, binding: &str) -> ! {
    panic!(
        "shaders/{shader}.wgsl: `{binding}` is bound to a field that is not an array of {}",
        std::any::type_name::<T>()
    )
}

/// The storage bindings `numbers` of `shader`, each on the array `place` says it binds (a
/// gather's `dstK` on its field's other array). Called by the generated `Bindings::bind`.
pub fn bind<'a, const N: usize>(
    arrays: &'a mut Arrays,
    shader: &'static Shader,
    place: &dyn Fn(&Binding) -> Place,
    numbers: [u32; N],
) -> [Bound<'a>; N] {
    let decls = numbers.map(|n| shader.bindings.iter().find(|b| b.binding == n).expect("a generated number"));
    let mut found = arrays.disjoint(decls.map(place)).into_iter();
    decls.map(|b| Bound { array: found.next().flatten(), shader: shader.name, binding: b.name })
}

/// The generated tables: one `Shader` per file (`DENSITY` for `shaders/density.wgsl`) and its
/// bindings module (`density::Bindings`), `ALL`, the field names `names`, and the shared
/// modules `SHARED`.
pub mod tables {
    use super::{Binding, Role, Shader, Space, WgslElem, bind};
    use crate::fields::{Arrays, ElemType, Place};
    // The 3-D build's shaders bind no `Stress` (the paper's 2-D scheme alone has one).
    #[allow(unused_imports)]
    use crate::shared::dim::{Stress, Vector};
    include!(concat!(env!("OUT_DIR"), "/shaders.rs"));
}

pub use tables::names;

/// The source of a shared module by name.
fn shared(name: &str) -> Option<&'static str> {
    tables::SHARED.iter().find(|(k, _)| *k == name).map(|(_, src)| *src)
}

/// A shader's line `#dimensions 2` (or 3): it is built for these dimensions only (the paper's
/// 2-D scheme); without it, for both. The composition drops the line, the build script reflects
/// the shader only in the builds it names.
pub const DIMENSIONS: &str = "#dimensions";

/// The full WGSL of a shader: the workgroup size, the dimension's module
/// (`shaders/shared/dim2.wgsl` or `dim3.wgsl`), the pass's defines (its `Elem` alias), then the shader with each
/// `#import NAME` line replaced by `shaders/shared/NAME.wgsl` (each module once; `params` is
/// imported by the modules that need it, so the order of imports does not matter).
pub fn compose(shader: &Shader, defines: &str, workgroup: u32) -> Result<String, String> {
    let dim = crate::shared::dim::WGSL_MODULE;
    let dim_src = shared(dim).ok_or_else(|| format!("shaders/shared/{dim}.wgsl is missing"))?;
    let mut out = format!("const WORKGROUP: u32 = {workgroup}u;\n{dim_src}{defines}\n");
    let mut included = Vec::new();
    expand(shader.wgsl, shader.name, &mut included, &mut out)?;
    Ok(out)
}

fn expand(src: &str, from: &str, included: &mut Vec<String>, out: &mut String) -> Result<(), String> {
    for line in src.lines().filter(|l| !l.trim().starts_with(DIMENSIONS)) {
        match line.trim().strip_prefix("#import ") {
            Some(name) => {
                let name = name.trim();
                let module =
                    shared(name).ok_or_else(|| format!("{from}: #import {name}: no shaders/shared/{name}.wgsl"))?;
                if !included.iter().any(|k| k == name) {
                    included.push(name.to_string());
                    expand(module, name, included, out)?;
                }
            }
            None => {
                out.push_str(line);
                out.push('\n');
            }
        }
    }
    Ok(())
}
