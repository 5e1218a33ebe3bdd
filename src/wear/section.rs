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
    /// The section as the contact sees it through the contact filter
    /// `filter` (the wavenumber `k`, rad/m, to `|H_c(k)|`): every harmonic
    /// `m` of the samples scaled by `filter(2 pi m / (n h))` (zero phase,
    /// exact for the periodic section; the mean kept).
    pub fn filtered(&self, filter: &dyn Fn(f64) -> f64) -> RailSection {
        let n = self.heights.len();
        let mut planner = realfft::RealFftPlanner::<f64>::new();
        let fwd = planner.plan_fft_forward(n);
        let inv = planner.plan_fft_inverse(n);
        let mut y = self.heights.clone();
        let mut spec = fwd.make_output_vec();
        // the buffers have the plans' sizes: the only error is a wrong length
        if fwd.process(&mut y, &mut spec).is_err() {
            return self.clone();
        }
        let dk = TWO_PI / self.length_m();
        for (m, c) in spec.iter_mut().enumerate() {
            let h = if m == 0 { 1.0 } else { filter(m as f64 * dk) };
            *c *= h / n as f64;
        }
        spec[0].im = 0.0;
        if n.is_multiple_of(2) {
            spec[n / 2].im = 0.0;
        }
        let mut out = inv.make_output_vec();
        if inv.process(&mut spec, &mut out).is_err() {
            return self.clone();
        }
        RailSection {
            spacing: self.spacing,
            heights: out,
            shortest: self.shortest,
        }
    }

    /// The base-10 1/3-octave wavelength bands of the section, as centres
    /// of the spatial frequency `1 / lambda` (1/m, the bands of
    /// [`crate::math::bands`]): from the band of the section length to the
    /// band of its shortest wavelength of interest, keeping the bands that
    /// hold at least one harmonic `m / (n h)`, `1 <= m <= n / 2`.
    pub fn band_centres_per_m(&self) -> Vec<f64> {
        let length = self.length_m();
        crate::math::bands::third_octave_centres_hz(1.0 / length, 1.0 / self.shortest)
            .into_iter()
            .filter(|&fc| !self.band_harmonics(fc).is_empty())
            .collect()
    }

    /// The harmonics `m` (`1 <= m <= n / 2`) of the samples in the band of
    /// centre `fc` (1/m): `f_lo <= m / (n h) < f_hi`, the edges of
    /// [`crate::math::bands::third_octave_edges_hz`].
    pub fn band_harmonics(&self, fc: f64) -> Vec<usize> {
        let (lo, hi) = crate::math::bands::third_octave_edges_hz(fc);
        let length = self.length_m();
        (1..=self.heights.len() / 2)
            .filter(|&m| {
                let f = m as f64 / length;
                f >= lo && f < hi
            })
            .collect()
    }

    /// The mean square (m^2) of the roughness in each band of centre
    /// `centres` (1/m): the one-sided periodogram of the samples summed over
    /// the band ([`crate::analysis::bands::band_mean_squares`], the sample
    /// spacing in place of the time step). Levels:
    /// [`crate::analysis::bands::level_db`] re
    /// [`crate::analysis::bands::ROUGHNESS_REF_M`].
    pub fn band_mean_squares(&self, centres: &[f64]) -> Vec<f64> {
        let p = crate::analysis::bands::periodogram(&self.heights, self.spacing);
        crate::analysis::bands::band_mean_squares(&p, centres, |_| 1.0)
    }
}

/// The least-squares slope of `ln y` against `x` (per unit of `x`): the
/// growth per passage of an amplitude `y` sampled after `x` passages.
/// `None` for fewer than two points, a `y` not finite and positive or all
/// `x` equal.
///
/// ```
/// let x = [0.0f64, 100.0, 200.0, 300.0];
/// let y: Vec<f64> = x.iter().map(|p| 2e-6 * (1e-4 * p).exp()).collect();
/// let g = wheelrail::wear::section::log_growth_fit(&x, &y).unwrap();
/// assert!((g - 1e-4).abs() < 1e-15);
/// ```
pub fn log_growth_fit(x: &[f64], y: &[f64]) -> Option<f64> {
    let n = x.len().min(y.len());
    if n < 2 || y[..n].iter().any(|v| !(v.is_finite() && *v > 0.0)) {
        return None;
    }
    let mx = x[..n].iter().sum::<f64>() / n as f64;
    let ly: Vec<f64> = y[..n].iter().map(|v| v.ln()).collect();
    let my = ly.iter().sum::<f64>() / n as f64;
    let sxx: f64 = x[..n].iter().map(|v| (v - mx) * (v - mx)).sum();
    if sxx <= 0.0 {
        return None;
    }
    let sxy: f64 = x[..n]
        .iter()
        .zip(&ly)
        .map(|(a, b)| (a - mx) * (b - my))
        .sum();
    Some(sxy / sxx)
}

/// The linear prediction of the fitted band growth: each harmonic `m` of
/// `initial` grows as `|c_m| e^{G_m p}` with `G_m = rate(m)` (per passage,
/// the linear rate at the wavelength `n h / m`), the band mean square is
/// `sum |c_m|^2 e^{2 G_m p} / 2` over the band's harmonics, and its root is
/// fitted over `passes` as [`log_growth_fit`] fits the loop's bands (the
/// same quantity, so a band of several lines is predicted as the loop
/// measures it). `None` for a band without harmonics.
pub fn band_growth_linear(
    initial: &RailSection,
    centres: &[f64],
    rate: &dyn Fn(usize) -> f64,
    passes: &[f64],
) -> Vec<Option<f64>> {
    let p0 = passes.first().copied().unwrap_or(0.0);
    centres
        .iter()
        .map(|&fc| {
            let ms: Vec<(f64, f64)> = initial
                .band_harmonics(fc)
                .into_iter()
                .map(|m| (initial.harmonic(m).norm_sqr() * 0.5, rate(m)))
                .collect();
            if ms.is_empty() {
                return None;
            }
            let y: Vec<f64> = passes
                .iter()
                .map(|p| {
                    ms.iter()
                        .map(|(a, g)| a * (2.0 * g * (p - p0)).exp())
                        .sum::<f64>()
                        .sqrt()
                })
                .collect();
            log_growth_fit(passes, &y)
        })
        .collect()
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
    /// The wear of one passage at the samples, m (periodic track: less the
    /// smooth-rail pattern but for its mean).
    pub wear_m: Vec<f64>,
    /// How far the rail came down in this step, m (`N` times the mean wear).
    pub lowered_m: f64,
    /// Largest change of the roughness in this step, m.
    pub largest_change_m: f64,
    /// Periodic track: the wear of one passage of the smooth rail (the
    /// support passing alone) at the samples, m; taken out of `wear_m`
    /// but for its mean. `None` on a continuous track.
    pub parametric_wear_m: Option<Vec<f64>>,
}

/// One step of the wear loop: a time-domain run of `solver` (built once for
/// the section: [`crate::time_domain::RunSettings::resolve_for`] on it, so
/// the plans are reused across steps) on the current `section` at velocity
/// `v` (m/s), the force over the last steady period mapped onto the samples
/// (linear interpolation in time), the wear of one passage
/// ([`WearLaw::wear_profile`]) and the profile update with the wear of
/// `passes` passages, `r <- r - N (w - mean w)`.
///
/// On a discretely supported track the run also marches the smooth rail
/// (the parametric state of the support passing, same steps); the wear of
/// that march, a pattern fixed to the supports whatever the roughness, is
/// taken out of the roughness change (its mean stays in the lowering): the
/// loop follows the growth of the roughness present, as the linear rate
/// does, and reports the smooth-rail wear in
/// [`PassOutcome::parametric_wear_m`].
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
    wear_pass_filtered(solver, law, section, v, passes, None)
}

/// [`wear_pass`] with the contact filter `filter` (the wavenumber, rad/m,
/// to `|H_c|`; `None`: no filter): the run is made on
/// [`RailSection::filtered`] (the roughness the contact sees), the wear
/// applied to the rail's own profile (docs/model.md §13: `dQ = H_c r /
/// (...)`).
///
/// # Errors
/// As [`wear_pass`].
pub fn wear_pass_filtered(
    solver: &Solver,
    law: &WearLaw,
    section: &mut RailSection,
    v: f64,
    passes: f64,
    filter: Option<&dyn Fn(f64) -> f64>,
) -> Result<PassOutcome, Error> {
    crate::error::positive(PASSES_PER_STEP, passes, "")?;
    let r = match filter {
        Some(f) => solver.run_excitation(&section.filtered(f))?,
        None => solver.run_excitation(section)?,
    };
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
    let spacing = section.spacing;
    // the force at the samples x_j: the time in the last period at which
    // the contact is at x_j, linear interpolation in time
    let at_samples = |q: &[f64]| -> Vec<f64> {
        (0..n)
            .map(|j| {
                let x = j as f64 * spacing;
                let x0 = v * first as f64 * dt;
                let dx = (x - x0).rem_euclid(length);
                let u = dx / (v * dt);
                let i = (u.floor() as usize).min(per_period - 1);
                let f = u - i as f64;
                let a = q[(first + i).min(q.len() - 1)];
                let b = q[(first + i + 1).min(q.len() - 1)];
                a + f * (b - a)
            })
            .collect()
    };
    let force = at_samples(&h.q);
    let mut wear = law.wear_profile(&force, section.spacing, true);
    // on a periodic track: the wear of the smooth rail under the support
    // passing (the same march without roughness, same steps), taken out of
    // the roughness change (its mean stays in the lowering)
    let parametric = match &r.parametric {
        Some(par)
            if par
                .smooth
                .as_ref()
                .is_some_and(|s| s.history.q.len() >= end) =>
        {
            let q_smooth = par.smooth.as_ref().map_or(&[][..], |s| &s.history.q[..]);
            let w0 = law.wear_profile(&at_samples(q_smooth), section.spacing, true);
            let m0 = w0.iter().sum::<f64>() / n as f64;
            for (w, p) in wear.iter_mut().zip(&w0) {
                *w -= p - m0;
            }
            Some(w0)
        }
        _ => None,
    };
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
        parametric_wear_m: parametric,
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
