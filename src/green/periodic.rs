//! Moving-contact kernels of the periodic (discretely supported) track
//! (docs/model.md §11.4).
//!
//! With `alpha_p(Omega, V)` the receptance harmonics of §11.3, the rail
//! displacement at the contact under a force `Q(t)` is
//!
//! `z_r(t) = sum_p e^{i p Omega_L t} (g_p * Q)(t)`,
//! `g_p(s) = (1/2pi) int alpha_p(Omega, V) e^{i Omega s} dOmega`,
//!
//! (`Omega_L = 2 pi V / L`, the load above support 0 at `t = 0`): the
//! kernels `h_m(s) = e^{i m Omega_L s} g_m(s)` of §11.4 with the modulation
//! taken outside the convolution, so every kernel is an ordinary causal
//! convolution of the (unmodulated) force. `alpha_{-p}(-Omega) =
//! conj(alpha_p(Omega))` gives `g_{-p} = conj(g_p)` and `g_0` real: the
//! march needs `g_0` and the real and imaginary parts of `g_1 .. g_M`,
//! `2 M + 1` real kernels.
//!
//! With the force piecewise linear between steps, the weights are exact as
//! for the continuous track ([`super::TrackGreen`]):
//! `w^p_m = (1/2pi) int alpha_p(W) dt sinc^2(W dt / 2) e^{i W m dt} dW`.
//! The short-time start of `g_0` is the rail's own asymptote (the free
//! rail: the supports act only after the first instants), integrated
//! exactly in the time domain; the harmonics `p != 0` carry no singular
//! start (the position dependence of the response builds up from zero) and
//! are transformed whole. The spectra are sampled as in
//! [`super::TrackGreen`]: exact on the uniform FFT grid up to
//! `max(exact_up_to_hz, 2 f_pp)`, above it from a checked cubic interpolant
//! in `ln W` on a geometric grid ([`PERIODIC_POINTS_PER_OCTAVE`]: the higher
//! pinned-pinned resonances of the harmonics need a finer grid than the
//! continuous track's power law), with the aliases `W + 2 pi q / dt` folded
//! in; one evaluation at `W >= 0` gives every harmonic at `+W` and `-W`.
//! The weights are kept over the first three quarters of the FFT period,
//! which doubles until every kernel has decayed in the last eighth of them.

use std::borrow::Cow;
use std::f64::consts::PI;
use std::sync::Arc;

use num_complex::Complex64;
use rayon::prelude::*;
use rustfft::FftPlanner;

mod tables;

use super::spectrum::{kept_len, leak_range, next_aliases, tail_range, window_enough};
use super::{sinc2, GreenOptions};
use crate::error::{Error, NumericalError};
use crate::track::discrete::table::HarmonicsTable;
use crate::track::{PeriodicTrack, ShortTimeStart, Track};
use tables::{cubic_ln_row, evaluate_all, exact_band_table, geo_from_table, high_band_table};
pub use tables::{
    PERIODIC_HIGH_TABLE_DEGREE, PERIODIC_HIGH_TABLE_TOLERANCE, PERIODIC_TABLE_TOLERANCE,
};

const TWO_PI: f64 = 2.0 * PI;

/// Points per octave of the geometric grid above the exact band: the
/// harmonics `p != 0` peak at the higher pinned-pinned resonances (about
/// `p^2 f_pp`), whose half-power width with the Kelvin-Voigt rail damping is
/// a few per cent of the frequency; 128 points per octave (0.54 %) keep the
/// cubic's error at the check points below [`PERIODIC_INTERPOLATION_TOLERANCE`]
/// of `|alpha_0|` on the Euler-Bernoulli rail; the grid is refined where
/// that is not enough (the Timoshenko rail's harmonics decay more slowly).
pub const PERIODIC_POINTS_PER_OCTAVE: usize = 128;

/// The geometric grid is refined (points per octave doubled) until its
/// interpolant meets [`PERIODIC_INTERPOLATION_TOLERANCE`], up to this many
/// points per octave (0.07 %).
pub const MAX_POINTS_PER_OCTAVE: usize = 1024;

/// The cubic Lagrange interpolant of `y[.][p]` on the nodes
/// `ln W_j = ln0 + j h` at `w` (rad/s).
fn cubic_ln(y: &[Vec<Complex64>], ln0: f64, h: f64, w: f64, p: usize) -> Complex64 {
    let (i0, [l0, l1, l2, l3]) = cubic_ln_basis(y.len(), ln0, h, w);
    y[i0][p] * l0 + y[i0 + 1][p] * l1 + y[i0 + 2][p] * l2 + y[i0 + 3][p] * l3
}

/// The first of the four nodes (of `n`) of the cubic Lagrange interpolant
/// on `ln W_j = ln0 + j h` at `w` (rad/s), and its four weights.
fn cubic_ln_basis(n: usize, ln0: f64, h: f64, w: f64) -> (usize, [f64; 4]) {
    let x = (w.ln() - ln0) / h;
    let i0 = ((x.floor() as isize) - 1).clamp(0, n as isize - 4) as usize;
    let t = x - i0 as f64;
    let l0 = -(t - 1.0) * (t - 2.0) * (t - 3.0) / 6.0;
    let l1 = t * (t - 2.0) * (t - 3.0) / 2.0;
    let l2 = -t * (t - 1.0) * (t - 3.0) / 2.0;
    let l3 = t * (t - 1.0) * (t - 2.0) / 6.0;
    (i0, [l0, l1, l2, l3])
}

/// The high-frequency interpolant of the harmonics must reproduce fresh
/// evaluations between its nodes to this, relative to `|alpha_0|` there.
/// The error budget of the periodic kernels: above `2 f_pp` the harmonics
/// enter the march only through force components of a few per cent of
/// `Q0`, so `1e-5` of `alpha_0` there is two orders below the 2e-3 at which
/// the time domain is checked against the frequency domain (measured:
/// 5e-6 at the `p = 2` pinned-pinned peak near 4.9 kHz on `slab-discrete`).
pub const PERIODIC_INTERPOLATION_TOLERANCE: f64 = 1e-5;

/// The kernels must have decayed to this fraction of the largest weight
/// in the last eighth of the weights kept (the first three quarters of the
/// FFT period, as on the continuous track) and in the period's last
/// quarter (the leak before `t = 0`). The harmonics come from an
/// adaptive quadrature whose error (about 1e-7 of `alpha_0`) varies from
/// one frequency to the next and leaves a floor of 1e-9..5e-8 in the
/// weights (measured on `slab-discrete`), so the continuous track's 1e-8
/// cannot be reached reliably; 1e-6 truncates the ringing of the
/// pinned-pinned mode where it has decayed by 120 dB.
pub const PERIODIC_TAIL_TOLERANCE: f64 = 1e-6;

/// Each harmonic kernel `g_p`, `p != 0`, drops the longest tail whose
/// summed `|w^p_k|` is at most this fraction of the summed `|w^0_k|` (a
/// bound on the rail displacement that tail adds under a force step,
/// relative to that of `g_0`): the higher harmonics ring out much earlier
/// than `g_0`, and a short kernel is convolved more cheaply. Measured on
/// `slab-discrete` at 84 m/s, 30 um / 80 mm, M = 8: a bound of 1e-6 moved
/// `Q_max` by 4.4e-6 relative (the tails add coherently), so 1e-8 keeps the
/// truncation below the 1e-6 of the harmonic-count criterion.
pub const HARMONIC_TAIL_TOLERANCE: f64 = 1e-8;

/// The exact band covers at least this multiple of the pinned-pinned
/// frequency (its resonance and the dip above it).
const EXACT_PP_FACTOR: f64 = 2.0;

/// Diagnostics of a periodic-track kernel computation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PeriodicDiagnostics {
    /// FFT period finally used, s.
    pub window_s: f64,
    /// Largest |w^p| over the tail and the leak (`[5 T / 8, T)` of the
    /// period `T`) relative to max |w^0|.
    pub tail_ratio: f64,
    /// Aliases `q = 1..=aliases` (each sign) folded into the spectra.
    pub aliases: usize,
    /// Frequencies at which the harmonics were evaluated.
    pub harmonic_evaluations: usize,
    /// Worst error of the high-frequency interpolant at its check points,
    /// relative to `|alpha_0|` there.
    pub interpolation_error: f64,
    /// The largest checked error of the exact band's table, relative to
    /// `max_p |alpha_p|` at its test points (0 without a table,
    /// [`HarmonicsEvaluation::Table`]).
    pub table_error: f64,
}

/// The moving-contact kernels of a periodic track for one velocity and time
/// step: the weights of `g_p`, `p = -M..M`, and the quasi-static periodic
/// state.
#[derive(Debug, Clone)]
pub struct PeriodicGreen {
    dt: f64,
    v: f64,
    m: usize,
    omega_l: f64,
    /// `weights[p][k]`, m/N, `p = 0..M`: `g_0` over `k < n`, `g_p`, `p >= 1`,
    /// up to its support (`g_{-p} = conj(g_p)`).
    weights: Vec<Vec<Complex64>>,
    /// `alpha_p(0, V)`, m/N, index `p + M`.
    quasi_static: Vec<Complex64>,
    /// `supports[p]`, `p = 0..M`: the weights of `g_{+-p}` vanish from this
    /// index on (steps).
    supports: Vec<usize>,
    /// The exact band's checked table of the harmonics (when the kernels
    /// were sampled from it).
    exact_table: Option<HarmonicsTable>,
    diagnostics: PeriodicDiagnostics,
}

/// How [`PeriodicGreen::with_evaluation`] samples the harmonics
/// `alpha_p(W, V)` of the kernels' spectra.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum HarmonicsEvaluation {
    /// [`PeriodicTrack::receptance_harmonics_grid`] on the sorted frequencies
    /// (each quadrature starts from a neighbour's converged partition, in
    /// blocks). Not the default: at the run's frequency spacing and speed it
    /// is slower than one quadrature per frequency (measured on
    /// `slab-discrete` at 84 m/s, M = 8: 1185 frequencies of the exact band
    /// 1.9 s on two threads against 1.6 s on one, the high-frequency grid
    /// 0.90 s against 0.86 s;
    /// the neighbour's partition is refined where this frequency's
    /// integrand is not, since its peaks move with `Omega + k V`).
    Grid,
    /// One [`PeriodicTrack::receptance_harmonics`] per frequency, in
    /// parallel.
    PerFrequency,
    /// The default: the exact band from a checked
    /// [`HarmonicsTable`] on `[0, max(exact_up_to_hz, 2 f_pp)]` (piecewise
    /// Chebyshev, its nodes and test points one quadrature each, every
    /// round's sorted batch by [`PeriodicTrack::receptance_harmonics_grid`]:
    /// a table's nodes lie close together, where a neighbour's converged
    /// partition saves work, unlike the FFT grid's frequencies of
    /// [`Self::Grid`]) to [`PERIODIC_TABLE_TOLERANCE`], instead of one
    /// quadrature per frequency of the FFT grid (whose spacing halves with
    /// every doubling of the FFT period); the band above from a second
    /// table in `ln W` ([`PERIODIC_HIGH_TABLE_TOLERANCE`]) sampled on the
    /// finest geometric grid ([`MAX_POINTS_PER_OCTAVE`]), whose cubic is
    /// checked against fresh quadratures as the grid of quadratures is.
    /// A table that does not converge leaves its band to
    /// [`Self::PerFrequency`] (the results then are those of that mode).
    #[default]
    Table,
}

impl PeriodicGreen {
    /// Computes the weights `w^p_0 .. w^p_{n-1}` of every kernel `g_p`,
    /// `|p| <= m`, for the step `dt` (s) at the velocity `v` (m/s).
    ///
    /// # Errors
    /// [`Error::Parameter`] for a track that is not periodic or a bad
    /// velocity or harmonic count; [`Error::Numerical`] if an evaluation
    /// fails, the high-frequency interpolant misses its check, or a kernel
    /// does not decay within [`GreenOptions::max_fft_len`] steps.
    pub fn new(
        track: &dyn Track,
        v: f64,
        dt: f64,
        n: usize,
        m: usize,
        opts: &GreenOptions,
    ) -> Result<Self, Error> {
        Self::with_evaluation(track, v, dt, n, m, opts, HarmonicsEvaluation::default())
    }

    /// As [`Self::new`], sampling the harmonics as `how` says (the kernels
    /// of the two ways agree within the quadrature and interpolation
    /// tolerances, not bit for bit).
    ///
    /// # Errors
    /// As [`Self::new`].
    pub fn with_evaluation(
        track: &dyn Track,
        v: f64,
        dt: f64,
        n: usize,
        m: usize,
        opts: &GreenOptions,
        how: HarmonicsEvaluation,
    ) -> Result<Self, Error> {
        // as many aliases as the leak before t = 0 needs (as for the
        // continuous track, `GreenOptions::aliases`): a kernel set whose
        // leak exceeds the tail tolerance is computed again with the
        // folding its decay predicts
        let tol = PERIODIC_TAIL_TOLERANCE.max(opts.tail_tolerance);
        let mut aliases = opts.aliases;
        let mut last: Option<(usize, f64)> = None;
        let mut exact_table = None;
        loop {
            let o = GreenOptions { aliases, ..*opts };
            let leak = match Self::folded(track, v, dt, n, m, &o, how, &mut exact_table)? {
                Ok(g) => return Ok(g),
                Err(leak) => leak,
            };
            let next = (aliases < opts.max_aliases)
                .then(|| next_aliases(aliases, leak, last, tol))
                .flatten();
            let Some(next) = next else {
                return Err(NumericalError::CheckFailed {
                    what: "periodic-track kernels",
                    detail: format!(
                        "{leak:e} of the peak leaks before t = 0 with {aliases} aliases folded (tolerance {tol:e})"
                    ),
                }
                .into());
            };
            last = Some((aliases, leak));
            aliases = next.min(opts.max_aliases);
        }
    }

    /// [`Self::with_evaluation`] with `opts.aliases` folded, or `Err(leak)`
    /// (relative to the peak) when the leak before `t = 0` exceeds the tail
    /// tolerance and the tail. `exact_table` keeps the exact band's table
    /// (and its quadratures) from one folding to the next.
    #[allow(clippy::too_many_arguments)]
    fn folded(
        track: &dyn Track,
        v: f64,
        dt: f64,
        n: usize,
        m: usize,
        opts: &GreenOptions,
        how: HarmonicsEvaluation,
        exact_table: &mut Option<(Option<HarmonicsTable>, usize)>,
    ) -> Result<Result<Self, f64>, Error> {
        let pt = track
            .periodic()
            .ok_or_else(|| crate::ParameterError::Inconsistent {
                parameter: "track".into(),
                reason: "the periodic-track kernels need a discretely supported track".into(),
            })?;
        let nh = 2 * m + 1;
        let l = pt.spacing_m();
        let omega_l = TWO_PI * v / l;
        let start: Arc<dyn ShortTimeStart> = track.short_time_start();
        let quasi_static = pt.receptance_harmonics(0.0, v, m)?;
        let nyquist = PI / dt;
        let mut evals = 1usize;

        // remainder b_p(W) = alpha_p(W) - delta_p0 alpha_A(W) at W >= 0
        let remainder = |w: f64, a: &[Complex64]| -> Vec<Complex64> {
            let mut b = a.to_vec();
            b[m] -= start.receptance(w);
            b
        };

        // geometric grid above the exact band
        let f_pp = pt.pinned_pinned_frequency_hz();
        let w_u = (TWO_PI * opts.exact_up_to_hz.max(EXACT_PP_FACTOR * f_pp)).min(nyquist);
        let w_top = nyquist * (2 * opts.aliases + 1) as f64 * 1.01;
        // nodes on the finest lattice ln W = ln w_u + key ln2 / MAX_POINTS_PER_OCTAVE,
        // evaluated once and kept as the grid refines
        let h_min = std::f64::consts::LN_2 / MAX_POINTS_PER_OCTAVE as f64;
        let w_of = |key: i64| (w_u.ln() + key as f64 * h_min).exp();
        let mut cache: std::collections::HashMap<i64, Vec<Complex64>> =
            std::collections::HashMap::new();
        // the checked tables of the exact band and of the band above it
        // (HarmonicsEvaluation::Table); a table that cannot be built to its
        // tolerance (or misses the geometric grid's check) leaves that band
        // to one quadrature per frequency
        let tables = match how {
            HarmonicsEvaluation::Table => {
                // the exact band's table of an earlier folding serves again;
                // the two bands' tables are independent: built at once
                let high = || high_band_table(pt, v, m, w_u, w_top);
                let (lo, (hi, e_hi)) = match exact_table.take() {
                    Some(lo) => (lo, high()),
                    None => rayon::join(|| exact_band_table(pt, v, m, w_u), high),
                };
                let (lo, e) = exact_table.insert(lo);
                evals += *e + e_hi;
                lo.as_ref().and_then(|lo| hi.map(|hi| (lo, hi)))
            }
            _ => None,
        };
        let from_table = tables.as_ref().and_then(|(_, hi)| {
            let r = geo_from_table(pt, hi, start.as_ref(), w_u, w_top, v, m);
            if let Ok((_, _, _, _, e)) = &r {
                evals += e;
            }
            r.ok()
        });
        let mut ppo = PERIODIC_POINTS_PER_OCTAVE;
        let (geo_y, ln0, h_ln, worst_interp) = if let Some((y, ln0, h, worst, _)) = from_table {
            (y, ln0, h, worst)
        } else {
            loop {
                let stride = (MAX_POINTS_PER_OCTAVE / ppo) as i64;
                let h_ln = std::f64::consts::LN_2 / ppo as f64;
                let ln0 = w_u.ln() - 2.0 * h_ln;
                let npts = ((w_top.ln() + 2.0 * h_ln - ln0) / h_ln).ceil() as usize + 1;
                let node_key = |j: usize| (j as i64 - 2) * stride;
                // check points half way between nodes
                let check_keys: Vec<i64> = (2..npts.saturating_sub(3))
                    .step_by((npts / 24).max(1))
                    .map(|j| node_key(j) + stride / 2)
                    .collect();
                let mut wanted: Vec<i64> = (0..npts)
                    .map(node_key)
                    .chain(check_keys.iter().copied())
                    .collect();
                wanted.retain(|k| !cache.contains_key(k));
                wanted.sort_unstable();
                wanted.dedup();
                let ws: Vec<f64> = wanted.iter().map(|&k| w_of(k)).collect();
                let vals = evaluate_all(pt, &ws, v, m, how)?;
                evals += vals.len();
                for (k, a) in wanted.into_iter().zip(vals) {
                    cache.insert(k, a);
                }
                let geo_y: Vec<Vec<Complex64>> = (0..npts)
                    .map(|j| {
                        let key = node_key(j);
                        let w = w_of(key);
                        remainder(w, &cache[&key])
                            .into_iter()
                            .map(|b| start.scale_remainder(b, w))
                            .collect()
                    })
                    .collect();
                let mut worst: f64 = 0.0;
                for &key in &check_keys {
                    let w = w_of(key);
                    let a = &cache[&key];
                    let b = remainder(w, a);
                    let scale = a[m].norm();
                    for (p, bp) in b.iter().enumerate() {
                        let y = cubic_ln(&geo_y, ln0, h_ln, w, p);
                        let err = (start.unscale_remainder(y, w) - bp).norm() / scale;
                        worst = worst.max(err);
                    }
                }
                if worst <= PERIODIC_INTERPOLATION_TOLERANCE {
                    break (geo_y, ln0, h_ln, worst);
                }
                if ppo >= MAX_POINTS_PER_OCTAVE || !worst.is_finite() {
                    return Err(NumericalError::CheckFailed {
                    what: "periodic-track kernels (high-frequency interpolant)",
                    detail: format!(
                        "relative error {worst:e} > {PERIODIC_INTERPOLATION_TOLERANCE:e} of |alpha_0| with {ppo} points per octave"
                    ),
                }
                .into());
                }
                ppo *= 2;
            }
        };

        let mut fft_len = ((opts.initial_window_s / dt).ceil() as usize)
            .next_power_of_two()
            .max(4096);
        // exact remainders on the uniform grid k dw <= w_u, kept across doublings
        let mut exact: Vec<Vec<Complex64>> = Vec::new();
        let mut prev_len = 0usize;
        let analytic = start.weights(dt, n);
        // the exact band from its table (any grid spacing, so the
        // doublings of the FFT period cost no further quadratures)
        let table = tables.as_ref().map(|(lo, _)| lo);
        loop {
            let dw = TWO_PI / (fft_len as f64 * dt);
            let half = fft_len / 2;
            let k_u = ((w_u / dw).floor() as usize).min(half);
            let refine = fft_len.checked_div(prev_len).unwrap_or(1);
            let fresh_k: Vec<usize> = (0..=k_u)
                .filter(|&k| !(refine > 1 && k % refine == 0 && k / refine < exact.len()))
                .collect();
            let fresh_w: Vec<f64> = fresh_k.iter().map(|&k| k as f64 * dw).collect();
            let fresh_v = match table {
                Some(t) => fresh_w
                    .par_iter()
                    .map(|&w| t.evaluate(w.min(w_u)))
                    .collect::<Result<Vec<_>, _>>()?,
                None => {
                    let v = evaluate_all(pt, &fresh_w, v, m, how)?;
                    evals += v.len();
                    v
                }
            };
            let mut grid = vec![Vec::new(); k_u + 1];
            for k in 0..=k_u {
                if refine > 1 && k % refine == 0 && k / refine < exact.len() {
                    grid[k] = std::mem::take(&mut exact[k / refine]);
                }
            }
            for ((&k, &w), a) in fresh_k.iter().zip(&fresh_w).zip(&fresh_v) {
                grid[k] = remainder(w, a);
            }
            exact = grid;
            prev_len = fft_len;
            // b_p, p = 0..M, at any W (either sign) on this grid: exact or
            // interpolated; b_p(-W) = conj(b_{-p}(W))
            let b_row = |w: f64, out: &mut [Complex64]| {
                let aw = w.abs();
                let k = (aw / dw).round() as usize;
                let on_grid = k <= k_u && (aw - k as f64 * dw).abs() <= 1e-9 * dw;
                if w >= 0.0 {
                    if on_grid {
                        out.copy_from_slice(&exact[k][m..nh]);
                    } else {
                        cubic_ln_row(&geo_y, ln0, h_ln, aw, m..nh, out);
                        let s = start.unscale_remainder(Complex64::new(1.0, 0.0), aw);
                        out.iter_mut().for_each(|o| *o *= s);
                    }
                } else {
                    if on_grid {
                        for (o, p) in out.iter_mut().zip(m..nh) {
                            *o = exact[k][nh - 1 - p];
                        }
                    } else {
                        cubic_ln_row(&geo_y, ln0, h_ln, aw, (m..nh).map(|p| nh - 1 - p), out);
                        let s = start.unscale_remainder(Complex64::new(1.0, 0.0), aw);
                        out.iter_mut().for_each(|o| *o *= s);
                    }
                    out.iter_mut().for_each(|o| *o = o.conj());
                }
            };
            let period_w = TWO_PI / dt;
            let mut planner = FftPlanner::<f64>::new();
            let ifft = planner.plan_fft_inverse(fft_len);
            let scale = 1.0 / fft_len as f64;
            // p >= 0 only: g_{-p} = conj(g_p) exactly; the spectra of all
            // harmonics row by row (`rows[j * (M + 1) + p]`), one
            // interpolation basis and one sinc^2 per frequency
            let width = m + 1;
            let mut rows = vec![Complex64::new(0.0, 0.0); fft_len * width];
            rows.par_chunks_mut(width * 256)
                .enumerate()
                .for_each(|(c, chunk)| {
                    let mut b = vec![Complex64::new(0.0, 0.0); width];
                    for (r, row) in chunk.chunks_mut(width).enumerate() {
                        let j = c * 256 + r;
                        let jj = if j <= half {
                            j as f64
                        } else {
                            j as f64 - fft_len as f64
                        };
                        let w0 = jj * dw;
                        for q in -(opts.aliases as i64)..=(opts.aliases as i64) {
                            let w = w0 + q as f64 * period_w;
                            b_row(w, &mut b);
                            let s = sinc2(0.5 * w * dt);
                            for (o, bp) in row.iter_mut().zip(&b) {
                                *o += bp * s;
                            }
                        }
                    }
                });
            // the kernel g_p from its spectrum
            let kernel_of = |p: usize| -> Vec<Complex64> {
                let mut spec: Vec<Complex64> =
                    rows.iter().skip(p).step_by(width).copied().collect();
                ifft.process(&mut spec);
                spec.iter_mut().for_each(|x| *x *= scale);
                spec
            };
            let mut kernels = vec![kernel_of(0)];
            let wmax = analytic
                .iter()
                .zip(&kernels[0])
                .map(|(a, b)| (a + b.re).abs())
                .fold(0.0, f64::max);
            // the tail (the last eighth of the weights kept) and the leak of
            // the truncated alias series before t = 0 (the last quarter)
            let peak = |kernels: &[Vec<Complex64>], r: std::ops::Range<usize>| {
                kernels
                    .iter()
                    .map(|k| k[r.clone()].iter().map(|x| x.norm()).fold(0.0, f64::max))
                    .fold(0.0, f64::max)
            };
            let tol = PERIODIC_TAIL_TOLERANCE.max(opts.tail_tolerance);
            // the larger of tail and leak, relative to the peak weight
            let ratio = |tail: f64, leak: f64| {
                if wmax > 0.0 {
                    tail.max(leak) / wmax
                } else {
                    0.0
                }
            };
            // g_0 rings longest: a window its tail says is too short is
            // doubled before the other kernels are transformed (unless its
            // leak before t = 0 asks for more aliases)
            let (tail0, leak0) = (
                peak(&kernels, tail_range(fft_len)),
                peak(&kernels, leak_range(fft_len)),
            );
            let leaks = leak0 > tol * wmax && leak0 > tail0;
            if !leaks
                && !window_enough(ratio(tail0, leak0), tol, fft_len, n)
                && fft_len < opts.max_fft_len
            {
                fft_len *= 2;
                continue;
            }
            kernels.extend(
                (1..width)
                    .into_par_iter()
                    .map(kernel_of)
                    .collect::<Vec<_>>(),
            );
            drop(rows);
            let (tail, leak) = (
                peak(&kernels, tail_range(fft_len)),
                peak(&kernels, leak_range(fft_len)),
            );
            if leak > tol * wmax && leak > tail {
                return Ok(Err(leak / wmax));
            }
            let tail_ratio = ratio(tail, leak);
            let enough = window_enough(tail_ratio, tol, fft_len, n);
            if !enough && fft_len < opts.max_fft_len {
                fft_len *= 2;
                continue;
            }
            if !enough {
                return Err(NumericalError::CheckFailed {
                    what: "periodic-track kernels",
                    detail: format!(
                        "the kernels have not decayed within {} s (tail {tail_ratio:e} of the peak): the track damping is too light for this model",
                        fft_len as f64 * dt
                    ),
                }
                .into());
            }
            let used = n.min(kept_len(fft_len));
            // the mass |w^0| of g_0 (with its analytic start) that the
            // dropped tails of g_p are measured against
            let mass0: f64 = analytic
                .iter()
                .zip(&kernels[0][..used])
                .map(|(a, b)| (a + b.re).abs())
                .sum();
            let tail_limit = HARMONIC_TAIL_TOLERANCE * mass0;
            let mut upper = Vec::with_capacity(m + 1);
            let mut supports = Vec::with_capacity(m + 1);
            for (p, k) in kernels.iter_mut().enumerate() {
                // g_0 whole (over the weights kept); g_p, p >= 1,
                // without the longest tail whose summed |w^p| is at most the
                // tail tolerance of the summed |w^0|: the higher harmonics
                // ring out much earlier than g_0
                let keep = if p == 0 {
                    used
                } else {
                    let mut tail = 0.0;
                    let mut keep = used;
                    while keep > 0 {
                        tail += k[keep - 1].norm();
                        if tail > tail_limit {
                            break;
                        }
                        keep -= 1;
                    }
                    keep
                };
                supports.push(keep);
                let w: Vec<Complex64> = if p == 0 {
                    // g_0 is real (its imaginary part is rounding), with
                    // the analytic start over all n steps
                    let mut w = vec![Complex64::new(0.0, 0.0); n];
                    w[..keep].copy_from_slice(&k[..keep]);
                    for (wi, a) in w.iter_mut().zip(&analytic) {
                        *wi = Complex64::new(wi.re + a, 0.0);
                    }
                    w
                } else {
                    // stored up to its support only
                    k[..keep].to_vec()
                };
                upper.push(w);
            }
            let weights = upper;
            return Ok(Ok(PeriodicGreen {
                dt,
                v,
                m,
                omega_l,
                weights,
                quasi_static,
                supports,
                exact_table: tables.as_ref().map(|(lo, _)| (*lo).clone()),
                diagnostics: PeriodicDiagnostics {
                    window_s: fft_len as f64 * dt,
                    tail_ratio,
                    aliases: opts.aliases,
                    harmonic_evaluations: evals,
                    interpolation_error: worst_interp,
                    table_error: tables.as_ref().map_or(0.0, |(lo, hi)| {
                        lo.max_checked_error().max(hi.max_checked_error())
                    }),
                },
            }));
        }
    }

    /// Time step, s.
    pub fn time_step(&self) -> f64 {
        self.dt
    }

    /// Velocity, m/s.
    pub fn velocity(&self) -> f64 {
        self.v
    }

    /// The harmonic count `M`.
    pub fn harmonics(&self) -> usize {
        self.m
    }

    /// The checked table of the harmonics `alpha_p(Omega, V)`, `|p| <= M`
    /// (m/N), over the exact band `[0, max(exact_up_to_hz, 2 f_pp)]` that
    /// the kernels' spectra were sampled from
    /// ([`HarmonicsEvaluation::Table`]); `None` if the kernels were sampled
    /// otherwise.
    pub fn harmonics_table(&self) -> Option<&HarmonicsTable> {
        self.exact_table.as_ref()
    }

    /// Support-passing angular frequency `Omega_L = 2 pi V / L`, rad/s.
    pub fn support_passing_rad_s(&self) -> f64 {
        self.omega_l
    }

    /// The weights of `g_p` (`p` in `-M..=M`), m/N, up to the kernel's
    /// [`support`](Self::support): `g_0` over all the steps, `g_p`,
    /// `p != 0`, over its support (the weights beyond are zero). `g_{-p} =
    /// conj(g_p)` is formed on request (only `p >= 0` is stored).
    pub fn weights(&self, p: i64) -> Cow<'_, [Complex64]> {
        let w = &self.weights[p.unsigned_abs() as usize];
        if p >= 0 {
            Cow::Borrowed(w)
        } else {
            Cow::Owned(w.iter().map(|z| z.conj()).collect())
        }
    }

    /// The weights of `g_p` (`p` in `-M..=M`) vanish from this index on
    /// (steps): `g_0` is kept over the first three quarters of the FFT
    /// period, each
    /// `g_p`, `p != 0`, without the longest tail whose summed `|w^p_k|` is
    /// at most [`HARMONIC_TAIL_TOLERANCE`] of the summed `|w^0_k|`.
    pub fn support(&self, p: i64) -> usize {
        self.supports[p.unsigned_abs() as usize]
    }

    /// `alpha_p(0, V)`, m/N, index `p + M`: the quasi-static periodic
    /// deflection under a constant unit load is `sum_p alpha_p(0, V) e^{i p Omega_L t}`.
    pub fn quasi_static(&self) -> &[Complex64] {
        &self.quasi_static
    }

    /// The quasi-static rail deflection under the constant load `q0` (N) at
    /// `t` (s), without its mean `q0 alpha_0(0, V)`, m.
    pub fn quasi_static_variation(&self, q0: f64, t: f64) -> f64 {
        // e^{i p Omega_L t} as powers of e^{i Omega_L t} (rounding grows
        // like p ulp, far below the 1e-6 of the kernels)
        let z = Complex64::from_polar(1.0, self.omega_l * t);
        let mut e = z;
        let mut s = 0.0;
        for a in &self.quasi_static[self.m + 1..] {
            s += 2.0 * (a * e).re;
            e *= z;
        }
        q0 * s
    }

    /// Diagnostics of the computation.
    pub fn diagnostics(&self) -> PeriodicDiagnostics {
        self.diagnostics
    }
}

/// The default accuracy of the harmonic truncation: the harmonics beyond
/// `M` must sum to at most this fraction of `|alpha_0|` at the probe
/// frequencies of [`truncation_tails`] (the rail displacement at the
/// contact that the truncation leaves out, relative to the whole). With
/// it `slab-discrete` keeps `M = 2` (its Euler-Bernoulli harmonics fall
/// like `p^-4`; `Q_max` at 84 m/s, 30 um / 80 mm moves by 4e-5 relative
/// from `M = 2` to 16, by 8e-6 from 8 to 16) and `ballasted-discrete`
/// `M = 16` (the Timoshenko rail's fall like `p^-2`: the shear compliance
/// between load and support varies like `|x|` across a support).
pub const DEFAULT_TRACK_HARMONICS_ACCURACY: f64 = 1e-2;

/// Largest `M` the automatic choice takes.
pub const MAX_AUTO_HARMONICS: usize = 32;

/// Harmonics evaluated by the probe of [`truncation_tails`] (the tail
/// beyond it is not counted: it is below the probe's last terms).
pub const TRUNCATION_PROBE: usize = 48;

/// `tails[M]`, `M = 0..=TRUNCATION_PROBE`: the largest over the probe
/// frequencies (0, the pinned-pinned frequency and twice it) of
/// `sum_{M < |p| <= TRUNCATION_PROBE} |alpha_p(Omega, V)| / |alpha_0(Omega, V)|`.
///
/// # Errors
/// As [`PeriodicTrack::receptance_harmonics`].
pub fn truncation_tails(pt: &dyn PeriodicTrack, v: f64) -> Result<Vec<f64>, Error> {
    let f_pp = pt.pinned_pinned_frequency_hz();
    let probes = [0.0, TWO_PI * f_pp, 2.0 * TWO_PI * f_pp];
    let all = evaluate_all(
        pt,
        &probes,
        v,
        TRUNCATION_PROBE,
        HarmonicsEvaluation::PerFrequency,
    )?;
    let mut tails = vec![0.0f64; TRUNCATION_PROBE + 1];
    for a in &all {
        let a0 = a[TRUNCATION_PROBE].norm();
        let mut tail = 0.0;
        for mm in (0..=TRUNCATION_PROBE).rev() {
            tails[mm] = tails[mm].max(tail / a0);
            if mm > 0 {
                tail += a[TRUNCATION_PROBE + mm].norm() + a[TRUNCATION_PROBE - mm].norm();
            }
        }
    }
    Ok(tails)
}
