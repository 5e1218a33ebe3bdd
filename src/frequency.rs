//! The linearised frequency-domain receptance model (MODEL.md §6).
//!
//! For small dynamic forces the Hertz spring is linearised about `Q0`:
//!
//! `dQ(Omega) / r(Omega) = 1 / (alpha_w(Omega) + alpha_r(Omega, V) + 1/k_H)`
//!
//! with the corrugation frequency `Omega = 2 pi V / lambda`.

use num_complex::Complex64;
use serde::Serialize;

use crate::error::Error;
use crate::system::System;

/// `1 / (alpha_w + alpha_r + 1/k_H)`, N/m: contact force per unit roughness.
pub fn force_per_roughness(alpha_w: Complex64, alpha_r: Complex64, k_h: f64) -> Complex64 {
    1.0 / (alpha_w + alpha_r + 1.0 / k_h)
}

/// The receptances and the force transfer at one frequency.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ReceptancePoint {
    /// Frequency seen by the moving wheel, Hz.
    pub f_hz: f64,
    /// Wheel receptance `alpha_w`, m/N.
    pub wheel: Complex64,
    /// Rail receptance at the moving contact `alpha_r`, m/N.
    pub rail: Complex64,
    /// Contact flexibility `1/k_H`, m/N.
    pub contact: f64,
    /// `dQ/r`, N/m.
    pub force_per_roughness: Complex64,
}

/// Evaluates the receptances at `f_hz` (Hz, > 0) for the velocity `v` (m/s).
///
/// # Errors
/// As [`crate::track::TrackModel::receptance`].
pub fn receptance_point(system: &System, f_hz: f64, v: f64) -> Result<ReceptancePoint, Error> {
    let omega = 2.0 * std::f64::consts::PI * f_hz;
    let wheel = system.wheel_receptance(omega);
    let rail = system.rail_receptance(omega, v)?;
    let k_h = system.contact().linear_stiffness();
    Ok(ReceptancePoint {
        f_hz,
        wheel,
        rail,
        contact: 1.0 / k_h,
        force_per_roughness: force_per_roughness(wheel, rail, k_h),
    })
}

/// Lowest frequency of the contact-resonance search, Hz.
pub const RESONANCE_SEARCH_MIN_HZ: f64 = 10.0;
/// Highest frequency of the contact-resonance search, Hz.
pub const RESONANCE_SEARCH_MAX_HZ: f64 = 5000.0;

/// The frequency (Hz) of the largest `|dQ/r|` at velocity `v` over the band
/// `[f1, f2]` Hz: a scan on a logarithmic grid of 400 points brackets the
/// largest sample, golden-section search refines it to 1e-9 relative.
///
/// # Errors
/// As [`receptance_point`].
pub fn peak_in_band(system: &System, v: f64, f1: f64, f2: f64) -> Result<(f64, f64), Error> {
    let mut err: Option<Error> = None;
    let mut value = |lf: f64| -> f64 {
        match receptance_point(system, lf.exp(), v) {
            Ok(p) => p.force_per_roughness.norm(),
            Err(e) => {
                err.get_or_insert(e);
                f64::NAN
            }
        }
    };
    let res = crate::numerics::bracketed_max(
        &mut value,
        f1.ln(),
        f2.ln(),
        400,
        1e-9,
        "force-transfer peak",
    );
    if let Some(e) = err {
        return Err(e);
    }
    let (lf, v) = res?;
    Ok((lf.exp(), v))
}

/// The contact resonance at velocity `v`: the peak of `|dQ/r|` between
/// [`RESONANCE_SEARCH_MIN_HZ`] and [`RESONANCE_SEARCH_MAX_HZ`], Hz. It sets
/// the time-step rule of the time-domain solver.
///
/// # Errors
/// As [`receptance_point`].
pub fn contact_resonance_hz(system: &System, v: f64) -> Result<f64, Error> {
    Ok(peak_in_band(system, v, RESONANCE_SEARCH_MIN_HZ, RESONANCE_SEARCH_MAX_HZ)?.0)
}
