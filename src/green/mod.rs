//! Green's functions of the wheel and of the rail at the moving contact,
//! and their convolution weights for a force that is piecewise linear
//! between time steps (docs/model.md §5).
//!
//! With the force `q(t) = sum_j q_j L(t/dt - j)` (`L` the unit hat of
//! half-width `dt`), the displacement at step `n` is `sum_j w_{n-j} q_j` with
//! the exact weights
//!
//! `w_m = int g(s) L(s/dt - m) ds = (1/2pi) int alpha(W) dt S(W) e^{i W m dt} dW`,
//! `S(W) = sinc^2(W dt / 2)`,
//!
//! (`w_0` uses the half hat `[0, dt]` because `g = 0` before the impulse).
//!
//! - **Wheel** ([`wheel_weights`]): closed form per mode — the modal Green's
//!   function `2 phi^2 e^{-zeta w t} sin(w_d t) / w_d` and the rigid
//!   translation `2 t / M_ws` integrate exactly against the hat.
//! - **Rail** ([`TrackGreen`]): `alpha_r = alpha_A + alpha_B`, where
//!   `alpha_A(W) = sqrt(2) / (4 EI^(1/4) m^(3/4)) (i W + gamma)^(-3/2)` is the
//!   free-rail receptance at the shifted frequency `W - i gamma`, whose Green's
//!   function `g_A(t) = e^{-gamma t} sqrt(t) / (sqrt(2 pi) (EI m^3)^(1/4))`
//!   carries the `sqrt(t)` start of `g_r` exactly (the tail treated
//!   analytically); `gamma = c_1 / (2 m_1)` also cancels the pad-damping term
//!   of the high-frequency expansion, so `alpha_B = alpha_r - alpha_A` falls
//!   like `W^(-5/2)`. The weights of `g_A` are integrated in the time domain
//!   (Gauss-Legendre, `s = dt u^2` on the first step); those of `g_B` come
//!   from one inverse real FFT of `sum_p alpha_B(W_p) S(W_p)` (the aliases
//!   `W_p = W + 2 pi p / dt` folded in), with `alpha_B` evaluated exactly on
//!   the uniform frequency grid up to [`GreenOptions::exact_up_to_hz`] and
//!   interpolated above it from exact values on a geometric grid (it is a
//!   smooth power law there). The weights are kept over the first three
//!   quarters of the FFT period, which grows until the kernel has decayed
//!   in the last eighth of them (the first period sized by the track's
//!   slowest free decay, [`Track::free_decay_rate_per_s`]); the aliases
//!   folded grow until the ringing their truncation leaves before `t = 0`
//!   (the period's last quarter) is as small ([`GreenOptions::aliases`]).

pub mod periodic;
mod spectrum;
mod wheel;

use std::sync::Arc;

use num_complex::Complex64;

use crate::convolution::real_fft_inverse_after;
use crate::error::{Error, NumericalError};
use crate::track::{ShortTimeStart, Track};
use crate::wheelset::WheelsetModes;

pub use periodic::{PeriodicDiagnostics, PeriodicGreen};
use rayon::prelude::*;
use spectrum::{
    decay_window_len, exact_band, kept_len, leak_range, next_aliases, run_window_cap, strided,
    tail_range, window_enough, GeoGrid, ALIAS_NODES, ALIAS_STRIDE, BAND_BLOCK, MAIN_NODE_SPACING,
};
pub use spectrum::{BAND_NODE_REACH, BAND_TOLERANCE};
pub use wheel::{wheel_response, wheel_weights};

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

/// `(sin(x)/x)^2`, accurate near 0: the spectrum of the unit hat function
/// of half-width `dt` is `dt sinc2(omega dt / 2)`.
///
/// ```
/// assert_eq!(wheelrail::green::sinc2(0.0), 1.0);
/// assert!(wheelrail::green::sinc2(std::f64::consts::PI).abs() < 1e-30);
/// ```
#[inline]
pub fn sinc2(x: f64) -> f64 {
    if x.abs() < 1e-4 {
        1.0 - x * x / 3.0
    } else {
        let s = x.sin() / x;
        s * s
    }
}

/// The FFT length to try after `len` failed the tail check: the decay of
/// the kernel part `out` from its largest value over `[L/4, L/2)` to its
/// largest over `[L/2, 3L/4)` (`L = len`), read as an exponential decay
/// (the latest one seen: the track kernel's decay slows with time),
/// predicts the smallest `len 2^j` whose tail (from `5/8` of it, see
/// `spectrum::tail_range`) falls below the tail tolerance relative to
/// `wmax`; at least twice `len`, at most the length
/// whose first half holds twice the run's `n` steps (enough by itself) and
/// [`GreenOptions::max_fft_len`]. A prediction that falls short is caught by
/// the check on the next length: this only skips lengths that would fail.
fn next_fft_len(out: &[f64], wmax: f64, len: usize, n: usize, opts: &GreenOptions) -> usize {
    let peak = |r: std::ops::Range<usize>| out[r].iter().map(|x| x.abs()).fold(0.0, f64::max);
    let (m_b, tail) = (peak(len / 4..len / 2), peak(len / 2..kept_len(len)));
    let cap = run_window_cap(n, opts.max_fft_len).max(2 * len);
    let mut next = 2 * len;
    if tail > 0.0 && m_b > tail && wmax > 0.0 {
        // |g(t)| ~ tail rho^((t - L/2) / (L/4)); the tail of length L'
        // starts at 5 L' / 8
        let rho = tail / m_b;
        while next < cap {
            let quarters = (tail_range(next).start - len / 2) as f64 / (len / 4) as f64;
            if tail * rho.powf(quarters) <= opts.tail_tolerance * wmax {
                break;
            }
            next *= 2;
        }
    }
    next.min(cap)
}

/// Settings of the track Green's function computation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GreenOptions {
    /// `alpha_r` is evaluated exactly on the FFT grid up to this frequency
    /// (Hz) or four times the highest cut-on frequency of the track, whichever
    /// is higher; above it from the geometric-grid interpolant.
    pub exact_up_to_hz: f64,
    /// Points per octave of the geometric grid above `exact_up_to_hz`.
    pub points_per_octave: usize,
    /// Aliases `p = 1..=aliases` (each sign) folded into the spectrum at
    /// first; more (doubled, then as many as the decay of the leak
    /// predicts), up to `max_aliases`, while what the truncation of the
    /// series leaves before `t = 0` exceeds `tail_tolerance` of the peak
    /// (a remainder `alpha_B` that falls slowly, e.g. a Timoshenko rail
    /// with Kelvin-Voigt damping, whose remainder falls like `W^-2`).
    pub aliases: usize,
    /// Most aliases folded (`aliases` fixes the folding).
    pub max_aliases: usize,
    /// Initial FFT period, s (at least; see `decay_window`).
    pub initial_window_s: f64,
    /// Start instead from the longest FFT period (a power of two of steps)
    /// whose tail begins before the track's slowest free vibration
    /// ([`Track::free_decay_rate_per_s`]) has decayed to `tail_tolerance`,
    /// if that is longer: a first window that usually passes the tail
    /// check, instead of a trial that only measures the decay (the check
    /// still decides).
    pub decay_window: bool,
    /// The kernel's largest value in the last eighth of the weights kept
    /// (`[5 T / 8, 3 T / 4)` of the FFT period `T`) and in the period's
    /// last quarter (the leak before `t = 0`) must be below this fraction
    /// of its largest value.
    pub tail_tolerance: f64,
    /// Largest FFT size.
    pub max_fft_len: usize,
    /// Also compute the point values `g_r(t_m)` (for plots and checks; one
    /// more spectrum and FFT).
    pub point_values: bool,
}

impl Default for GreenOptions {
    fn default() -> Self {
        GreenOptions {
            exact_up_to_hz: 3000.0,
            points_per_octave: 32,
            aliases: 1,
            max_aliases: 64,
            initial_window_s: 0.125,
            decay_window: true,
            tail_tolerance: 1e-8,
            max_fft_len: 1 << 23,
            point_values: false,
        }
    }
}

/// Diagnostics of a track Green's function computation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GreenDiagnostics {
    /// FFT period finally used, s.
    pub window_s: f64,
    /// Largest |w| over the tail and the leak (`[5 T / 8, T)` of the period
    /// `T`) relative to max |w|.
    pub tail_ratio: f64,
    /// Aliases `p = 1..=aliases` folded into the spectrum.
    pub aliases: usize,
    /// Exact evaluations of `alpha_r`.
    pub receptance_evaluations: usize,
    /// Decay rate `gamma` of the analytic part, 1/s.
    pub gamma_per_s: f64,
    /// Worst relative error of the high-frequency interpolant of `alpha_r`
    /// at its check points.
    pub interpolation_error: f64,
}

/// The track Green's function at the moving contact for one velocity and
/// time step: convolution weights (m/N) ready for the march.
#[derive(Debug, Clone)]
pub struct TrackGreen {
    dt: f64,
    v: f64,
    weights: Vec<f64>,
    /// `g_B` point values at `t_m` (m/(N s)) on the same grid.
    gb_points: Vec<f64>,
    start: Arc<dyn ShortTimeStart>,
    diagnostics: GreenDiagnostics,
}

/// Bins of the kernel's spectrum per parallel task (a few tens of
/// microseconds of work each).
const SPECTRUM_CHUNK: usize = 4096;

/// The interpolant of `alpha_r` above the exact band must reproduce exact
/// values between its nodes to this (relative); measured ~1e-9 on the
/// default track with 32 points per octave.
pub const INTERPOLATION_TOLERANCE: f64 = 1e-6;

impl TrackGreen {
    /// Computes the weights `w_0 .. w_{n-1}` of `g_r(t; V)` for the step `dt`.
    ///
    /// # Errors
    /// [`Error::Parameter`] for `V >= V_cr`; [`Error::Numerical`] if a
    /// receptance evaluation fails, the high-frequency interpolant misses
    /// its check, or the kernel does not decay within
    /// [`GreenOptions::max_fft_len`] steps.
    pub fn new(
        track: &dyn Track,
        v: f64,
        dt: f64,
        n: usize,
        opts: &GreenOptions,
    ) -> Result<Self, Error> {
        let start = track.short_time_start();
        let mut fft_len = ((opts.initial_window_s / dt).ceil() as usize)
            .next_power_of_two()
            .max(4096);
        if let Some(rate) = track.free_decay_rate_per_s().filter(|_| opts.decay_window) {
            // no longer than the run can use, as for the later lengths
            let len = decay_window_len(rate, opts.tail_tolerance, dt);
            fft_len = fft_len.max(len.min(run_window_cap(n, opts.max_fft_len)));
        }
        // The analytic part's weights depend on no receptance value: on a
        // thread of their own while this one evaluates the receptance (the
        // same weights as in sequence; each window's inverse FFT is planned
        // beside its exact band).
        std::thread::scope(|s| {
            let early_start = start.clone();
            let early = s.spawn(move || early_start.weights(dt, n));
            let mut early = Some(early);
            Self::compute(track, v, dt, n, opts, &start, fft_len, || {
                early
                    .take()
                    .map(|h| h.join().unwrap_or_else(|p| std::panic::resume_unwind(p)))
            })
        })
    }

    /// The body of [`Self::new`]: `analytic()` gives the analytic part's
    /// weights (called once, when they are first needed), `fft_len` is the
    /// first window's FFT length.
    #[allow(clippy::too_many_arguments)]
    fn compute(
        track: &dyn Track,
        v: f64,
        dt: f64,
        n: usize,
        opts: &GreenOptions,
        start: &Arc<dyn ShortTimeStart>,
        mut fft_len: usize,
        mut analytic: impl FnMut() -> Option<Vec<f64>>,
    ) -> Result<Self, Error> {
        let alpha_a = |w: f64| start.receptance(w);
        // analytic part, time domain (filled in before its first use)
        let mut weights: Vec<f64> = Vec::new();

        let mut rx = track.moving_receptance(v)?;
        let nyquist = std::f64::consts::PI / dt;
        let mut evals = 0usize;
        // geometric grid of y = alpha_B (gamma + i w)^(5/2) above the exact
        // band, up to the highest alias folded in
        let w_u = (TWO_PI * opts.exact_up_to_hz.max(4.0 * track.highest_cut_on_hz())).min(nyquist);
        let w_top = |aliases: usize| nyquist * (2 * aliases + 1) as f64 * 1.01;
        let mut aliases = opts.aliases;
        let mut geo = GeoGrid::new(w_u, opts.points_per_octave);
        let mut extend_geo = |geo: &mut GeoGrid, aliases: usize| -> Result<usize, Error> {
            let n = geo.extend(w_top(aliases), start.as_ref(), &mut |w| rx.evaluate(w))?;
            if !(geo.worst <= INTERPOLATION_TOLERANCE) {
                return Err(NumericalError::CheckFailed {
                    what: "track Green's function (high-frequency interpolant)",
                    detail: format!(
                        "relative error {:e} > {INTERPOLATION_TOLERANCE:e}",
                        geo.worst
                    ),
                }
                .into());
            }
            Ok(n)
        };
        evals += extend_geo(&mut geo, aliases)?;

        // alpha_B on the uniform grid k dw, k dw <= w_u (exact or from the
        // checked interpolant of the band), and the exact values so far,
        // kept across doublings
        let mut exact: Vec<Complex64>;
        let mut known: Vec<Option<Complex64>> = Vec::new();
        let period_w = TWO_PI / dt;
        // the FFT lengths planned so far (a plan depends on the sequence)
        let mut planned: Vec<usize> = Vec::new();
        // the leak of the last folding (more aliases must reduce it)
        let mut last_leak: Option<(usize, f64)> = None;
        let mut folding_done = false;
        'window: loop {
            planned.push(fft_len);
            let dw = TWO_PI / (fft_len as f64 * dt);
            let half = fft_len / 2;
            let k_u = ((w_u / dw).floor() as usize).min(half);
            // refine the exact grid: the old grid's entries are every
            // `refine`-th of the new one (the length grows by a power of two)
            let refine = planned
                .iter()
                .rev()
                .nth(1)
                .map_or(1, |&prev| fft_len / prev);
            // the exact values of the coarser grid (every `refine`-th bin)
            let mut fresh = vec![None; k_u + 1 + BAND_NODE_REACH];
            for (k, a) in fresh.iter_mut().enumerate() {
                if refine > 1 && k % refine == 0 {
                    *a = known.get(k / refine).copied().flatten();
                }
            }
            let reference = |k: usize, ab: Complex64| (ab + alpha_a(k as f64 * dw)).norm();
            // the band in two parts at a fixed block (the same split on any
            // number of threads), each with its own evaluator, on two cores:
            // the lowest quarter, mostly evaluated at every bin, and the rest
            let half_band = |lo: usize, hi: usize, mut known: Vec<Option<Complex64>>| {
                let mut rx = track.moving_receptance(v)?;
                let mut n = 0usize;
                let mut eval = |k: usize| -> Result<Complex64, Error> {
                    let w = k as f64 * dw;
                    n += 1;
                    Ok(rx.evaluate(w)? - alpha_a(w))
                };
                let vals = exact_band(lo, hi, &mut known, &mut eval, &reference)?;
                Ok::<_, Error>((vals, known, n))
            };
            let split = (k_u / BAND_BLOCK).div_ceil(4) * BAND_BLOCK;
            if split == 0 {
                let (vals, k, n) = half_band(0, k_u, fresh)?;
                (exact, known) = (vals, k);
                evals += n;
            } else {
                // the upper part on a thread of its own, the lower one here,
                // and the inverse FFT of this length planned (the
                // process-wide cache) on a third
                let (lower, upper) = std::thread::scope(|s| {
                    let planner = s.spawn(|| {
                        real_fft_inverse_after(&planned);
                    });
                    let upper = s.spawn(|| half_band(split, k_u, fresh.clone()));
                    let lower = half_band(0, split - 1, fresh.clone());
                    planner
                        .join()
                        .unwrap_or_else(|p| std::panic::resume_unwind(p));
                    let upper = upper
                        .join()
                        .unwrap_or_else(|p| std::panic::resume_unwind(p));
                    (lower, upper)
                });
                let ((mut vals, k_low, n_low), (vals_up, k_up, n_up)) = (lower?, upper?);
                vals.extend(vals_up);
                exact = vals;
                // each half's own values on its side of the split
                known = k_low
                    .iter()
                    .zip(&k_up)
                    .enumerate()
                    .map(|(k, (a, b))| if k < split { a.or(*b) } else { b.or(*a) })
                    .collect();
                evals += n_low + n_up;
            }
            loop {
                let ab_at = |w: f64| -> Complex64 {
                    let aw = w.abs();
                    let k = (aw / dw).round() as usize;
                    let val = if k <= k_u && (aw - k as f64 * dw).abs() <= 1e-9 * dw {
                        exact[k]
                    } else {
                        geo.interp(aw, start.as_ref())
                    };
                    if w < 0.0 {
                        val.conj()
                    } else {
                        val
                    }
                };
                // The spectrum at bin k (W = k dw, x = W dt / 2) is
                // sum_p alpha_B(W_p) S(W_p) with S(W_p) = sin^2(x) / (x + p pi)^2
                // (with the hat; 1 without): the alias terms p != 0 sit at
                // |W_p| >= pi / dt where alpha_B is a smooth power law, so their
                // sum A(k) (the sin^2 factored out) is interpolated from every
                // ALIAS_STRIDE-th bin; so is the main term above the exact band
                // (nodes MAIN_NODE_SPACING W apart); both interpolants are
                // checked.
                let scale = |w: f64, with_hat: bool| {
                    if with_hat {
                        let x = 0.5 * w * dt;
                        1.0 / (x * x)
                    } else {
                        1.0
                    }
                };
                let alias_sum = |k: usize, with_hat: bool| -> Complex64 {
                    let w0 = k as f64 * dw;
                    let mut sum = Complex64::new(0.0, 0.0);
                    for p in 1..=aliases {
                        for sgn in [-1.0, 1.0] {
                            let w = w0 + sgn * p as f64 * period_w;
                            sum += ab_at(w) * scale(w, with_hat);
                        }
                    }
                    sum
                };
                let main_term = |k: usize, with_hat: bool| -> Complex64 {
                    let w0 = k as f64 * dw;
                    ab_at(w0) * scale(w0, with_hat)
                };
                let spectrum = |with_hat: bool| -> Vec<Complex64> {
                    let k_s = (k_u + 1).min(half + 1);
                    let alias_stride = (half / ALIAS_NODES).max(ALIAS_STRIDE);
                    let alias_part = || {
                        strided(0, half, alias_stride, &|k| alias_sum(k, with_hat))
                            .unwrap_or_else(|| (0..=half).map(|k| alias_sum(k, with_hat)).collect())
                    };
                    // the main term octave by octave, the stride growing with
                    // the frequency (its relative variation per bin falls)
                    let main_part = || {
                        let mut main = Vec::with_capacity((half + 1).saturating_sub(k_s));
                        let mut k0 = k_s;
                        while k0 <= half {
                            let mut k1 = (2 * k0 - 1).min(half);
                            if half - k1 < k0 {
                                k1 = half; // a short last octave joins this one
                            }
                            let stride = (MAIN_NODE_SPACING * k0 as f64) as usize;
                            let nodes = (stride > 1)
                                .then(|| strided(k0, k1, stride, &|k| main_term(k, with_hat)))
                                .flatten();
                            match nodes {
                                Some(v) => main.extend(v),
                                None => main.extend((k0..=k1).map(|k| main_term(k, with_hat))),
                            }
                            k0 = k1 + 1;
                        }
                        main
                    };
                    // the two terms and the bins of the spectrum in parallel
                    // (independent values: the same on any number of threads)
                    let (alias, main) = rayon::join(alias_part, main_part);
                    let mut spec = vec![Complex64::new(0.0, 0.0); half + 1];
                    let bin = |k: usize, sk: &mut Complex64| {
                        let w0 = k as f64 * dw;
                        let sin2 = if with_hat {
                            let sn = (0.5 * w0 * dt).sin();
                            sn * sn
                        } else {
                            1.0
                        };
                        *sk = if k < k_s {
                            let hat = if with_hat { sinc2(0.5 * w0 * dt) } else { 1.0 };
                            exact[k] * hat + alias[k] * sin2
                        } else {
                            (main[k - k_s] + alias[k]) * sin2
                        };
                    };
                    spec.par_chunks_mut(SPECTRUM_CHUNK)
                        .enumerate()
                        .for_each(|(c, chunk)| {
                            for (i, sk) in chunk.iter_mut().enumerate() {
                                bin(c * SPECTRUM_CHUNK + i, sk);
                            }
                        });
                    spec[0].im = 0.0;
                    spec[half].im = 0.0;
                    spec
                };
                let inverse = |mut spec: Vec<Complex64>| -> Result<Vec<f64>, NumericalError> {
                    let inv = real_fft_inverse_after(&planned);
                    let mut out = vec![0.0; fft_len];
                    inv.process(&mut spec, &mut out)
                        .map_err(|e| NumericalError::CheckFailed {
                            what: "track Green's function FFT",
                            detail: format!("{e}"),
                        })?;
                    // w_B,m = (1/M) sum_k W_k e^{2 pi i k m / M}
                    let scale = 1.0 / fft_len as f64;
                    out.iter_mut().for_each(|x| *x *= scale);
                    Ok(out)
                };
                let out_s = inverse(spectrum(true))?;
                if let Some(w) = analytic() {
                    weights = w;
                }
                let wmax = weights
                    .iter()
                    .zip(&out_s)
                    .map(|(a, b)| (a + b).abs())
                    .fold(0.0, f64::max);
                // the last eighth of the kept weights holds the kernel's
                // tail, the period's last quarter (the times just before 0)
                // what truncating the alias series leaves
                let peak = |r: std::ops::Range<usize>| {
                    out_s[r].iter().map(|x| x.abs()).fold(0.0, f64::max)
                };
                let (tail, leak) = (peak(tail_range(fft_len)), peak(leak_range(fft_len)));
                let tail_ratio = if wmax > 0.0 {
                    tail.max(leak) / wmax
                } else {
                    0.0
                };
                let leak_ratio = if wmax > 0.0 { leak / wmax } else { 0.0 };
                if !folding_done
                    && leak_ratio > opts.tail_tolerance
                    && leak > tail
                    && aliases < opts.max_aliases
                {
                    match next_aliases(aliases, leak_ratio, last_leak, opts.tail_tolerance) {
                        Some(next) => {
                            last_leak = Some((aliases, leak_ratio));
                            aliases = next.min(opts.max_aliases);
                            evals += extend_geo(&mut geo, aliases)?;
                            continue;
                        }
                        // the folding does not reach the leak: the window decides
                        None => folding_done = true,
                    }
                }
                let enough = window_enough(tail_ratio, opts.tail_tolerance, fft_len, n);
                if !enough && fft_len < opts.max_fft_len {
                    fft_len = next_fft_len(&out_s, wmax, fft_len, n, opts);
                    continue 'window;
                }
                if !enough {
                    return Err(NumericalError::CheckFailed {
                        what: "track Green's function",
                        detail: format!(
                            "the kernel has not decayed within {} s (tail {tail_ratio:e} of its peak): the track damping is too light for this model",
                            fft_len as f64 * dt
                        ),
                    }
                    .into());
                }
                let used = n.min(kept_len(fft_len));
                for (wm, b) in weights.iter_mut().zip(&out_s).take(used) {
                    *wm += b;
                }
                // point values of g_B (no hat): g_B(t_m) = w / dt
                let gb_points = if opts.point_values {
                    let out_p = inverse(spectrum(false))?;
                    out_p[..used].iter().map(|x| x / dt).collect()
                } else {
                    Vec::new()
                };
                return Ok(TrackGreen {
                    dt,
                    v,
                    weights,
                    gb_points,
                    start: start.clone(),
                    diagnostics: GreenDiagnostics {
                        window_s: fft_len as f64 * dt,
                        tail_ratio,
                        receptance_evaluations: evals,
                        gamma_per_s: start.decay_rate(),
                        interpolation_error: geo.worst,
                        aliases,
                    },
                });
            }
        }
    }

    /// The weights `w_0 .. w_{n-1}`, m/N.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// The weights `w_0 .. w_{n-1}` (m/N), without a copy.
    pub fn into_weights(self) -> Vec<f64> {
        self.weights
    }

    /// Time step, s.
    pub fn time_step(&self) -> f64 {
        self.dt
    }

    /// Velocity, m/s.
    pub fn velocity(&self) -> f64 {
        self.v
    }

    /// `g_r(t_m; V)` at the grid points `t_m = m dt` (m/(N s)), from the
    /// analytic part and the FFT of `alpha_B` (no hat smoothing), for
    /// plots and checks; empty unless [`GreenOptions::point_values`] was set.
    pub fn point_values(&self) -> Vec<f64> {
        self.gb_points
            .iter()
            .enumerate()
            .map(|(m, gb)| {
                let t = m as f64 * self.dt;
                self.start.green(t) + gb
            })
            .collect()
    }

    /// The analytic part `g_A(t)`, m/(N s).
    pub fn analytic_part(&self, t: f64) -> f64 {
        self.start.green(t)
    }

    /// Diagnostics of the computation.
    pub fn diagnostics(&self) -> GreenDiagnostics {
        self.diagnostics
    }
}

/// The convolution kernels of one run: wheel and rail weights and their
/// sum (the combined kernel of the march). Shared read-only between runs.
#[derive(Debug, Clone)]
pub struct Kernels {
    /// Time step, s.
    pub dt: f64,
    /// Wheel weights, m/N.
    pub wheel: Arc<Vec<f64>>,
    /// Rail weights, m/N.
    pub rail: Arc<Vec<f64>>,
    /// `wheel + rail`, m/N.
    pub combined: Arc<Vec<f64>>,
    /// Diagnostics of the rail kernel.
    pub rail_diagnostics: GreenDiagnostics,
}

impl Kernels {
    /// Builds both kernels for `n` steps of `dt` at velocity `v`.
    ///
    /// # Errors
    /// As [`TrackGreen::new`].
    pub fn new(
        modes: &WheelsetModes,
        track: &dyn Track,
        v: f64,
        dt: f64,
        n: usize,
        opts: &GreenOptions,
    ) -> Result<Self, Error> {
        let wheel = wheel_weights(modes, dt, n);
        let tg = TrackGreen::new(track, v, dt, n, opts)?;
        let rail_diagnostics = tg.diagnostics();
        let rail = tg.weights;
        let combined: Vec<f64> = wheel.iter().zip(&rail).map(|(a, b)| a + b).collect();
        Ok(Kernels {
            dt,
            wheel: Arc::new(wheel),
            rail: Arc::new(rail),
            combined: Arc::new(combined),
            rail_diagnostics,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The exact band from its checked interpolant: within
    /// [`BAND_TOLERANCE`] of the function at every bin, every bin of the
    /// blocks with a sharp peak evaluated, and far fewer evaluations than
    /// bins where the function is smooth.
    #[test]
    fn exact_band_is_within_its_tolerance() {
        let k_u = 3000;
        // a smooth power law, and a peak 2 bins wide at bin 1500
        let f = |k: usize| {
            let x = k as f64;
            let smooth = Complex64::new(1.0, 0.0) / Complex64::new(1.0, x / 1000.0).powf(1.5);
            smooth + Complex64::new(0.0, 1e-3) / Complex64::new(1.0, (x - 1500.0) / 2.0)
        };
        let mut known = vec![None; k_u + 1 + BAND_NODE_REACH];
        let mut evals = 0;
        let mut eval = |k: usize| -> Result<Complex64, Error> {
            evals += 1;
            Ok(f(k))
        };
        let reference = |_k: usize, a: Complex64| a.norm();
        let band = exact_band(0, k_u, &mut known, &mut eval, &reference).unwrap();
        assert_eq!(band.len(), k_u + 1);
        for (k, a) in band.iter().enumerate() {
            let e = f(k);
            assert!(
                (a - e).norm() <= BAND_TOLERANCE * e.norm(),
                "bin {k}: {a} vs {e}"
            );
        }
        // the first block and the block of the peak at every bin
        for k in (0..BAND_BLOCK).chain(1408..1536) {
            assert!(known[k].is_some(), "bin {k} not evaluated");
        }
        assert!(
            10 * evals < 6 * (k_u + 1),
            "{evals} evaluations for {} bins",
            k_u + 1
        );
    }
}
