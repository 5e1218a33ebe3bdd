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
//!
//! With [`DiscreteTransfer::Sidebands`] the rate of a discrete track is the
//! one with the sidebands of §11.5 (docs/model.md §13, "the growth rate
//! with sidebands"): the force harmonics `D_p` at `k + 2 pi p / L` about
//! the parametric state of the harmonic balance
//! ([`crate::frequency::sidebands::sideband_response_with_harmonics`]),
//! folded back onto `k` by the Fourier coefficients along the bay of the
//! linearised wear law at the parametric force
//! ([`WearLaw::linear_response`]):
//! `G = -H_c(k) Re{ sum_p K_{-p}(k) D_p / r^ }` ([`sideband_growth_rate`]).
//! The bay-averaged rate stays beside it
//! ([`GrowthPoint::growth_rate_bay_averaged`]).
//!
//! The fast map ([`GrowthModel::with_harmonics_table`], `wheelrail
//! growth`): per velocity the harmonics `alpha_j(Omega + n Omega_L, V)` of
//! all the row's sideband frequencies come from one checked
//! [`HarmonicsTable`] (interpolated to 1e-6 of `max_j |alpha_j|`, the
//! quadrature's own actual error) and the wear law along the bay from its
//! checked interpolant in the force ([`KERNEL_FORCE_DEGREE`],
//! [`KERNEL_FORCE_TOLERANCE`]); the rows agree with the exact ones to
//! about 1e-6 of the row's largest `|G|` (tests/wear.rs). Without it every
//! frequency is one quadrature and the rates are those of the exact model.
//! The map of `wheelrail growth` also takes per velocity the stated-accuracy
//! number of sidebands `P <= M` (`sideband_tolerance`,
//! [`DEFAULT_SIDEBAND_TOLERANCE`], the rule of [`GrowthModel::velocity_row`]):
//! on ballasted-discrete `P = 3..5` instead of `M = 9..13`.

use num_complex::Complex64;
use rayon::prelude::*;
use serde::Serialize;

use super::law::WearLaw;
use crate::error::{Error, ParameterError};
use crate::frequency::sidebands::{sideband_response_with_harmonics, Sidebands};
use crate::system::System;
use crate::track::discrete::table::{HarmonicsTable, TableOptions};

use super::kernel::{bay_state, wear_kernel_with, KernelPhases, KernelPlan};
mod sidebands;
pub use sidebands::{SidebandRows, SIDEBAND_TOLERANCE};

pub use super::kernel::{
    sideband_growth_rate, wear_kernel_coefficients, KERNEL_FORCE_DEGREE, KERNEL_FORCE_TOLERANCE,
    WEAR_BAY_SAMPLES_PER_HARMONIC,
};

/// Fewest sideband frequencies `(2P + 1) x wavelengths` of a row for which
/// [`GrowthModel::with_harmonics_table`] builds a table: with the default
/// options a table took 177..681 exact evaluations on slab-discrete at
/// 10..100 m/s (`M = 2`, 20..200 mm), so below about this count the exact
/// harmonics are as cheap.
pub const TABLE_MIN_FREQUENCIES: usize = 700;

/// Most sidebands `P` each side for which [`GrowthModel::with_harmonics_table`]
/// builds a table: with many sidebands the `4P + 1` harmonics over the
/// range widened by `2 P Omega_L` need more exact evaluations than the row.
/// Measured on ballasted-discrete, 181 wavelengths 20..200 mm, table
/// against exact grid: 40 m/s, `P = 3..6`: 0.81 / 1.08 s, 1.04 / 1.69 s,
/// 1.80 / 2.55 s, 1.78 / 3.84 s; 100 m/s, `P = 3..6`: 0.96 / 0.91 s,
/// 1.28 / 1.45 s, 1.59 / 2.10 s, 2.06 / 3.26 s; with only 13 wavelengths
/// at 70 m/s, `P = 12` (725 frequencies): 17.8 s against 8.7 s. Above it
/// the exact harmonics.
pub const TABLE_MAX_SIDEBANDS: usize = 6;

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
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub enum DiscreteTransfer {
    /// `1 / (alpha_w + alpha_0(Omega, V) + 1/k_H)`: the bay-averaged moving
    /// receptance about the static load, no sidebands, with the wear law at
    /// `Q0` (the rate of [`GrowthModel::new`]).
    #[default]
    BayAveraged,
    /// The sidebands of docs/model.md §11.5 about the parametric state of
    /// the harmonic balance, with the wear law along the bay at the
    /// parametric force (docs/model.md §13): `P <= M` sidebands each side
    /// (`P = M` or the stated-accuracy rule of `sideband_tolerance`), `M`
    /// the rail harmonics.
    Sidebands {
        /// `M` (the upper bound of `P`); `None`: per velocity the smallest `M` whose
        /// left-out harmonics meet `harmonics_tolerance`
        /// ([`crate::time_domain::settings::resolve_harmonics`], the rule of
        /// the time domain).
        harmonics: Option<usize>,
        /// The accuracy of the automatic `M` (fraction of `|alpha_0|`).
        harmonics_tolerance: f64,
        /// The stated accuracy of the number of sidebands `P` of a row
        /// (dimensionless, a fraction of the row's largest `|G|`, in
        /// `(0, 1)`): `Some(tol)`, per velocity the smallest `P <= M` whose
        /// row changes by at most `tol` of its largest `|G|` when the
        /// sideband `P` is added to `P - 1` ([`GrowthModel::velocity_row`],
        /// docs/model.md §13, "the number of sidebands"); `None`, `P = M`.
        /// The parametric state keeps the `M` rail harmonics either way.
        sideband_tolerance: Option<f64>,
    },
}

impl DiscreteTransfer {
    /// The sideband model with the automatic `M` of the default accuracy
    /// ([`crate::green::periodic::DEFAULT_TRACK_HARMONICS_ACCURACY`]) and
    /// `P = M` sidebands.
    pub fn sidebands() -> Self {
        DiscreteTransfer::Sidebands {
            harmonics: None,
            harmonics_tolerance: crate::green::periodic::DEFAULT_TRACK_HARMONICS_ACCURACY,
            sideband_tolerance: None,
        }
    }

    /// The sideband model with the automatic `M` of the default accuracy
    /// and the stated-accuracy number of sidebands `P <= M` of
    /// [`DEFAULT_SIDEBAND_TOLERANCE`] (the rule of
    /// [`GrowthModel::velocity_row`]; `wheelrail growth`).
    pub fn sidebands_within_tolerance() -> Self {
        DiscreteTransfer::Sidebands {
            harmonics: None,
            harmonics_tolerance: crate::green::periodic::DEFAULT_TRACK_HARMONICS_ACCURACY,
            sideband_tolerance: Some(DEFAULT_SIDEBAND_TOLERANCE),
        }
    }
}

/// Default stated accuracy of the number of sidebands of a growth row
/// ([`DiscreteTransfer::Sidebands`]'s `sideband_tolerance`): 1e-4 of the
/// row's largest `|G|`, two decades above the quadrature's own noise in
/// the rates (~1e-6, the `P = M - 1` against `P = M` differences on
/// ballasted-discrete) and far below the map's resolution of the
/// fastest-growing wavelength (1 mm steps, where `G` changes by about 1e-3
/// of its peak).
pub const DEFAULT_SIDEBAND_TOLERANCE: f64 = 1e-4;

/// Bound of the decay ratio `Delta_P / Delta_{P-1}` the sideband rule
/// extrapolates with (a slower decay is taken as this): the prediction only
/// picks the level to compute, the check on the whole row decides.
const SIDEBAND_DECAY_MAX: f64 = 0.5;

/// The sideband rule's first level, `min(4, M)` sidebands: on
/// ballasted-discrete (`M = 9..13`) the rule takes `P = 3..5` at 10..100
/// m/s (measured), so one level mostly settles it, else the decay of its
/// last two changes predicts the next.
const SIDEBAND_FIRST_LEVEL: usize = 4;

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
    /// The bay-averaged rate without sidebands
    /// ([`DiscreteTransfer::BayAveraged`]); on a continuous track, and with
    /// the bay-averaged transfer, the rate itself. Per passage.
    pub growth_rate_bay_averaged: f64,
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
    table: Option<TableOptions>,
}

impl std::fmt::Debug for GrowthModel<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GrowthModel")
            .field("law", &self.law)
            .field("c_f", &self.c_f)
            .field("discrete", &self.discrete)
            .field("table", &self.table)
            .finish()
    }
}

impl<'s> GrowthModel<'s> {
    /// Sets how the force transfer of a discrete track is formed (no effect
    /// on a continuous track).
    pub fn with_discrete_transfer(mut self, discrete: DiscreteTransfer) -> Self {
        self.discrete = discrete;
        self
    }

    /// How the force transfer of a discrete track is formed.
    pub fn discrete_transfer(&self) -> DiscreteTransfer {
        self.discrete
    }

    /// The model without a contact filter (`H_c = 1`), bay-averaged on a
    /// discrete track.
    pub fn new(system: &'s System, law: WearLaw) -> Self {
        GrowthModel {
            system,
            c_f: law.depth_slope(),
            law,
            filter: Box::new(no_contact_filter),
            discrete: DiscreteTransfer::BayAveraged,
            table: None,
        }
    }

    /// Sets how the sideband model takes the receptance harmonics
    /// `alpha_j(Omega + n Omega_L, V)` of a row (no effect on a continuous
    /// track or with [`DiscreteTransfer::BayAveraged`]): `None` (the
    /// default), one exact quadrature per frequency; `Some(opts)`, per
    /// velocity one checked [`HarmonicsTable`] over all the row's sideband
    /// frequencies (docs/model.md §13, the growth rate with sidebands),
    /// interpolated to `opts.rel_tol` of `max_p |alpha_p|`, when the row has
    /// at least [`TABLE_MIN_FREQUENCIES`] frequencies and at most
    /// [`TABLE_MAX_SIDEBANDS`] sidebands (else, or if the table does not
    /// converge, the exact harmonics). With a table the bay-averaged column
    /// takes `alpha_0` from it too. `Some` also takes the wear law along the
    /// bay from its checked interpolant in the force
    /// ([`KERNEL_FORCE_DEGREE`], [`KERNEL_FORCE_TOLERANCE`]).
    pub fn with_harmonics_table(mut self, table: Option<TableOptions>) -> Self {
        self.table = table;
        self
    }

    /// The table options of the sideband rows (`None`: exact harmonics).
    pub fn harmonics_table(&self) -> Option<TableOptions> {
        self.table
    }

    /// Sets the contact filter `H_c(k)` (k in rad/m).
    pub fn with_contact_filter(mut self, filter: Box<ContactFilter>) -> Self {
        self.filter = filter;
        self
    }

    /// The system.
    pub fn system(&self) -> &'s System {
        self.system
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

    /// The bay-averaged force transfer `dQ/r` (N/m) on a discrete track at
    /// `omega` (rad/s) and `v` (m/s): `1 / (alpha_w + alpha_0(Omega, V) +
    /// 1/k_H)` ([`DiscreteTransfer::BayAveraged`], whatever the model's
    /// transfer; the sideband model's `D_p` come from
    /// [`crate::frequency::sidebands::sideband_response`]).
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
        let a0 = pt.receptance_harmonics(omega, v, 0)?[0];
        Ok(crate::frequency::force_per_roughness(wheel, a0, k_h))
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
            growth_rate_bay_averaged: g,
        }
    }

    /// The rates at the velocity `v` (m/s) for every wavelength (m).
    ///
    /// With [`DiscreteTransfer::Sidebands`] and a `sideband_tolerance`
    /// `tol`, the number of sidebands `P` of the row is the smallest
    /// `2 <= P <= M` whose last sideband changes the row by at most `tol`
    /// of its largest `|G|`,
    /// `max_j |G_P(lambda_j) - G_{P-1}(lambda_j)| <= tol max_j |G_P(lambda_j)|`
    /// (`G_{P-1}` from the same harmonics, truncated), or `P = M` (the
    /// reference: `M` is the bound, `M <= 2` gives `P = M`); the row
    /// reported is `G_P`. The sidebands' contributions decay geometrically
    /// (about 1/20 per sideband at the first ones on ballasted-discrete),
    /// so the left-out ones change `G` by less than the last one kept
    /// (tests/wear.rs checks the rows against `P = M`). The rule computes
    /// the harmonics of one level `L` (first `min(4, M)`) and the rows of
    /// every `P <= L` from them (the middle harmonics); if no `P <= L`
    /// passes, the changes `Delta_{L-1}, Delta_L` of the last two sidebands
    /// give the decay ratio `rho` (at most [`SIDEBAND_DECAY_MAX`]) and the
    /// next level is the first whose extrapolated change `Delta_L
    /// rho^(P-L)` meets `tol` (at least `L + 1`, at most `M`); its check
    /// on the whole row decides, a miss is followed by the
    /// next. The parametric state keeps the `M` rail harmonics (one
    /// harmonic balance per row).
    ///
    /// # Errors
    /// [`ParameterError`] for a velocity not in `(0, V_cr)`, a wavelength
    /// not finite and positive or a `sideband_tolerance` not in `(0, 1)`;
    /// the errors of the receptances.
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
                // the sideband rows first: with a table they give alpha_0
                let sidebands = match self.discrete {
                    DiscreteTransfer::BayAveraged => None,
                    DiscreteTransfer::Sidebands {
                        harmonics,
                        harmonics_tolerance,
                        sideband_tolerance,
                    } => {
                        let (m, _) = crate::time_domain::settings::resolve_harmonics(
                            pt,
                            v,
                            harmonics,
                            harmonics_tolerance,
                        )?;
                        Some(match sideband_tolerance {
                            None => self.rows_with_mean(pt, v, wavelengths, m, m)?,
                            Some(tol) => {
                                let r = self.rows_within(pt, v, wavelengths, m, tol)?;
                                (r.rows, r.mean)
                            }
                        })
                    }
                };
                let a0_table = sidebands.as_ref().and_then(|(_, a0)| a0.as_ref());
                let bay_averaged: Vec<GrowthPoint> = wavelengths
                    .iter()
                    .enumerate()
                    .map(|(j, &l)| {
                        let w = tp * v / l;
                        let dq = match a0_table {
                            Some(a0) => crate::frequency::force_per_roughness(
                                self.system.wheel_receptance(w),
                                a0[j],
                                k_h,
                            ),
                            None => self.discrete_force_per_roughness(w, v)?,
                        };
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
                    .collect::<Result<_, Error>>()?;
                match sidebands {
                    None => Ok(bay_averaged),
                    Some((rows, _)) => Ok(bay_averaged
                        .into_iter()
                        .zip(rows)
                        .map(|(ba, (g, d0))| GrowthPoint {
                            growth_rate_per_passage: g,
                            force_per_roughness_n_per_m: d0.norm(),
                            force_phase_deg: d0.arg().to_degrees(),
                            growth_rate_bay_min: ba.growth_rate_bay_min.min(g),
                            growth_rate_bay_max: ba.growth_rate_bay_max.max(g),
                            ..ba
                        })
                        .collect()),
                }
            }
        }
    }

    /// The contact filter `H_c(k)` at the wavenumber `k` (rad/m).
    pub fn contact_filter(&self, k: f64) -> f64 {
        (self.filter)(k)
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

    /// Rounding of a sum of three products against one product.
    const ROUNDING: f64 = 1e-15;
    /// A mean of 64 equal values against the value, and the coefficients of
    /// a constant (rounding of 64 terms, relative to the mean).
    const MEAN_ROUNDING: f64 = 1e-12;
    /// First-order coefficient of a 1e-3 modulation: the next term is third
    /// order (relative 1e-6), the central difference of the reference 1e-9.
    const MODULATION_TOL: f64 = 1e-4;

    #[test]
    fn sideband_rate_folds_the_sidebands_back() {
        let z = Complex64::new(0.0, 0.0);
        let d = [
            Complex64::from_polar(2e8, 0.3),
            Complex64::from_polar(1e9, -2.0),
            Complex64::from_polar(3e8, -1.0),
        ];
        let sb = Sidebands {
            omega: 1e3,
            omega_l: 1e2,
            force_per_roughness: d.to_vec(),
        };
        // a bay-constant law: only D_0 counts
        let c0 = Complex64::new(2e-14, 0.0);
        let g0 = sideband_growth_rate(1.0, &[z, c0, z], &sb);
        assert!((g0 - growth_rate(2e-14, 1.0, 1.0, d[1])).abs() <= ROUNDING * g0.abs());
        // K_{+1} folds D_{-1} back onto k, K_{-1} folds D_{+1}
        let k1 = Complex64::from_polar(5e-15, 0.7);
        let g = sideband_growth_rate(1.0, &[z, c0, k1], &sb);
        let expect = g0 - (k1 * d[0]).re;
        assert!((g - expect).abs() <= ROUNDING * g.abs(), "{g} vs {expect}");
        let g = sideband_growth_rate(1.0, &[k1, c0, z], &sb);
        let expect = g0 - (k1 * d[2]).re;
        assert!((g - expect).abs() <= ROUNDING * g.abs(), "{g} vs {expect}");
    }

    /// A full-slip law on a 6 x 5 mm patch at 70 kN (the tests' law).
    fn full_slip_law() -> WearLaw {
        use crate::wear::{HertzPatch, SlipLaw, WearParams};
        let patch = HertzPatch::from_semi_axes(6e-3, 5e-3, 70e3).unwrap();
        WearLaw::new(
            WearParams {
                wear_coefficient_m3_per_j: 6.8e-13,
                friction_coefficient: 0.3,
                creepage: 0.002,
                slip_law: SlipLaw::FullSlip,
            },
            patch,
        )
        .unwrap()
    }

    #[test]
    fn kernel_coefficients_of_a_modulated_force() {
        let law = full_slip_law();
        let k = 2.0 * std::f64::consts::PI / 0.04;
        // a constant force: K_0 = c_F H_w, the others vanish
        let flat = vec![70e3; 64];
        let kc = wear_kernel_coefficients(&law, k, &flat, 2);
        let c0 = law.depth_slope() * law.wear_filter(k);
        assert!((kc[2].re / c0 - 1.0).abs() < MEAN_ROUNDING);
        for j in [0, 1, 3, 4] {
            assert!(kc[j].norm() < MEAN_ROUNDING * c0.abs(), "{j}: {}", kc[j]);
        }
        // Q = Q0 (1 + e cos theta): K_1 = K_-1 = e Q0 dK/dQ / 2 to first order
        let e = 1e-3;
        let q: Vec<f64> = (0..64)
            .map(|i| 70e3 * (1.0 + e * (2.0 * std::f64::consts::PI * i as f64 / 64.0).cos()))
            .collect();
        let kc = wear_kernel_coefficients(&law, k, &q, 2);
        let h = 70.0;
        let dk = (law.linear_response(k, 70e3 + h) - law.linear_response(k, 70e3 - h)) / (2.0 * h);
        let expect = 0.5 * e * 70e3 * dk;
        for j in [1, 3] {
            assert!(
                (kc[j].re / expect - 1.0).abs() < MODULATION_TOL,
                "{} vs {expect}",
                kc[j]
            );
            assert!(kc[j].im.abs() < MEAN_ROUNDING * expect.abs());
        }
    }

    /// The interpolated kernel against every sample: the check's
    /// tolerance of the largest `|K|` (1e-11) summed over the 68 samples'
    /// weights of a coefficient (at most 1 in sum), with rounding.
    const KERNEL_PLAN_TOL: f64 = 1e-10;

    #[test]
    fn kernel_plan_matches_every_sample() {
        let law = full_slip_law();
        // a parametric force of +-8 % with two harmonics, 68 samples, P = 2
        let n = 68;
        let q: Vec<f64> = (0..n)
            .map(|i| {
                let t = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
                70e3 * (1.0 + 0.06 * t.cos() + 0.02 * (2.0 * t + 0.4).sin())
            })
            .collect();
        let ph = KernelPhases::new(n, 2);
        let plan = KernelPlan::new(&q, &ph).unwrap();
        for lambda in [0.02, 0.035, 0.06, 0.1, 0.2] {
            let k = 2.0 * std::f64::consts::PI / lambda;
            let exact = wear_kernel_with(&law, k, &q, &ph);
            let got = plan.kernel(&law, k, &q, &ph);
            let scale = exact[2].norm();
            for (a, b) in got.iter().zip(&exact) {
                assert!(
                    (a - b).norm() <= KERNEL_PLAN_TOL * scale,
                    "{lambda}: {a} vs {b}"
                );
            }
            // the fast path was taken (not the exact fallback): bit-equal
            // results would hide a plan that always misses its check
            assert_ne!(got, exact, "{lambda}");
        }
        // a constant force: no plan, every sample exact
        assert!(KernelPlan::new(&vec![70e3; n], &ph).is_none());
    }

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
