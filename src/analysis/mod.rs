//! Steady state and results of a time history (docs/model.md §7).
//!
//! The record is cut into corrugation cycles `[c T, (c+1) T)`, `T = lambda / V`.
//! Per cycle the force extrema are refined between samples by a local
//! quartic through the five samples around the discrete extremum. The
//! steady state starts at the first cycle from which **every** later cycle's
//! extrema differ from the last cycle's by at most `tol * A`, `A` the dynamic
//! force amplitude (half peak-to-peak) of the last cycle (this bounds both
//! the cycle-to-cycle change and the drift over the whole tail, relative to
//! what is measured; a floor of 1e-9 `Q0` serves zero roughness). The
//! results are taken over the whole cycles from there to the end:
//! `Q_max`, `Q_min` (0 when the wheel leaves the rail), the asymmetry ratio
//! `(Q_max - Q0) / (Q0 - Q_min)`, the dynamic force amplitude
//! `(Q_max - Q_min) / 2`, mean and amplitude of `z_w`, `z_r`, the fraction
//! of time in loss of contact, and the least-squares Fourier fundamentals
//! (phasors for `Re{A e^{i Omega t}}`) of `Q - Q0`, `z_w`, `z_r`.

use num_complex::Complex64;
use serde::Serialize;

pub mod bands;
pub mod impact;
mod monitor;

pub use monitor::SteadyMonitor;

use crate::error::{fmt_value, Error, NumericalError, ParameterError};

/// Whole steady cycles demanded after the transient.
pub const MIN_STEADY_CYCLES: usize = 8;

/// Harmonics fitted by least squares for the fundamentals and means.
const FIT_HARMONICS: usize = 8;
/// The fit uses the last this many steady cycles (the steady window is
/// periodic to within the tolerance; more cycles add cost, not accuracy).
const FIT_CYCLES: usize = 64;
/// Smallest accepted `L_jj^2 / N` of the Cholesky factor `L` of the Gram
/// matrix of the `N` samples of the basis: the squared norm of the part of
/// basis function `j` independent of the earlier ones relative to that of
/// the mean (about 1/2 for a cosine over whole cycles); below it the normal
/// equations amplify rounding by more than 1e8 (error ~ eps / ratio ~ 2e-8
/// relative), so the fit is refused.
const FIT_MIN_INDEPENDENCE: f64 = 1e-8;

/// Extremum of a sampled signal near sample `i` by the quartic through
/// samples `i-2 ..= i+2` (clamped to the record): returns the extreme value.
fn refine_extremum(y: &[f64], i: usize, maximum: bool) -> f64 {
    if y.len() < 5 {
        return y[i];
    }
    let c = i.clamp(2, y.len() - 3);
    let p = [y[c - 2], y[c - 1], y[c], y[c + 1], y[c + 2]];
    // quartic in s = index - c through s = -2..2; derivative zero by Newton
    // coefficients of P(s) = a0 + a1 s + a2 s^2 + a3 s^3 + a4 s^4
    let a0 = p[2];
    let a1 = (p[0] - 8.0 * p[1] + 8.0 * p[3] - p[4]) / 12.0;
    let a2 = (-p[0] + 16.0 * p[1] - 30.0 * p[2] + 16.0 * p[3] - p[4]) / 24.0;
    let a3 = (-p[0] + 2.0 * p[1] - 2.0 * p[3] + p[4]) / 12.0;
    let a4 = (p[0] - 4.0 * p[1] + 6.0 * p[2] - 4.0 * p[3] + p[4]) / 24.0;
    let val = |s: f64| a0 + s * (a1 + s * (a2 + s * (a3 + s * a4)));
    let mut s = (i as f64 - c as f64).clamp(-1.0, 1.0);
    for _ in 0..20 {
        let d1 = a1 + s * (2.0 * a2 + s * (3.0 * a3 + s * 4.0 * a4));
        let d2 = 2.0 * a2 + s * (6.0 * a3 + s * 12.0 * a4);
        if d2 == 0.0 {
            break;
        }
        let step = d1 / d2;
        s -= step;
        if step.abs() < 1e-14 {
            break;
        }
    }
    let refined = val(s.clamp(-1.0, 1.0));
    let sample = y[i];
    // the interpolant may not move the extremum the wrong way or by more than
    // a sample spacing; fall back to the sample then
    if !refined.is_finite()
        || s.abs() > 1.0
        || (maximum && refined < sample)
        || (!maximum && refined > sample)
    {
        sample
    } else {
        refined
    }
}

/// Least-squares fit of `y = c0 + sum_k (a_k cos k w t + b_k sin k w t)`
/// (`t` in s, `omega` in rad/s); returns `c0` and the phasors
/// `A_k = a_k - i b_k` (`y ~ Re{A_k e^{i k w t}}`), in the unit of `y`.
///
/// # Errors
/// [`NumericalError::CheckFailed`] when the sampled basis functions are not
/// independent (fewer samples than the `1 + 2 harmonics` functions, or a
/// frequency at which they coincide on the samples, such as `omega = 0` or
/// the Nyquist frequency of uniform samples): the normal equations are then
/// singular or nearly so (`FIT_MIN_INDEPENDENCE`), and no fit is returned;
/// [`NumericalError::NonFinite`] when `y` holds NaN or infinity.
pub fn fourier_fit(
    t: &[f64],
    y: &[f64],
    omega: f64,
    harmonics: usize,
) -> Result<(f64, Vec<Complex64>), NumericalError> {
    let mut fits = fourier_fit_many(t, &[y], omega, harmonics).map_err(|(_, e)| e)?;
    Ok(fits.remove(0))
}

/// A Fourier fit: the mean and the phasors of the harmonics (see
/// [`fourier_fit`]).
pub type Fit = (f64, Vec<Complex64>);

/// The sums of the normal equations of [`fourier_fit_many`] over the
/// samples: the upper triangle of `A^T A` (row-major, `nb x nb`) and
/// `A^T y` of every signal (`nb` each), accumulated sample by sample in
/// the samples' order (over contiguous rows, compiled for the widest
/// instruction set the CPU has, [`crate::math::simd::dispatch`]: the same
/// sums bit for bit).
struct NormalSums<'a> {
    t: &'a [f64],
    ys: &'a [&'a [f64]],
    omega: f64,
    harmonics: usize,
}

impl pulp::WithSimd for NormalSums<'_> {
    type Output = (Vec<f64>, Vec<f64>);
    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) -> Self::Output {
        let NormalSums {
            t,
            ys,
            omega,
            harmonics,
        } = self;
        let nb = 1 + 2 * harmonics;
        let mut upper = vec![0.0; nb * nb];
        let mut sums = vec![0.0; nb * ys.len()];
        let mut row = vec![0.0; nb];
        for (i, &ti) in t.iter().enumerate() {
            row[0] = 1.0;
            for k in 1..=harmonics {
                let (s, c) = (k as f64 * omega * ti).sin_cos();
                row[2 * k - 1] = c;
                row[2 * k] = s;
            }
            for a in 0..nb {
                let ra = row[a];
                for (sum, y) in sums.chunks_exact_mut(nb).zip(ys) {
                    sum[a] += ra * y[i];
                }
                for (x, rb) in upper[a * nb + a..(a + 1) * nb].iter_mut().zip(&row[a..]) {
                    *x += ra * rb;
                }
            }
        }
        (upper, sums)
    }
}

/// [`fourier_fit`] of several signals sampled at the same times `t`: the
/// basis and its normal matrix are built and factored once (each signal's
/// fit is the one [`fourier_fit`] returns, to the bit).
///
/// # Errors
/// As [`fourier_fit`], with the index of the signal whose fit failed (0 when
/// the basis itself fails).
pub fn fourier_fit_many(
    t: &[f64],
    ys: &[&[f64]],
    omega: f64,
    harmonics: usize,
) -> Result<Vec<Fit>, (usize, NumericalError)> {
    let nb = 1 + 2 * harmonics;
    let samples = ys.iter().fold(t.len(), |n, y| n.min(y.len()));
    let (upper, sums) = crate::math::simd::dispatch(NormalSums {
        t: &t[..samples],
        ys,
        omega,
        harmonics,
    });
    let mut ata = nalgebra::DMatrix::<f64>::zeros(nb, nb);
    for a in 0..nb {
        for b in a..nb {
            let x = upper[a * nb + b];
            ata[(a, b)] = x;
            ata[(b, a)] = x;
        }
    }
    let atys: Vec<nalgebra::DVector<f64>> = sums
        .chunks_exact(nb)
        .map(nalgebra::DVector::from_column_slice)
        .collect();
    let failed = |why: String| {
        (0, NumericalError::CheckFailed {
            what: "least-squares Fourier fit",
            detail: format!(
                "{samples} samples, {nb} basis functions (mean and {harmonics} harmonics of {} rad/s): {why}",
                fmt_value(omega)
            ),
        })
    };
    // the mean's squared norm: the number of samples
    let scale = ata[(0, 0)];
    let chol = ata.cholesky().ok_or_else(|| {
        failed("the normal equations are singular (the basis functions are not independent on the samples)".into())
    })?;
    let l = chol.l_dirty();
    for j in 0..nb {
        let independence = l[(j, j)] * l[(j, j)] / scale;
        if !(independence >= FIT_MIN_INDEPENDENCE) {
            return Err(failed(format!(
                "basis function {j} has almost no part independent of the earlier ones on the samples ({} of the mean's squared norm, at least {} needed)",
                fmt_value(independence),
                fmt_value(FIT_MIN_INDEPENDENCE)
            )));
        }
    }
    atys.iter()
        .enumerate()
        .map(|(i, aty)| {
            let sol = chol.solve(aty);
            if let Some(j) = sol.iter().position(|x| !x.is_finite()) {
                return Err((
                    i,
                    NumericalError::NonFinite {
                        what: "least-squares Fourier fit",
                        detail: format!(
                            "coefficient {j} of {nb} (the samples hold NaN or infinity)"
                        ),
                    },
                ));
            }
            let phasors = (1..=harmonics)
                .map(|k| Complex64::new(sol[2 * k - 1], -sol[2 * k]))
                .collect();
            Ok((sol[0], phasors))
        })
        .collect()
}

/// Results of a steady-state analysis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SteadyState {
    /// Time at which the steady window starts, s.
    pub start_s: f64,
    /// Whole cycles in the steady window.
    pub cycles: usize,
    /// Whole cycles in the record.
    pub total_cycles: usize,
    /// Largest deviation of any steady cycle's extrema from the last cycle's, N.
    pub residual_change_n: f64,
    /// Maximum contact force, N.
    pub q_max: f64,
    /// Minimum contact force, N (0: loss of contact).
    pub q_min: f64,
    /// `(Q_max - Q0) / (Q0 - Q_min)`.
    pub asymmetry: f64,
    /// `(Q_max - Q_min) / 2`, N.
    pub dynamic_force_amplitude: f64,
    /// Mean contact force over the steady window, N (equals `Q0`).
    pub q_mean: f64,
    /// Mean wheel displacement at the contact, m (downwards positive).
    pub z_wheel_mean: f64,
    /// Half peak-to-peak of the wheel displacement, m.
    pub z_wheel_amplitude: f64,
    /// Mean rail displacement at the contact, m.
    pub z_rail_mean: f64,
    /// Half peak-to-peak of the rail displacement, m.
    pub z_rail_amplitude: f64,
    /// Fraction of time with the wheel off the rail.
    pub loss_of_contact_fraction: f64,
    /// Fundamental of `Q - Q0` (phasor, N).
    pub force_fundamental: Complex64,
    /// Fundamental of `z_w` (phasor, m).
    pub wheel_fundamental: Complex64,
    /// Fundamental of `z_r` (phasor, m).
    pub rail_fundamental: Complex64,
}

/// The sampled history the analysis needs.
pub struct Record<'a> {
    /// Time step, s.
    pub dt: f64,
    /// Contact force, N.
    pub q: &'a [f64],
    /// Contact compression, m (negative: loss of contact).
    pub delta: &'a [f64],
    /// Wheel displacement, m.
    pub z_wheel: &'a [f64],
    /// Rail displacement, m.
    pub z_rail: &'a [f64],
}

/// Finds the steady state of a record and takes its results.
///
/// `period` is the corrugation period `lambda / V` (s), `q0` the static load
/// (N), `tol` the steady-state tolerance relative to the dynamic force
/// amplitude, `duration_name`
/// the parameter to name when the record is too short.
///
/// # Errors
/// [`ParameterError::DurationTooShort`] when fewer than
/// [`MIN_STEADY_CYCLES`] steady cycles remain, with a suggested duration;
/// [`NumericalError`] from a Fourier fit ([`fourier_fit`]) that fails,
/// naming the signal.
pub fn steady_state(
    rec: &Record,
    period: f64,
    q0: f64,
    tol: f64,
    duration_name: &str,
) -> Result<SteadyState, Error> {
    steady_state_fitted(rec, period, period, q0, tol, duration_name)
}

/// [`steady_state`] with cycles of `period` (s: the common period of the
/// excitation and the support passing on a periodic track) and the
/// fundamentals fitted at `1 / fit_period` (the corrugation frequency; its
/// harmonics are the fitted ones), over whole cycles of `period`.
///
/// # Errors
/// As [`steady_state`].
pub fn steady_state_fitted(
    rec: &Record,
    period: f64,
    fit_period: f64,
    q0: f64,
    tol: f64,
    duration_name: &str,
) -> Result<SteadyState, Error> {
    steady_state_within(rec, period, fit_period, q0, tol, duration_name, FIT_CYCLES)
}

/// Whole common periods the fit of the periodic track uses at least
/// ([`steady_state_periodic`]): over whole common periods the
/// support-passing components are orthogonal to the fitted harmonics up to
/// the leakage of the window's rounding to whole samples (at most one
/// sample per period), which more periods divide; with 4 the force
/// fundamental moved by 1.0e-6 relative from the fit over 40 common
/// periods (measured on `slab-discrete` at 84 m/s, 30 um / 80 mm, M = 8:
/// 46625.748 -> 46625.796 N; `fd_gap_relative` 0.027793 -> 0.027792).
pub const PERIODIC_FIT_PERIODS: usize = 4;

/// [`steady_state_fitted`] on a periodic track, whose common period
/// `period` (s) holds many corrugation periods `fit_period` (s): the fit
/// takes the whole common periods that cover the continuous track's
/// [`FIT_CYCLES`] corrugation periods, at least [`PERIODIC_FIT_PERIODS`]
/// (not 64 common periods: the steady window is periodic to within the
/// tolerance, so they add cost, not accuracy). The steady state itself
/// (extrema, start, residual) is found as by [`steady_state_fitted`].
///
/// # Errors
/// As [`steady_state`].
pub fn steady_state_periodic(
    rec: &Record,
    period: f64,
    fit_period: f64,
    q0: f64,
    tol: f64,
    duration_name: &str,
) -> Result<SteadyState, Error> {
    let cover = (FIT_CYCLES as f64 * fit_period / period).ceil();
    let periods = if cover.is_finite() && cover >= 1.0 {
        (cover as usize).clamp(PERIODIC_FIT_PERIODS, FIT_CYCLES)
    } else {
        FIT_CYCLES
    };
    steady_state_within(rec, period, fit_period, q0, tol, duration_name, periods)
}

/// [`steady_state_fitted`] with the fit over at most `fit_cycles` (>= 1)
/// of the last steady cycles of `period`.
fn steady_state_within(
    rec: &Record,
    period: f64,
    fit_period: f64,
    q0: f64,
    tol: f64,
    duration_name: &str,
    fit_cycles: usize,
) -> Result<SteadyState, Error> {
    let n = rec.q.len();
    let dt = rec.dt;
    let duration = n.saturating_sub(1) as f64 * dt;
    let total_cycles = ((n as f64 - 1.0) * dt / period).floor() as usize;
    let too_short = |reason: String| {
        Error::from(ParameterError::DurationTooShort {
            parameter: duration_name.to_string(),
            duration,
            reason,
        })
    };
    if total_cycles < MIN_STEADY_CYCLES + 1 {
        return Err(too_short(format!(
            "it holds {total_cycles} corrugation cycles of {} s; at least {} are needed",
            fmt_value(period),
            MIN_STEADY_CYCLES + 1
        )));
    }
    // sample range of cycle c: t in [cT, (c+1)T)
    let range = |c: usize| -> (usize, usize) {
        let a = ((c as f64 * period) / dt - 1e-9).ceil().max(0.0) as usize;
        let b = ((((c + 1) as f64 * period) / dt - 1e-9).ceil() as usize).min(n);
        (a, b)
    };
    let mut ext = Vec::with_capacity(total_cycles);
    for c in 0..total_cycles {
        let (a, b) = range(c);
        let (mut imax, mut imin) = (a, a);
        let mut contact_lost = false;
        for i in a..b {
            if rec.q[i] > rec.q[imax] {
                imax = i;
            }
            if rec.q[i] < rec.q[imin] {
                imin = i;
            }
            if rec.delta[i] <= 0.0 {
                contact_lost = true;
            }
        }
        let qmax = refine_extremum(rec.q, imax, true);
        let qmin = if contact_lost {
            0.0
        } else {
            refine_extremum(rec.q, imin, false).max(0.0)
        };
        ext.push((qmax, qmin));
    }
    let last = ext[total_cycles - 1];
    let abs_tol = tol * (0.5 * (last.0 - last.1)).max(1e-9 * q0);
    // first cycle from which every later cycle is within tol of the last
    let mut start = total_cycles - 1;
    let mut residual: f64 = 0.0;
    for c in (0..total_cycles).rev() {
        let d = (ext[c].0 - last.0).abs().max((ext[c].1 - last.1).abs());
        if d > abs_tol {
            break;
        }
        residual = residual.max(d);
        start = c;
    }
    let steady_cycles = total_cycles - start;
    if steady_cycles < MIN_STEADY_CYCLES {
        // estimate the length needed from how late the transient still moves
        let needed = (start + 2 * MIN_STEADY_CYCLES) as f64 * period * 1.5;
        return Err(too_short(format!(
            "the force extrema still change by more than {} N (tolerance {} of the dynamic force amplitude) within the last {} cycles: no steady state; try at least {} s",
            fmt_value(abs_tol),
            fmt_value(tol),
            MIN_STEADY_CYCLES,
            fmt_value(needed.max(2.0 * duration))
        )));
    }
    let (a, _) = range(start);
    let (_, b) = range(total_cycles - 1);
    let q_max = ext[start..]
        .iter()
        .map(|e| e.0)
        .fold(f64::NEG_INFINITY, f64::max);
    let q_min = ext[start..]
        .iter()
        .map(|e| e.1)
        .fold(f64::INFINITY, f64::min);
    let (fa, _) = range(total_cycles - steady_cycles.min(fit_cycles.max(1)));
    let t: Vec<f64> = (fa..b).map(|i| i as f64 * dt).collect();
    let omega = 2.0 * std::f64::consts::PI / fit_period;
    let dq: Vec<f64> = rec.q[fa..b].iter().map(|q| q - q0).collect();
    let signals = [
        "contact force Q - Q0",
        "wheel displacement z_w",
        "rail displacement z_r",
    ];
    let fits = fourier_fit_many(
        &t,
        &[&dq, &rec.z_wheel[fa..b], &rec.z_rail[fa..b]],
        omega,
        FIT_HARMONICS,
    )
    .map_err(|(i, e)| {
        let signal = signals[i];
        match e {
            NumericalError::CheckFailed { what, detail } => NumericalError::CheckFailed {
                what,
                detail: format!("{signal}: {detail}"),
            },
            NumericalError::NonFinite { what, detail } => NumericalError::NonFinite {
                what,
                detail: format!("{signal}: {detail}"),
            },
            other => other,
        }
    })?;
    let [(dq_mean, fq), (zw_mean, fw), (zr_mean, fr)]: [Fit; 3] =
        fits.try_into().map_err(|_| NumericalError::CheckFailed {
            what: "least-squares Fourier fit",
            detail: "three signals, not three fits".into(),
        })?;
    let half_range = |y: &[f64]| {
        let (mut imax, mut imin) = (a, a);
        for i in a..b {
            if y[i] > y[imax] {
                imax = i;
            }
            if y[i] < y[imin] {
                imin = i;
            }
        }
        0.5 * (refine_extremum(y, imax, true) - refine_extremum(y, imin, false))
    };
    // time with delta < 0, delta linear between samples
    let mut off = 0.0;
    for i in a..b.saturating_sub(1) {
        let (d0, d1) = (rec.delta[i], rec.delta[i + 1]);
        off += if d0 <= 0.0 && d1 <= 0.0 {
            dt
        } else if d0 <= 0.0 || d1 <= 0.0 {
            let neg = d0.min(d1);
            let pos = d0.max(d1);
            dt * (-neg) / (pos - neg)
        } else {
            0.0
        };
    }
    let span = (b - a).saturating_sub(1) as f64 * dt;
    Ok(SteadyState {
        start_s: a as f64 * dt,
        cycles: steady_cycles,
        total_cycles,
        residual_change_n: residual,
        q_max,
        q_min,
        asymmetry: (q_max - q0) / (q0 - q_min),
        dynamic_force_amplitude: 0.5 * (q_max - q_min),
        q_mean: q0 + dq_mean,
        z_wheel_mean: zw_mean,
        z_wheel_amplitude: half_range(rec.z_wheel),
        z_rail_mean: zr_mean,
        z_rail_amplitude: half_range(rec.z_rail),
        loss_of_contact_fraction: if span > 0.0 { off / span } else { 0.0 },
        force_fundamental: fq[0],
        wheel_fundamental: fw[0],
        rail_fundamental: fr[0],
    })
}

/// The phasor `A` of `y ~ Re{A e^{i omega t}}` (unit of `y`) from the
/// samples `y[i]` at `t_i = (i0 + i) dt` (s), `omega` rad/s (not 0): the
/// projection `(2 / N) sum_i y_i e^{-i omega t_i}`, exact when the samples
/// span whole periods of every frequency present (the common period of a
/// periodic-track run).
pub fn phasor_at(y: &[f64], i0: usize, dt: f64, omega: f64) -> Complex64 {
    let n = y.len() as f64;
    let s: Complex64 = y
        .iter()
        .enumerate()
        .map(|(i, &v)| Complex64::from_polar(v, -omega * (i0 + i) as f64 * dt))
        .sum();
    2.0 * s / n
}

/// Statistics of a transient record (a non-periodic excitation): taken over
/// the whole record.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TransientStats {
    /// Largest contact force, N.
    pub q_max: f64,
    /// Smallest contact force, N (0: loss of contact).
    pub q_min: f64,
    /// Time of the largest force, s.
    pub q_max_time_s: f64,
    /// Fraction of the steps with the wheel off the rail.
    pub loss_of_contact_fraction: f64,
    /// Longest interval without contact, s (0 if contact is never lost).
    pub longest_loss_of_contact_s: f64,
    /// Number of separate intervals without contact.
    pub loss_of_contact_intervals: usize,
}

/// The statistics of a contact-force record `q` (N) sampled every `dt` (s).
/// An interval without contact runs over consecutive samples with
/// `Q = 0`; its length counts the steps from the first to one past the last
/// such sample.
pub fn transient_stats(q: &[f64], dt: f64) -> TransientStats {
    let mut out = TransientStats {
        q_max: f64::NEG_INFINITY,
        q_min: f64::INFINITY,
        q_max_time_s: 0.0,
        loss_of_contact_fraction: 0.0,
        longest_loss_of_contact_s: 0.0,
        loss_of_contact_intervals: 0,
    };
    let (mut off, mut run, mut longest) = (0usize, 0usize, 0usize);
    for (i, &x) in q.iter().enumerate() {
        if x > out.q_max {
            out.q_max = x;
            out.q_max_time_s = i as f64 * dt;
        }
        out.q_min = out.q_min.min(x);
        if x <= 0.0 {
            off += 1;
            if run == 0 {
                out.loss_of_contact_intervals += 1;
            }
            run += 1;
            longest = longest.max(run);
        } else {
            run = 0;
        }
    }
    if !q.is_empty() {
        out.loss_of_contact_fraction = off as f64 / q.len() as f64;
    }
    out.longest_loss_of_contact_s = longest as f64 * dt;
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The dispatched normal sums of the Fourier fit (AVX2 on a CPU that
    /// has it) against the same code run on pulp's scalar level: the same
    /// sums, bit for bit.
    #[test]
    fn dispatched_normal_sums_are_bit_identical_to_the_baseline() {
        use pulp::WithSimd;
        let t: Vec<f64> = (0..3001).map(|i| i as f64 * 7.4e-6).collect();
        let y1: Vec<f64> = t.iter().map(|&x| 7e4 + 300.0 * (2e3 * x).sin()).collect();
        let y2: Vec<f64> = t.iter().map(|&x| (5e3 * x).cos() * x).collect();
        let ys: [&[f64]; 2] = [&y1, &y2];
        let job = || NormalSums {
            t: &t,
            ys: &ys,
            omega: 1e3,
            harmonics: 12,
        };
        let (ua, sa) = crate::math::simd::dispatch(job());
        let (ub, sb) = job().with_simd(pulp::Scalar::new());
        let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&ua), bits(&ub));
        assert_eq!(bits(&sa), bits(&sb));
    }

    #[test]
    fn quartic_refines_a_sampled_cosine_peak() {
        // 40 samples per period, peak between samples
        let w = 2.0 * std::f64::consts::PI / 40.0;
        let y: Vec<f64> = (0..100).map(|i| (w * (i as f64 - 20.37)).cos()).collect();
        let v = refine_extremum(&y, 20, true);
        // quartic error ~ (w h)^5 / 5! ~ 3e-7
        assert!((v - 1.0).abs() < 1e-6, "{v}");
        assert!(y[20] < v);
    }

    /// The fundamental of a record with support-passing components, fitted
    /// over [`PERIODIC_FIT_PERIODS`] common periods, against its exact
    /// value: the leakage of the components that are not fitted (the
    /// window rounded to whole samples) is below this (relative; measured
    /// in the test's message).
    const PERIODIC_FIT_REL: f64 = 1e-5;

    /// The periodic track's fit takes a few common periods and still finds
    /// the fundamental; with one period for both (a continuous track) it is
    /// the continuous fit bit for bit.
    #[test]
    fn periodic_fit_over_a_few_common_periods() {
        let (dt, q0) = (7.5e-6, 70_000.0);
        let (f, f_l) = (1050.0, 84.0 / 0.65);
        // 1050 / f_l = 65 / 8: the common period is 8 support passings
        let period = 8.0 / f_l;
        let n = (45.0 * period / dt) as usize;
        let fund = Complex64::from_polar(40_000.0, 0.7);
        let w = 2.0 * std::f64::consts::PI * f;
        let wl = 2.0 * std::f64::consts::PI * f_l;
        let q: Vec<f64> = (0..n)
            .map(|i| {
                let t = i as f64 * dt;
                q0 + (fund * Complex64::from_polar(1.0, w * t)).re
                    + 1_300.0 * (wl * t).cos()
                    + 6_000.0 * ((w + wl) * t + 0.3).cos()
            })
            .collect();
        let delta = vec![1e-4; n];
        let z: Vec<f64> = q.iter().map(|x| 1e-9 * (x - q0)).collect();
        let rec = Record {
            dt,
            q: &q,
            delta: &delta,
            z_wheel: &z,
            z_rail: &z,
        };
        let few = steady_state_periodic(&rec, period, 1.0 / f, q0, 1e-6, "d").unwrap();
        let all = steady_state_fitted(&rec, period, 1.0 / f, q0, 1e-6, "d").unwrap();
        let e_few = (few.force_fundamental - fund).norm() / fund.norm();
        let e_all = (all.force_fundamental - fund).norm() / fund.norm();
        eprintln!(
            "fundamental over {PERIODIC_FIT_PERIODS} periods {e_few:e}, over {} {e_all:e}",
            all.cycles.min(FIT_CYCLES)
        );
        assert!(e_few <= PERIODIC_FIT_REL, "{e_few:e}");
        assert_eq!(few.q_max, all.q_max);
        // one period for both: the continuous fit
        let a = steady_state_periodic(&rec, period, period, q0, 1e-6, "d").unwrap();
        let b = steady_state_fitted(&rec, period, period, q0, 1e-6, "d").unwrap();
        assert_eq!(a.force_fundamental, b.force_fundamental);
        assert_eq!(a.rail_fundamental, b.rail_fundamental);
    }

    #[test]
    fn fourier_fit_recovers_phasors() {
        let w = 2.0 * std::f64::consts::PI * 50.0;
        let t: Vec<f64> = (0..2000).map(|i| i as f64 * 1e-4).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|t| 0.3 + 2.0 * (w * t).cos() - 0.5 * (w * t).sin() + 0.1 * (2.0 * w * t).sin())
            .collect();
        let (c0, ph) = fourier_fit(&t, &y, w, 3).unwrap();
        assert!((c0 - 0.3).abs() < 1e-12);
        assert!((ph[0] - Complex64::new(2.0, 0.5)).norm() < 1e-12);
        assert!((ph[1] - Complex64::new(0.0, -0.1)).norm() < 1e-12);
    }

    /// A degenerate fit is an error naming the fit and why, never zeros.
    #[test]
    fn degenerate_fourier_fits_are_errors() {
        let w = 2.0 * std::f64::consts::PI * 50.0;
        let dt = 1e-4;
        let t: Vec<f64> = (0..2000).map(|i| i as f64 * dt).collect();
        let y: Vec<f64> = t.iter().map(|t| 1.0 + (w * t).cos()).collect();
        let check_failed = |r: Result<(f64, Vec<Complex64>), NumericalError>| match r {
            Err(NumericalError::CheckFailed { what, detail }) => {
                assert_eq!(what, "least-squares Fourier fit");
                assert!(!detail.contains('\n'), "one line: {detail}");
                detail
            }
            other => panic!("expected CheckFailed, got {other:?}"),
        };
        // fewer samples (5) than basis functions (1 + 2 * 3 = 7)
        let d = check_failed(fourier_fit(&t[..5], &y[..5], w, 3));
        assert!(d.starts_with("5 samples, 7 basis functions"), "{d}");
        // no samples at all
        check_failed(fourier_fit(&[], &[], w, 3));
        // omega = 0: every cosine is the mean, every sine vanishes
        let d = check_failed(fourier_fit(&t, &y, 0.0, 3));
        assert!(d.contains("singular") || d.contains("independent"), "{d}");
        // the Nyquist frequency of the samples: sin(pi i) is zero up to rounding
        let nyquist = std::f64::consts::PI / dt;
        let d = check_failed(fourier_fit(&t, &y, nyquist, 1));
        assert!(d.contains("singular") || d.contains("independent"), "{d}");
        // half the sampling frequency's harmonic 2 coincides with the mean
        check_failed(fourier_fit(&t, &y, nyquist / 2.0, 2));
        // NaN in the data
        let mut bad = y.clone();
        bad[7] = f64::NAN;
        assert!(matches!(
            fourier_fit(&t, &bad, w, 3),
            Err(NumericalError::NonFinite { .. })
        ));
        // and the same data at a sound frequency fits
        assert!(fourier_fit(&t, &y, w, 3).is_ok());
    }
}
