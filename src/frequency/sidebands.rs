//! The frequency domain on the periodic track (docs/model.md §11.5): the
//! response to a small corrugation, linearised about the parametric steady
//! state, over the harmonics `Omega_m = Omega + m Omega_L`.
//!
//! With `Q_p(t)` the contact force on the smooth rail (period `L / V`) and
//! `k_H(t) = (3/2) C_H^(2/3) Q_p(t)^(1/3)`, a corrugation
//! `r = Re{r^ e^{i Omega t}}` gives `dQ = Re{sum_n D_n e^{i Omega_n t}}` with
//!
//! `sum_n [alpha_w(Omega_m) delta_mn + alpha_{m-n}(Omega_n, V) + c_{m-n}] D_n = r^ delta_m0`,
//!
//! `c_j` the Fourier coefficients of `1 / k_H(t)`; `|m|, |n| <= P`. On a
//! continuous track only `D_0` remains and it is §6. The parametric state
//! is taken from a smooth-rail march (the time domain's steady state);
//! the same linear operator at `Omega = 0`, driven by the quasi-static
//! deflection's variation, is the first-order harmonic balance of the
//! parametric state itself ([`parametric_linear`]).

use std::f64::consts::PI;

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use rayon::prelude::*;

use crate::error::{Error, NumericalError, ParameterError};
use crate::system::System;
use crate::track::discrete::table::HarmonicsTable;
use crate::track::PeriodicTrack;

/// The sideband response: `D_n` per unit roughness phasor, `n = -P..P`
/// (index `n + P`), N/m.
#[derive(Debug, Clone, PartialEq)]
pub struct Sidebands {
    /// `Omega` of the corrugation, rad/s.
    pub omega: f64,
    /// Support-passing frequency `Omega_L = 2 pi V / L`, rad/s.
    pub omega_l: f64,
    /// `D_n / r^`, N/m, index `n + P`.
    pub force_per_roughness: Vec<Complex64>,
}

impl Sidebands {
    /// The number of sidebands `P` on each side.
    pub fn sidebands(&self) -> usize {
        self.force_per_roughness.len() / 2
    }

    /// `D_n / r^` (N/m) for `n` in `-P..=P`.
    pub fn at(&self, n: i64) -> Complex64 {
        self.force_per_roughness[(n + self.sidebands() as i64) as usize]
    }
}

/// The Fourier coefficients `c_j`, `j = -2P..2P` (index `j + 2P`), of
/// `1 / k_H(t)` (m/N) from the parametric force `q_p` (N) sampled at `dt`
/// (s) over a whole number of periods `L / V` (the samples `t_i = t0 + i dt`,
/// `t0` in s), with the Hertz constant `c_h` (N/m^1.5).
///
/// # Errors
/// [`ParameterError::Inconsistent`] if the parametric force loses contact
/// (the linearisation has no stiffness there).
pub fn compliance_coefficients(
    q_p: &[f64],
    t0: f64,
    dt: f64,
    omega_l: f64,
    c_h: f64,
    p: usize,
) -> Result<Vec<Complex64>, Error> {
    if let Some(q) = q_p.iter().find(|q| !(**q > 0.0)) {
        return Err(ParameterError::Inconsistent {
            parameter: "parametric contact force".into(),
            reason: format!(
                "the smooth-rail contact force reaches {q} N: with loss of contact the linearised model with sidebands does not apply"
            ),
        }
        .into());
    }
    let n = q_p.len() as f64;
    let jmax = 2 * p as i64;
    Ok((-jmax..=jmax)
        .map(|j| {
            let mut s = Complex64::new(0.0, 0.0);
            for (i, &q) in q_p.iter().enumerate() {
                let t = t0 + i as f64 * dt;
                let k_h = 1.5 * c_h.powf(2.0 / 3.0) * q.cbrt();
                s += Complex64::from_polar(1.0 / k_h, -(j as f64) * omega_l * t);
            }
            s / n
        })
        .collect())
}

/// `alpha_w` at any sign of the frequency (`alpha_w(-w) = conj(alpha_w(w))`).
fn wheel(system: &System, w: f64) -> Complex64 {
    if w < 0.0 {
        system.wheel_receptance(-w).conj()
    } else {
        system.wheel_receptance(w)
    }
}

/// Solves the sideband system at `omega` (rad/s) and `v` (m/s) with the
/// compliance coefficients `c` of [`compliance_coefficients`] (`2P + 1`
/// equations, `P = (c.len() - 1) / 4`).
///
/// # Errors
/// Errors of the harmonics; [`NumericalError`] if the system is singular.
pub fn sideband_response(
    system: &System,
    pt: &dyn PeriodicTrack,
    omega: f64,
    v: f64,
    c: &[Complex64],
) -> Result<Sidebands, Error> {
    let p = (c.len() - 1) / 4;
    let omega_l = 2.0 * PI * v / pt.spacing_m();
    let a = operator(system, pt, omega, v, c, p)?;
    solve_sidebands(a, omega, omega_l, p)
}

/// [`sideband_response`] with the receptance harmonics given:
/// `harmonics[n + P]` holds `alpha_j(Omega + n Omega_L, V)`, `j = -2P..2P`
/// (index `j + 2P`, m/N, as [`PeriodicTrack::receptance_harmonics`] with
/// `2P` harmonics returns them) for `n = -P..P`, `omega_l` the
/// support-passing frequency (rad/s). The same system as
/// [`sideband_response`], for a caller that has computed the harmonics of
/// many frequencies at once (e.g. by
/// [`PeriodicTrack::receptance_harmonics_grid`]).
///
/// # Errors
/// [`ParameterError::Inconsistent`] if `harmonics` does not hold `2P + 1`
/// lists of `4P + 1` values; [`NumericalError`] if the system is singular.
pub fn sideband_response_with_harmonics(
    system: &System,
    omega: f64,
    omega_l: f64,
    c: &[Complex64],
    harmonics: &[Vec<Complex64>],
) -> Result<Sidebands, Error> {
    let p = (c.len() - 1) / 4;
    let a = sideband_operator(system, omega, omega_l, c, harmonics)?;
    solve_sidebands(a, omega, omega_l, p)
}

/// The matrix of the sideband system, `A_mn = alpha_w(Omega_m) delta_mn +
/// alpha_{m-n}(Omega_n, V) + c_{m-n}` (m/N, `m, n = -P..P`, index `+ P`),
/// with the harmonics given as for [`sideband_response_with_harmonics`]:
/// `A D = r` for the roughness phasors `r_m` (m) of a profile at all the
/// wavenumbers `k + 2 pi m / L` gives the force harmonics `D_n` (N), e.g.
/// for the growth of a pattern along the bay (examples/bloch_growth.rs).
/// A harmonic at zero frequency has the row `D_n = 0` (the free wheelset).
///
/// # Errors
/// As [`sideband_response_with_harmonics`].
pub fn sideband_operator(
    system: &System,
    omega: f64,
    omega_l: f64,
    c: &[Complex64],
    harmonics: &[Vec<Complex64>],
) -> Result<DMatrix<Complex64>, Error> {
    let p = (c.len() - 1) / 4;
    check_harmonics(harmonics, p)?;
    operator_with(system, omega, omega_l, c, p, |n| {
        Ok(harmonics[(n + p as i64) as usize].clone())
    })
}

/// `harmonics` holds `2P + 1` lists of `4P + 1` receptance harmonics.
fn check_harmonics(harmonics: &[Vec<Complex64>], p: usize) -> Result<(), Error> {
    if harmonics.len() != 2 * p + 1 || harmonics.iter().any(|h| h.len() != 4 * p + 1) {
        return Err(ParameterError::Inconsistent {
            parameter: "sideband receptance harmonics".into(),
            reason: format!(
                "{} lists given, {} wanted of {} harmonics each",
                harmonics.len(),
                2 * p + 1,
                4 * p + 1
            ),
        }
        .into());
    }
    Ok(())
}

/// Solves the assembled sideband system for the unit roughness phasor.
fn solve_sidebands(
    a: DMatrix<Complex64>,
    omega: f64,
    omega_l: f64,
    p: usize,
) -> Result<Sidebands, Error> {
    let nn = 2 * p + 1;
    let mut rhs = DVector::<Complex64>::zeros(nn);
    // a roughness at zero frequency is a constant height: the free
    // wheelset follows it without a force
    if !is_zero_frequency(omega, omega_l) {
        rhs[p] = Complex64::new(1.0, 0.0);
    }
    let d = solve(a, rhs)?;
    Ok(Sidebands {
        omega,
        omega_l,
        force_per_roughness: d.iter().copied().collect(),
    })
}

/// The receptance harmonics the sideband system of [`sideband_response`]
/// with `P` sidebands needs at `omega` (rad/s) and `v` (m/s), in the form
/// [`sideband_response_with_harmonics`] takes them: element `n + P` holds
/// `alpha_j(Omega + n Omega_L, V)`, `j = -2P..2P`; one quadrature per
/// frequency, in parallel (the values do not depend on the threads). They
/// do not depend on the compliance coefficients, so a caller can compute
/// them beside the parametric state.
///
/// # Errors
/// As [`PeriodicTrack::receptance_harmonics`], for the first failing
/// frequency in the order of `n`.
pub fn sideband_harmonics(
    pt: &dyn PeriodicTrack,
    omega: f64,
    v: f64,
    p: usize,
) -> Result<Vec<Vec<Complex64>>, Error> {
    let omega_l = 2.0 * PI * v / pt.spacing_m();
    let pi = p as i64;
    let all: Vec<Result<Vec<Complex64>, Error>> = (-pi..=pi)
        .into_par_iter()
        .map(|n| pt.receptance_harmonics(omega + n as f64 * omega_l, v, 2 * p))
        .collect();
    all.into_iter().collect()
}

/// The receptance harmonics of the sideband system with `P` sidebands
/// truncated to the `M` harmonics a march on the periodic track keeps: as
/// [`sideband_harmonics`] (element `n + P` holds `alpha_j(Omega + n
/// Omega_L, V)`, `j = -2P..2P`, index `j + 2P`), with `alpha_j = 0` for
/// `|j| > M` (the truncation the march and the harmonic balance make);
/// the kept harmonics interpolated from `table` (a checked table of the
/// `2M + 1` harmonics at `v`, e.g.
/// [`crate::green::PeriodicGreen::harmonics_table`]) where its range holds
/// `|Omega_n|` (`alpha_j(-W) = conj(alpha_{-j}(W))`), else one quadrature
/// of `M` harmonics per frequency (in parallel).
///
/// # Errors
/// As [`PeriodicTrack::receptance_harmonics`] and
/// [`HarmonicsTable::evaluate`], for the first failing `n`.
pub fn sideband_harmonics_kept(
    pt: &dyn PeriodicTrack,
    omega: f64,
    v: f64,
    p: usize,
    m: usize,
    table: Option<&HarmonicsTable>,
) -> Result<Vec<Vec<Complex64>>, Error> {
    let omega_l = 2.0 * PI * v / pt.spacing_m();
    let (pi, mi) = (p as i64, m as i64);
    let kept = mi.min(2 * pi);
    let all: Vec<Result<Vec<Complex64>, Error>> = (-pi..=pi)
        .into_par_iter()
        .map(|n| {
            let a = harmonics_at(pt, table, omega + n as f64 * omega_l, v, m)?;
            let mut out = vec![Complex64::new(0.0, 0.0); 4 * p + 1];
            for j in -kept..=kept {
                out[(j + 2 * pi) as usize] = a[(j + mi) as usize];
            }
            Ok(out)
        })
        .collect();
    all.into_iter().collect()
}

/// `alpha_j(w, V)`, `|j| <= M` (index `j + M`), m/N, at `w` (rad/s, any
/// sign): from `table` where it holds `2M + 1` harmonics and its range
/// holds `|w|` (`alpha_j(-W) = conj(alpha_{-j}(W))`), else one quadrature.
fn harmonics_at(
    pt: &dyn PeriodicTrack,
    table: Option<&HarmonicsTable>,
    w: f64,
    v: f64,
    m: usize,
) -> Result<Vec<Complex64>, Error> {
    let aw = w.abs();
    match table.filter(|t| t.len() == 2 * m + 1) {
        Some(t) if t.range().0 <= aw && aw <= t.range().1 => {
            let a = t.evaluate(aw)?;
            Ok(if w < 0.0 {
                (0..=2 * m).map(|i| a[2 * m - i].conj()).collect()
            } else {
                a
            })
        }
        _ => pt.receptance_harmonics(w, v, m),
    }
}

/// The matrix `alpha_w(Omega_m) delta_mn + alpha_{m-n}(Omega_n, V) + c_{m-n}`.
fn operator(
    system: &System,
    pt: &dyn PeriodicTrack,
    omega: f64,
    v: f64,
    c: &[Complex64],
    p: usize,
) -> Result<DMatrix<Complex64>, Error> {
    let omega_l = 2.0 * PI * v / pt.spacing_m();
    let harmonics = sideband_harmonics(pt, omega, v, p)?;
    sideband_operator(system, omega, omega_l, c, &harmonics)
}

/// The matrix of [`operator`] with the harmonics `alpha_j(Omega_n, V)`,
/// `j = -2P..2P`, of row block `n` from `harmonics(n)`.
fn operator_with(
    system: &System,
    omega: f64,
    omega_l: f64,
    c: &[Complex64],
    p: usize,
    mut harmonics: impl FnMut(i64) -> Result<Vec<Complex64>, Error>,
) -> Result<DMatrix<Complex64>, Error> {
    let nn = 2 * p + 1;
    let pi = p as i64;
    let mut a = DMatrix::<Complex64>::zeros(nn, nn);
    let mut free = Vec::new();
    for n in -pi..=pi {
        let w_n = omega + n as f64 * omega_l;
        let h = harmonics(n)?;
        for m in -pi..=pi {
            let (i, j) = ((m + pi) as usize, (n + pi) as usize);
            a[(i, j)] = h[(m - n + 2 * pi) as usize] + c[(m - n + 2 * pi) as usize];
            if m == n {
                a[(i, j)] += wheel(system, w_n);
            }
        }
        if is_zero_frequency(w_n, omega_l) {
            free.push((n + pi) as usize);
        }
    }
    // a harmonic at zero frequency (Omega = -n Omega_L: the corrugation's
    // wavelength is L / n): the free wheelset's receptance is unbounded
    // there, so D_n = 0 and its equation only fixes the wheelset's offset
    // (the limit of the system as Omega_n -> 0); the row is D_n = 0
    for i in free {
        a.row_mut(i).fill(Complex64::new(0.0, 0.0));
        a[(i, i)] = Complex64::new(1.0, 0.0);
    }
    Ok(a)
}

/// A harmonic `Omega_n` (rad/s) within this fraction of the support-passing
/// frequency of zero is taken as zero in the sideband system (rounding of
/// `2 pi V / lambda` against `n 2 pi V / L` for `lambda = L / n`).
pub const ZERO_FREQUENCY_REL: f64 = 1e-9;

/// Whether `w` (rad/s) is zero within [`ZERO_FREQUENCY_REL`] of `omega_l`
/// (rad/s).
fn is_zero_frequency(w: f64, omega_l: f64) -> bool {
    w.abs() <= ZERO_FREQUENCY_REL * omega_l.abs()
}

fn solve(a: DMatrix<Complex64>, rhs: DVector<Complex64>) -> Result<DVector<Complex64>, Error> {
    a.lu().solve(&rhs).ok_or_else(|| {
        NumericalError::CheckFailed {
            what: "sideband system",
            detail: "singular matrix".into(),
        }
        .into()
    })
}

/// The first-order harmonic balance of the parametric state: with `k_H`
/// constant at the static load `q0` (N), the force variation `D_m`
/// (`m = -P..P`, index `m + P`, N; `D_0 = 0`: the wheelset is free) driven by
/// the variation of the quasi-static deflection `q0 sum_{m != 0} alpha_m(0, V)
/// e^{i m Omega_L t}` at `v` (m/s). Its error is second order in the
/// parametric variation (the Hertz law's curvature).
///
/// # Errors
/// As [`sideband_response`].
pub fn parametric_linear(
    system: &System,
    pt: &dyn PeriodicTrack,
    v: f64,
    q0: f64,
    p: usize,
) -> Result<Vec<Complex64>, Error> {
    let k_h = system.contact().linear_stiffness();
    let mut c = vec![Complex64::new(0.0, 0.0); 4 * p + 1];
    c[2 * p] = Complex64::new(1.0 / k_h, 0.0);
    let qs = pt.receptance_harmonics(0.0, v, p)?;
    // the equations m != 0 with D_0 = 0 (the rigid wheelset's mean)
    let full = operator(system, pt, 0.0, v, &c, p)?;
    let idx: Vec<usize> = (0..2 * p + 1).filter(|&i| i != p).collect();
    let mut a = DMatrix::<Complex64>::zeros(idx.len(), idx.len());
    let mut rhs = DVector::<Complex64>::zeros(idx.len());
    for (r, &i) in idx.iter().enumerate() {
        for (s, &j) in idx.iter().enumerate() {
            a[(r, s)] = full[(i, j)];
        }
        // the roughness equivalent of the deflection variation: -q0 alpha_m(0)
        rhs[r] = -qs[i] * q0;
    }
    let d = solve(a, rhs)?;
    let mut out = vec![Complex64::new(0.0, 0.0); 2 * p + 1];
    for (r, &i) in idx.iter().enumerate() {
        out[i] = d[r];
    }
    Ok(out)
}

/// Newton iterations allowed to the harmonic balance.
const BALANCE_ITERATIONS: usize = 50;
/// The harmonic balance stops once the Newton step is below this fraction
/// of the static load (quadratic convergence: the error after it is far
/// smaller).
const BALANCE_STEP_TOL: f64 = 1e-12;

/// The parametric steady state by harmonic balance (docs/model.md §11.4,
/// the method the time domain is checked against): the smooth-rail contact
/// force `Q(t) = Q0 + sum_{0 < |n| <= P} D_n e^{i n Omega_L t}` at `v` (m/s)
/// with the rail displacement at the contact
/// `z_r = sum_m [q0 alpha_m(0, V) + sum_n alpha_{m-n}(n Omega_L, V) D_n] e^{i m Omega_L t}`
/// (`|m - n| <= M`, the harmonics the march keeps), the wheel's
/// `-alpha_w(n Omega_L) D_n`, and the Hertz law enforced on `8 (2P + 1)`
/// points per bay, solved by Newton's method (the Jacobian is the sideband
/// operator at `Omega = 0` with the current `1 / k_H(t)`; the first step is
/// the linear balance [`parametric_linear`]). Returns `D_n`, `n = -P..P`
/// (index `n + P`, `D_0 = 0`: the free wheelset carries the mean), N.
///
/// # Errors
/// [`ParameterError::Inconsistent`] on loss of contact; errors of the
/// harmonics; [`NumericalError::NoConvergence`] if Newton does not converge.
pub fn parametric_harmonic_balance(
    system: &System,
    pt: &dyn PeriodicTrack,
    v: f64,
    q0: f64,
    p: usize,
    m: usize,
) -> Result<Vec<Complex64>, Error> {
    let harmonics = balance_harmonics(pt, v, p, m, None)?;
    balance_from_harmonics(system, pt, v, q0, p, m, harmonics)
}

/// The receptance harmonics of the harmonic balance with `P` force
/// harmonics and `M` rail harmonics at `v` (m/s): element `n` holds
/// `alpha_j(n Omega_L, V)`, `|j| <= M` (index `j + M`), m/N, `n = 0..P`;
/// each interpolated from `table` (a checked table of the `2M + 1`
/// harmonics at `v`, e.g. [`crate::green::PeriodicGreen::harmonics_table`])
/// where its range holds `n Omega_L`, else one quadrature (in parallel).
///
/// # Errors
/// As [`PeriodicTrack::receptance_harmonics`] and
/// [`HarmonicsTable::evaluate`], for the first failing `n`.
pub fn balance_harmonics(
    pt: &dyn PeriodicTrack,
    v: f64,
    p: usize,
    m: usize,
    table: Option<&HarmonicsTable>,
) -> Result<Vec<Vec<Complex64>>, Error> {
    let omega_l = 2.0 * PI * v / pt.spacing_m();
    let all: Vec<Result<Vec<Complex64>, Error>> = (0..=p)
        .into_par_iter()
        .map(|n| harmonics_at(pt, table, n as f64 * omega_l, v, m))
        .collect();
    all.into_iter().collect()
}

/// [`parametric_harmonic_balance`] from the harmonics of
/// [`balance_harmonics`].
fn balance_from_harmonics(
    system: &System,
    pt: &dyn PeriodicTrack,
    v: f64,
    q0: f64,
    p: usize,
    m: usize,
    mut harmonics: Vec<Vec<Complex64>>,
) -> Result<Vec<Complex64>, Error> {
    let omega_l = 2.0 * PI * v / pt.spacing_m();
    let c_h = system.contact().hertz_constant();
    let pi = p as i64;
    let mi = m as i64;
    // the data are made exactly conjugate-symmetric (alpha_{-p}(-W) =
    // conj(alpha_p(W))), so the real force stays real through Newton
    // (only |m| <= M drive the balance, so only those are computed: the
    // force harmonics P may exceed the harmonics' own limit)
    let positive = harmonics.split_off(1);
    let mut qs = harmonics.into_iter().next().unwrap_or_default();
    if qs.len() != 2 * m + 1 || positive.len() != p || positive.iter().any(|h| h.len() != 2 * m + 1)
    {
        return Err(ParameterError::Inconsistent {
            parameter: "harmonic-balance receptance harmonics".into(),
            reason: format!("{} lists wanted of {} harmonics each", p + 1, 2 * m + 1),
        }
        .into());
    }
    for k in 1..=m {
        qs[m - k] = qs[m + k].conj();
    }
    // alpha_d(n Omega_L), |d| <= M
    let alpha = |d: i64, n: i64| -> Complex64 {
        if n > 0 {
            positive[(n - 1) as usize][(d + mi) as usize]
        } else {
            positive[(-n - 1) as usize][(-d + mi) as usize].conj()
        }
    };
    // T_mn for m, n != 0
    let idx: Vec<i64> = (-pi..=pi).filter(|&n| n != 0).collect();
    let nn = idx.len();
    let mut t = DMatrix::<Complex64>::zeros(nn, nn);
    for (j, &n) in idx.iter().enumerate() {
        let w_n = n as f64 * omega_l;
        for (i, &mm) in idx.iter().enumerate() {
            let d = mm - n;
            if d.abs() <= mi {
                t[(i, j)] = alpha(d, n);
            }
            if mm == n {
                t[(i, j)] += wheel(system, w_n);
            }
        }
    }
    // the quasi-static deflection's variation over the harmonics the march
    // keeps, |m| <= M (as the march's drive; beyond M the force harmonics
    // are only those the Hertz law and the kept coupling generate)
    let drive: Vec<Complex64> = idx
        .iter()
        .map(|&mm| {
            if mm.abs() <= mi {
                qs[(mm + mi) as usize] * q0
            } else {
                Complex64::new(0.0, 0.0)
            }
        })
        .collect();
    let nt = 8 * (2 * p + 1);
    let mut d = DVector::<Complex64>::zeros(nn);
    let coeff = |y: &[f64], k: i64| -> Complex64 {
        y.iter()
            .enumerate()
            .map(|(i, &yi)| {
                Complex64::from_polar(yi, -(k as f64) * 2.0 * PI * i as f64 / nt as f64)
            })
            .sum::<Complex64>()
            / nt as f64
    };
    for _ in 0..BALANCE_ITERATIONS {
        let q: Vec<f64> = (0..nt)
            .map(|i| {
                let th = 2.0 * PI * i as f64 / nt as f64;
                q0 + idx
                    .iter()
                    .zip(d.iter())
                    .map(|(&n, dn)| (dn * Complex64::from_polar(1.0, n as f64 * th)).re)
                    .sum::<f64>()
            })
            .collect();
        if let Some(x) = q.iter().find(|x| !(**x > 0.0)) {
            return Err(ParameterError::Inconsistent {
                parameter: "parametric contact force".into(),
                reason: format!("the harmonic balance reaches {x} N: loss of contact"),
            }
            .into());
        }
        let delta_h: Vec<f64> = q.iter().map(|x| (x / c_h).powf(2.0 / 3.0)).collect();
        let flex: Vec<f64> = q
            .iter()
            .map(|x| 2.0 / 3.0 * c_h.powf(-2.0 / 3.0) * x.cbrt().recip())
            .collect();
        let mut jac = t.clone();
        let mut res = DVector::<Complex64>::zeros(nn);
        // the compliance's coefficients depend on mm - n only, |mm - n| <= 2P:
        // each computed once
        let flex_c: Vec<Complex64> = (-2 * pi..=2 * pi).map(|k| coeff(&flex, k)).collect();
        for (i, &mm) in idx.iter().enumerate() {
            res[i] = coeff(&delta_h, mm) + drive[i] + (t.row(i) * &d)[0];
            for (j, &n) in idx.iter().enumerate() {
                jac[(i, j)] += flex_c[(mm - n + 2 * pi) as usize];
            }
        }
        let step = solve(jac, -res)?;
        d += &step;
        if step.iter().map(|s| s.norm()).fold(0.0, f64::max) <= BALANCE_STEP_TOL * q0 {
            let mut out = vec![Complex64::new(0.0, 0.0); 2 * p + 1];
            for (&n, dn) in idx.iter().zip(d.iter()) {
                out[(n + pi) as usize] = *dn;
            }
            return Ok(out);
        }
    }
    Err(NumericalError::NoConvergence {
        what: "harmonic balance of the parametric state",
        detail: format!("{BALANCE_ITERATIONS} Newton iterations at {v} m/s"),
    }
    .into())
}

/// Force harmonics of [`balance_compliance`]'s harmonic balance per rail
/// harmonic kept (the march's force has them all; the registry's balance
/// check uses the same rule).
pub const BALANCE_PER_HARMONIC: usize = 3;
/// Fewest force harmonics of [`balance_compliance`]'s harmonic balance.
pub const BALANCE_MIN_HARMONICS: usize = 8;
/// Samples per force harmonic and bay of the compliance coefficients of
/// [`balance_compliance`] (the force is band-limited to the balance's
/// harmonics; `1 / k_H(t)` is smooth, its coefficients converge
/// geometrically).
const COMPLIANCE_SAMPLES_PER_HARMONIC: usize = 16;

/// The parametric steady state by harmonic balance
/// ([`parametric_harmonic_balance`], `max(3 M, 8)` force harmonics, `M`
/// rail harmonics) at `v` (m/s) and the compliance coefficients `c_j`
/// (m/N, `j = -2P..2P`) of `1 / k_H(t)` about it for [`sideband_response`]:
/// the frequency domain's own linearisation point, no time-domain run.
/// Returns `(c, D)`, `D_n` (N, `n = -P_b..P_b`, index `n + P_b`) the
/// balance's force harmonics, `Q(t) = Q0 + sum_n D_n e^{i n Omega_L t}`.
///
/// # Errors
/// As [`parametric_harmonic_balance`] and [`compliance_coefficients`].
pub fn balance_compliance(
    system: &System,
    pt: &dyn PeriodicTrack,
    v: f64,
    p: usize,
    m: usize,
) -> Result<(Vec<Complex64>, Vec<Complex64>), Error> {
    balance_compliance_with(system, pt, v, p, m, None)
}

/// [`balance_compliance`] with the balance's receptance harmonics taken
/// from `table` where it covers them ([`balance_harmonics`]; the run on a
/// periodic track passes the table its kernels were sampled from, so the
/// balance and the march see the same harmonics).
///
/// # Errors
/// As [`balance_compliance`].
pub fn balance_compliance_with(
    system: &System,
    pt: &dyn PeriodicTrack,
    v: f64,
    p: usize,
    m: usize,
    table: Option<&HarmonicsTable>,
) -> Result<(Vec<Complex64>, Vec<Complex64>), Error> {
    let q0 = system.contact().static_load();
    let pb = (BALANCE_PER_HARMONIC * m).max(BALANCE_MIN_HARMONICS);
    let harmonics = balance_harmonics(pt, v, pb, m, table)?;
    let d = balance_from_harmonics(system, pt, v, q0, pb, m, harmonics)?;
    let omega_l = 2.0 * PI * v / pt.spacing_m();
    let n = COMPLIANCE_SAMPLES_PER_HARMONIC * (2 * pb.max(2 * p) + 1);
    let dt = 2.0 * PI / omega_l / n as f64;
    let q = parametric_force_samples(&d, q0, n);
    let c = compliance_coefficients(&q, 0.0, dt, omega_l, system.contact().hertz_constant(), p)?;
    Ok((c, d))
}

/// The parametric force `Q(theta_i) = Q0 + sum_n Re{D_n e^{i n theta_i}}`,
/// N, at the `n` phases `theta_i = 2 pi i / n` of one bay (`theta =
/// Omega_L t`), from the force harmonics `d` (N, `n = -P..P`, index
/// `n + P`, as [`parametric_harmonic_balance`] and [`balance_compliance`]
/// return them) and the static load `q0` (N).
pub fn parametric_force_samples(d: &[Complex64], q0: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| balance_force(d, q0, 2.0 * PI * i as f64 / n as f64))
        .collect()
}

/// `Q0 + sum_n D_n e^{i n theta}` (N) of the balance harmonics `d`
/// (`n = -P..P`, index `n + P`) at the bay phase `theta` (rad).
pub fn balance_force(d: &[Complex64], q0: f64, theta: f64) -> f64 {
    let p = (d.len() / 2) as i64;
    q0 + d
        .iter()
        .zip(-p..=p)
        .map(|(dn, n)| (dn * Complex64::from_polar(1.0, n as f64 * theta)).re)
        .sum::<f64>()
}
