//! sloshsph, the application: SPH for seismic sloshing in liquid-storage tanks (Ono, Iwamoto &
//! Scawthorn 2007), with wall loads compared against Housner (1957) and linear theory. Built
//! once; it runs a case on the solver core of the case's dimension (`cores`) through the
//! dimension-free facade (`sloshsph_facade`).
//!
//! Module map (docs/design.md): `cli` (the command line) → `run` (a case from start to end),
//! `run_dir` (who owns the output directory), `resume` and `checkpoint` (continuing a run),
//! `output` and `vtk` (the files), `measures` (wall pressures, wave heights and slopes from
//! the raw probes); `report` (2-D and 3-D tanks, the dam break), `compare`, `plot` (figures
//! and tables; `numbers` prints their values, `written` is what a report hands back with what
//! it left out), `theory` (Housner, linear potential flow, the cylinder, the two-mass model),
//! `design` (design quantities); `sweep` (many runs), `study` (spacing), `bench`, `check`; `exit` (codes).
//! The rules every command obeys (docs/reliability.md): `console` (printing that cannot fail),
//! `exclusive` (no write through a link), `run_dir` and `staging` (who owns an output
//! directory), `threads` (the `--threads` rule), `auto_note` (what `auto` says); the bounded
//! reader is the case crate's `bounded`.

pub mod auto_note;
pub mod bench;
pub mod check;
pub mod checkpoint;
pub mod checksum;
pub mod cli;
pub mod compare;
pub mod console;
pub mod cores;
pub mod design;
pub mod exclusive;
pub mod exit;
pub mod harmonics;
pub mod inputs;
pub mod measures;
pub mod numbers;
pub mod output;
pub mod plot;
pub mod profile;
pub mod report;
pub mod reserve;
pub mod resume;
pub mod run;
pub mod run_dir;
pub mod run_files;
pub mod staging;
pub mod study;
pub mod sweep;
pub mod tempdir;
pub mod theory;
pub mod threads;
pub mod vtk;
pub mod written;
