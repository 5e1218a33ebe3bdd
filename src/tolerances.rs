//! Tolerances of the models' internal consistency checks, one home for them
//! (tests define their own next to the assertion, with the same naming).

/// FE vs transfer-matrix wheelset frequency agreement demanded when the
/// modal plan is built (the verification bound; the converged mesh
/// reaches ~1e-8).
pub const WHEELSET_FE_TMM: f64 = 1e-4;
