//! The growth of sleeper-periodic corrugation patterns on a discretely
//! supported track (docs/model.md §13, "patterns along the bay").
//!
//! The map's rate ([`super::GrowthModel`]) is the growth of a profile of one
//! wavenumber `k`, its sidebands folded back onto `k`. The wear of a bay-
//! periodic track also feeds the sidebands back onto their own wavenumbers,
//! so the profiles that keep their shape from passage to passage are the
//! patterns of a whole family `r(x) = sum_n r_n e^{i (k + n K) x}`,
//! `K = 2 pi / L`, `|n| <= P`: a wavelength whose amplitude varies along the
//! bay. One passage changes the family's phasors by `dr = B r` with
//!
//! `B_nj = -sum_q K_{n-q}(k + n K) (A^{-1})_qj H_c(k + j K)`,
//!
//! `A` the sideband operator about the parametric state
//! ([`crate::frequency::sidebands::sideband_operator`]: `D = A^{-1} r`) and
//! `K_j` the wear law's Fourier coefficients along the bay
//! ([`super::wear_kernel_coefficients`]). `Re B_00` is the map's rate with
//! sidebands; the eigenvalue of `B` with the largest real part is the rate
//! of the fastest-growing pattern of the family, and its eigenvector the
//! pattern (the weight of each wavenumber in it).

use nalgebra::DMatrix;
use num_complex::Complex64;
use serde::Serialize;

use super::growth::{wear_kernel_coefficients, GrowthModel};
use super::kernel::bay_state;
use crate::error::{Error, NumericalError, ParameterError};
use crate::frequency::sidebands::sideband_operator;
use crate::track::PeriodicTrack;

/// A pattern with more than this share of its weight (`sum |r_n|^2`) on the
/// truncated edges `n = +-P` of its family is not resolved by the `P`
/// sidebands and is left out.
pub const PATTERN_EDGE_SHARE: f64 = 0.05;

/// The fastest-growing pattern of one family.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PatternGrowth {
    /// Speed, m/s.
    pub velocity_m_per_s: f64,
    /// The family's base wavelength `2 pi / k`, m.
    pub wavelength_m: f64,
    /// Growth rate per passage of the fastest-growing resolved pattern
    /// (the real part of its eigenvalue), 1/passage.
    pub growth_rate_per_passage: f64,
    /// The wavelength of the pattern's largest component, m.
    pub dominant_wavelength_m: f64,
    /// That component's share of the pattern's weight, -.
    pub dominant_share: f64,
    /// `Re B_00`: the map's rate with sidebands at `wavelength_m`,
    /// 1/passage.
    pub uniform_rate_per_passage: f64,
}

/// The patterns' growth of a [`GrowthModel`] on its periodic track at one
/// speed, with `P` sidebands each side and the parametric state of `M` rail
/// harmonics.
pub struct PatternModel<'m, 's> {
    model: &'m GrowthModel<'s>,
    pt: &'m dyn PeriodicTrack,
    v: f64,
    p: usize,
    c: Vec<Complex64>,
    q_p: Vec<f64>,
}

impl<'m, 's> PatternModel<'m, 's> {
    /// The parametric state at `v` (m/s) by harmonic balance with `m` rail
    /// harmonics, for families of `p >= 1` sidebands each side.
    ///
    /// # Errors
    /// [`ParameterError`] on a continuous track, `p = 0` or a velocity not
    /// finite and positive; as
    /// [`crate::frequency::sidebands::balance_compliance`].
    pub fn new(model: &'m GrowthModel<'s>, v: f64, p: usize, m: usize) -> Result<Self, Error> {
        crate::error::positive(crate::track::VELOCITY, v, "m/s")?;
        if p == 0 {
            return Err(ParameterError::Inconsistent {
                parameter: "pattern sidebands P".into(),
                reason: "a pattern needs at least one sideband each side".into(),
            }
            .into());
        }
        let pt = model
            .system()
            .track()
            .periodic()
            .ok_or_else(|| ParameterError::Inconsistent {
                parameter: "track".into(),
                reason: "patterns along the bay need a discretely supported track".into(),
            })?;
        let (c, q_p) = bay_state(model.system(), pt, v, p, m)?;
        Ok(PatternModel {
            model,
            pt,
            v,
            p,
            c,
            q_p,
        })
    }

    /// The passage operator `B` (1/passage, `(2P + 1)^2`, index `n + P`) of
    /// the family of the wavelength `lambda` (m).
    ///
    /// # Errors
    /// As the receptance harmonics; [`NumericalError`] for a singular
    /// sideband system.
    pub fn operator(&self, lambda: f64) -> Result<DMatrix<Complex64>, Error> {
        crate::error::positive("wavelength lambda", lambda, "m")?;
        let tp = 2.0 * std::f64::consts::PI;
        let (p, pi) = (self.p, self.p as i64);
        let (k, kk) = (tp / lambda, tp / self.pt.spacing_m());
        let omega_l = kk * self.v;
        let harmonics = (-pi..=pi)
            .map(|n| {
                self.pt
                    .receptance_harmonics((k + n as f64 * kk) * self.v, self.v, 2 * p)
            })
            .collect::<Result<Vec<_>, _>>()?;
        let a = sideband_operator(
            self.model.system(),
            k * self.v,
            omega_l,
            &self.c,
            &harmonics,
        )?;
        let ainv = a.try_inverse().ok_or_else(|| NumericalError::CheckFailed {
            what: "sideband system",
            detail: format!("singular at {lambda} m"),
        })?;
        let nn = 2 * p + 1;
        let filter: Vec<f64> = (-pi..=pi)
            .map(|j| self.model.contact_filter(k + j as f64 * kk))
            .collect();
        let mut b = DMatrix::<Complex64>::zeros(nn, nn);
        for n in -pi..=pi {
            let kc =
                wear_kernel_coefficients(self.model.law(), k + n as f64 * kk, &self.q_p, 2 * p);
            for j in 0..nn {
                let s: Complex64 = (-pi..=pi)
                    .map(|q| kc[(n - q + 2 * pi) as usize] * ainv[((q + pi) as usize, j)])
                    .sum();
                b[((n + pi) as usize, j)] = -s * filter[j];
            }
        }
        Ok(b)
    }

    /// The fastest-growing resolved pattern (at most [`PATTERN_EDGE_SHARE`]
    /// of its weight on the edges) of the family of `lambda` (m); `None` if
    /// no pattern is resolved.
    ///
    /// # Errors
    /// As [`Self::operator`]; [`NumericalError`] if the eigenproblem fails.
    pub fn fastest(&self, lambda: f64) -> Result<Option<PatternGrowth>, Error> {
        let b = self.operator(lambda)?;
        let nn = b.nrows();
        let fm = faer::Mat::<faer::c64>::from_fn(nn, nn, |r, s| {
            let z = b[(r, s)];
            faer::c64::new(z.re, z.im)
        });
        let e = fm.eigen().map_err(|e| NumericalError::CheckFailed {
            what: "pattern eigenproblem",
            detail: format!("{e:?}"),
        })?;
        let tp = 2.0 * std::f64::consts::PI;
        let (k, kk) = (tp / lambda, tp / self.pt.spacing_m());
        let mut best: Option<PatternGrowth> = None;
        for t in 0..nn {
            let mu = e.S()[t];
            let u = e.U().col(t);
            let w: Vec<f64> = (0..nn).map(|r| u[r].norm_sqr()).collect();
            let total: f64 = w.iter().sum();
            if !(total > 0.0) || (w[0] + w[nn - 1]) / total > PATTERN_EDGE_SHARE {
                continue;
            }
            let (dom, wd) = w
                .iter()
                .enumerate()
                .fold((0, 0.0), |a, (i, &x)| if x > a.1 { (i, x) } else { a });
            if best
                .as_ref()
                .is_some_and(|b| b.growth_rate_per_passage >= mu.re)
            {
                continue;
            }
            best = Some(PatternGrowth {
                velocity_m_per_s: self.v,
                wavelength_m: lambda,
                growth_rate_per_passage: mu.re,
                dominant_wavelength_m: tp / (k + (dom as f64 - self.p as f64) * kk).abs(),
                dominant_share: wd / total,
                uniform_rate_per_passage: b[(self.p, self.p)].re,
            });
        }
        Ok(best)
    }
}
