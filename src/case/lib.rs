//! sloshsph's case, the same for both dimensions: the TOML schema with its defaults
//! (`schema`), reading a file with its `--set` overrides (`load`, `overrides`, `lines`),
//! validation (`validate`, `warnings`), the parameters derived once from a valid case
//! (`resolved`), ground-motion records (`records`) and the excitation they and the sinusoids
//! give (`excitation`). docs/case-format.md describes the file field by field.

pub mod bounded;
pub mod error;
pub mod excitation;
pub mod lines;
pub mod load;
pub mod numbers;
pub mod overrides;
pub mod records;
pub mod resolved;
pub mod schema;
pub mod validate;
pub mod warnings;

pub use error::CaseError;
pub use load::LoadedCase;
pub use resolved::Resolved;
pub use schema::*;
