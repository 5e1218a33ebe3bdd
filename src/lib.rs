//! wheelrail (crate docs written below)

// `!(x <= tol)` is used on purpose: it is true for NaN, so a NaN fails a check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod contact;
pub mod convolution;
pub mod error;
pub mod frequency;
pub mod green;
pub mod metrics;
pub mod numerics;
pub mod output;
pub mod params;
pub mod plot;
pub mod poly;
pub mod quad;
pub mod report;
pub mod schema;
pub mod solver;
pub mod study;
pub mod system;
pub mod tolerances;
pub mod track;
pub mod validation;
pub mod wheelset;

pub use error::{Error, NumericalError, ParameterError, Result};
