//! Wear and corrugation growth (docs/model.md §13).
//!
//! - [`law`]: the frictional-work wear law on the elliptic Hertz patch
//!   ([`HertzPatch`], [`WearLaw`]: the depth per passage `w(Q)`, full slip
//!   or the Vermeulen-Johnson partial-slip law, `c_F = dw/dQ`, the wear
//!   filter `H_w(k)` (`J_0(k a)` in full slip), the non-linear wear of a force
//!   history, the profile update `r - (w - mean w)`);
//! - [`growth`]: the linear growth rate per passage
//!   `G(k, V) = - c_F Re{H_w H_c / (alpha_w + alpha_r + 1/k_H)}` over a map
//!   of velocities and wavelengths, on the continuous and the discrete
//!   track (bay-averaged, or with the sidebands of §11.5 and the wear law
//!   along the bay), and for a traffic mix;
//! - [`pattern`]: on the discrete track, the growth of the patterns along
//!   the bay (a wavelength and its sidebands, the wear's own feedback
//!   between them): the fastest-growing pattern of each family.
//!
//! The physics knows nothing of keys or files: the `[wear]` section of the
//! configuration builds these models.

pub mod growth;
mod kernel;
pub mod law;
pub mod pattern;
pub mod section;

pub use growth::{
    growth_rate, no_contact_filter, sideband_growth_rate, wear_kernel_coefficients, ContactFilter,
    DiscreteTransfer, GrowthMap, GrowthModel, GrowthPoint, TrafficGroup,
};
pub use law::{HertzPatch, SlipLaw, WearLaw, WearParams};
pub use pattern::{PatternGrowth, PatternModel, PATTERN_EDGE_SHARE};
pub use section::{
    band_growth_linear, log_growth_fit, wear_pass, wear_pass_filtered, PassOutcome, RailSection,
};

/// Applies the wear `w` (m, one value per sample) of one passage to the
/// rail profile `r` (m, the height of the running surface, upwards
/// positive): `r <- r - (w - mean w)` (docs/model.md §13: a uniform wear
/// lowers the rail and leaves the roughness unchanged). Returns the mean
/// wear, m: how far the rail as a whole came down.
///
/// ```
/// let mut r = vec![1e-6, -1e-6, 0.5e-6];
/// let lowered = wheelrail::wear::apply_wear(&mut r, &[2e-9, 2e-9, 2e-9]);
/// assert_eq!(r, vec![1e-6, -1e-6, 0.5e-6]);
/// assert!((lowered - 2e-9).abs() < 1e-24);
/// ```
pub fn apply_wear(r: &mut [f64], w: &[f64]) -> f64 {
    let n = r.len().min(w.len());
    if n == 0 {
        return 0.0;
    }
    let mean = w[..n].iter().sum::<f64>() / n as f64;
    for (ri, wi) in r.iter_mut().zip(w) {
        *ri -= wi - mean;
    }
    mean
}
