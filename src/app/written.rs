//! What `report` and `compare` hand back: the Markdown file they wrote and what they left out,
//! each item with its reason and the run that would make it (the command line prints them).

use std::path::PathBuf;

pub struct Written {
    /// report.md or compare.md.
    pub path: PathBuf,
    /// "what: why; what run would make it", one per table or figure not made.
    pub left_out: Vec<String>,
}
