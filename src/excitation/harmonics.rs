//! A sum of harmonics `r(x) = sum_j a_j sin(2 pi x / lambda_j + phi_j)`
//! (docs/model.md §12).

use num_complex::Complex64;

use super::{Excitation, SpectralLine};
use crate::error::{fmt_value, positive, ParameterError};

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

/// Name of the harmonics in errors.
pub const HARMONICS: &str = "excitation.harmonics";
/// Largest multiple of a wavelength searched for the common period.
const MAX_PERIOD_MULTIPLE: usize = 64;
/// Relative tolerance of the common period.
const PERIOD_TOL: f64 = 1e-9;

/// One harmonic: amplitude (m), wavelength (m), phase (rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Harmonic {
    /// Amplitude `a_j`, m (>= 0).
    pub amplitude_m: f64,
    /// Wavelength `lambda_j`, m (> 0).
    pub wavelength_m: f64,
    /// Phase `phi_j`, rad.
    pub phase_rad: f64,
}

/// A sum of harmonics; periodic when the wavelengths have a common period
/// (each a whole fraction of it, found up to 64 times the longest).
#[derive(Debug, Clone, PartialEq)]
pub struct Harmonics {
    items: Vec<Harmonic>,
    period: Option<f64>,
}

impl Harmonics {
    /// The sum of `items` (at least one).
    ///
    /// # Errors
    /// [`ParameterError`] naming `excitation.harmonics[j]` for an amplitude
    /// negative or not finite, a wavelength not positive, a phase not finite.
    pub fn new(items: Vec<Harmonic>) -> Result<Self, ParameterError> {
        if items.is_empty() {
            return Err(ParameterError::Missing {
                parameter: HARMONICS.into(),
                reason: "a sum of harmonics needs at least one".into(),
            });
        }
        for (j, h) in items.iter().enumerate() {
            let name = format!("{HARMONICS}[{j}]");
            if !(h.amplitude_m >= 0.0 && h.amplitude_m.is_finite()) {
                return Err(ParameterError::Inconsistent {
                    parameter: format!("{name}.amplitude_m"),
                    reason: format!("{} m must be finite and >= 0", fmt_value(h.amplitude_m)),
                });
            }
            positive(&format!("{name}.wavelength_m"), h.wavelength_m, "m")?;
            if !h.phase_rad.is_finite() {
                return Err(ParameterError::NotFinite {
                    parameter: format!("{name}.phase_rad"),
                    value: h.phase_rad,
                    unit: "rad",
                });
            }
        }
        let longest = items.iter().map(|h| h.wavelength_m).fold(0.0, f64::max);
        let period = (1..=MAX_PERIOD_MULTIPLE)
            .map(|m| m as f64 * longest)
            .find(|p| {
                items.iter().all(|h| {
                    let n = p / h.wavelength_m;
                    (n - n.round()).abs() <= PERIOD_TOL * n.max(1.0)
                })
            });
        Ok(Harmonics { items, period })
    }

    /// The harmonics.
    pub fn items(&self) -> &[Harmonic] {
        &self.items
    }
}

impl Excitation for Harmonics {
    fn roughness(&self, x: f64) -> f64 {
        self.items
            .iter()
            .map(|h| h.amplitude_m * (TWO_PI * x / h.wavelength_m + h.phase_rad).sin())
            .sum()
    }

    fn shortest_wavelength(&self) -> f64 {
        self.items
            .iter()
            .map(|h| h.wavelength_m)
            .fold(f64::INFINITY, f64::min)
    }

    fn spatial_period(&self) -> Option<f64> {
        self.period
    }

    fn extent(&self) -> Option<f64> {
        // a non-periodic sum is run over 64 of its longest wavelengths
        match self.period {
            Some(_) => None,
            None => Some(
                MAX_PERIOD_MULTIPLE as f64
                    * self
                        .items
                        .iter()
                        .map(|h| h.wavelength_m)
                        .fold(0.0, f64::max),
            ),
        }
    }

    /// `a sin(k x + phi) = Re{-i a e^{i phi} e^{i k x}}`, in the given order.
    fn lines(&self) -> Vec<SpectralLine> {
        if self.period.is_none() {
            return Vec::new();
        }
        self.items
            .iter()
            .map(|h| SpectralLine {
                wavenumber_rad_per_m: TWO_PI / h.wavelength_m,
                phasor_m: Complex64::new(0.0, -h.amplitude_m)
                    * Complex64::from_polar(1.0, h.phase_rad),
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn harmonics_period_lines_and_errors() {
        let h = |a: f64, l: f64, p: f64| Harmonic {
            amplitude_m: a,
            wavelength_m: l,
            phase_rad: p,
        };
        let s = Harmonics::new(vec![h(1e-5, 0.08, 0.0), h(5e-6, 0.04, 0.3)]).unwrap();
        assert!((s.spatial_period().unwrap() - 0.08).abs() < 1e-15);
        assert_eq!(s.shortest_wavelength(), 0.04);
        for x in [0.0, 0.011, 0.5] {
            let z: f64 = s
                .lines()
                .iter()
                .map(|l| (l.phasor_m * Complex64::new(0.0, l.wavenumber_rad_per_m * x).exp()).re)
                .sum();
            assert!((z - s.roughness(x)).abs() < 1e-18);
        }
        let t = Harmonics::new(vec![h(1e-5, 0.08, 0.0), h(1e-5, 0.06, 0.0)]).unwrap();
        assert!((t.spatial_period().unwrap() - 0.24).abs() < 1e-12);
        let u = Harmonics::new(vec![h(1e-5, 0.08, 0.0), h(1e-5, 0.08 / 2f64.sqrt(), 0.0)]).unwrap();
        assert_eq!(u.spatial_period(), None);
        assert!(u.lines().is_empty() && u.extent().is_some());
        let e = Harmonics::new(vec![h(1e-5, -0.08, 0.0)]).unwrap_err();
        assert!(e.to_string().contains("harmonics[0].wavelength_m"), "{e}");
        assert!(Harmonics::new(vec![]).is_err());
    }
}
