//! The rail section of the wear loop (docs/model.md §13, non-linear growth
//! loop): a periodic sampled rail profile, linearly interpolated, that a
//! wheelset passes repeatedly; each pass is one time-domain run on the
//! current profile, the wear of its force history, and the profile update.
//!
//! This is the loop's own minimal state (a profile of equally spaced
//! samples that the loop rewrites), not an excitation kind of the
//! configuration: any excitation gives its initial profile through
//! [`RailSection::from_excitation`].

use num_complex::Complex64;

use super::{apply_wear, WearLaw};
use crate::error::{Error, NumericalError, ParameterError};
use crate::excitation::{Excitation, SpectralLine};
use crate::time_domain::Solver;

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

/// Fewest samples of a section.
pub const MIN_SAMPLES: usize = 8;

/// Largest profile change of one loop step, relative to the root mean
/// square of the current roughness: the linearisation over the passes a
/// step stands for holds while the change is small against the profile.
pub const MAX_STEP_CHANGE: f64 = 0.1;

/// Name of the passes-per-step scaling in errors.
pub const PASSES_PER_STEP: &str = "passes per step N";

/// A periodic rail section: heights `r_j` (m, upwards positive) at
/// `x_j = j h`, `j = 0 .. n`, repeated with the period `n h`, linearly
/// interpolated between samples.
#[derive(Debug, Clone, PartialEq)]
pub struct RailSection {
    spacing: f64,
    heights: Vec<f64>,
    shortest: f64,
}

impl RailSection {
    /// A section of samples `heights` (m) every `spacing` m whose shortest
    /// wavelength of interest (m, for the time-step rule) is
    /// `shortest_wavelength` (at least two spacings).
    ///
    /// # Errors
    /// [`ParameterError`] for fewer than [`MIN_SAMPLES`] samples, a spacing
    /// or wavelength not finite and positive, a wavelength below two
    /// spacings, or a height not finite.
    pub fn new(
        spacing: f64,
        heights: Vec<f64>,
        shortest_wavelength: f64,
    ) -> Result<Self, ParameterError> {
        crate::error::positive("section sample spacing h", spacing, "m")?;
        crate::error::positive("section shortest wavelength", shortest_wavelength, "m")?;
        if heights.len() < MIN_SAMPLES {
            return Err(ParameterError::Inconsistent {
                parameter: "section samples".into(),
                reason: format!(
                    "{} samples: a section needs at least {MIN_SAMPLES}",
                    heights.len()
                ),
            });
        }
        if shortest_wavelength < 2.0 * spacing {
            return Err(ParameterError::Inconsistent {
                parameter: "section shortest wavelength".into(),
                reason: format!(
                    "{shortest_wavelength:e} m is below two sample spacings ({:e} m)",
                    2.0 * spacing
                ),
            });
        }
        if let Some(x) = heights.iter().find(|x| !x.is_finite()) {
            return Err(ParameterError::NotFinite {
                parameter: "section height".into(),
                value: *x,
                unit: "m",
            });
        }
        Ok(RailSection {
            spacing,
            heights,
            shortest: shortest_wavelength,
        })
    }

    /// The section of `n` samples over `length` m sampled from an
    /// excitation (its shortest wavelength carried over).
    ///
    /// # Errors
    /// As [`Self::new`].
    pub fn from_excitation(
        e: &dyn Excitation,
        length: f64,
        n: usize,
    ) -> Result<Self, ParameterError> {
        crate::error::positive("section length", length, "m")?;
        let h = length / n.max(1) as f64;
        let heights = (0..n).map(|j| e.roughness(j as f64 * h)).collect();
        RailSection::new(h, heights, e.shortest_wavelength())
    }

    /// Sample spacing `h`, m.
    pub fn spacing_m(&self) -> f64 {
        self.spacing
    }

    /// Length (period) `n h`, m.
    pub fn length_m(&self) -> f64 {
        self.spacing * self.heights.len() as f64
    }

    /// The heights, m.
    pub fn heights(&self) -> &[f64] {
        &self.heights
    }

    /// The complex amplitude (m) of the harmonic `m` (wavenumber
    /// `2 pi m / (n h)`) of the samples: `r_j = sum Re{c_m e^{i k_m x_j}}`.
    pub fn harmonic(&self, m: usize) -> Complex64 {
        harmonic(&self.heights, m)
    }
}

/// `(2 / n) sum_j y_j e^{-i 2 pi m j / n}` (half that for `m = 0`).
fn harmonic(y: &[f64], m: usize) -> Complex64 {
    let n = y.len();
    let s: Complex64 = y
        .iter()
        .enumerate()
        .map(|(j, &v)| v * Complex64::from_polar(1.0, -TWO_PI * (m * j % n) as f64 / n as f64))
        .sum();
    if m == 0 {
        s / n as f64
    } else {
        s * (2.0 / n as f64)
    }
}

impl Excitation for RailSection {
    fn roughness(&self, x: f64) -> f64 {
        let n = self.heights.len();
        let u = (x / self.spacing).rem_euclid(n as f64);
        let j = (u.floor() as usize).min(n - 1);
        let f = u - j as f64;
        let a = self.heights[j];
        let b = self.heights[(j + 1) % n];
        a + f * (b - a)
    }

    fn shortest_wavelength(&self) -> f64 {
        self.shortest
    }

    fn spatial_period(&self) -> Option<f64> {
        Some(self.length_m())
    }

    /// The harmonics of the samples, the fundamental (one wave over the
    /// section) first, up to the Nyquist wavenumber.
    fn lines(&self) -> Vec<SpectralLine> {
        let n = self.heights.len();
        (1..=n / 2)
            .map(|m| SpectralLine {
                wavenumber_rad_per_m: TWO_PI * m as f64 / self.length_m(),
                phasor_m: self.harmonic(m),
            })
            .collect()
    }
}

/// The outcome of one loop step.
#[derive(Debug, Clone, PartialEq)]
pub struct PassOutcome {
    /// The contact force at the section samples over the last steady
    /// period, N.
    pub force_n: Vec<f64>,
    /// The wear of one passage at the samples, m.
    pub wear_m: Vec<f64>,
    /// How far the rail came down in this step, m (`N` times the mean wear).
    pub lowered_m: f64,
    /// Largest change of the roughness in this step, m.
    pub largest_change_m: f64,
}

/// One step of the wear loop: a time-domain run of `solver` (built once for
/// the section: [`crate::time_domain::RunSettings::resolve_for`] on it, so
/// the plans are reused across steps) on the current `section` at velocity
/// `v` (m/s), the force over the last steady period mapped onto the samples
/// (linear interpolation in time), the wear of one passage
/// ([`WearLaw::wear_profile`]) and the profile update with the wear of
/// `passes` passages, `r <- r - N (w - mean w)`.
///
/// # Errors
/// [`ParameterError`] naming [`PASSES_PER_STEP`] if the change would
/// exceed [`MAX_STEP_CHANGE`] times the rms roughness (the profile is then
/// left unchanged: take fewer passes per step); the errors of the run.
pub fn wear_pass(
    solver: &Solver,
    law: &WearLaw,
    section: &mut RailSection,
    v: f64,
    passes: f64,
) -> Result<PassOutcome, Error> {
    crate::error::positive(PASSES_PER_STEP, passes, "")?;
    let r = solver.run_excitation(section)?;
    let h = &r.history;
    let dt = h.dt;
    let length = section.length_m();
    let per_period = (length / (v * dt)).round() as usize;
    let end =
        ((r.steady.start_s / dt).round() as usize + r.steady.cycles * per_period).min(h.q.len());
    if per_period < 2 || end < per_period + 1 {
        return Err(NumericalError::CheckFailed {
            what: "wear loop",
            detail: "the run holds no whole steady period".into(),
        }
        .into());
    }
    let first = end - per_period;
    let n = section.heights.len();
    let force: Vec<f64> = (0..n)
        .map(|j| {
            // the time in the last period at which the contact is at x_j
            let x = j as f64 * section.spacing;
            let x0 = v * first as f64 * dt;
            let dx = (x - x0).rem_euclid(length);
            let u = dx / (v * dt);
            let i = (u.floor() as usize).min(per_period - 1);
            let f = u - i as f64;
            let a = h.q[first + i];
            let b = h.q[(first + i + 1).min(h.q.len() - 1)];
            a + f * (b - a)
        })
        .collect();
    let wear = law.wear_profile(&force, section.spacing, true);
    let mean = wear.iter().sum::<f64>() / n as f64;
    let largest = wear
        .iter()
        .map(|w| (passes * (w - mean)).abs())
        .fold(0.0, f64::max);
    let rms = (section.heights.iter().map(|x| x * x).sum::<f64>() / n as f64).sqrt();
    if largest > MAX_STEP_CHANGE * rms {
        return Err(ParameterError::Inconsistent {
            parameter: PASSES_PER_STEP.into(),
            reason: format!(
                "N = {passes} passes change the profile by up to {largest:.3e} m, more than {MAX_STEP_CHANGE} of its rms {rms:.3e} m: take fewer passes per step"
            ),
        }
        .into());
    }
    let scaled: Vec<f64> = wear.iter().map(|w| passes * w).collect();
    let lowered = apply_wear(&mut section.heights, &scaled);
    Ok(PassOutcome {
        force_n: force,
        wear_m: wear,
        lowered_m: lowered,
        largest_change_m: largest,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Linear interpolation reproduces the samples exactly.
    const SAMPLE_TOL: f64 = 1e-20;

    #[test]
    fn interpolation_periodicity_and_lines() {
        let n = 64;
        let h = 1e-3;
        let k = TWO_PI / (n as f64 * h) * 4.0;
        let s = RailSection::new(
            h,
            (0..n).map(|j| 1e-6 * (k * j as f64 * h).cos()).collect(),
            4.0 * h,
        )
        .unwrap();
        for j in 0..n {
            assert!((s.roughness(j as f64 * h) - s.heights()[j]).abs() < SAMPLE_TOL);
            assert!((s.roughness(j as f64 * h + s.length_m()) - s.heights()[j]).abs() < 1e-18);
        }
        let mid = s.roughness(0.5 * h);
        assert!((mid - 0.5 * (s.heights()[0] + s.heights()[1])).abs() < SAMPLE_TOL);
        let lines = s.lines();
        assert_eq!(lines.len(), n / 2);
        assert!((lines[3].phasor_m - Complex64::new(1e-6, 0.0)).norm() < 1e-18);
        assert!(lines[0].phasor_m.norm() < 1e-18);
        assert!(RailSection::new(h, vec![0.0; 4], 4.0 * h).is_err());
        assert!(RailSection::new(h, vec![0.0; 16], 1.5 * h).is_err());
    }
}
