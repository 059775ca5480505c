//! Twin of `gather_id.wgsl`: gather the particle ids into cell order and record where each id
//! now sits (`index_of_id`).

use super::twin::TwinArgs;
use super::{Domain, PassDef, entry, gather::gather};
use crate::shaders::tables::{self, gather_id::Bindings};
use crate::shared::faults::Fault;

/// The gather of the ids.
pub const GATHER_ID: PassDef = PassDef {
    name: "gather_id",
    ..PassDef::of(&tables::GATHER_ID, &[entry("gather_id", Domain::Particles)], twin_of!(gather_id, twin))
};

fn twin(b: Bindings, _: &mut TwinArgs) -> Result<(), Fault> {
    gather(b.sorted, b.src, b.dst);
    for (k, &i) in b.dst.iter().enumerate() {
        b.index_of_id[i as usize] = k as u32;
    }
    Ok(())
}
