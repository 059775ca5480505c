//! Schemes: each is a list of fields and a recording of its step over the shared passes
//! (`passes`). A new scheme is a new recording, never a branch inside a pass.

pub mod ono2007;
pub mod recording;

use crate::fields::FieldDecl;
use recording::Recording;

/// A scheme as the engines run it.
#[derive(Clone, Copy, Debug)]
pub struct Scheme {
    pub name: &'static str,
    pub fields: &'static [FieldDecl],
    pub recording: Recording,
}
