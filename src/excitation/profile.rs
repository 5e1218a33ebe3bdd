//! A measured roughness profile: samples `(x_m, r_m)` interpolated
//! linearly (docs/model.md §12), repeated periodically or run once after a
//! lead-in.

use super::{Excitation, SpectralLine};
use crate::error::{fmt_value, ParameterError};

/// How a profile is run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ProfileMode {
    /// Repeated with the period `x_last - x_first` (the last sample is the
    /// first of the next period; give `r_last = r_first` for a seamless
    /// profile).
    Periodic,
    /// Run once: the contact starts `lead_in` m before the first sample;
    /// over the lead-in the roughness rises from 0 to `r_first` along a
    /// raised cosine, after the last sample it stays at `r_last`.
    SinglePass {
        /// Lead-in length, m (>= 0).
        lead_in_m: f64,
    },
}

/// A sampled profile, interpolated linearly between the samples.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    x: Vec<f64>,
    r: Vec<f64>,
    mode: ProfileMode,
}

/// Name of the profile in errors.
pub const PROFILE: &str = "excitation.profile";

impl Profile {
    /// A profile from `x` (m, strictly increasing) and `r` (m, upwards
    /// positive) of equal length >= 2, run as `mode`; `what(j)` names
    /// sample `j` in errors (e.g. a file line).
    ///
    /// # Errors
    /// [`ParameterError`] naming the sample: a value not finite, `x` not
    /// strictly increasing, fewer than two samples, unequal lengths, a
    /// negative lead-in.
    pub fn new(
        x: Vec<f64>,
        r: Vec<f64>,
        mode: ProfileMode,
        what: &dyn Fn(usize) -> String,
    ) -> Result<Self, ParameterError> {
        if x.len() != r.len() || x.len() < 2 {
            return Err(ParameterError::Inconsistent {
                parameter: PROFILE.into(),
                reason: format!(
                    "needs at least 2 samples with one x and one r each (got {} x, {} r)",
                    x.len(),
                    r.len()
                ),
            });
        }
        for j in 0..x.len() {
            for (name, v) in [("x_m", x[j]), ("r_m", r[j])] {
                if !v.is_finite() {
                    return Err(ParameterError::Inconsistent {
                        parameter: what(j),
                        reason: format!("{name} = {} is not a finite number", fmt_value(v)),
                    });
                }
            }
            if j > 0 && x[j] <= x[j - 1] {
                return Err(ParameterError::Inconsistent {
                    parameter: what(j),
                    reason: format!(
                        "x_m = {} m does not increase (previous {} m): the samples must be sorted by x with no repeats",
                        fmt_value(x[j]),
                        fmt_value(x[j - 1])
                    ),
                });
            }
        }
        if let ProfileMode::SinglePass { lead_in_m } = mode {
            if !(lead_in_m >= 0.0 && lead_in_m.is_finite()) {
                return Err(ParameterError::Inconsistent {
                    parameter: "excitation.lead_in_m".into(),
                    reason: format!("{} m must be finite and >= 0", fmt_value(lead_in_m)),
                });
            }
        }
        Ok(Profile { x, r, mode })
    }

    fn interpolate(&self, s: f64) -> f64 {
        let (x, r) = (&self.x, &self.r);
        let n = x.len();
        if s <= x[0] {
            return r[0];
        }
        if s >= x[n - 1] {
            return r[n - 1];
        }
        let j = x.partition_point(|&v| v <= s) - 1;
        let t = (s - x[j]) / (x[j + 1] - x[j]);
        r[j] + t * (r[j + 1] - r[j])
    }

    /// Length covered by the samples, m.
    pub fn span(&self) -> f64 {
        self.x[self.x.len() - 1] - self.x[0]
    }
}

impl Excitation for Profile {
    fn roughness(&self, x: f64) -> f64 {
        match self.mode {
            ProfileMode::Periodic => {
                let p = self.span();
                self.interpolate(self.x[0] + x.rem_euclid(p))
            }
            ProfileMode::SinglePass { lead_in_m } => {
                if x < lead_in_m {
                    if x <= 0.0 {
                        return 0.0;
                    }
                    return self.r[0] * 0.5 * (1.0 - (std::f64::consts::PI * x / lead_in_m).cos());
                }
                self.interpolate(self.x[0] + x - lead_in_m)
            }
        }
    }

    /// Twice the largest sample spacing (the Nyquist wavelength of the
    /// coarsest part of the profile).
    fn shortest_wavelength(&self) -> f64 {
        2.0 * self.x.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max)
    }

    fn spatial_period(&self) -> Option<f64> {
        match self.mode {
            ProfileMode::Periodic => Some(self.span()),
            ProfileMode::SinglePass { .. } => None,
        }
    }

    fn extent(&self) -> Option<f64> {
        match self.mode {
            ProfileMode::Periodic => None,
            ProfileMode::SinglePass { lead_in_m } => Some(lead_in_m + self.span()),
        }
    }

    /// A periodic profile's fundamental (the steady-state analysis compares
    /// it with the frequency domain), by the trapezoidal rule over one
    /// period; none for a single pass.
    fn lines(&self) -> Vec<SpectralLine> {
        if self.mode != ProfileMode::Periodic {
            return Vec::new();
        }
        let p = self.span();
        let k = 2.0 * std::f64::consts::PI / p;
        // exact Fourier coefficient of the piecewise-linear profile
        let mut c = num_complex::Complex64::new(0.0, 0.0);
        for j in 0..self.x.len() - 1 {
            let (x0, x1) = (self.x[j] - self.x[0], self.x[j + 1] - self.x[0]);
            let (r0, r1) = (self.r[j], self.r[j + 1]);
            let e = |x: f64| num_complex::Complex64::new(0.0, -k * x).exp();
            let i = num_complex::Complex64::i();
            // int_{x0}^{x1} (r0 + s (x - x0)) e^{-ikx} dx, s = slope
            let s = (r1 - r0) / (x1 - x0);
            let f = |x: f64, r: f64| (i * r / k + s / (k * k)) * e(x);
            c += f(x1, r1) - f(x0, r0);
        }
        vec![SpectralLine {
            wavenumber_rad_per_m: k,
            phasor_m: 2.0 * c / p,
        }]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn what(j: usize) -> String {
        format!("p.csv line {}", j + 1)
    }

    #[test]
    fn profile_interpolates_and_repeats() {
        let x: Vec<f64> = (0..=64).map(|j| j as f64 * 0.08 / 64.0).collect();
        let r: Vec<f64> = x
            .iter()
            .map(|x| 1e-5 * (2.0 * std::f64::consts::PI * x / 0.08).sin())
            .collect();
        let p = Profile::new(x, r, ProfileMode::Periodic, &what).unwrap();
        assert!((p.spatial_period().unwrap() - 0.08).abs() < 1e-15);
        // the fundamental of the piecewise-linear sine is -i a, less the
        // interpolation loss sinc^2(pi / 64) = 0.9992
        let l = p.lines()[0];
        assert!(
            (l.phasor_m.im + 1e-5 * 0.9992).abs() < 1e-9,
            "{:?}",
            l.phasor_m
        );
        assert!(l.phasor_m.re.abs() < 1e-12);
        assert!((p.roughness(0.02 + 0.08 * 3.0) - 1e-5).abs() < 1e-12);
        let s = Profile::new(
            vec![0.0, 1.0, 2.0],
            vec![1e-4, 2e-4, 0.0],
            ProfileMode::SinglePass { lead_in_m: 0.5 },
            &what,
        )
        .unwrap();
        assert_eq!(s.roughness(0.0), 0.0);
        assert!((s.roughness(0.5) - 1e-4).abs() < 1e-18);
        assert!((s.roughness(1.0) - 1.5e-4).abs() < 1e-18);
        assert_eq!(s.extent(), Some(2.5));
        assert_eq!(s.shortest_wavelength(), 2.0);
    }

    #[test]
    fn bad_profiles_name_the_line() {
        let e = Profile::new(
            vec![0.0, 1.0, 1.0],
            vec![0.0; 3],
            ProfileMode::Periodic,
            &what,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("line 3") && e.contains("increase"), "{e}");
        let e = Profile::new(
            vec![0.0, 1.0],
            vec![0.0, f64::NAN],
            ProfileMode::Periodic,
            &what,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("line 2") && e.contains("r_m"), "{e}");
        assert!(Profile::new(vec![0.0], vec![0.0], ProfileMode::Periodic, &what).is_err());
    }
}
