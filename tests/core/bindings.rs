//! A twin's bindings as the CPU engine builds them from the generated struct
//! (`tables::NAME::Bindings::bind`): each binding on the array of the field it binds, a gather's
//! destination on its field's other array, and no array bound twice.

use sloshsph2d::fields::{Arrays, Place, Sizes};
use sloshsph2d::passes::gather;
use sloshsph2d::schemes::delta_sph::FIELDS;
use sloshsph2d::schemes::recording::Op;
use sloshsph2d::shaders::names;
use sloshsph2d::shaders::tables::{density_step, gather as gather_shader};

/// δ-SPH's arrays for 4 particles.
fn arrays() -> Arrays {
    let sizes = Sizes { particles: 4, cells: 1, watched: 0, columns: 1, batch: 1, reduce: 1, faults: 3, gauges: 0 };
    Arrays::new(FIELDS, &sizes)
}

#[test]
fn a_dispatch_binds_the_fields_of_its_bindings_names() {
    let mut a = arrays();
    a.get_mut::<f32>(names::DRHO).copy_from_slice(&[1.0, 2.0, 3.0, 4.0]);
    let op = Op::Dispatch(&sloshsph2d::passes::density_step::PASS);
    let b = density_step::Bindings::bind(&mut a, &|b| op.place(b));
    assert_eq!(b.drho, &[1.0, 2.0, 3.0, 4.0]);
    b.rho.copy_from_slice(&[5.0; 4]);
    assert_eq!(a.get::<f32>(names::RHO), &[5.0; 4]);
}

#[test]
fn a_gather_reads_its_field_and_writes_the_fields_other_array() {
    let mut a = arrays();
    a.get_mut::<f32>(names::RHO).copy_from_slice(&[1.0, 2.0, 3.0, 4.0]);
    a.get_mut::<u32>(names::SORTED).copy_from_slice(&[3, 2, 1, 0]);
    let op = Op::Gather { pass: &gather::GATHER_F32, fields: &[names::RHO] };
    let b = gather_shader::Bindings::<f32>::bind(&mut a, &|b| op.place(b));
    gather::gather(b.sorted, b.src, b.dst);
    assert_eq!(a.get::<f32>(names::RHO), &[1.0, 2.0, 3.0, 4.0], "the gather leaves its source");
    a.swap_spare(names::RHO);
    assert_eq!(a.get::<f32>(names::RHO), &[4.0, 3.0, 2.0, 1.0], "its destination becomes the field");
}

#[test]
#[should_panic(expected = "is bound twice by one op")]
fn one_array_is_never_bound_twice() {
    let mut a = arrays();
    let _ = a.disjoint([Place::Field(names::RHO), Place::Field(names::RHO)]);
}

#[test]
fn the_scans_scratch_has_no_cpu_array() {
    let mut a = arrays();
    let [rho, scratch] = a.disjoint([Place::Field(names::RHO), Place::Scratch]);
    assert!(rho.is_some() && scratch.is_none());
}
