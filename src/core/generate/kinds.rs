//! The kinds of a shader binding, shared by the generator (src/core/build.rs compiles this file
//! into the build script) and the core (`crate::shaders`, which the generated tables are written
//! in): its address space and access, its element type, and its role.

/// The address space and access of a binding.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Space {
    /// `var<storage, read>`
    Read,
    /// `var<storage, read_write>` (also for atomics)
    ReadWrite,
    /// `var<uniform>`
    Uniform,
}

/// The element type a storage binding declares, as naga reflects it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WgslElem {
    U32,
    /// `atomic<u32>`: a `u32` to the twin, which alone writes it.
    AtomicU32,
    F32,
    /// `Vector` or `Packed`: one vector of the dimension.
    Vector,
    /// `Stress`: four f32.
    Stress,
    /// `Elem`, the type alias of a generic pass (the gathers: `PassDef::generic`).
    Generic,
    /// A uniform's struct.
    Struct,
}

/// What a binding is for, from its name (the generator's convention, docs/passes.md): a field
/// of its name; a gather's slot K, `srcK` (the field) and `dstK` (its other buffer), K omitted
/// for 0; the scan's input `scan_in` and output `scan_out`, fields its pass names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    Field,
    Src(u32),
    Dst(u32),
    ScanIn,
    ScanOut,
}

impl Role {
    /// The role of a binding of this name.
    pub fn of(name: &str) -> Role {
        let slot = |rest: &str| if rest.is_empty() { Some(0) } else { rest.parse().ok() };
        match name {
            "scan_in" => Role::ScanIn,
            "scan_out" => Role::ScanOut,
            _ => {
                if let Some(k) = name.strip_prefix("src").and_then(slot) {
                    Role::Src(k)
                } else if let Some(k) = name.strip_prefix("dst").and_then(slot) {
                    Role::Dst(k)
                } else {
                    Role::Field
                }
            }
        }
    }
}
