//! Undamped Floquet bands of the periodic track: the frequencies of the
//! free waves of a given Floquet phase, pass bands, the unfolded dispersion
//! and the critical speed.
//!
//! On the undamped track the dispersion relation at the Floquet phase
//! `c = cos(theta)` (`mu = i theta`) is the real function
//! `F(w) = D_s (g_1 - 2c)(g_2 - 2c) + N_s [a_1 (1/lambda_1 - lambda_1)(g_2 - 2c) + a_2 (1/lambda_2 - lambda_2)(g_1 - 2c)]`,
//! `g_j = lambda_j + 1/lambda_j`, `K_s = N_s / D_s` (the denominators of the
//! symbol `1 + K_s T(c)` cleared, so `F` is finite); its roots in `w` are
//! found by a scan and bisection.

// Index loops over small fixed-size matrices read as the formulas they code.
#![allow(clippy::needless_range_loop)]

use std::f64::consts::PI;

use num_complex::Complex64;

use super::DiscreteTrack;
use crate::error::NumericalError;

const I: Complex64 = Complex64::new(0.0, 1.0);
const ONE: Complex64 = Complex64::new(1.0, 0.0);

/// Upper end of the band search, Hz.
pub const BAND_SEARCH_MAX_HZ: f64 = 5000.0;

/// Bands searched for the critical speed.
pub const CRITICAL_BANDS: usize = 3;

/// Scan points per band search (log-spaced from [`SCAN_MIN_HZ`]).
const SCAN_POINTS: usize = 1200;

/// Lowest frequency of the scans, Hz.
const SCAN_MIN_HZ: f64 = 1.0;

/// `F(w; c)` of the module docs on the undamped track.
fn band_function(t: &DiscreteTrack, c: f64, w: f64) -> f64 {
    let p = t.p.lossless();
    let wc = Complex64::new(w, 0.0);
    let l = p.spacing_m;
    let waves = p.rail.free_waves_complex(wc);
    let kp = p.pad_stiffness_n_per_m;
    let (ns, ds) = match &p.support_mass {
        None => (kp, 1.0),
        Some(s) => {
            let kf = s.foundation_stiffness_n_per_m - s.mass_kg * w * w;
            (kp * kf, kp + kf)
        }
    };
    let lam = waves.map(|f| (-I * f.wavenumber * l).exp());
    let gm = lam.map(|x| x + ONE / x - 2.0 * c);
    let e = [
        waves[0].amplitude * (ONE / lam[0] - lam[0]),
        waves[1].amplitude * (ONE / lam[1] - lam[1]),
    ];
    let f = ds * gm[0] * gm[1] + ns * (e[0] * gm[1] + e[1] * gm[0]);
    // normalise by the size of the terms, keeping the sign
    let scale =
        (ds * gm[0] * gm[1]).norm() + (ns * e[0] * gm[1]).norm() + (ns * e[1] * gm[0]).norm();
    if scale > 0.0 {
        f.re / scale
    } else {
        f.re
    }
}

/// Roots in `w` (rad/s, ascending) of the band function at phase `c` below
/// `f_max` Hz.
pub(crate) fn band_frequencies(t: &DiscreteTrack, c: f64, f_max: f64) -> Vec<f64> {
    first_band_frequencies(t, c, f_max, usize::MAX)
}

/// The lowest `count` of [`band_frequencies`] (the scan stops at the
/// `count`-th root; the roots are the same to the bit).
fn first_band_frequencies(t: &DiscreteTrack, c: f64, f_max: f64, count: usize) -> Vec<f64> {
    let (lo, hi) = ((2.0 * PI * SCAN_MIN_HZ).ln(), (2.0 * PI * f_max).ln());
    let mut out = Vec::new();
    let mut prev_w = lo.exp();
    let mut prev = band_function(t, c, prev_w);
    for i in 1..=SCAN_POINTS {
        let w = (lo + (hi - lo) * i as f64 / SCAN_POINTS as f64).exp();
        let fv = band_function(t, c, w);
        if prev.is_finite() && fv.is_finite() && prev * fv < 0.0 {
            // bisection
            let (mut a, mut b, mut fa) = (prev_w, w, prev);
            for _ in 0..100 {
                let mid = 0.5 * (a + b);
                let fm = band_function(t, c, mid);
                if fm * fa <= 0.0 {
                    b = mid;
                } else {
                    a = mid;
                    fa = fm;
                }
                if b - a <= 1e-12 * b {
                    break;
                }
            }
            let root = 0.5 * (a + b);
            // a sign change through a pole of the cleared function is not a root:
            // accept only small values at the root
            if band_function(t, c, root).abs() < 1e-6 {
                out.push(root);
                if out.len() >= count {
                    break;
                }
            }
        }
        prev = fv;
        prev_w = w;
    }
    out
}

/// The unfolded dispersion at `k` (1/m): band `n = max(1, ceil(|k| L / pi))`
/// at phase `cos(k L)`, rad/s.
pub(crate) fn unfolded(t: &DiscreteTrack, k: f64) -> Option<f64> {
    let l = t.p.spacing_m;
    let n = ((k.abs() * l / PI).ceil() as usize).max(1);
    first_band_frequencies(t, (k * l).cos(), BAND_SEARCH_MAX_HZ, n)
        .get(n - 1)
        .copied()
}

/// Minimum phase velocity over the first [`CRITICAL_BANDS`] unfolded
/// bands: a scan of 48 phases per band (evaluated in parallel) refined by
/// golden-section search.
pub(crate) fn critical_speed(t: &DiscreteTrack) -> Result<f64, NumericalError> {
    use rayon::prelude::*;
    let l = t.p.spacing_m;
    // no band below the search limit: a large finite phase velocity (keeps the
    // golden-section search finite)
    let phase = |k: f64| unfolded(t, k).map_or(1e300, |w| w / k);
    let per_band = 48;
    let scan: Vec<(f64, f64)> = (1..=(per_band * CRITICAL_BANDS))
        .into_par_iter()
        .map(|i| {
            let k = PI / l * i as f64 / per_band as f64;
            (k, phase(k))
        })
        .collect();
    let mut best = (0.0, f64::INFINITY);
    for (k, v) in scan {
        if v < best.1 {
            best = (k, v);
        }
    }
    if best.1 >= 1e300 {
        return Err(NumericalError::CheckFailed {
            what: "discrete track critical speed",
            detail: format!("no Floquet band below {BAND_SEARCH_MAX_HZ} Hz"),
        });
    }
    let h = PI / l / per_band as f64;
    let (a, b) = ((best.0 - h).max(1e-9), best.0 + h);
    let refined = crate::math::numerics::golden_max(
        |k| -phase(k),
        a,
        b,
        1e-9 * b,
        "discrete track critical speed",
    )
    .map(|(_, negv)| -negv)
    .unwrap_or(best.1);
    Ok(refined.min(best.1))
}

/// Pass bands of the undamped track below `f_max` Hz: where a root `c_r`
/// of the dispersion relation is real with `|c_r| <= 1`.
pub(crate) fn pass_bands_hz(t: &DiscreteTrack, f_max: f64) -> Vec<(f64, f64)> {
    let lossless = DiscreteTrack {
        p: t.p.lossless(),
        lossless: true,
        v_cr: t.v_cr,
    };
    let passing = |w: f64| -> bool {
        let lat = lossless.lattice(Complex64::new(w, 0.0));
        // |zeta| = 1 for a propagating Floquet wave
        lat.zeta.iter().any(|z| (z.norm() - 1.0).abs() < 1e-7)
    };
    let (lo, hi) = ((2.0 * PI * SCAN_MIN_HZ).ln(), (2.0 * PI * f_max).ln());
    let n = 4 * SCAN_POINTS;
    let ws: Vec<f64> = (0..=n)
        .map(|i| (lo + (hi - lo) * i as f64 / n as f64).exp())
        .collect();
    let refine = |mut a: f64, mut b: f64, state_a: bool| -> f64 {
        for _ in 0..80 {
            let m = 0.5 * (a + b);
            if passing(m) == state_a {
                a = m;
            } else {
                b = m;
            }
            if b - a <= 1e-9 * b {
                break;
            }
        }
        0.5 * (a + b)
    };
    let mut bands = Vec::new();
    let mut start: Option<f64> = None;
    let mut prev = passing(ws[0]);
    if prev {
        start = Some(ws[0]);
    }
    for i in 1..ws.len() {
        let s = passing(ws[i]);
        if s != prev {
            let edge = refine(ws[i - 1], ws[i], prev);
            if s {
                start = Some(edge);
            } else if let Some(a) = start.take() {
                bands.push((a / (2.0 * PI), edge / (2.0 * PI)));
            }
        }
        prev = s;
    }
    if let Some(a) = start {
        bands.push((a / (2.0 * PI), f_max));
    }
    bands
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The scan that stops at the `count`-th root finds the lowest roots of
    /// the full scan to the bit (the unfolded dispersion and the critical
    /// speed rely on it), at phases inside the bands and at their edges.
    #[test]
    fn first_roots_are_the_full_scans_lowest() {
        for (name, t) in crate::track::discrete::harmonics::tests::presets() {
            for c in [1.0, 0.5, 0.0, -0.7, -1.0] {
                let all = band_frequencies(&t, c, BAND_SEARCH_MAX_HZ);
                assert!(!all.is_empty(), "{name}, c = {c}: no band");
                for count in 1..=all.len().min(CRITICAL_BANDS) {
                    let first = first_band_frequencies(&t, c, BAND_SEARCH_MAX_HZ, count);
                    assert_eq!(first, all[..count], "{name}, c = {c}, count {count}");
                }
            }
        }
    }
}
