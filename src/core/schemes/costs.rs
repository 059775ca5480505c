//! What each pass of a scheme's step must move at the least, for the profile: the arrays its
//! ops bind, each streamed once (a read-only array read once, a written one written once), and
//! the dispatches a step (one per entry point of each op). A pass far slower than its bytes at
//! the device's bandwidth is where the step loses time; neighbour loops read their neighbours'
//! data again, which this floor assumes the cache serves.

use super::Scheme;
use crate::fields::{Sizes, index_of};
use sloshsph_facade::PassCost;

/// The costs of the passes of a scheme's step, in step order (a pass recorded twice, such as a
/// gather, sums its ops).
pub fn of(scheme: &Scheme, sizes: &Sizes) -> Vec<PassCost> {
    let mut out: Vec<PassCost> = Vec::new();
    for op in scheme.recording.ops() {
        let Some(pass) = op.pass() else { continue };
        let bytes: u64 = op
            .bound_fields()
            .iter()
            .map(|(f, _)| {
                let d = &scheme.fields[index_of(scheme.fields, f)];
                sizes.len(d.extent) * d.elem.bytes()
            })
            .sum();
        let per_particle = bytes as f64 / sizes.particles.max(1) as f64;
        let dispatches = pass.entries.len() as u32;
        match out.iter_mut().find(|c| c.name == pass.name) {
            Some(c) => {
                c.dispatches += dispatches;
                c.bytes_per_particle += per_particle;
            }
            None => out.push(PassCost { name: pass.name, dispatches, bytes_per_particle: per_particle }),
        }
    }
    out
}
