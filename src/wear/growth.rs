//! The linear growth rate of corrugation per wheel passage
//! (docs/model.md §13):
//!
//! `G(k, V) = - c_F Re{ H_w(k) H_c(k) / (alpha_w + alpha_r + 1/k_H)(k V) }`
//!
//! with `c_F = dw/dQ` and `H_w` from the [`WearLaw`], `H_c` the contact
//! filter (an argument: [`ContactFilter`], default [`no_contact_filter`])
//! and the force transfer of the frequency-domain model at
//! `Omega = k V = 2 pi V / lambda`. Positive: the wavelength grows.
//!
//! On a discretely supported track ([`crate::track::Track::periodic`]) the
//! rate is given twice: bay-averaged, with the `p = 0` harmonic
//! `alpha_0(Omega, V)` of the moving load (the mean receptance the moving
//! wheel sees), and its range along the bay, with the stationary point
//! receptance `alpha(x, x, Omega)` at [`BAY_POSITIONS`] + 1 positions
//! `x = j L / (2 BAY_POSITIONS)` from a support to mid-span (the bay is
//! symmetric): the rate a wheel would give if the receptance of its
//! position acted alone (the `V -> 0` reading of the harmonics, §11.3).
//! The sidebands of §11.5 are not included; their hook is
//! [`DiscreteTransfer`] / [`GrowthModel::discrete_force_per_roughness`].

use num_complex::Complex64;
use rayon::prelude::*;
use serde::Serialize;

use super::law::WearLaw;
use crate::error::{Error, ParameterError};
use crate::system::System;

/// The contact filter `H_c(k)`: the wavenumber `k` (rad/m) to a
/// dimensionless real factor (1: no filter). The filters of
/// `excitation.contact_filter` (issue 13) plug in here.
pub type ContactFilter = dyn Fn(f64) -> f64 + Send + Sync;

/// No contact filter: `H_c = 1`.
pub fn no_contact_filter(_k: f64) -> f64 {
    1.0
}

/// Positions along the half bay for the range of the rate on a discrete
/// track (9 positions from a support to mid-span: the mid-span value, where
/// the pinned-pinned receptance peaks, is one of them).
pub const BAY_POSITIONS: usize = 8;

/// The growth rate per passage from the linearised wear law `c_F` (m/N), the
/// wear and contact filters and the force transfer `dQ/r` (N/m).
///
/// ```
/// use num_complex::Complex64;
/// // force in phase with the roughness: the high spots wear, G < 0
/// assert!(wheelrail::wear::growth_rate(1e-14, 1.0, 1.0, Complex64::new(1e9, 0.0)) < 0.0);
/// // force lagging by more than 90 degrees: G > 0
/// assert!(wheelrail::wear::growth_rate(1e-14, 1.0, 1.0, Complex64::new(-1e8, -1e9)) > 0.0);
/// ```
pub fn growth_rate(c_f: f64, h_w: f64, h_c: f64, force_per_roughness: Complex64) -> f64 {
    -c_f * (h_w * h_c * force_per_roughness).re
}

/// How the force transfer on a discretely supported track is formed.
///
/// Hook for the sidebands (docs/model.md §11.5, issue 12): a variant
/// `Sidebands { harmonics }` that solves the linear system over the
/// harmonics for the fundamental `D_0 / r^` goes here, evaluated in
/// [`GrowthModel::discrete_force_per_roughness`]; nothing else changes.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub enum DiscreteTransfer {
    /// `1 / (alpha_w + alpha_0(Omega, V) + 1/k_H)`: the bay-averaged moving
    /// receptance, no sidebands.
    #[default]
    BayAveraged,
}

/// One point of the growth map.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
pub struct GrowthPoint {
    /// Velocity, m/s.
    pub velocity_m_per_s: f64,
    /// Corrugation wavelength, m.
    pub wavelength_m: f64,
    /// Excitation frequency `V / lambda`, Hz.
    pub f_hz: f64,
    /// Growth rate per passage (relative change of the amplitude; on a
    /// discrete track the bay average).
    pub growth_rate_per_passage: f64,
    /// `|dQ/r|`, N/m.
    pub force_per_roughness_n_per_m: f64,
    /// Phase of `dQ` relative to `r`, degrees (growth needs below -90).
    pub force_phase_deg: f64,
    /// Discrete track: smallest rate along the bay (else the rate).
    pub growth_rate_bay_min: f64,
    /// Discrete track: largest rate along the bay (else the rate).
    pub growth_rate_bay_max: f64,
}

/// A growth map over velocities and wavelengths, `points[i * nl + j]` at
/// `velocities[i]`, `wavelengths[j]`.
#[derive(Debug, Clone, PartialEq)]
pub struct GrowthMap {
    /// Velocities, m/s.
    pub velocities_m_per_s: Vec<f64>,
    /// Wavelengths, m.
    pub wavelengths_m: Vec<f64>,
    /// The points, velocity-major.
    pub points: Vec<GrowthPoint>,
}

impl GrowthMap {
    /// For each velocity the wavelength (m) of the largest positive rate,
    /// `None` where nothing grows.
    pub fn fastest_growing(&self) -> Vec<Option<f64>> {
        let nl = self.wavelengths_m.len();
        self.points
            .chunks(nl.max(1))
            .map(|row| {
                row.iter()
                    .filter(|p| p.growth_rate_per_passage > 0.0)
                    .max_by(|a, b| {
                        a.growth_rate_per_passage
                            .total_cmp(&b.growth_rate_per_passage)
                    })
                    .map(|p| p.wavelength_m)
            })
            .collect()
    }
}

/// One vehicle/speed group of a traffic mix.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TrafficGroup {
    /// Velocity, m/s.
    pub velocity_m_per_s: f64,
    /// Share of the passages (any positive scale; normalised by the sum).
    pub weight: f64,
}

/// The plan object of the growth rate: the system, the wear law and the
/// contact filter.
pub struct GrowthModel<'s> {
    system: &'s System,
    law: WearLaw,
    c_f: f64,
    filter: Box<ContactFilter>,
    discrete: DiscreteTransfer,
}

impl std::fmt::Debug for GrowthModel<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GrowthModel")
            .field("law", &self.law)
            .field("c_f", &self.c_f)
            .field("discrete", &self.discrete)
            .finish()
    }
}

impl<'s> GrowthModel<'s> {
    /// The model without a contact filter (`H_c = 1`), bay-averaged on a
    /// discrete track.
    pub fn new(system: &'s System, law: WearLaw) -> Self {
        GrowthModel {
            system,
            c_f: law.depth_slope(),
            law,
            filter: Box::new(no_contact_filter),
            discrete: DiscreteTransfer::BayAveraged,
        }
    }

    /// Sets the contact filter `H_c(k)` (k in rad/m).
    pub fn with_contact_filter(mut self, filter: Box<ContactFilter>) -> Self {
        self.filter = filter;
        self
    }

    /// The wear law.
    pub fn law(&self) -> &WearLaw {
        &self.law
    }

    /// `c_F = dw/dQ` at `Q0`, m/N.
    pub fn depth_slope(&self) -> f64 {
        self.c_f
    }

    /// `H_w(k) H_c(k)` at the wavenumber `k` (rad/m).
    pub fn filters(&self, k: f64) -> f64 {
        self.law.wear_filter(k) * (self.filter)(k)
    }

    /// The force transfer `dQ/r` (N/m) on a discrete track at `omega`
    /// (rad/s) and `v` (m/s), as [`DiscreteTransfer`] says: the hook of the
    /// sidebands.
    ///
    /// # Errors
    /// As [`crate::track::PeriodicTrack::receptance_harmonics`].
    pub fn discrete_force_per_roughness(&self, omega: f64, v: f64) -> Result<Complex64, Error> {
        let Some(pt) = self.system.track().periodic() else {
            return Err(ParameterError::Inconsistent {
                parameter: "track.support".into(),
                reason: "not a discretely supported track".into(),
            }
            .into());
        };
        let k_h = self.system.contact().linear_stiffness();
        let wheel = self.system.wheel_receptance(omega);
        match self.discrete {
            DiscreteTransfer::BayAveraged => {
                let a0 = pt.receptance_harmonics(omega, v, 0)?[0];
                Ok(crate::frequency::force_per_roughness(wheel, a0, k_h))
            }
        }
    }

    fn point_from(&self, v: f64, lambda: f64, dq: Complex64, range: (f64, f64)) -> GrowthPoint {
        let k = 2.0 * std::f64::consts::PI / lambda;
        let g = growth_rate(self.c_f, self.law.wear_filter(k), (self.filter)(k), dq);
        GrowthPoint {
            velocity_m_per_s: v,
            wavelength_m: lambda,
            f_hz: v / lambda,
            growth_rate_per_passage: g,
            force_per_roughness_n_per_m: dq.norm(),
            force_phase_deg: dq.arg().to_degrees(),
            growth_rate_bay_min: range.0.min(g),
            growth_rate_bay_max: range.1.max(g),
        }
    }

    /// The rates at the velocity `v` (m/s) for every wavelength (m).
    ///
    /// # Errors
    /// [`ParameterError`] for a velocity not in `(0, V_cr)` or a wavelength
    /// not finite and positive; the errors of the receptances.
    pub fn velocity_row(&self, v: f64, wavelengths: &[f64]) -> Result<Vec<GrowthPoint>, Error> {
        crate::error::positive(crate::track::VELOCITY, v, "m/s")?;
        for &l in wavelengths {
            crate::error::positive("wavelength lambda", l, "m")?;
        }
        let tp = 2.0 * std::f64::consts::PI;
        let k_h = self.system.contact().linear_stiffness();
        match self.system.track().periodic() {
            None => {
                let mut plan = self.system.track().moving_receptance(v)?;
                wavelengths
                    .iter()
                    .map(|&l| {
                        let w = tp * v / l;
                        let rail = plan.evaluate(w)?;
                        let wheel = self.system.wheel_receptance(w);
                        let dq = crate::frequency::force_per_roughness(wheel, rail, k_h);
                        let g = self.point_from(v, l, dq, (f64::INFINITY, f64::NEG_INFINITY));
                        Ok(g)
                    })
                    .collect()
            }
            Some(pt) => {
                let spacing = pt.spacing_m();
                wavelengths
                    .iter()
                    .map(|&l| {
                        let w = tp * v / l;
                        let dq = self.discrete_force_per_roughness(w, v)?;
                        let wheel = self.system.wheel_receptance(w);
                        let k = tp / l;
                        let hf = self.filters(k);
                        let mut range = (f64::INFINITY, f64::NEG_INFINITY);
                        for j in 0..=BAY_POSITIONS {
                            let x = 0.5 * spacing * j as f64 / BAY_POSITIONS as f64;
                            let a = pt.stationary_receptance(x, x, w);
                            let dqx = crate::frequency::force_per_roughness(wheel, a, k_h);
                            let g = growth_rate(self.c_f, hf, 1.0, dqx);
                            range = (range.0.min(g), range.1.max(g));
                        }
                        Ok(self.point_from(v, l, dq, range))
                    })
                    .collect()
            }
        }
    }

    /// The map over `velocities` (m/s) x `wavelengths` (m), parallel over
    /// the velocities.
    ///
    /// # Errors
    /// As [`Self::velocity_row`] (the first error in velocity order).
    pub fn map(&self, velocities: &[f64], wavelengths: &[f64]) -> Result<GrowthMap, Error> {
        let rows: Vec<Result<Vec<GrowthPoint>, Error>> = velocities
            .par_iter()
            .map(|&v| self.velocity_row(v, wavelengths))
            .collect();
        let mut points = Vec::with_capacity(velocities.len() * wavelengths.len());
        for r in rows {
            points.extend(r?);
        }
        Ok(GrowthMap {
            velocities_m_per_s: velocities.to_vec(),
            wavelengths_m: wavelengths.to_vec(),
            points,
        })
    }

    /// The combined rate per passage of a traffic mix at every wavelength
    /// (m): `sum_i w_i G(lambda, V_i) / sum_i w_i` (the weights are shares
    /// of the passages).
    ///
    /// # Errors
    /// [`ParameterError`] for an empty mix or a weight not finite and
    /// positive; as [`Self::velocity_row`].
    pub fn traffic_rates(
        &self,
        traffic: &[TrafficGroup],
        wavelengths: &[f64],
    ) -> Result<Vec<f64>, Error> {
        if traffic.is_empty() {
            return Err(ParameterError::Missing {
                parameter: "traffic".into(),
                reason: "a traffic mix needs at least one group".into(),
            }
            .into());
        }
        let mut total = 0.0;
        for t in traffic {
            total += crate::error::positive("traffic weight", t.weight, "")?;
        }
        let vs: Vec<f64> = traffic.iter().map(|t| t.velocity_m_per_s).collect();
        let m = self.map(&vs, wavelengths)?;
        let nl = wavelengths.len();
        Ok((0..nl)
            .map(|j| {
                traffic
                    .iter()
                    .enumerate()
                    .map(|(i, t)| t.weight * m.points[i * nl + j].growth_rate_per_passage)
                    .sum::<f64>()
                    / total
            })
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sign_follows_the_phase_lag() {
        // |dQ/r| = 1, phase from 0 to -180 degrees: growth iff the lag > 90
        for deg in [0.0f64, -45.0, -89.0, -91.0, -135.0, -179.0] {
            let dq = Complex64::from_polar(1e9, deg.to_radians());
            let g = growth_rate(1e-14, 0.9, 1.0, dq);
            assert_eq!(g > 0.0, deg < -90.0, "{deg}");
        }
    }
}
