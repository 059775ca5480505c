//! Twin of `gather.wgsl`: gather one carried field into cell order, so that each neighbour row
//! is a contiguous range of every array. A scheme gathers each of its carried fields once a step
//! (`Op::Gather`): one field at a time here, three vectors at a time (`gather3`), the ids with
//! their index (`gather_id`), so the number of carried fields is not bounded by the storage
//! buffers a pass may bind. The engine then makes the written buffer the field's own.

use super::twin::TwinArgs;
use super::{Domain, GpuForm, PassDef, entry};
use crate::fields::ElemType;
use crate::shaders::tables::{self, gather::Bindings};
use crate::shared::faults::Fault;
use rayon::prelude::*;

const ENTRIES: &[super::Entry] = &[entry("gather", Domain::Particles)];

/// A gather of one field of the element type T.
const fn single<T: ElemType>(name: &'static str) -> PassDef {
    PassDef {
        name,
        shader: &tables::GATHER,
        generic: Some(T::ELEM),
        overrides: &[],
        entries: ENTRIES,
        form: GpuForm::Particle,
        twin: twin_of!(gather, twin::<T>),
    }
}

/// The gather of a u32 field (kinds).
pub const GATHER_U32: PassDef = single::<u32>("gather_u32");

/// The gather of a f32 field (a carried density).
pub const GATHER_F32: PassDef = single::<f32>("gather_f32");

fn twin<T: ElemType>(b: Bindings<T>, _: &mut TwinArgs) -> Result<(), Fault> {
    gather(b.sorted, b.src, b.dst);
    Ok(())
}

/// `dst[k] = src[sorted[k]]`.
pub fn gather<T: Copy + Send + Sync>(sorted: &[u32], src: &[T], dst: &mut [T]) {
    dst.par_iter_mut().zip(sorted.par_iter()).for_each(|(d, &s)| *d = src[s as usize]);
}
