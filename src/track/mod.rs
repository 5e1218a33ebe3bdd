//! The track as the moving contact sees it (docs/model.md §3, §10, §11).
//!
//! Every track model implements [`Track`]: its critical speed, its
//! dispersion and cut-on frequencies, the plan object of the moving-contact
//! response ([`Track::moving_receptance`]: `alpha_r(Omega, V)` at one
//! velocity along a sequence of frequencies) and its own short-time
//! asymptote ([`Track::short_time_start`]: the analytic start of the Green's
//! function at the contact, which the time domain treats exactly).
//!
//! Tracks whose dynamic stiffness is rational in the wavenumber `k`
//! implement [`RationalTrack`] and share the residue machinery of
//! [`residues`] (roots of the denominator, checked residuals, Aberth
//! continuation along frequency, a quadrature cross-check).
//!
//! - [`SlabTrack`] (`slab`): the continuous two-layer track: a rail beam
//!   (Euler-Bernoulli or Timoshenko, optional Kelvin-Voigt damping) on a
//!   pad over the half slab (the paper's track) or, with `EI_2 = 0`, over
//!   sleepers smeared into a mass (the continuous ballasted track);
//! - [`DiscreteTrack`] (`discrete`): a rail on discrete supports (pad,
//!   support mass, foundation) at spacing `L`, the periodic track of §11,
//!   reached through [`Track::periodic`] ([`PeriodicTrack`]);
//!   [`finite_element`] is its independent finite-element check;
//! - [`WinklerBeam`] (`winkler`): one beam on a viscoelastic Winkler
//!   foundation, the verification case with closed forms.
//!
//! Closed forms used only to verify the models live on the verification
//! side (`validation::closed_forms`), not here.

use std::sync::Arc;

use num_complex::Complex64;

use crate::error::{fmt_value, Error, NumericalError, ParameterError};
use crate::math::numerics::golden_max;

mod asymptote;
pub mod discrete;
pub mod fe_march;
pub mod finite_element;
pub mod properties;
pub mod rail;
pub mod residues;
mod slab;
mod winkler;

pub use asymptote::{
    EulerBernoulliKelvinVoigtStart, EulerBernoulliStart, ShortTimeStart, TimoshenkoStart,
};
pub use discrete::{DiscreteTrack, DiscreteTrackParams, FloquetWaves, PeriodicTrack, SupportMass};
pub use rail::{FreeWave, RailBeam, TimoshenkoShear};
pub use residues::{RationalTrack, ResidueReceptance};
pub use slab::{SlabTrack, SlabTrackParams, TRIM_REL};
pub use winkler::WinklerBeam;

/// Name of the running speed in errors of the physics layer.
pub const VELOCITY: &str = "velocity V";

/// The plan object of the moving-contact response at one velocity: the rail
/// receptance at the moving load `alpha_r(Omega, V)` along a sequence of
/// frequencies (an evaluator may carry state from one frequency to the
/// next, e.g. polynomial roots).
pub trait MovingResponse {
    /// The velocity, m/s.
    fn velocity(&self) -> f64;
    /// `alpha_r(Omega, V)`, m/N, at the frequency `Omega` seen by the moving
    /// load (rad/s, any sign: `alpha_r(-Omega) = conj(alpha_r(Omega))`).
    ///
    /// # Errors
    /// [`Error::Numerical`] if the evaluation fails its own check.
    fn evaluate(&mut self, omega: f64) -> Result<Complex64, Error>;
}

/// A track model behind the contact.
pub trait Track: Send + Sync + std::fmt::Debug {
    /// Critical speed, m/s: minimum phase velocity of free waves on the
    /// undamped track.
    fn critical_speed(&self) -> f64;

    /// Undamped dispersion: the angular frequencies (rad/s, ascending) of
    /// the free waves of wavenumber `k` (1/m).
    fn dispersion(&self, k: f64) -> Vec<f64>;

    /// Cut-on frequencies (free waves at `k = 0`), Hz, ascending.
    fn cut_on_frequencies_hz(&self) -> Vec<f64> {
        let tp = 2.0 * std::f64::consts::PI;
        self.dispersion(0.0).iter().map(|w| w / tp).collect()
    }

    /// Highest cut-on frequency, Hz: above a few times it the receptance is
    /// a smooth power law (the Green's function's exact band ends there).
    fn highest_cut_on_hz(&self) -> f64 {
        self.cut_on_frequencies_hz().last().copied().unwrap_or(0.0)
    }

    /// The slowest decay rate, 1/s, of the track's free vibration at zero
    /// wavenumber (its cut-on modes with their damping): `min -Re lambda`
    /// over the roots of the characteristic polynomial of `e^{lambda t}`.
    /// `None` if the model does not give it. A moving load's kernel decays
    /// at least about this fast (dispersion adds its own algebraic decay),
    /// so it sizes the first FFT window of the track Green's function.
    fn free_decay_rate_per_s(&self) -> Option<f64> {
        None
    }

    /// The plan object of `alpha_r(Omega, V)` at velocity `v` (m/s).
    ///
    /// # Errors
    /// [`ParameterError`] for `V` negative, not finite or not below the
    /// critical speed.
    fn moving_receptance(&self, v: f64) -> Result<Box<dyn MovingResponse + '_>, ParameterError>;

    /// The analytic short-time start of the rail Green's function at the
    /// contact and its receptance (the high-frequency asymptote), which the
    /// time domain integrates exactly.
    fn short_time_start(&self) -> Arc<dyn ShortTimeStart>;

    /// Decay rate along the track at rest of its least attenuated free
    /// wave, dB/m, at the frequency `w` (rad/s, > 0).
    ///
    /// # Errors
    /// [`Error::Numerical`] if the waves cannot be computed or none decays.
    fn decay_rate_db_per_m(&self, w: f64) -> Result<f64, Error>;

    /// Checks `0 <= V < V_cr`.
    ///
    /// # Errors
    /// [`ParameterError::AboveCriticalSpeed`] (with the critical speed), or
    /// [`ParameterError::NotFinite`] for NaN/inf, or
    /// [`ParameterError::Inconsistent`] for negative `V`; the parameter is
    /// [`VELOCITY`].
    fn check_velocity(&self, v: f64) -> Result<(), ParameterError> {
        check_velocity_below(v, self.critical_speed())
    }

    /// Moving-load receptance `alpha_r(Omega, V)`, m/N, at one frequency.
    ///
    /// # Errors
    /// As [`Self::moving_receptance`] and [`MovingResponse::evaluate`].
    fn receptance(&self, omega: f64, v: f64) -> Result<Complex64, Error> {
        self.moving_receptance(v)?.evaluate(omega)
    }

    /// The periodic (discretely supported) track behind this one, if any:
    /// its stationary receptance at any position, receptance harmonics,
    /// Floquet waves and pinned-pinned frequency. `None` for a continuous
    /// track.
    fn periodic(&self) -> Option<&dyn PeriodicTrack> {
        None
    }
}

/// Checks `0 <= v < v_cr` (m/s); errors name [`VELOCITY`].
///
/// # Errors
/// As [`Track::check_velocity`].
pub fn check_velocity_below(v: f64, v_cr: f64) -> Result<(), ParameterError> {
    if !v.is_finite() {
        return Err(ParameterError::NotFinite {
            parameter: VELOCITY.into(),
            value: v,
            unit: "m/s",
        });
    }
    if v < 0.0 {
        return Err(ParameterError::Inconsistent {
            parameter: VELOCITY.into(),
            reason: format!(
                "V = {} m/s is negative (the wheelset runs in +x)",
                fmt_value(v)
            ),
        });
    }
    if v >= v_cr {
        return Err(ParameterError::AboveCriticalSpeed {
            parameter: VELOCITY.into(),
            velocity: v,
            critical: v_cr,
        });
    }
    Ok(())
}

/// Minimum phase velocity `min_k omega(k) / k` of a dispersion branch
/// `omega(k)` (rad/s of 1/m): a scan of `log k` over `1e-4 .. 1e4` 1/m
/// brackets the smallest sample, golden-section search refines it (to
/// `1e-13` in `log k`). Returns `(k, v)` in 1/m and m/s.
///
/// # Errors
/// [`NumericalError::CheckFailed`] if the minimum lies at an end of the
/// scanned range.
pub fn min_phase_velocity<F: Fn(f64) -> f64>(omega: F) -> Result<(f64, f64), NumericalError> {
    let phase = |lk: f64| {
        let k = lk.exp();
        omega(k) / k
    };
    let (lo, hi) = ((1e-4f64).ln(), (1e4f64).ln());
    let n = 4000;
    let h = (hi - lo) / n as f64;
    let mut best = (0usize, f64::INFINITY);
    for i in 0..=n {
        let v = phase(lo + h * i as f64);
        if v < best.1 {
            best = (i, v);
        }
    }
    if best.0 == 0 || best.0 == n {
        return Err(NumericalError::CheckFailed {
            what: "track critical speed",
            detail: "the minimum phase velocity is not inside k = 1e-4 .. 1e4 1/m".into(),
        });
    }
    let a = lo + h * (best.0 - 1) as f64;
    let b = lo + h * (best.0 + 1) as f64;
    let (lk, negv) = golden_max(|x| -phase(x), a, b, 1e-13, "track critical speed")?;
    Ok((lk.exp(), -negv))
}
