//! The build script's generator (src/core/generate/): naga's reflection of a shader however its
//! bindings are written, the element types and roles it reads, the errors that stop the build
//! with the file and line, and the Rust it emits for a twin.

#[path = "../../src/core/generate/emit.rs"]
mod emit;
#[path = "../../src/core/generate/kinds.rs"]
mod kinds;
#[path = "../../src/core/generate/reflect.rs"]
pub mod reflect;

use reflect::{Binding, Elem, Reflection, Role, Sources, Space};

/// The repository's shared modules (`#import`), by name.
fn shared(name: &str) -> Option<String> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/shaders/shared");
    std::fs::read_to_string(format!("{dir}/{name}.wgsl")).ok()
}

fn reflect_in(dim: u32, src: &str) -> Result<Reflection, String> {
    reflect::reflect("shaders/test.wgsl", src, &Sources { shared: &shared, dim })
}

fn binding(r: &Reflection, name: &str) -> Binding {
    r.bindings.iter().find(|b| b.name == name).cloned().unwrap_or_else(|| panic!("no `{name}` in {r:?}"))
}

const ENTRY: &str = "@compute @workgroup_size(WORKGROUP)\nfn main() {}\n";

#[test]
fn a_binding_over_several_lines_and_the_attributes_in_either_order_are_read() {
    let src = format!(
        "#import params\n@group(0)\n    @binding(3)\n    var<storage, read>\n    x: array<f32>;\n\
         @binding(2) @group(0) var<storage, read_write> y: array<u32>;\n{ENTRY}"
    );
    let r = reflect_in(2, &src).unwrap();
    let numbers: Vec<(u32, &str)> = r.bindings.iter().map(|b| (b.binding, b.name.as_str())).collect();
    assert_eq!(numbers, [(2, "y"), (3, "x")], "by binding number, the parameters' uniforms left out");
    let x = binding(&r, "x");
    assert_eq!((x.group, x.space, x.elem, x.stride, x.role), (0, Space::Read, Elem::F32, 4, Role::Field));
    assert_eq!(binding(&r, "y").space, Space::ReadWrite);
    assert_eq!(r.imports, ["params"]);
    assert_eq!(r.entry_points, ["main"]);
}

#[test]
fn the_element_types_of_both_dimensions_are_read() {
    let src = format!(
        "@group(0) @binding(2) var<storage, read> v: array<Vector>;\n\
         @group(0) @binding(3) var<storage, read> p: array<Packed>;\n\
         @group(0) @binding(4) var<storage, read_write> a: array<atomic<u32>>;\n\
         @group(0) @binding(5) var<storage, read> s: array<Stress>;\n\
         @group(0) @binding(6) var<storage, read> g: array<Elem>;\n{ENTRY}"
    );
    let r2 = reflect_in(2, &src).unwrap();
    let elems: Vec<(Elem, u32)> = r2.bindings.iter().map(|b| (b.elem, b.stride)).collect();
    assert_eq!(
        elems,
        [(Elem::Vector, 8), (Elem::Vector, 8), (Elem::AtomicU32, 4), (Elem::Stress, 16), (Elem::Generic, 4)]
    );
    // In 3-D `Packed` is a struct of three f32; an array<vec3<f32>> pads each element to 16
    // bytes, which the recording check refuses for a vector field.
    let r3 = reflect_in(3, &src).unwrap();
    assert_eq!((binding(&r3, "p").elem, binding(&r3, "p").stride), (Elem::Vector, 12));
    assert_eq!((binding(&r3, "v").elem, binding(&r3, "v").stride), (Elem::Vector, 16));
}

#[test]
fn a_struct_binding_is_a_uniform_or_an_error() {
    let uniform = format!("struct U {{ n: u32 }}\n@group(0) @binding(0) var<uniform> u: U;\n{ENTRY}");
    let b = binding(&reflect_in(2, &uniform).unwrap(), "u");
    assert_eq!((b.space, b.elem, b.stride), (Space::Uniform, Elem::Struct, 0));
    let bad =
        format!("struct Odd {{ a: f32, b: u32 }}\n\n@group(0) @binding(2) var<storage, read> o: array<Odd>;\n{ENTRY}");
    let e = reflect_in(2, &bad).unwrap_err();
    assert!(e.starts_with("shaders/test.wgsl:3: binding `o`: an array of Odd has no twin type"), "{e}");
    let scalar = format!("@group(0) @binding(2) var<storage, read> n: u32;\n{ENTRY}");
    assert!(reflect_in(2, &scalar).unwrap_err().contains("must be an array"));
}

#[test]
fn the_roles_come_from_the_names() {
    assert_eq!(Role::of("src"), Role::Src(0));
    assert_eq!(Role::of("dst2"), Role::Dst(2));
    assert_eq!(Role::of("scan_in"), Role::ScanIn);
    assert_eq!(Role::of("scan_out"), Role::ScanOut);
    assert_eq!(Role::of("sorted"), Role::Field);
    assert_eq!(Role::of("dstx"), Role::Field);
}

#[test]
fn a_shader_naga_refuses_stops_the_build_at_its_file_and_line() {
    let src = "#import params\nfn f() -> u32 {\n    return undefined_name;\n}\n";
    let e = reflect_in(2, src).unwrap_err();
    assert!(e.starts_with("shaders/test.wgsl:3:"), "{e}");
    let e = reflect_in(2, "#import nosuch\n").unwrap_err();
    assert!(e.contains("shaders/test.wgsl:1: #import nosuch: no shaders/shared/nosuch.wgsl"), "{e}");
}

#[test]
fn the_dimensions_line_says_which_builds_reflect_a_shader() {
    assert_eq!(reflect::dimensions("a.wgsl", "// none\n").unwrap(), [2, 3]);
    assert_eq!(reflect::dimensions("a.wgsl", "#dimensions 2\n").unwrap(), [2]);
    assert_eq!(reflect::dimensions("a.wgsl", "#dimensions 2 3\n").unwrap(), [2, 3]);
    let e = reflect::dimensions("a.wgsl", "\n#dimensions two\n").unwrap_err();
    assert!(e.starts_with("a.wgsl:2:"), "{e}");
}

#[test]
fn overrides_are_listed() {
    let src = format!("override WENDLAND: bool;\nfn f() -> bool {{ return WENDLAND; }}\n{ENTRY}");
    assert_eq!(reflect_in(2, &src).unwrap().overrides, ["WENDLAND"]);
}

/// The emitted struct: a field per storage binding, `&[T]` read-only and `&mut [T]` writable, T
/// the element's Rust type (generic for `Elem`), bound by binding number.
#[test]
fn the_emitted_struct_types_each_binding_as_the_shader_declares_it() {
    let src = format!(
        "@group(0) @binding(2) var<storage, read> pos: array<Packed>;\n\
         @group(0) @binding(3) var<storage, read_write> rho: array<f32>;\n{ENTRY}"
    );
    let mut out = String::new();
    emit::shader(&mut out, "test", "/x/shaders/test.wgsl", &reflect_in(2, &src).unwrap());
    for line in [
        "pub const TEST: Shader = Shader {",
        "pub mod test {",
        "pub const POS: u32 = 2;",
        "pub struct Bindings<'a> {",
        "pub pos: &'a [Vector],",
        "pub rho: &'a mut [f32],",
        "let [pos, rho] = bind(arrays, &TEST, place, [2, 3]);",
        "Bindings { pos: pos.read(), rho: rho.write() }",
    ] {
        assert!(out.contains(line), "`{line}` is not in\n{out}");
    }
    let generic = format!("@group(0) @binding(2) var<storage, read> src: array<Elem>;\n{ENTRY}");
    let mut out = String::new();
    emit::shader(&mut out, "g", "/x/shaders/g.wgsl", &reflect_in(2, &generic).unwrap());
    assert!(out.contains("pub struct Bindings<'a, T: ElemType> {") && out.contains("pub src: &'a [T],"), "{out}");
}

/// `names` holds each field name once, not the gathers' and the scan's slot names.
#[test]
fn the_field_names_are_every_bound_name_once() {
    let a = format!(
        "@group(0) @binding(2) var<storage, read> pos: array<Packed>;\n@group(0) @binding(3) var<storage, read> src: array<Elem>;\n{ENTRY}"
    );
    let b = format!("@group(0) @binding(2) var<storage, read_write> pos: array<Packed>;\n{ENTRY}");
    let mut out = String::new();
    emit::names(&mut out, &[reflect_in(2, &a).unwrap(), reflect_in(2, &b).unwrap()]);
    assert_eq!(out.matches("pub const").count(), 1, "{out}");
    assert!(out.contains("pub const POS: &str = \"pos\";"), "{out}");
}
