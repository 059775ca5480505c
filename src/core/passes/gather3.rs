//! Twin of `gather3.wgsl`: gather three carried vector fields into cell order in one dispatch
//! (positions and both velocities): one dispatch instead of three, which matters where
//! dispatches are dear (small runs, software adapters).

use super::twin::TwinArgs;
use super::{Domain, GpuForm, PassDef, entry, gather::gather};
use crate::fields::ElemType;
use crate::shaders::tables::{self, gather3::Bindings};
use crate::shared::dim::Vector;
use crate::shared::faults::Fault;

/// The gather of three vector fields.
pub const GATHER_VECTOR3: PassDef = PassDef {
    name: "gather_vector3",
    shader: &tables::GATHER3,
    generic: Some(Vector::ELEM),
    overrides: &[],
    entries: &[entry("gather3", Domain::Particles)],
    form: GpuForm::Particle,
    twin: twin_of!(gather3, twin),
};

/// Each slot is a plain copy, so gathering the three one after the other gives the bits of the
/// shader's one loop.
fn twin(b: Bindings<Vector>, _: &mut TwinArgs) -> Result<(), Fault> {
    gather(b.sorted, b.src, b.dst);
    gather(b.sorted, b.src1, b.dst1);
    gather(b.sorted, b.src2, b.dst2);
    Ok(())
}
