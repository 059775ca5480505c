//! The application's tests, in one test binary: the command line, the README and the docs against
//! behaviour (and every path they name), reports, resume, sweeps, VTK, and the reliability suite
//! (bad input, checkpoints, signals, full disks, `--force`), most of them through the built binary.

#[path = "../common/mod.rs"]
mod common;
mod reliability_util;

mod adversarial;
mod cli;
mod docs;
mod imports;
mod paths;
mod readme;
mod reliability_checkpoint;
mod reliability_force;
mod reliability_input;
mod reliability_io;
mod reliability_resume;
mod reliability_signals;
mod report;
mod resume;
mod study;
mod sweep;
mod vtk;
