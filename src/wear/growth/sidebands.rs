//! The growth rate with sidebands on a periodic track (docs/model.md §13):
//! the sideband rows of [`GrowthModel`], the harmonics they need (exact or
//! from a checked [`HarmonicsTable`]) and the stated-accuracy number of
//! sidebands of [`GrowthModel::rows_within`].

use super::*;

impl<'s> GrowthModel<'s> {
    /// The growth rate with sidebands and the fundamental `D_0 / r^` (N/m)
    /// at `v` (m/s) for every wavelength (m) on the periodic track `pt`,
    /// with `p` sidebands each side and `m` rail harmonics of the parametric
    /// state (docs/model.md §13): the harmonic balance and the compliance
    /// coefficients once ([`crate::frequency::sidebands::balance_compliance`]), the parametric force on
    /// [`WEAR_BAY_SAMPLES_PER_HARMONIC`] samples per harmonic of the bay, the
    /// receptance harmonics of every `Omega + n Omega_L` in one grid
    /// ([`crate::track::PeriodicTrack::receptance_harmonics_grid`]), the
    /// sideband system per wavelength
    /// ([`sideband_response_with_harmonics`]) and [`sideband_growth_rate`]
    /// with the wear law's coefficients along the bay
    /// ([`wear_kernel_coefficients`]).
    ///
    /// # Errors
    /// As [`crate::frequency::sidebands::balance_compliance`] (loss of contact in the parametric state)
    /// and the receptance harmonics; [`crate::NumericalError`] for a
    /// singular sideband system.
    pub fn sideband_rows(
        &self,
        pt: &dyn crate::track::PeriodicTrack,
        v: f64,
        wavelengths: &[f64],
        p: usize,
        m: usize,
    ) -> Result<Vec<(f64, Complex64)>, Error> {
        self.rows_with_mean(pt, v, wavelengths, p, m)
            .map(|(rows, _)| rows)
    }

    /// [`Self::sideband_rows`] and, if a [`HarmonicsTable`] gave the
    /// harmonics, its `alpha_0(Omega_j, V)` (m/N) of every wavelength.
    #[allow(clippy::type_complexity)]
    pub(super) fn rows_with_mean(
        &self,
        pt: &dyn crate::track::PeriodicTrack,
        v: f64,
        wavelengths: &[f64],
        p: usize,
        m: usize,
    ) -> Result<(Vec<(f64, Complex64)>, Option<Vec<Complex64>>), Error> {
        let (responses, q_p, a0) = self.responses_with_mean(pt, v, wavelengths, p, m)?;
        Ok((self.rows_from(wavelengths, &responses, &q_p, p), a0))
    }

    /// The sideband responses `D_p / r^` of every wavelength (m) at `v`
    /// (m/s) with `p` sidebands and `m` rail harmonics (as
    /// [`Self::sideband_rows`]), and the parametric force along the bay (N,
    /// at the phases `2 pi i / n` of [`crate::frequency::sidebands::parametric_force_samples`]).
    ///
    /// # Errors
    /// As [`Self::sideband_rows`].
    pub fn sideband_responses(
        &self,
        pt: &dyn crate::track::PeriodicTrack,
        v: f64,
        wavelengths: &[f64],
        p: usize,
        m: usize,
    ) -> Result<(Vec<Sidebands>, Vec<f64>), Error> {
        self.responses_with_mean(pt, v, wavelengths, p, m)
            .map(|(r, q, _)| (r, q))
    }

    /// [`Self::sideband_responses`] and, with a table, `alpha_0(Omega_j,
    /// V)` of every wavelength from it.
    #[allow(clippy::type_complexity)]
    fn responses_with_mean(
        &self,
        pt: &dyn crate::track::PeriodicTrack,
        v: f64,
        wavelengths: &[f64],
        p: usize,
        m: usize,
    ) -> Result<(Vec<Sidebands>, Vec<f64>, Option<Vec<Complex64>>), Error> {
        let (c, q_p) = bay_state(self.system, pt, v, p, m)?;
        let level = self.harmonics_level(pt, v, wavelengths, p, self.table.as_ref())?;
        let responses = level.responses(self.system, wavelengths, &c, p)?;
        let a0 = level.mean(wavelengths.len());
        Ok((responses, q_p, a0))
    }

    /// The receptance harmonics `alpha_j(Omega_i + n Omega_L, V)`, `|j| <=
    /// 2 p`, `|n| <= p`, of every wavelength (m) at `v` (m/s): from a
    /// [`HarmonicsTable`] with `table` when the row has at least
    /// [`TABLE_MIN_FREQUENCIES`] sideband frequencies and at most
    /// [`TABLE_MAX_SIDEBANDS`] sidebands, else (or if the table does not
    /// converge) the exact grid.
    ///
    /// # Errors
    /// As [`crate::track::PeriodicTrack::receptance_harmonics_grid`].
    fn harmonics_level(
        &self,
        pt: &dyn crate::track::PeriodicTrack,
        v: f64,
        wavelengths: &[f64],
        p: usize,
        table: Option<&TableOptions>,
    ) -> Result<HarmonicsLevel, Error> {
        let tp = 2.0 * std::f64::consts::PI;
        let omega_l = tp * v / pt.spacing_m();
        let pi = p as i64;
        // sideband n of wavelength j at index (n + P) nl + j: each block a
        // sorted sweep for the grid's neighbour starts
        let omegas: Vec<f64> = (-pi..=pi)
            .flat_map(|n| {
                wavelengths
                    .iter()
                    .map(move |&l| tp * v / l + n as f64 * omega_l)
            })
            .collect();
        let table = match table {
            Some(opts) if omegas.len() >= TABLE_MIN_FREQUENCIES && p <= TABLE_MAX_SIDEBANDS => {
                harmonics_table(pt, v, 2 * p, &omegas, opts)?
            }
            _ => None,
        };
        let h = match &table {
            Some(t) => omegas
                .iter()
                .map(|&w| t.evaluate(w))
                .collect::<Result<Vec<_>, Error>>()?,
            None => pt.receptance_harmonics_grid(&omegas, v, 2 * p)?,
        };
        Ok(HarmonicsLevel {
            v,
            omega_l,
            p,
            tabled: table.is_some(),
            h,
        })
    }

    /// The rows of the stated-accuracy number of sidebands `P <= m` at `v`
    /// (m/s) with `m` rail harmonics and the tolerance `tol` (of the row's
    /// largest `|G|`): the rule of [`Self::velocity_row`].
    ///
    /// # Errors
    /// [`ParameterError`] for `tol` not in `(0, 1)`; as
    /// [`Self::sideband_rows`].
    pub fn rows_within(
        &self,
        pt: &dyn crate::track::PeriodicTrack,
        v: f64,
        wavelengths: &[f64],
        m: usize,
        tol: f64,
    ) -> Result<SidebandRows, Error> {
        let tol = crate::error::positive(SIDEBAND_TOLERANCE, tol, "")?;
        if tol >= 1.0 {
            return Err(ParameterError::OutOfRange {
                parameter: SIDEBAND_TOLERANCE.into(),
                value: tol,
                unit: "",
                min: 0.0,
                max: 1.0,
            }
            .into());
        }
        // one parametric state for every level: its compliance
        // coefficients at P are the middle 4P + 1 of those at M (the same
        // samples: the balance's P_b = max(3M, 8) > 2P)
        let (c, q_p) = bay_state(self.system, pt, v, m, m)?;
        let c_at = |p: usize| &c[2 * (m - p)..=2 * (m + p)];
        let mut level = SIDEBAND_FIRST_LEVEL.min(m);
        loop {
            let h = self.harmonics_level(pt, v, wavelengths, level, self.table.as_ref())?;
            // the wear law's coefficients once per level: those of P < level
            // are their middle ones (the same sums, bit for bit)
            let kernels = self.kernels(wavelengths, &q_p, level);
            // the rows of every P <= level from the same harmonics (the
            // middle ones), and the change each sideband brings; at
            // level = M <= 2 there is no P < M to check (P = M)
            let from = if level == m && m <= 2 { m } else { 1 };
            let rows: Vec<Vec<(f64, Complex64)>> = (from..=level)
                .map(|p| {
                    let responses = h.responses(self.system, wavelengths, c_at(p), p)?;
                    Ok(self.rows_with_kernels(wavelengths, &responses, &kernels))
                })
                .collect::<Result<_, Error>>()?;
            let rates: Vec<Vec<f64>> = rows
                .iter()
                .map(|r| r.iter().map(|x| x.0).collect())
                .collect();
            // changes[p - from - 1]: max |G_p - G_{p-1}| / max |G_p|
            let changes: Vec<f64> = rates
                .windows(2)
                .map(|w| match largest_change(&w[0], &w[1]) {
                    // no change (e.g. no growth at all): any P is exact
                    0.0 => 0.0,
                    d => d / largest(&w[1]),
                })
                .collect();
            let change = |p: usize| (p > from).then(|| changes[p - from - 1]);
            let pass = (from + 1..=level).find(|&p| change(p).is_some_and(|c| c <= tol));
            if let Some(p) = pass.or((level == m).then_some(m)) {
                return Ok(SidebandRows {
                    rows: rows.into_iter().nth(p - from).unwrap_or_default(),
                    sidebands: p,
                    change: change(p),
                    tabled: h.tabled,
                    mean: h.mean(wavelengths.len()),
                });
            }
            // the next level from the decay of the last two changes
            let last = change(level).unwrap_or(0.0);
            let rho = match change(level - 1) {
                Some(c) if c > 0.0 => (last / c).min(SIDEBAND_DECAY_MAX),
                _ => SIDEBAND_DECAY_MAX,
            };
            let mut next = level + 1;
            let mut d = last * rho;
            while next < m && !(d <= tol) {
                next += 1;
                d *= rho;
            }
            level = next;
        }
    }

    /// [`sideband_growth_rate`] and `D_0 / r^` of every wavelength from its
    /// responses with `p` sidebands and the parametric force `q_p` (N).
    fn rows_from(
        &self,
        wavelengths: &[f64],
        responses: &[Sidebands],
        q_p: &[f64],
        p: usize,
    ) -> Vec<(f64, Complex64)> {
        let kernels = self.kernels(wavelengths, q_p, p);
        self.rows_with_kernels(wavelengths, responses, &kernels)
    }

    /// The Fourier coefficients `K_j(k)`, `j = -p..p` (m/N), along the bay
    /// of the linearised wear law at the parametric force `q_p` (N) for
    /// every wavelength (m): the fast map through the law's checked
    /// interpolant in the force, else every sample exactly. The
    /// coefficients of `j` do not depend on `p` (the same phasors, nodes,
    /// check and sums), so those of a smaller `p` are the middle ones.
    fn kernels(&self, wavelengths: &[f64], q_p: &[f64], p: usize) -> Vec<Vec<Complex64>> {
        let tp = 2.0 * std::f64::consts::PI;
        let phases = KernelPhases::new(q_p.len(), p);
        let plan = if self.table.is_some() {
            KernelPlan::new(q_p, &phases)
        } else {
            None
        };
        wavelengths
            .iter()
            .map(|&l| {
                let k = tp / l;
                match &plan {
                    Some(plan) => plan.kernel(&self.law, k, q_p, &phases),
                    None => wear_kernel_with(&self.law, k, q_p, &phases),
                }
            })
            .collect()
    }

    /// [`sideband_growth_rate`] and `D_0 / r^` of every wavelength (m) from
    /// its responses and its wear-law coefficients `kernels` (of at least
    /// as many sidebands as the responses: [`sideband_growth_rate`] takes
    /// the middle ones).
    fn rows_with_kernels(
        &self,
        wavelengths: &[f64],
        responses: &[Sidebands],
        kernels: &[Vec<Complex64>],
    ) -> Vec<(f64, Complex64)> {
        let tp = 2.0 * std::f64::consts::PI;
        wavelengths
            .iter()
            .zip(responses)
            .zip(kernels)
            .map(|((&l, s), kernel)| {
                let k = tp / l;
                (sideband_growth_rate((self.filter)(k), kernel, s), s.at(0))
            })
            .collect()
    }
}

/// Name of the sideband rule's tolerance in errors.
pub const SIDEBAND_TOLERANCE: &str = "growth sideband tolerance";

/// The rows of the sideband rule ([`GrowthModel::rows_within`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SidebandRows {
    /// `(G, D_0 / r^)` of every wavelength (per passage, N/m).
    pub rows: Vec<(f64, Complex64)>,
    /// The number of sidebands `P` of the rows.
    pub sidebands: usize,
    /// `max_j |G_P - G_{P-1}| / max_j |G_P|` of the row (`None` at `P = M`,
    /// the reference, not checked).
    pub change: Option<f64>,
    /// Whether the harmonics came from a [`HarmonicsTable`].
    pub tabled: bool,
    /// With a table, its `alpha_0(Omega_j, V)` (m/N) of every wavelength.
    pub mean: Option<Vec<Complex64>>,
}

/// The receptance harmonics of a row's sideband frequencies at one level
/// `p`: `h[(n + p) nl + j]` holds `alpha_i(Omega_j + n Omega_L, V)`, `i =
/// -2p..2p` (index `i + 2p`, m/N).
struct HarmonicsLevel {
    v: f64,
    omega_l: f64,
    p: usize,
    tabled: bool,
    h: Vec<Vec<Complex64>>,
}

impl HarmonicsLevel {
    /// The sideband responses with `p <= self.p` sidebands (the middle
    /// harmonics of each of the middle `2p + 1` frequencies) and the
    /// compliance coefficients `c` (`4p + 1`, m/N).
    fn responses(
        &self,
        system: &System,
        wavelengths: &[f64],
        c: &[Complex64],
        p: usize,
    ) -> Result<Vec<Sidebands>, Error> {
        let tp = 2.0 * std::f64::consts::PI;
        let nl = wavelengths.len();
        let (lp, off) = (self.p, self.p - p);
        (0..nl)
            .map(|j| {
                let k = tp / wavelengths[j];
                let hs: Vec<Vec<Complex64>> = (off..off + 2 * p + 1)
                    .map(|n| {
                        let h = &self.h[n * nl + j];
                        if off == 0 {
                            h.clone()
                        } else {
                            h[2 * off..=2 * (lp + p)].to_vec()
                        }
                    })
                    .collect();
                sideband_response_with_harmonics(system, k * self.v, self.omega_l, c, &hs)
            })
            .collect()
    }

    /// With a table, `alpha_0(Omega_j, V)` of every wavelength.
    fn mean(&self, nl: usize) -> Option<Vec<Complex64>> {
        let p = self.p;
        self.tabled
            .then(|| (0..nl).map(|j| self.h[p * nl + j][2 * p]).collect())
    }
}

/// The largest finite `|x|` (the exact sideband model gives NaN at a few
/// points).
fn largest(x: &[f64]) -> f64 {
    x.iter()
        .map(|g| g.abs())
        .filter(|g| g.is_finite())
        .fold(0.0, f64::max)
}

/// The largest finite `|a - b|`.
fn largest_change(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .filter(|d| d.is_finite())
        .fold(0.0, f64::max)
}

/// The [`HarmonicsTable`] of `alpha_j(Omega, V)`, `j = -m..m`, over the
/// range of `omegas` (rad/s) at `v` (m/s) from the track's exact grid;
/// `None` if it does not converge within its options (the caller then
/// takes the exact harmonics).
///
/// # Errors
/// Any other error of the table or of the harmonics.
fn harmonics_table(
    pt: &dyn crate::track::PeriodicTrack,
    v: f64,
    m: usize,
    omegas: &[f64],
    opts: &TableOptions,
) -> Result<Option<HarmonicsTable>, Error> {
    let lo = omegas.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = omegas.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !(hi > lo) {
        return Ok(None);
    }
    match HarmonicsTable::new(lo, hi, 2 * m + 1, opts, |w| {
        pt.receptance_harmonics_grid(w, v, m)
    }) {
        Ok(t) => Ok(Some(t)),
        Err(Error::Numerical(crate::error::NumericalError::NoConvergence { .. })) => Ok(None),
        Err(e) => Err(e),
    }
}
