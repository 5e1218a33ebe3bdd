//! The sampled track spectrum of [`super::TrackGreen`]: the strided
//! interpolant of the alias terms and the exact band's checked block
//! interpolant (fewer exact receptance evaluations, each block within
//! [`BAND_TOLERANCE`] of `|alpha_r|`).

use num_complex::Complex64;

use crate::error::Error;
use crate::track::ShortTimeStart;

/// Fewest bins between the nodes of the interpolant of the alias terms of
/// the track spectrum (see [`TrackGreen::new`]).
pub(super) const ALIAS_STRIDE: usize = 16;
/// Nodes of the alias interpolant over the spectrum: the alias terms vary on
/// the scale of `pi / dt`, i.e. of the whole spectrum, so the stride is
/// `half / ALIAS_NODES` (at least [`ALIAS_STRIDE`]); the cubic's error is
/// then about `(1 / ALIAS_NODES)^4`, far below [`STRIDE_TOLERANCE`].
pub(super) const ALIAS_NODES: usize = 2048;
/// Spacing of the nodes of the interpolant of the main term above the
/// exact band, relative to the frequency (a power law varying on the scale
/// of its frequency): the stride of an octave from bin `k0` is
/// `floor(MAIN_NODE_SPACING k0)` bins (every bin below 2), so it doubles
/// with each octave and the cubic's relative error is the same on any
/// grid: at most 3.1e-10 at the checks on the reference case (about
/// `85 r^4` for the spacing `r`: the main term is the geometric grid's
/// piecewise cubic, not a bare power law; 1.6e-9 at `r = 2e-3`), a third
/// of [`STRIDE_TOLERANCE`]. (A fixed stride of 4 bins missed the check on
/// the coarser grid of a first window, 4 Hz bins at 3 kHz, and then every
/// bin was evaluated.)
pub(super) const MAIN_NODE_SPACING: f64 = 1.4e-3;
/// A strided interpolant must reproduce its function at the check bins to
/// this (relative), else every bin is evaluated: well below the error of
/// the high-frequency interpolant it samples ([`INTERPOLATION_TOLERANCE`],
/// measured ~1e-9), so the stride adds no error of its own (the cubic's
/// error is about `5 (stride dw / W)^4`, see [`MAIN_NODE_SPACING`]).
pub(super) const STRIDE_TOLERANCE: f64 = 1e-9;
/// Check bins of a strided interpolant (spread over its range).
pub(super) const STRIDE_CHECKS: usize = 24;

/// `f(k)` for `k = k0 ..= k1`, from `f` at every `stride`-th bin from `k0`
/// (two nodes past `k1`) and cubics in between (the first interval from the
/// first four nodes); `None` if the interpolant misses [`STRIDE_TOLERANCE`]
/// at a check bin half way between nodes, or the range is too short to gain.
pub(super) fn strided(
    k0: usize,
    k1: usize,
    stride: usize,
    f: &dyn Fn(usize) -> Complex64,
) -> Option<Vec<Complex64>> {
    let intervals = (k1 - k0) / stride + 1;
    if intervals < 4 * STRIDE_CHECKS {
        return None;
    }
    let nodes: Vec<Complex64> = (0..intervals + 2).map(|i| f(k0 + stride * i)).collect();
    let cubic = |t: f64| {
        [
            -(t - 1.0) * (t - 2.0) * (t - 3.0) / 6.0,
            t * (t - 2.0) * (t - 3.0) / 2.0,
            -t * (t - 1.0) * (t - 3.0) / 2.0,
            t * (t - 1.0) * (t - 2.0) / 6.0,
        ]
    };
    // weights per offset j in an interval: interior (nodes i-1 ..= i+2 at
    // 1 + j/stride) and first interval (nodes 0 ..= 3 at j/stride)
    let inner: Vec<[f64; 4]> = (0..stride)
        .map(|j| cubic(1.0 + j as f64 / stride as f64))
        .collect();
    let first: Vec<[f64; 4]> = (0..stride)
        .map(|j| cubic(j as f64 / stride as f64))
        .collect();
    let value = |k: usize| -> Complex64 {
        let (i, j) = ((k - k0) / stride, (k - k0) % stride);
        let (i0, l) = if i == 0 {
            (0, &first[j])
        } else {
            (i - 1, &inner[j])
        };
        nodes[i0] * l[0] + nodes[i0 + 1] * l[1] + nodes[i0 + 2] * l[2] + nodes[i0 + 3] * l[3]
    };
    let step = (k1 - k0) / STRIDE_CHECKS;
    for c in 0..STRIDE_CHECKS {
        let k = k0 + stride * ((c * step) / stride) + stride / 2;
        if k > k1 {
            break;
        }
        let exact = f(k);
        if !((value(k) - exact).norm() <= STRIDE_TOLERANCE * exact.norm()) {
            return None;
        }
    }
    Some((k0..=k1).map(value).collect())
}

/// Bins of one block of the exact band of [`TrackGreen::new`]: each block
/// above the first is interpolated from nodes if its checks pass, else
/// evaluated at every bin (the first block, the lowest frequencies where
/// the moving receptance has its sharpest features, always is).
pub(super) const BAND_BLOCK: usize = 128;
/// Node strides (bins) tried in a block, coarsest first; each halves the
/// previous, so its nodes include those already evaluated.
pub(super) const BAND_STRIDES: [usize; 3] = [8, 4, 2];
/// The cubic interpolant of `alpha_B` in a block must reproduce it to this,
/// relative to `|alpha_r|` (the receptance the kernel transforms): at its
/// direct check bins, and as predicted at every other node from the
/// interpolant of twice the stride. Three orders below
/// [`INTERPOLATION_TOLERANCE`], the bound of the interpolant above the
/// band, so the kernel moves by about this relative amount at most.
pub const BAND_TOLERANCE: f64 = 1e-9;
/// Bins past the band that the nodes of its last block reach: `3 s` past
/// the last interval, which ends less than `s` past the band.
pub const BAND_NODE_REACH: usize = 4 * BAND_STRIDES[0];
/// The error of a cubic interpolant falls 16-fold when its stride halves.
pub(super) const CUBIC_HALVING: f64 = 16.0;
/// Safety factor on the error predicted from twice the stride.
pub(super) const BAND_SAFETY: f64 = 4.0;
/// Direct check bins (half way between nodes) per interpolated block.
pub(super) const BAND_CHECKS: usize = 2;

/// The weights at `t` of the cubic through nodes 0, 1, 2, 3.
pub(super) fn cubic_weights(t: f64) -> [f64; 4] {
    [
        -(t - 1.0) * (t - 2.0) * (t - 3.0) / 6.0,
        t * (t - 2.0) * (t - 3.0) / 2.0,
        -t * (t - 1.0) * (t - 3.0) / 2.0,
        t * (t - 1.0) * (t - 2.0) / 6.0,
    ]
}

/// `alpha_B` at bin `k`: the value in `known`, else `eval(k)` (stored if
/// `known` reaches bin `k`).
pub(super) fn band_value(
    k: usize,
    known: &mut [Option<Complex64>],
    eval: &mut dyn FnMut(usize) -> Result<Complex64, Error>,
) -> Result<Complex64, Error> {
    if let Some(&Some(a)) = known.get(k) {
        return Ok(a);
    }
    let a = eval(k)?;
    if let Some(slot) = known.get_mut(k) {
        *slot = Some(a);
    }
    Ok(a)
}

/// `alpha_B` (m/N) at the bins `k0 .. k1` (`k0 >= 3 s`) from the cubic
/// through the nodes every `s` bins from `k0 - 3 s` to `k1 + 3 s`, or `None` if it
/// misses [`BAND_TOLERANCE`]: predicted at the odd nodes from the cubic of
/// stride `2 s` ([`CUBIC_HALVING`], [`BAND_SAFETY`]) and at
/// [`BAND_CHECKS`] bins half way between nodes against exact values, both
/// relative to `reference(k, alpha_B)`, `|alpha_r|` (m/N) at bin `k`.
pub(super) fn band_block(
    k0: usize,
    k1: usize,
    s: usize,
    known: &mut [Option<Complex64>],
    eval: &mut dyn FnMut(usize) -> Result<Complex64, Error>,
    reference: &dyn Fn(usize, Complex64) -> f64,
) -> Result<Option<Vec<Complex64>>, Error> {
    let n_int = (k1 - k0).div_ceil(s);
    let mut nodes = Vec::with_capacity(n_int + 7);
    for j in 0..=n_int + 6 {
        nodes.push(band_value(k0 + s * j - 3 * s, known, eval)?);
    }
    // nodes[j] sits at bin k0 + s (j - 3); the odd nodes i = 1, 3, ..
    // (nodes[i + 3]) against the cubic through i - 3, i - 1, i + 1, i + 3
    let mid = cubic_weights(1.5);
    for i in (1..=n_int).step_by(2) {
        let p = (nodes[i] + nodes[i + 6]) * mid[0] + (nodes[i + 2] + nodes[i + 4]) * mid[1];
        let a = nodes[i + 3];
        let scale = reference(k0 + s * i, a);
        if !((p - a).norm() / CUBIC_HALVING * BAND_SAFETY <= BAND_TOLERANCE * scale) {
            return Ok(None);
        }
    }
    let weights: Vec<[f64; 4]> = (0..s)
        .map(|j| cubic_weights(1.0 + j as f64 / s as f64))
        .collect();
    let value = |k: usize| -> Complex64 {
        let (i, j) = ((k - k0) / s, (k - k0) % s);
        let l = &weights[j];
        // nodes i - 1 ..= i + 2 (i >= 0, so i - 1 >= -1)
        nodes[i + 2] * l[0] + nodes[i + 3] * l[1] + nodes[i + 4] * l[2] + nodes[i + 5] * l[3]
    };
    let mut vals: Vec<Complex64> = (k0..k1).map(value).collect();
    for c in 0..BAND_CHECKS {
        let k = k0 + s * ((2 * c + 1) * n_int / (2 * BAND_CHECKS)) + s / 2;
        if k >= k1 {
            continue;
        }
        let exact = band_value(k, known, eval)?;
        if !((vals[k - k0] - exact).norm() <= BAND_TOLERANCE * reference(k, exact)) {
            return Ok(None);
        }
    }
    // the bins evaluated exactly (nodes, checks, earlier grids) keep their values
    for (k, v) in (k0..k1).zip(vals.iter_mut()) {
        if let Some(a) = known[k] {
            *v = a;
        }
    }
    Ok(Some(vals))
}

/// `alpha_B` at the bins `k_lo ..= k_u` of the exact band (`k_lo` a
/// multiple of [`BAND_BLOCK`]): block by block, each above the first block
/// of the band from the coarsest node stride of [`BAND_STRIDES`] whose
/// interpolant passes its checks ([`band_block`]), else at every bin.
/// `known` holds the exact values so far (the nodes of a block reach
/// [`BAND_NODE_REACH`] bins past it); `eval(k)` evaluates bin `k`.
pub(super) fn exact_band(
    k_lo: usize,
    k_u: usize,
    known: &mut [Option<Complex64>],
    eval: &mut dyn FnMut(usize) -> Result<Complex64, Error>,
    reference: &dyn Fn(usize, Complex64) -> f64,
) -> Result<Vec<Complex64>, Error> {
    let mut out = Vec::with_capacity((k_u + 1).saturating_sub(k_lo));
    let mut k0 = k_lo;
    while k0 <= k_u {
        let k1 = (k0 + BAND_BLOCK).min(k_u + 1);
        let mut vals = None;
        if k0 >= BAND_BLOCK {
            for &s in &BAND_STRIDES {
                if k1 - k0 >= 4 * s {
                    vals = band_block(k0, k1, s, known, eval, reference)?;
                    if vals.is_some() {
                        break;
                    }
                }
            }
        }
        match vals {
            Some(v) => out.extend(v),
            None => {
                for k in k0..k1 {
                    out.push(band_value(k, known, eval)?);
                }
            }
        }
        k0 = k1;
    }
    Ok(out)
}

/// The remainder `alpha_B` above the exact band from its scaled values
/// `y = s(W) alpha_B(W)` ([`ShortTimeStart::scale_remainder`]) on the
/// geometric grid `ln W_j = ln0 + j h` and the 4-point Lagrange cubic in
/// `ln W`; extended upwards (the nodes kept) when more aliases are folded.
pub(super) struct GeoGrid {
    ln0: f64,
    h: f64,
    y: Vec<Complex64>,
    /// Worst relative error of the interpolant at its check points.
    pub(super) worst: f64,
}

impl GeoGrid {
    /// An empty grid whose first node lies two steps below `w_u` (rad/s),
    /// `points_per_octave` nodes per octave.
    pub(super) fn new(w_u: f64, points_per_octave: usize) -> Self {
        let h = std::f64::consts::LN_2 / points_per_octave as f64;
        GeoGrid {
            ln0: w_u.ln() - 2.0 * h,
            h,
            y: Vec::new(),
            worst: 0.0,
        }
    }

    /// Extends the nodes to two past `w_top` (rad/s) with `alpha_B` from
    /// `eval` (rad/s -> the exact `alpha_r`, m/N) and checks the new part of
    /// the interpolant half way between nodes (about 12 checks over the
    /// whole grid); returns the evaluations made.
    pub(super) fn extend(
        &mut self,
        w_top: f64,
        start: &dyn ShortTimeStart,
        eval: &mut dyn FnMut(f64) -> Result<Complex64, Error>,
    ) -> Result<usize, Error> {
        let old = self.y.len();
        let npts = ((w_top.ln() + 2.0 * self.h - self.ln0) / self.h).ceil() as usize + 1;
        if npts <= old {
            return Ok(0);
        }
        for j in old..npts {
            let w = (self.ln0 + self.h * j as f64).exp();
            let ab = eval(w)? - start.receptance(w);
            self.y.push(start.scale_remainder(ab, w));
        }
        let mut evals = npts - old;
        // check points from the first interval not yet checked (the
        // whole grid at first)
        let step = (npts / 12).max(1);
        let first = if old == 0 {
            2
        } else {
            old.saturating_sub(3).max(2)
        };
        for j in (first..npts - 3).step_by(step) {
            let w = (self.ln0 + self.h * (j as f64 + 0.5)).exp();
            let exact = eval(w)?;
            evals += 1;
            let err = (self.interp(w, start) + start.receptance(w) - exact).norm() / exact.norm();
            self.worst = self.worst.max(err);
        }
        Ok(evals)
    }

    /// `alpha_B` (m/N) at `w >= w_u` (rad/s) from the 4-point Lagrange
    /// interpolant in `ln w`.
    pub(super) fn interp(&self, w: f64, start: &dyn ShortTimeStart) -> Complex64 {
        let npts = self.y.len();
        let x = (w.ln() - self.ln0) / self.h;
        let i0 = ((x.floor() as isize) - 1).clamp(0, npts as isize - 4) as usize;
        let t = x - i0 as f64;
        let [l0, l1, l2, l3] = cubic_weights(t);
        let y = self.y[i0] * l0 + self.y[i0 + 1] * l1 + self.y[i0 + 2] * l2 + self.y[i0 + 3] * l3;
        start.unscale_remainder(y, w)
    }
}

/// The samples of an FFT period of `len` that hold the kernel's weights:
/// its first three quarters. What lies beyond them (dropped) is bounded by
/// the tail check over [`tail_range`]; the wrapped-around kernel
/// `g(t + T)` they also hold is smaller still, and the ringing the
/// truncated alias series leaves at negative times is checked over
/// [`leak_range`].
pub(super) fn kept_len(len: usize) -> usize {
    3 * len / 4
}

/// The samples over which the kernel's tail is measured: the last eighth of
/// the kept part, `[5 T / 8, 3 T / 4)` (the kernel decays, so its largest
/// value there bounds what is dropped beyond `3 T / 4`).
pub(super) fn tail_range(len: usize) -> std::ops::Range<usize> {
    5 * len / 8..kept_len(len)
}

/// The samples over which the leak of the truncated alias series is
/// measured: the period's last quarter, the times `[-T / 4, 0)` (it rings
/// at the Nyquist frequency on both sides of `t = 0` and does not shrink
/// with the period).
pub(super) fn leak_range(len: usize) -> std::ops::Range<usize> {
    kept_len(len)..len
}

/// The longest FFT length a run of `n` steps can use: the period whose
/// first half holds twice the run (enough by itself, see
/// [`window_enough`]), at most `max_fft_len`.
pub(super) fn run_window_cap(n: usize, max_fft_len: usize) -> usize {
    (4 * n).next_power_of_two().min(max_fft_len)
}

/// Whether an FFT period of `len` samples is long enough for a run of `n`
/// steps: the kernel's tail and leak within `tol` of its peak
/// (`tail_ratio`), or the period's first half holding twice the run.
pub(super) fn window_enough(tail_ratio: f64, tol: f64, len: usize, n: usize) -> bool {
    tail_ratio <= tol || len / 2 >= 2 * n
}

/// The longest FFT length (a power of two, at least 1) whose tail
/// ([`tail_range`], from `5/8` of the period) begins no later than the time
/// in which a free vibration decaying at `rate` (1/s, > 0) falls to `tol`
/// (relative) of its start, at the step `dt` (s). Rounded down: the kernel
/// decays faster than that vibration alone (its dispersion adds an
/// algebraic decay), so this length is rarely longer than what the tail
/// check accepts.
pub(super) fn decay_window_len(rate: f64, tol: f64, dt: f64) -> usize {
    let t = (1.0 / tol).ln() / rate * 8.0 / 5.0;
    let steps = t / dt;
    if !(steps >= 2.0) {
        return 1;
    }
    // the largest power of two <= steps (below usize's top bit)
    let steps = steps.min((usize::MAX / 2) as f64) as usize;
    1usize << (usize::BITS - 1 - steps.leading_zeros())
}

/// A further folding of aliases must shrink the leak before `t = 0` at
/// least this much, else the leak is not the truncation of the alias
/// series and the folding stops (the truncation error falls like `p^-3`
/// for a remainder `alpha_B ~ W^-2`: 5-7 per doubling measured on the
/// ballasted track).
pub(super) const ALIAS_GAIN: f64 = 2.0;

/// The aliases to fold after `aliases` left the leak `leak` before `t = 0`
/// (relative to the kernel's peak, above `tol`): twice as many at first,
/// then as many as the leak's decay since the last folding `last`
/// (`(aliases, leak)`, read as a power of `p`) predicts for `tol`; `None`
/// if the last folding did not shrink the leak by [`ALIAS_GAIN`].
pub(super) fn next_aliases(
    aliases: usize,
    leak: f64,
    last: Option<(usize, f64)>,
    tol: f64,
) -> Option<usize> {
    match last {
        None => Some((2 * aliases).max(1)),
        Some((_, l0)) if leak * ALIAS_GAIN > l0 => None,
        Some((p0, l0)) => {
            let rate = (l0 / leak).ln() / (aliases as f64 / p0 as f64).ln();
            let want = (leak / tol).powf(1.0 / rate);
            Some(((aliases as f64 * want).ceil() as usize).max(aliases + 1))
        }
    }
}
