//! The Rust the build script writes from the shaders' reflection (`reflect.rs`): per pass shader
//! its table (`Shader`) and a module of the shader's name with its binding numbers and the
//! struct its CPU twin takes (`Bindings`: each storage binding by its name, `&[T]` where the
//! shader reads it, `&mut [T]` where it writes it, T the element type it declares); and `names`,
//! every name a shader binds a field by, which the schemes declare their fields with.

use super::reflect::{Binding, Elem, Reflection, Role, Space};
use std::fmt::Write as _;

/// The Rust element type of a storage binding (`T` for the generic `Elem`).
fn rust_type(e: Elem) -> &'static str {
    match e {
        Elem::U32 | Elem::AtomicU32 => "u32",
        Elem::F32 => "f32",
        Elem::Vector => "Vector",
        Elem::Stress => "Stress",
        Elem::Generic => "T",
        Elem::Struct => unreachable!("a uniform is not a storage binding"),
    }
}

fn role(r: Role) -> String {
    match r {
        Role::Field => "Role::Field".into(),
        Role::Src(k) => format!("Role::Src({k})"),
        Role::Dst(k) => format!("Role::Dst({k})"),
        Role::ScanIn => "Role::ScanIn".into(),
        Role::ScanOut => "Role::ScanOut".into(),
    }
}

/// The declaration as the shader writes it, for the doc comment of its field.
fn declaration(b: &Binding) -> String {
    let space = match b.space {
        Space::Read => "storage, read",
        Space::ReadWrite => "storage, read_write",
        Space::Uniform => "uniform",
    };
    let elem = match b.elem {
        Elem::U32 => "u32",
        Elem::AtomicU32 => "atomic<u32>",
        Elem::F32 => "f32",
        Elem::Vector => "Vector",
        Elem::Stress => "Stress",
        Elem::Generic => "Elem",
        Elem::Struct => "",
    };
    format!("@group({}) @binding({}) var<{space}> {}: array<{elem}>", b.group, b.binding, b.name)
}

/// The table and the binding module of one pass shader.
pub fn shader(out: &mut String, name: &str, path: &str, r: &Reflection) {
    let _ = writeln!(out, "/// `shaders/{name}.wgsl`.");
    let _ = writeln!(out, "pub const {}: Shader = Shader {{", name.to_uppercase());
    let _ = writeln!(out, "    name: {name:?},");
    let _ = writeln!(out, "    wgsl: include_str!({path:?}),");
    let _ = writeln!(out, "    imports: &{:?},", r.imports);
    let _ = writeln!(out, "    entry_points: &{:?},", r.entry_points);
    let _ = writeln!(out, "    overrides: &{:?},", r.overrides);
    let _ = writeln!(out, "    bindings: &[");
    for b in &r.bindings {
        let _ = writeln!(
            out,
            "        Binding {{ group: {}, binding: {}, name: {:?}, space: Space::{:?}, elem: WgslElem::{:?}, stride: {}, role: {} }},",
            b.group,
            b.binding,
            b.name,
            b.space,
            b.elem,
            b.stride,
            role(b.role)
        );
    }
    let _ = writeln!(out, "    ],\n}};\n");
    bindings_module(out, name, r);
}

/// `pub mod NAME { BINDING numbers; struct Bindings; Bindings::bind }`.
fn bindings_module(out: &mut String, name: &str, r: &Reflection) {
    let storage: Vec<&Binding> = r.bindings.iter().filter(|b| b.space != Space::Uniform).collect();
    let generic = storage.iter().any(|b| b.elem == Elem::Generic);
    let (params, args) = if generic { ("<'a, T: ElemType>", "<'a, T>") } else { ("<'a>", "<'a>") };
    let _ = writeln!(out, "/// The bindings of `shaders/{name}.wgsl`, as its CPU twin takes them.");
    let _ = writeln!(out, "pub mod {name} {{");
    let _ = writeln!(out, "    use super::*;\n");
    let _ = writeln!(out, "    /// The shader.");
    let _ = writeln!(out, "    pub const SHADER: &Shader = &{};\n", name.to_uppercase());
    for b in &r.bindings {
        let _ = writeln!(out, "    /// The binding number of `{}`.", b.name);
        let _ = writeln!(out, "    pub const {}: u32 = {};", b.name.to_uppercase(), b.binding);
    }
    let _ = writeln!(
        out,
        "\n    /// Each storage binding of the shader by its name: read-only or writable as it declares."
    );
    let _ = writeln!(out, "    pub struct Bindings{params} {{");
    for b in &storage {
        let mutability = if b.space == Space::ReadWrite { "mut " } else { "" };
        let _ = writeln!(out, "        /// `{}`", declaration(b));
        let _ = writeln!(out, "        pub {}: &'a {mutability}[{}],", b.name, rust_type(b.elem));
    }
    if storage.is_empty() {
        let _ = writeln!(out, "        _none: std::marker::PhantomData<&'a ()>,");
    }
    let _ = writeln!(out, "    }}\n");
    let _ = writeln!(out, "    impl{params} Bindings{args} {{");
    let _ = writeln!(out, "        /// The fields the bindings are bound to (`place`), on the CPU engine's arrays.");
    let _ = writeln!(out, "        pub fn bind(arrays: &'a mut Arrays, place: &dyn Fn(&Binding) -> Place) -> Self {{");
    let names: Vec<&str> = storage.iter().map(|b| b.name.as_str()).collect();
    let numbers: Vec<String> = storage.iter().map(|b| b.binding.to_string()).collect();
    let _ = writeln!(
        out,
        "            let [{}] = bind(arrays, &{}, place, [{}]);",
        names.join(", "),
        name.to_uppercase(),
        numbers.join(", ")
    );
    let fields: Vec<String> = storage
        .iter()
        .map(|b| format!("{}: {}.{}()", b.name, b.name, if b.space == Space::ReadWrite { "write" } else { "read" }))
        .collect();
    if storage.is_empty() {
        let _ = writeln!(out, "            Bindings {{ _none: std::marker::PhantomData }}");
    } else {
        let _ = writeln!(out, "            Bindings {{ {} }}", fields.join(", "));
    }
    let _ = writeln!(out, "        }}\n    }}\n}}\n");
}

/// `pub mod names`: every name a field is bound by (a storage binding of the role `Field`).
pub fn names(out: &mut String, all: &[Reflection]) {
    let mut names: Vec<&str> = all
        .iter()
        .flat_map(|r| r.bindings.iter())
        .filter(|b| b.space != Space::Uniform && b.role == Role::Field)
        .map(|b| b.name.as_str())
        .collect();
    names.sort();
    names.dedup();
    let _ = writeln!(out, "/// Every name a shader binds a field by: the schemes declare their fields with these.");
    let _ = writeln!(out, "pub mod names {{");
    for n in names {
        let _ = writeln!(out, "    pub const {}: &str = {n:?};", n.to_uppercase());
    }
    let _ = writeln!(out, "}}\n");
}
