//! The excitation: the roughness `r(x)` under the contact (height of the
//! rail running surface, positive upwards; wheel and rail roughness combine
//! into one relative profile), `x = V t` the position of the contact
//! (docs/model.md §1, §7, §12).
//!
//! The time-domain solver sees an excitation only through [`Excitation`]:
//! the roughness at the steps of a run, its shortest wavelength (for the
//! time-step rule), its spatial period if it is periodic (steady-state
//! analysis over whole periods) or `None` (transient analysis), and its
//! line spectrum for the frequency-domain prediction. A sine, a sum of
//! sines, a measured or random profile and a discrete defect all fit
//! behind it.
//!
//! - [`HarmonicCorrugation`]: `r(x) = a sin(2 pi x / lambda)`, the paper's
//!   short-pitch corrugation (periodic, one spectral line);
//! - [`CosineBump`]: a single cosine bump (`depth > 0`) or dip
//!   (`depth < 0`) of given length, a non-periodic excitation;
//! - [`harmonics::Harmonics`]: a sum of sines;
//! - [`profile::Profile`]: a measured profile (linear interpolation,
//!   periodic or a single pass with lead-in);
//! - [`spectrum::RandomProfile`]: a random-phase realisation of a
//!   1/3-octave band spectrum ([`spectrum::BandSpectrum`]);
//! - [`defects::WheelFlat`], [`defects::DippedJoint`]: discrete defects;
//! - [`contact_filter::ContactFilter`]: the contact filter applied to a
//!   profile or a spectrum.

use num_complex::Complex64;

pub mod contact_filter;
pub mod defects;
pub mod harmonics;
pub mod profile;
pub mod spectrum;

pub use contact_filter::ContactFilter;
pub use defects::{DippedJoint, WheelFlat};
pub use harmonics::{Harmonic, Harmonics};
pub use profile::{Profile, ProfileMode};
pub use spectrum::{BandSpectrum, RandomProfile};

use crate::error::{fmt_value, positive, ParameterError};

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

/// One line of a periodic excitation's spectrum: `r(x) = Re{phasor e^{i k x}}`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpectralLine {
    /// Wavenumber `k = 2 pi / lambda`, rad/m (> 0).
    pub wavenumber_rad_per_m: f64,
    /// Complex amplitude, m (`Re{phasor e^{i k x}}`).
    pub phasor_m: Complex64,
}

/// The roughness under the contact, as the solvers need it.
pub trait Excitation: Send + Sync + std::fmt::Debug {
    /// The roughness `r(x)` at the contact position `x` (m), m (upwards
    /// positive).
    fn roughness(&self, x: f64) -> f64;

    /// The roughness at the steps `t_n = n dt` of a run at velocity `v`
    /// (m/s), `n = 0 .. out.len()`, m. The default samples
    /// [`Self::roughness`] at `x = v n dt`; a kind may override it with the
    /// exact arithmetic of its time form.
    fn sample(&self, v: f64, dt: f64, out: &mut [f64]) {
        for (n, r) in out.iter_mut().enumerate() {
            *r = self.roughness(v * n as f64 * dt);
        }
    }

    /// The shortest wavelength the excitation contains, m: the time-step
    /// rule demands enough steps per `shortest_wavelength / V`.
    fn shortest_wavelength(&self) -> f64;

    /// The spatial period, m, if the excitation repeats (the steady state is
    /// then analysed over whole periods `period / V`); `None` for a
    /// transient excitation.
    fn spatial_period(&self) -> Option<f64>;

    /// The length of rail over which a non-periodic excitation acts, m
    /// (`None` for a periodic one): a transient run must cover it.
    fn extent(&self) -> Option<f64> {
        None
    }

    /// The line spectrum of a periodic excitation (the frequency-domain
    /// model responds to each line at `Omega = k V`); empty for a
    /// non-periodic one.
    fn lines(&self) -> Vec<SpectralLine>;
}

/// The excitation `0` with the time rules of another one: the same
/// shortest wavelength, spatial period and extent, a smooth rail under the
/// contact. A run of it with the same settings is the reference that the
/// parametric force of a discretely supported track is taken from (the
/// roughness response is the run of the excitation less this run).
#[derive(Debug, Clone, Copy)]
pub struct Smooth<'a>(pub &'a dyn Excitation);

impl Excitation for Smooth<'_> {
    fn roughness(&self, _x: f64) -> f64 {
        0.0
    }

    fn sample(&self, _v: f64, _dt: f64, out: &mut [f64]) {
        out.fill(0.0);
    }

    fn shortest_wavelength(&self) -> f64 {
        self.0.shortest_wavelength()
    }

    fn spatial_period(&self) -> Option<f64> {
        self.0.spatial_period()
    }

    fn extent(&self) -> Option<f64> {
        self.0.extent()
    }

    fn lines(&self) -> Vec<SpectralLine> {
        Vec::new()
    }
}

/// Short-pitch corrugation `r(x) = a sin(2 pi x / lambda)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HarmonicCorrugation {
    amplitude: f64,
    wavelength: f64,
}

impl HarmonicCorrugation {
    /// A corrugation of amplitude `amplitude` (m, half the peak-to-peak;
    /// 0 for a smooth rail) and wavelength `wavelength` (m).
    ///
    /// # Errors
    /// [`ParameterError`] naming `amplitude a` (negative or not finite) or
    /// `wavelength lambda` (not positive and finite).
    pub fn new(amplitude: f64, wavelength: f64) -> Result<Self, ParameterError> {
        if !amplitude.is_finite() {
            return Err(ParameterError::NotFinite {
                parameter: AMPLITUDE.into(),
                value: amplitude,
                unit: "m",
            });
        }
        if amplitude < 0.0 {
            return Err(ParameterError::Inconsistent {
                parameter: AMPLITUDE.into(),
                reason: format!(
                    "a = {} m is negative (a phase shift is not a negative amplitude)",
                    fmt_value(amplitude)
                ),
            });
        }
        positive(WAVELENGTH, wavelength, "m")?;
        Ok(HarmonicCorrugation {
            amplitude,
            wavelength,
        })
    }

    /// Amplitude `a`, m.
    pub fn amplitude(&self) -> f64 {
        self.amplitude
    }

    /// Wavelength `lambda`, m.
    pub fn wavelength(&self) -> f64 {
        self.wavelength
    }
}

/// Name of the corrugation amplitude in errors.
pub const AMPLITUDE: &str = "amplitude a";
/// Name of the corrugation wavelength in errors.
pub const WAVELENGTH: &str = "wavelength lambda";

impl Excitation for HarmonicCorrugation {
    fn roughness(&self, x: f64) -> f64 {
        self.amplitude * (TWO_PI * x / self.wavelength).sin()
    }

    /// `a sin(2 pi f t_n)` with `f = 1 / (lambda / V)`, the corrugation
    /// frequency, evaluated as `sin((omega n) dt)`.
    fn sample(&self, v: f64, dt: f64, out: &mut [f64]) {
        let omega = TWO_PI * (1.0 / (self.wavelength / v));
        for (n, r) in out.iter_mut().enumerate() {
            *r = self.amplitude * (omega * n as f64 * dt).sin();
        }
    }

    fn shortest_wavelength(&self) -> f64 {
        self.wavelength
    }

    fn spatial_period(&self) -> Option<f64> {
        Some(self.wavelength)
    }

    /// One line: `a sin(k x) = Re{-i a e^{i k x}}`.
    fn lines(&self) -> Vec<SpectralLine> {
        vec![SpectralLine {
            wavenumber_rad_per_m: TWO_PI / self.wavelength,
            phasor_m: Complex64::new(0.0, -self.amplitude),
        }]
    }
}

/// A single cosine bump or dip:
/// `r(x) = (d/2) (1 - cos(2 pi (x - x_0) / l))` on `[x_0, x_0 + l]`, 0
/// elsewhere (`d > 0` a bump, `d < 0` a dip; MODEL §12).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CosineBump {
    depth: f64,
    length: f64,
    start: f64,
}

/// Name of the bump height in errors.
pub const BUMP_DEPTH: &str = "bump height d";
/// Name of the bump length in errors.
pub const BUMP_LENGTH: &str = "bump length l";
/// Name of the bump start in errors.
pub const BUMP_START: &str = "bump start x_0";

impl CosineBump {
    /// A bump of height `depth` (m; negative: a dip) and length `length`
    /// (m) starting at `start` (m, >= 0) along the rail.
    ///
    /// # Errors
    /// [`ParameterError`] for a non-finite or zero height, a non-positive
    /// length or a negative start.
    pub fn new(depth: f64, length: f64, start: f64) -> Result<Self, ParameterError> {
        if !depth.is_finite() {
            return Err(ParameterError::NotFinite {
                parameter: BUMP_DEPTH.into(),
                value: depth,
                unit: "m",
            });
        }
        if depth == 0.0 {
            return Err(ParameterError::Inconsistent {
                parameter: BUMP_DEPTH.into(),
                reason: "d = 0 m is no bump".into(),
            });
        }
        positive(BUMP_LENGTH, length, "m")?;
        if !(start >= 0.0) || !start.is_finite() {
            return Err(ParameterError::Inconsistent {
                parameter: BUMP_START.into(),
                reason: format!("x_0 = {} m must be finite and >= 0", fmt_value(start)),
            });
        }
        Ok(CosineBump {
            depth,
            length,
            start,
        })
    }
}

impl Excitation for CosineBump {
    fn roughness(&self, x: f64) -> f64 {
        let s = x - self.start;
        if (0.0..=self.length).contains(&s) {
            0.5 * self.depth * (1.0 - (TWO_PI * s / self.length).cos())
        } else {
            0.0
        }
    }

    /// The bump is one cosine cycle of length `l`.
    fn shortest_wavelength(&self) -> f64 {
        self.length
    }

    fn spatial_period(&self) -> Option<f64> {
        None
    }

    fn extent(&self) -> Option<f64> {
        Some(self.start + self.length)
    }

    fn lines(&self) -> Vec<SpectralLine> {
        Vec::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn harmonic_samples_are_its_roughness() {
        let c = HarmonicCorrugation::new(30e-6, 0.08).unwrap();
        let (v, dt) = (84.0, 7.4e-6);
        let mut s = vec![0.0; 1000];
        c.sample(v, dt, &mut s);
        for (n, r) in s.iter().enumerate() {
            let x = v * n as f64 * dt;
            // the two forms differ by the rounding of the phase only
            assert!((r - c.roughness(x)).abs() <= 1e-15 * (1.0 + x / 0.08) * 30e-6 * 8.0);
        }
        // the line reproduces the profile: Re{phasor e^{ikx}}
        let l = c.lines()[0];
        for x in [0.0, 0.013, 0.05, 1.7] {
            let z = l.phasor_m * Complex64::new(0.0, l.wavenumber_rad_per_m * x).exp();
            assert!((z.re - c.roughness(x)).abs() < 1e-18);
        }
    }

    #[test]
    fn bump_shape_and_bad_input() {
        let b = CosineBump::new(1e-3, 0.5, 1.0).unwrap();
        assert_eq!(b.roughness(0.99), 0.0);
        assert!((b.roughness(1.25) - 1e-3).abs() < 1e-18);
        assert_eq!(b.roughness(1.6), 0.0);
        assert_eq!(b.spatial_period(), None);
        assert_eq!(b.extent(), Some(1.5));
        assert!(CosineBump::new(0.0, 0.5, 0.0).is_err());
        assert!(CosineBump::new(1e-3, -0.5, 0.0).is_err());
        assert!(CosineBump::new(f64::NAN, 0.5, 0.0).is_err());
        assert!(HarmonicCorrugation::new(-1e-6, 0.08).is_err());
        assert!(HarmonicCorrugation::new(1e-6, 0.0).is_err());
        let e = HarmonicCorrugation::new(1e-6, f64::INFINITY).unwrap_err();
        assert_eq!(e.parameter(), WAVELENGTH);
    }
}
