//! What the EWB models are for, beyond the FMUs: which reduced-order model is accurate
//! enough for a design, over grids of designs, and the models' facts as data. The FMUs do not
//! build this crate.
//!
//! - [`comparison`]: which ROM is accurate enough for a design (`ewb compare`);
//! - [`sweep`]: the comparison over a grid of designs, on all cores (`ewb sweep`);
//! - [`reduction`]: balanced truncation and residualisation with their certified bounds;
//! - [`catalog`]: the models' metadata and design facts as data, for tools and documentation;
//! - [`design_file`]: designs read from TOML and `--set NAME=VALUE`, written as JSON.
#![forbid(unsafe_code)]

pub mod catalog;
pub mod comparison;
pub mod design_file;
pub mod reduction;
pub mod sweep;
