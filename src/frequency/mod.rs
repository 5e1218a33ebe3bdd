//! The linearised frequency-domain receptance model (docs/model.md §6).
//!
//! For small dynamic forces the Hertz spring is linearised about `Q0`:
//!
//! `dQ(Omega) / r(Omega) = 1 / (alpha_w(Omega) + alpha_r(Omega, V) + 1/k_H)`
//!
//! with the corrugation frequency `Omega = 2 pi V / lambda`.

pub mod sidebands;

use num_complex::Complex64;
use serde::Serialize;

use crate::error::Error;
use crate::system::System;

/// `1 / (alpha_w + alpha_r + 1/k_H)`, N/m: contact force per unit roughness.
pub fn force_per_roughness(alpha_w: Complex64, alpha_r: Complex64, k_h: f64) -> Complex64 {
    1.0 / (alpha_w + alpha_r + 1.0 / k_h)
}

/// The receptances and the force transfer at one frequency.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ReceptancePoint {
    /// Frequency seen by the moving wheel, Hz.
    pub f_hz: f64,
    /// Wheel receptance `alpha_w`, m/N.
    pub wheel: Complex64,
    /// Rail receptance at the moving contact `alpha_r`, m/N.
    pub rail: Complex64,
    /// Contact flexibility `1/k_H`, m/N.
    pub contact: f64,
    /// `dQ/r`, N/m.
    pub force_per_roughness: Complex64,
}

/// Evaluates the receptances at `f_hz` (Hz, > 0) for the velocity `v` (m/s).
///
/// # Errors
/// As [`crate::track::TrackModel::receptance`].
pub fn receptance_point(system: &System, f_hz: f64, v: f64) -> Result<ReceptancePoint, Error> {
    let omega = 2.0 * std::f64::consts::PI * f_hz;
    let wheel = system.wheel_receptance(omega);
    let rail = system.rail_receptance(omega, v)?;
    let k_h = system.contact().linear_stiffness();
    Ok(ReceptancePoint {
        f_hz,
        wheel,
        rail,
        contact: 1.0 / k_h,
        force_per_roughness: force_per_roughness(wheel, rail, k_h),
    })
}

/// What to evaluate at one frequency beyond [`receptance_point`]: on a
/// discretely supported track at rest, the response and load positions
/// (m from a support); on any track, the moving-load harmonics `p = -M..M`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PointQuery {
    /// Response position `x`, m from a support (discrete track, `V = 0`;
    /// default 0, above a support).
    pub position_m: Option<f64>,
    /// Load position `x_F`, m (default: the response position).
    pub load_position_m: Option<f64>,
    /// Number of harmonics `M` of `alpha_p`, `p = -M..M`.
    pub harmonics: Option<usize>,
}

/// The receptances at one frequency on any track.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackPoint {
    /// Frequency seen by the wheel, Hz.
    pub f_hz: f64,
    /// Wheel receptance, m/N.
    pub wheel: Complex64,
    /// Rail receptance, m/N: `alpha_r(Omega, V)` on a continuous track; on
    /// a discrete track `alpha(x, x_F, Omega)` at rest and the `p = 0`
    /// harmonic `alpha_0(Omega, V)` when moving.
    pub rail: Complex64,
    /// Contact flexibility `1/k_H`, m/N.
    pub contact: f64,
    /// `dQ/r`, N/m, where one frequency describes it: `None` on a discrete
    /// track when moving (the force needs the sidebands) or at rest with
    /// the load away from the response point.
    pub force_per_roughness: Option<Complex64>,
    /// `alpha_p(Omega, V)`, `p = -M..M` (index `p + M`), when asked; on a
    /// continuous track every harmonic but `p = 0` vanishes.
    pub harmonics: Option<Vec<Complex64>>,
}

/// Name of the response position in errors.
pub const POSITION: &str = "response position x";

/// Evaluates the receptances at `f_hz` (Hz) for the velocity `v` (m/s) on
/// any track, as `q` asks.
///
/// # Errors
/// [`crate::ParameterError`] naming [`POSITION`] for a position on a
/// moving load (its position is `V t`) or a position not finite; the
/// errors of [`receptance_point`] and of the harmonics.
pub fn track_point(
    system: &System,
    f_hz: f64,
    v: f64,
    q: &PointQuery,
) -> Result<TrackPoint, Error> {
    let w = 2.0 * std::f64::consts::PI * f_hz;
    for x in [q.position_m, q.load_position_m].into_iter().flatten() {
        if !x.is_finite() {
            return Err(crate::ParameterError::NotFinite {
                parameter: POSITION.into(),
                value: x,
                unit: "m",
            }
            .into());
        }
    }
    let Some(pt) = system.track().periodic() else {
        let r = receptance_point(system, f_hz, v)?;
        let harmonics = q.harmonics.map(|m| {
            let mut h = vec![Complex64::new(0.0, 0.0); 2 * m + 1];
            h[m] = r.rail;
            h
        });
        return Ok(TrackPoint {
            f_hz,
            wheel: r.wheel,
            rail: r.rail,
            contact: r.contact,
            force_per_roughness: Some(r.force_per_roughness),
            harmonics,
        });
    };
    let wheel = system.wheel_receptance(w);
    let k_h = system.contact().linear_stiffness();
    if v == 0.0 {
        let x = q.position_m.unwrap_or(0.0);
        let x_f = q.load_position_m.unwrap_or(x);
        let rail = pt.stationary_receptance(x, x_f, w);
        // a wheel at rest at x: the contact is where load and response are
        let force = (x_f == x).then(|| force_per_roughness(wheel, rail, k_h));
        let harmonics = match q.harmonics {
            Some(m) => Some(pt.receptance_harmonics(w, 0.0, m)?),
            None => None,
        };
        return Ok(TrackPoint {
            f_hz,
            wheel,
            rail,
            contact: 1.0 / k_h,
            force_per_roughness: force,
            harmonics,
        });
    }
    if q.position_m.is_some() || q.load_position_m.is_some() {
        return Err(crate::ParameterError::Inconsistent {
            parameter: POSITION.into(),
            reason: "positions apply to V = 0: a moving load is at V t (above support 0 at t = 0)"
                .into(),
        }
        .into());
    }
    let m = q.harmonics.unwrap_or(0);
    let h = pt.receptance_harmonics(w, v, m)?;
    Ok(TrackPoint {
        f_hz,
        wheel,
        rail: h[m],
        contact: 1.0 / k_h,
        force_per_roughness: None,
        harmonics: q.harmonics.map(|_| h),
    })
}

/// Lowest frequency of the contact-resonance search, Hz.
pub const RESONANCE_SEARCH_MIN_HZ: f64 = 10.0;
/// Highest frequency of the contact-resonance search, Hz.
pub const RESONANCE_SEARCH_MAX_HZ: f64 = 5000.0;

/// Maximises `|dQ/r|(f, v(f))` over `x in [x1, x2]` with `f = freq(x)`,
/// `v = vel(f)`: a scan of 400 points brackets the largest sample,
/// golden-section search refines it to `xtol`; returns `(f, |dQ/r|)`.
fn max_force_transfer(
    system: &System,
    x1: f64,
    x2: f64,
    xtol: f64,
    freq: impl Fn(f64) -> f64 + Sync,
    vel: impl Fn(f64) -> f64 + Sync,
) -> Result<(f64, f64), Error> {
    use rayon::prelude::*;
    let point = |x: f64| -> Result<f64, Error> {
        let f = freq(x);
        receptance_point(system, f, vel(f)).map(|p| p.force_per_roughness.norm())
    };
    // the scan's points are independent: evaluated in parallel, the first
    // error (in the scan's order) reported as the sequential scan would
    let h = (x2 - x1) / (SCAN_POINTS - 1) as f64;
    let scan: Vec<Result<f64, Error>> = (0..SCAN_POINTS)
        .into_par_iter()
        .map(|i| point(x1 + h * i as f64))
        .collect();
    let mut samples = Vec::with_capacity(SCAN_POINTS);
    for r in scan {
        let v = r?;
        samples.push(v);
        if !v.is_finite() {
            break;
        }
    }
    let mut err: Option<Error> = None;
    let value = |x: f64| -> f64 {
        point(x).unwrap_or_else(|e| {
            err.get_or_insert(e);
            f64::NAN
        })
    };
    let res = crate::math::numerics::bracketed_max_sampled(
        value,
        &samples,
        x1,
        x2,
        SCAN_POINTS,
        xtol,
        "force-transfer peak",
    );
    if let Some(e) = err {
        return Err(e);
    }
    let (x, v) = res?;
    Ok((freq(x), v))
}

/// The frequency (Hz) of the largest `|dQ/r|` at velocity `v` over the band
/// `[f1, f2]` Hz (scan on a logarithmic grid of 400 points, then
/// golden-section search to 1e-9 in `ln f`), and the value there (N/m).
///
/// # Errors
/// As [`receptance_point`].
pub fn peak_in_band(system: &System, v: f64, f1: f64, f2: f64) -> Result<(f64, f64), Error> {
    let (x1, x2) = (f1.ln(), f2.ln());
    if system.track().periodic().is_none() {
        if let Some(best) = continued_scan(system, v, x1, x2) {
            return refine_scan_peak(system, v, x1, x2, best);
        }
    }
    max_force_transfer(system, x1, x2, PEAK_XTOL, f64::exp, |_| v)
}

/// [`peak_in_band`] with every point of its scan evaluated exactly (a
/// fresh receptance evaluation per point): the reference the continued
/// scan of [`peak_in_band`] reproduces bit for bit.
///
/// # Errors
/// As [`receptance_point`].
pub fn peak_in_band_exact(system: &System, v: f64, f1: f64, f2: f64) -> Result<(f64, f64), Error> {
    max_force_transfer(system, f1.ln(), f2.ln(), PEAK_XTOL, f64::exp, |_| v)
}

/// Points of the scan of the force-transfer peak searches (a logarithmic
/// grid).
pub const SCAN_POINTS: usize = 400;
/// Golden-section tolerance of the peak searches, in `ln f`.
pub const PEAK_XTOL: f64 = 1e-9;
/// A scan point whose continued value lies within this (relative) of the
/// largest continued value is re-evaluated exactly: far above the error of
/// a continued evaluation (its roots converge to 1e-14 relative and pass
/// the same residual check as the exact ones), so the point the exact scan
/// would pick is always among them.
const SCAN_CANDIDATE_REL: f64 = 1e-6;
/// The continued and the exact value of a candidate must agree to this
/// (relative), else the scan is repeated with exact evaluations.
const SCAN_AGREE_REL: f64 = 1e-9;

/// `|dQ/r|` exactly as [`max_force_transfer`] evaluates it (a fresh
/// receptance evaluation), NaN on an error (kept in `err`).
fn exact_transfer(system: &System, v: f64, x: f64, err: &mut Option<Error>) -> f64 {
    match receptance_point(system, x.exp(), v) {
        Ok(p) => p.force_per_roughness.norm(),
        Err(e) => {
            err.get_or_insert(e);
            f64::NAN
        }
    }
}

/// The scan of [`max_force_transfer`] at the fixed velocity `v` (m/s) on a
/// continuous track, its receptances continued from the previous frequency
/// (one root solve per point instead of a companion eigenvalue problem),
/// then the points within [`SCAN_CANDIDATE_REL`] of its largest value
/// re-evaluated exactly: the index and the exact value of the sample the
/// exact scan picks (its first largest). `None` (the caller scans exactly)
/// if any evaluation fails or is not finite, or a candidate's continued
/// value misses its exact one by more than [`SCAN_AGREE_REL`].
fn continued_scan(system: &System, v: f64, x1: f64, x2: f64) -> Option<(usize, f64)> {
    let mut rx = system.track().moving_receptance(v).ok()?;
    let k_h = system.contact().linear_stiffness();
    let h = (x2 - x1) / (SCAN_POINTS - 1) as f64;
    let mut values = Vec::with_capacity(SCAN_POINTS);
    for i in 0..SCAN_POINTS {
        let f_hz = (x1 + h * i as f64).exp();
        let omega = 2.0 * std::f64::consts::PI * f_hz;
        let rail = rx.evaluate(omega).ok()?;
        let value = force_per_roughness(system.wheel_receptance(omega), rail, k_h).norm();
        if !value.is_finite() {
            return None;
        }
        values.push(value);
    }
    let top = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mut best: Option<(usize, f64)> = None;
    let mut err = None;
    for (i, &approx) in values.iter().enumerate() {
        if approx < top * (1.0 - SCAN_CANDIDATE_REL) {
            continue;
        }
        let exact = exact_transfer(system, v, x1 + h * i as f64, &mut err);
        if err.is_some() || !((approx - exact).abs() <= SCAN_AGREE_REL * exact) {
            return None;
        }
        if best.is_none_or(|b| exact > b.1) {
            best = Some((i, exact));
        }
    }
    best
}

/// The golden-section refinement of [`max_force_transfer`] about the scan
/// sample `best` (index, exact value) at the fixed velocity `v` (m/s).
fn refine_scan_peak(
    system: &System,
    v: f64,
    x1: f64,
    x2: f64,
    best: (usize, f64),
) -> Result<(f64, f64), Error> {
    let h = (x2 - x1) / (SCAN_POINTS - 1) as f64;
    let lo = x1 + h * best.0.saturating_sub(1) as f64;
    let hi = (x1 + h * (best.0 + 1) as f64).min(x2);
    let mut err: Option<Error> = None;
    let res = crate::math::numerics::golden_max(
        |x| exact_transfer(system, v, x, &mut err),
        lo,
        hi,
        PEAK_XTOL,
        "force-transfer peak",
    );
    if let Some(e) = err {
        return Err(e);
    }
    let (x, value) = res?;
    let xs = x1 + h * best.0 as f64;
    let (x, value) = if best.1 > value {
        (xs, best.1)
    } else {
        (x, value)
    };
    Ok((x.exp(), value))
}

/// The contact resonance at velocity `v`: the peak of `|dQ/r|` between
/// [`RESONANCE_SEARCH_MIN_HZ`] and [`RESONANCE_SEARCH_MAX_HZ`], Hz. It sets
/// the time-step rule of the time-domain solver.
///
/// # Errors
/// As [`receptance_point`].
pub fn contact_resonance_hz(system: &System, v: f64) -> Result<f64, Error> {
    Ok(peak_in_band(system, v, RESONANCE_SEARCH_MIN_HZ, RESONANCE_SEARCH_MAX_HZ)?.0)
}

/// The linear prediction of one corrugation case: at velocity `V` the
/// corrugation `a sin(2 pi x / lambda)` excites `Omega = 2 pi V / lambda`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
pub struct LinearResponse {
    /// Velocity, m/s.
    pub velocity_m_per_s: f64,
    /// Corrugation frequency, Hz.
    pub f_hz: f64,
    /// `|dQ/r|`, N/m.
    pub force_per_roughness_n_per_m: f64,
    /// Contact force amplitude `a |dQ/r|`, N.
    pub force_amplitude_n: f64,
    /// Phase of `dQ` relative to `r`, degrees.
    pub force_phase_deg: f64,
    /// Rail displacement amplitude at the contact `|alpha_r dQ|`, m.
    pub rail_amplitude_m: f64,
    /// Wheel displacement amplitude at the contact `|alpha_w dQ|`, m.
    pub wheel_amplitude_m: f64,
    /// Phase of the wheel relative to the rail displacement, `arg(-alpha_w / alpha_r)`, degrees.
    pub wheel_rail_phase_deg: f64,
    /// Linear estimate of the maximum force `Q0 + a |dQ/r|`, N.
    pub q_max_n: f64,
    /// Linear estimate of the minimum force `max(Q0 - a |dQ/r|, 0)`, N.
    pub q_min_n: f64,
}

/// The linearised response to the corrugation `(amplitude, wavelength)` at
/// velocity `v` (m/s).
///
/// # Errors
/// As [`receptance_point`].
pub fn linear_response(
    system: &System,
    v: f64,
    amplitude: f64,
    wavelength: f64,
) -> Result<LinearResponse, Error> {
    let f = v / wavelength;
    let p = receptance_point(system, f, v)?;
    let dq = p.force_per_roughness * amplitude;
    let zr = p.rail * dq;
    let zw = -p.wheel * dq;
    let q0 = system.contact().static_load();
    Ok(LinearResponse {
        velocity_m_per_s: v,
        f_hz: f,
        force_per_roughness_n_per_m: p.force_per_roughness.norm(),
        force_amplitude_n: dq.norm(),
        force_phase_deg: p.force_per_roughness.arg().to_degrees(),
        rail_amplitude_m: zr.norm(),
        wheel_amplitude_m: zw.norm(),
        wheel_rail_phase_deg: (zw / zr).arg().to_degrees(),
        q_max_n: q0 + dq.norm(),
        q_min_n: (q0 - dq.norm()).max(0.0),
    })
}

/// The peak of `|dQ/r|` along a corrugation sweep, where the frequency and
/// the velocity move together (`V = f lambda`), over the band the velocities
/// `v_min .. v_max` cover.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SweepPeak {
    /// Frequency of the peak, Hz.
    pub f_hz: f64,
    /// The critical velocity it implies, `f_peak lambda`, m/s.
    pub critical_velocity_m_per_s: f64,
    /// `|dQ/r|` at the peak, N/m.
    pub force_per_roughness_n_per_m: f64,
    /// True if the largest value lies at an end of the band (no interior peak).
    pub at_band_edge: bool,
}

/// Finds the peak of `|dQ/r|(2 pi f, V = f lambda)` for `f` in
/// `[v_min / lambda, v_max / lambda]` by a scan that brackets the largest
/// sample and golden-section refinement (docs/model.md §6).
///
/// # Errors
/// As [`receptance_point`].
pub fn sweep_peak(
    system: &System,
    wavelength: f64,
    v_min: f64,
    v_max: f64,
) -> Result<SweepPeak, Error> {
    let (f1, f2) = (v_min / wavelength, v_max / wavelength);
    let (f, v) = max_force_transfer(system, f1, f2, 1e-9 * f2, |x| x, |f| f * wavelength)?;
    let h = (f2 - f1) / 399.0;
    Ok(SweepPeak {
        f_hz: f,
        critical_velocity_m_per_s: f * wavelength,
        force_per_roughness_n_per_m: v,
        at_band_edge: f - f1 < 0.5 * h || f2 - f < 0.5 * h,
    })
}
