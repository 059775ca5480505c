//! sloshsph: SPH for seismic sloshing in liquid-storage tanks (Ono, Iwamoto & Scawthorn 2007),
//! with wall loads compared against Housner (1957).
//!
//! Module map (DESIGN.md §3): `case` (schema, overrides, validation) → `setup` (particles) →
//! `params` (the POD struct every pass reads) → `cpu` (one twin per GPU pass) → `simulation`
//! (stepping) → `probes` (what the paper measures) → `theory` (Housner, hydrostatics) →
//! `output`, `run`, `run_dir` (who owns the output directory) and `resume` (files).

pub mod backend;
pub mod bench;
pub mod case;
pub mod check;
pub mod checkpoint;
pub mod cpu;
pub mod excitation;
pub mod gpu;
pub mod kernel;
pub mod output;
pub mod params;
pub mod plot;
pub mod probes;
pub mod records;
pub mod report;
pub mod resume;
pub mod run;
pub mod run_dir;
pub mod setup;
pub mod simulation;
pub mod study;
pub mod theory;
pub mod vtk;
