//! 1/3-octave band spectra of a record and the frequency-domain band
//! prediction (docs/model.md §12).
//!
//! **Time domain.** A record `y_0 .. y_{N-1}` (step `dt`, its mean removed)
//! is analysed as one rectangular window of length `T = N dt` (no
//! averaging over segments: a realisation of a random-phase spectrum run
//! over exactly one period has its lines on the FFT bins, so the window
//! neither leaks nor needs a taper). The band mean square is the sum of the
//! one-sided periodogram `2 |Y_n|^2 / N^2` over the bins `f_n = n / T` with
//! `f_lo <= f_n < f_hi`, the band edges `f_c 10^(-+1/20)` (base-10
//! 1/3-octave bands, IEC 61260-1, [`crate::math::bands`]). A velocity band
//! is the displacement band weighted by `(2 pi f_n)^2` per bin (the
//! derivative of the record's trigonometric interpolant), after the line
//! through the record's end points is taken off (no jump in the periodic
//! extension, which would add a flat floor of velocity power). Levels:
//! `10 lg(ms / ref^2)` dB, re 1 N for a force, re 1e-9 m/s for a velocity,
//! re 1 um for a roughness.
//!
//! **Frequency domain.** The linear prediction of a force band is
//! `integral over the band of S_f(k) |dQ/r(Omega = k V)|^2 dk`, `S_f` the
//! roughness spectrum after the contact filter, `k = 2 pi f / V`; the
//! integral is taken by the midpoint rule in `ln f` on
//! [`FD_POINTS_PER_BAND`] points.

use num_complex::Complex64;

use crate::math::bands::third_octave_edges_hz;

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

/// Reference of force levels, N.
pub const FORCE_REF_N: f64 = 1.0;
/// Reference of velocity levels, m/s.
pub const VELOCITY_REF_M_PER_S: f64 = 1e-9;
/// Reference of roughness levels, m.
pub const ROUGHNESS_REF_M: f64 = 1e-6;
/// Midpoints per band of the frequency-domain integral: the force transfer
/// is smooth on 0.1 % of a band (its sharpest peak, a wheelset mode of
/// damping ratio 0.016, is 3 % of its frequency wide).
pub const FD_POINTS_PER_BAND: usize = 256;
/// The statement of the averaging, for outputs.
pub const AVERAGING: &str = "one rectangular window over the analysis record (mean removed), one-sided periodogram summed over the bins f_lo <= f < f_hi of each base-10 1/3-octave band (edges f_c 10^(-+1/20)); no segment averaging";

/// The one-sided periodogram of `y` (mean removed): `(f_n Hz, 2 |Y_n|^2 /
/// N^2)` for `n = 1 .. N/2` (the Nyquist bin counted once).
pub fn periodogram(y: &[f64], dt: f64) -> Vec<(f64, f64)> {
    let n = y.len();
    if n < 2 {
        return Vec::new();
    }
    let mean = y.iter().sum::<f64>() / n as f64;
    let mut x: Vec<f64> = y.iter().map(|v| v - mean).collect();
    let mut planner = realfft::RealFftPlanner::<f64>::new();
    let fwd = planner.plan_fft_forward(n);
    let mut out = fwd.make_output_vec();
    if fwd.process(&mut x, &mut out).is_err() {
        return Vec::new();
    }
    let t = n as f64 * dt;
    let scale = 1.0 / (n as f64 * n as f64);
    out.iter()
        .enumerate()
        .skip(1)
        .map(|(i, c)| {
            let nyquist = n.is_multiple_of(2) && i == n / 2;
            let w = if nyquist { 1.0 } else { 2.0 };
            (i as f64 / t, w * c.norm_sqr() * scale)
        })
        .collect()
}

/// Band mean squares of a periodogram `p` for the band centres `centres`
/// (Hz), each bin weighted by `weight(f)`.
pub fn band_mean_squares(
    p: &[(f64, f64)],
    centres: &[f64],
    weight: impl Fn(f64) -> f64,
) -> Vec<f64> {
    centres
        .iter()
        .map(|&fc| {
            let (lo, hi) = third_octave_edges_hz(fc);
            p.iter()
                .filter(|(f, _)| *f >= lo && *f < hi)
                .map(|(f, v)| v * weight(*f))
                .sum()
        })
        .collect()
}

/// `10 lg(ms / reference^2)`, dB (`-inf` for 0).
pub fn level_db(mean_square: f64, reference: f64) -> f64 {
    10.0 * (mean_square / (reference * reference)).log10()
}

/// The band levels of a time-domain run.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TdBands {
    /// Band centres, Hz.
    pub band_centre_hz: Vec<f64>,
    /// Roughness under the contact, dB re 1 um.
    pub roughness_db: Vec<f64>,
    /// Contact force, dB re 1 N.
    pub force_db: Vec<f64>,
    /// Wheel velocity at the contact, dB re 1e-9 m/s.
    pub wheel_velocity_db: Vec<f64>,
    /// Rail velocity at the contact, dB re 1e-9 m/s.
    pub rail_velocity_db: Vec<f64>,
}

/// A displacement record less the straight line through its end points:
/// the periodic extension of the window then has no jump. A jump is a
/// sawtooth, whose displacement power falls as `1 / f^2`, i.e. a flat floor
/// of velocity power; the free wheelset's displacement drifts (its mean
/// velocity over the window is not zero), so without this its velocity
/// bands above 1 kHz would read that floor. The line only removes the mean
/// velocity (the DC line of the velocity spectrum).
fn end_matched(z: &[f64]) -> Vec<f64> {
    let n = z.len();
    if n < 2 {
        return z.to_vec();
    }
    let slope = (z[n - 1] - z[0]) / (n - 1) as f64;
    z.iter()
        .enumerate()
        .map(|(i, v)| v - slope * i as f64)
        .collect()
}

/// The band levels of the records `roughness` (m), `q` (N), `z_wheel`,
/// `z_rail` (m), all of step `dt` (s), for the band centres `centres` (Hz).
pub fn td_bands(
    centres: &[f64],
    dt: f64,
    roughness: &[f64],
    q: &[f64],
    z_wheel: &[f64],
    z_rail: &[f64],
) -> TdBands {
    let one = |_: f64| 1.0;
    let vel = |f: f64| (TWO_PI * f).powi(2);
    let lv = |ms: Vec<f64>, r: f64| ms.into_iter().map(|m| level_db(m, r)).collect();
    TdBands {
        band_centre_hz: centres.to_vec(),
        roughness_db: lv(
            band_mean_squares(&periodogram(roughness, dt), centres, one),
            ROUGHNESS_REF_M,
        ),
        force_db: lv(
            band_mean_squares(&periodogram(q, dt), centres, one),
            FORCE_REF_N,
        ),
        wheel_velocity_db: lv(
            band_mean_squares(&periodogram(&end_matched(z_wheel), dt), centres, vel),
            VELOCITY_REF_M_PER_S,
        ),
        rail_velocity_db: lv(
            band_mean_squares(&periodogram(&end_matched(z_rail), dt), centres, vel),
            VELOCITY_REF_M_PER_S,
        ),
    }
}

/// The linear frequency-domain band prediction at one band.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FdBand {
    /// Roughness mean square after the contact filter, m^2.
    pub roughness_ms: f64,
    /// Force mean square, N^2.
    pub force_ms: f64,
    /// Wheel velocity mean square, (m/s)^2.
    pub wheel_velocity_ms: f64,
    /// Rail velocity mean square, (m/s)^2.
    pub rail_velocity_ms: f64,
}

/// The frequency-domain prediction of each band: `psd(k)` the filtered
/// roughness spectrum (m^2/(rad/m)), `transfer(f)` the receptances at
/// `f` Hz as `(dQ/r N/m, alpha_w m/N, alpha_r m/N)`, `v` the velocity
/// (m/s). Wheel displacement `-alpha_w dQ`, rail `alpha_r dQ` (MODEL §5).
///
/// # Errors
/// The first error of `transfer`.
pub fn fd_bands<E>(
    centres: &[f64],
    v: f64,
    psd: impl Fn(f64) -> f64,
    mut transfer: impl FnMut(f64) -> Result<(Complex64, Complex64, Complex64), E>,
) -> Result<Vec<FdBand>, E> {
    let mut out = Vec::with_capacity(centres.len());
    for &fc in centres {
        let (lo, hi) = third_octave_edges_hz(fc);
        let h = (hi / lo).ln() / FD_POINTS_PER_BAND as f64;
        let mut b = FdBand {
            roughness_ms: 0.0,
            force_ms: 0.0,
            wheel_velocity_ms: 0.0,
            rail_velocity_ms: 0.0,
        };
        for i in 0..FD_POINTS_PER_BAND {
            let f = lo * ((i as f64 + 0.5) * h).exp();
            // dk = (2 pi / V) df = (2 pi f / V) d(ln f)
            let k = TWO_PI * f / v;
            let sk = psd(k) * k * h;
            let (t, aw, ar) = transfer(f)?;
            let w2 = (TWO_PI * f).powi(2);
            b.roughness_ms += sk;
            b.force_ms += sk * t.norm_sqr();
            b.wheel_velocity_ms += sk * (aw * t).norm_sqr() * w2;
            b.rail_velocity_ms += sk * (ar * t).norm_sqr() * w2;
        }
        out.push(b);
    }
    Ok(out)
}

/// [`fd_bands`] with the receptances of `system` at velocity `v` (m/s):
/// `dQ/r` of the continuous track (docs/model.md §6; on a discrete track
/// the moving `p = 0` harmonic of the rail receptance).
///
/// # Errors
/// As [`crate::frequency::receptance_point`].
pub fn fd_bands_of(
    system: &crate::system::System,
    centres: &[f64],
    v: f64,
    psd: impl Fn(f64) -> f64,
) -> Result<Vec<FdBand>, crate::error::Error> {
    fd_bands(centres, v, psd, |f| {
        let p = crate::frequency::receptance_point(system, f, v)?;
        Ok((p.force_per_roughness, p.wheel, p.rail))
    })
}

/// One output line of the sideband model per unit roughness phasor at a
/// roughness frequency `f`: the force `D_p / r` (N/m), the wheel and the
/// rail displacement at the contact (m/m) at `f + p f_L`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SidebandLine {
    /// Sideband index `p`.
    pub p: i64,
    /// `D_p / r`, N/m.
    pub force: Complex64,
    /// Wheel displacement per roughness, m/m.
    pub wheel: Complex64,
    /// Rail displacement at the contact per roughness, m/m.
    pub rail: Complex64,
}

/// The index of the band of `centres` (Hz) holding `f` (Hz), edges
/// `lo <= f < hi`.
fn band_of(centres: &[f64], f: f64) -> Option<usize> {
    centres.iter().position(|&fc| {
        let (lo, hi) = third_octave_edges_hz(fc);
        f >= lo && f < hi
    })
}

/// The frequency-domain band prediction with sidebands (docs/model.md
/// §11.5, §12): each roughness component at `f` (Hz) gives force at
/// `|f + p f_l|` (`f_l = V / L` Hz); a force band's mean square is
/// `sum_p integral S_f(k) |D_p / r|^2 dk` over the roughness frequencies
/// whose `p`-th line falls into it. The roughness is integrated as in
/// [`fd_bands`] over the bands of `source` (Hz, the bands the spectrum
/// covers; `psd` may be 0 on parts of them), the output lines binned into
/// the bands of `centres` (an output line at 0 Hz, the mean, is dropped),
/// on [`FD_SIDEBAND_POINTS_PER_BAND`] points per band.
/// `transfer(f)` gives the lines (see [`SidebandLine`]); it is called in
/// parallel, the sums are taken in a fixed order (the result does not
/// depend on the number of threads). The roughness of a band of `centres`
/// is its own integral on the same points.
///
/// # Errors
/// The first error of `transfer` in the order of the points.
pub fn fd_bands_sidebands<E: Send>(
    centres: &[f64],
    source: &[f64],
    v: f64,
    f_l: f64,
    psd: impl Fn(f64) -> f64 + Sync,
    transfer: impl Fn(f64) -> Result<Vec<SidebandLine>, E> + Sync,
) -> Result<Vec<FdBand>, E> {
    use rayon::prelude::*;
    let mut points = Vec::new();
    for &fc in source {
        let (lo, hi) = third_octave_edges_hz(fc);
        let h = (hi / lo).ln() / FD_SIDEBAND_POINTS_PER_BAND as f64;
        for i in 0..FD_SIDEBAND_POINTS_PER_BAND {
            let f = lo * ((i as f64 + 0.5) * h).exp();
            let k = TWO_PI * f / v;
            let sk = psd(k) * k * h;
            if sk > 0.0 {
                points.push((f, sk));
            }
        }
    }
    let lines: Vec<Result<Vec<SidebandLine>, E>> =
        points.par_iter().map(|&(f, _)| transfer(f)).collect();
    let mut out: Vec<FdBand> = centres
        .iter()
        .map(|_| FdBand {
            roughness_ms: 0.0,
            force_ms: 0.0,
            wheel_velocity_ms: 0.0,
            rail_velocity_ms: 0.0,
        })
        .collect();
    for (&(f, sk), l) in points.iter().zip(lines) {
        if let Some(b) = band_of(centres, f) {
            out[b].roughness_ms += sk;
        }
        for line in l? {
            let fo = (f + line.p as f64 * f_l).abs();
            let Some(b) = band_of(centres, fo) else {
                continue;
            };
            let w2 = (TWO_PI * fo).powi(2);
            out[b].force_ms += sk * line.force.norm_sqr();
            out[b].wheel_velocity_ms += sk * line.wheel.norm_sqr() * w2;
            out[b].rail_velocity_ms += sk * line.rail.norm_sqr() * w2;
        }
    }
    Ok(out)
}

/// Midpoints per band of the frequency-domain integral with sidebands
/// ([`fd_bands_sidebands`]): each point costs a sideband solve (`2P + 1`
/// receptance harmonics of the periodic track); 64 points put 8 across the
/// half-power width of the sharpest peak (3 % of its frequency), where
/// the midpoint rule errs by about `(h / width)^2 / 24`, below 0.01 dB.
pub const FD_SIDEBAND_POINTS_PER_BAND: usize = 64;

/// The band mean squares of lines `(f Hz, mean square)` in the bands of
/// `centres` (Hz).
pub fn line_bands(centres: &[f64], lines: &[(f64, f64)]) -> Vec<f64> {
    let mut out = vec![0.0; centres.len()];
    for &(f, ms) in lines {
        if let Some(b) = band_of(centres, f) {
            out[b] += ms;
        }
    }
    out
}

/// The frequency domain of a random profile on a periodic track: the
/// roughness response with sidebands ([`fd_bands_sidebands`]) about the
/// parametric steady state of the harmonic balance
/// ([`crate::frequency::sidebands::balance_compliance`], `P` sidebands each
/// side and `M` rail harmonics), and the parametric force's band mean
/// squares (its lines at `n V / L`, `2 |D_n|^2` each), N^2.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicFd {
    /// The roughness response per band.
    pub bands: Vec<FdBand>,
    /// The parametric force per band (smooth rail), N^2.
    pub parametric_force_ms: Vec<f64>,
    /// Sidebands each side `P`.
    pub sidebands: usize,
}

/// [`PeriodicFd`] of `system` on its periodic track `pt` at `v` (m/s) for
/// the output bands `centres` and the roughness bands `source` (Hz), with
/// `p` sidebands and `m` rail harmonics.
///
/// # Errors
/// As [`crate::frequency::sidebands::balance_compliance`] (loss of contact
/// in the parametric state) and [`crate::frequency::sidebands::sideband_response`].
#[allow(clippy::too_many_arguments)]
pub fn fd_bands_periodic(
    system: &crate::system::System,
    pt: &dyn crate::track::PeriodicTrack,
    centres: &[f64],
    source: &[f64],
    v: f64,
    p: usize,
    m: usize,
    psd: impl Fn(f64) -> f64 + Sync,
) -> Result<PeriodicFd, crate::error::Error> {
    use crate::frequency::sidebands::{balance_compliance, sideband_response};
    let (c, d) = balance_compliance(system, pt, v, p, m)?;
    let f_l = v / pt.spacing_m();
    let pb = (d.len() / 2) as i64;
    let par: Vec<(f64, f64)> = (1..=pb)
        .map(|n| (n as f64 * f_l, 2.0 * d[(n + pb) as usize].norm_sqr()))
        .collect();
    let one = Complex64::new(1.0, 0.0);
    let bands = fd_bands_sidebands(
        centres,
        source,
        v,
        f_l,
        psd,
        |f| -> Result<_, crate::error::Error> {
            let s = sideband_response(system, pt, TWO_PI * f, v, &c)?;
            let pi = s.sidebands() as i64;
            let lines = (-pi..=pi)
                .map(|q| {
                    let w = TWO_PI * (f + q as f64 * f_l);
                    let aw = if w < 0.0 {
                        system.wheel_receptance(-w).conj()
                    } else {
                        system.wheel_receptance(w)
                    };
                    let dq = s.at(q);
                    // the contact law of row q: rail = delta_q0 - alpha_w D_q - sum_n c_{q-n} D_n
                    let mut rail = if q == 0 {
                        one
                    } else {
                        Complex64::new(0.0, 0.0)
                    } - aw * dq;
                    for n in -pi..=pi {
                        rail -= c[(q - n + 2 * pi) as usize] * s.at(n);
                    }
                    SidebandLine {
                        p: q,
                        force: dq,
                        wheel: aw * dq,
                        rail,
                    }
                })
                .collect();
            Ok(lines)
        },
    )?;
    Ok(PeriodicFd {
        bands,
        parametric_force_ms: line_bands(centres, &par),
        sidebands: p,
    })
}

/// A loss-of-contact interval, s: `(start, end)` of consecutive samples
/// with `Q <= 0` (end one step past the last).
pub fn loss_of_contact_intervals(q: &[f64], dt: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, &x) in q.iter().enumerate() {
        match (x <= 0.0, start) {
            (true, None) => start = Some(i),
            (false, Some(s)) => {
                out.push((s as f64 * dt, i as f64 * dt));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        out.push((s as f64 * dt, q.len() as f64 * dt));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sine on a bin: the periodogram is exact to rounding.
    const BIN_TOL: f64 = 1e-12;

    /// Velocity power a drift may leave in a band far from the sine,
    /// relative to the sine's: the end-point line also takes off the
    /// on-bin sine's own end difference `a sin(2 pi k / N)`, a sawtooth
    /// leaving `4 / N^2` of the line's velocity power per bin (6e-8 at
    /// N = 8192), 4.4e-5 over the 740 bins of the 39 kHz band (without the
    /// line the drift's jump leaves 1e4 of the line there).
    const DRIFT_FLOOR: f64 = 1e-4;
    /// The sine's own band: the same sawtooth's share in it, `2 x 0.3 /
    /// (pi k)` = 5e-4.
    const LINE_TOL: f64 = 1e-3;

    #[test]
    fn a_drifting_displacement_has_no_velocity_floor() {
        // a sine on a bin riding on a drift (the free wheelset's
        // displacement): the velocity band of the sine is (2 pi f0 a)^2 / 2
        // and the bands above hold nothing (the drift's jump in the
        // periodic extension would put a flat velocity floor there)
        let (n, dt) = (8192, 1e-5);
        let f0 = 400.0 / (n as f64 * dt); // bin 400: 4.88 kHz / 10
        let a = 1e-6;
        let z: Vec<f64> = (0..n)
            .map(|i| {
                let t = i as f64 * dt;
                a * (TWO_PI * f0 * t).sin() + 3e-3 * t
            })
            .collect();
        let centres = [f0, 4.0 * f0, 8.0 * f0];
        let b = td_bands(&centres, dt, &z, &z, &z, &z);
        let ms = |db: f64| 1e-18 * 10f64.powf(db / 10.0);
        let expected = 0.5 * (TWO_PI * f0 * a).powi(2);
        let e = ms(b.wheel_velocity_db[0]) / expected - 1.0;
        assert!(e.abs() < LINE_TOL, "{e}");
        for (fc, db) in centres.iter().zip(&b.wheel_velocity_db).skip(1) {
            assert!(ms(*db) <= DRIFT_FLOOR * expected, "band {fc}: {db} dB");
        }
    }

    #[test]
    fn a_sine_on_a_bin_is_its_mean_square_in_its_band() {
        let (n, dt) = (4096, 1e-4);
        let f0 = 100.0 / (n as f64 * dt) * 4.0; // bin 400: 976.6 Hz
        let y: Vec<f64> = (0..n)
            .map(|i| 3.0 * (TWO_PI * f0 * i as f64 * dt).sin() + 7.0)
            .collect();
        let c = crate::math::bands::third_octave_centres_hz(800.0, 1250.0);
        let ms = band_mean_squares(&periodogram(&y, dt), &c, |_| 1.0);
        let total: f64 = ms.iter().sum();
        assert!((total / 4.5 - 1.0).abs() < BIN_TOL, "{ms:?}");
        // velocity weighting: (2 pi f0)^2 a^2 / 2
        let vs: f64 = band_mean_squares(&periodogram(&y, dt), &c, |f| (TWO_PI * f).powi(2))
            .iter()
            .sum();
        assert!((vs / (4.5 * (TWO_PI * f0).powi(2)) - 1.0).abs() < BIN_TOL);
        assert!((level_db(1e-12, ROUGHNESS_REF_M)).abs() < 1e-12);
    }

    #[test]
    fn intervals_of_lost_contact() {
        let q = [1.0, 0.0, 0.0, 2.0, 0.0, 1.0, 0.0];
        let iv = loss_of_contact_intervals(&q, 0.5);
        assert_eq!(iv, vec![(0.5, 1.5), (2.0, 2.5), (3.0, 3.5)]);
    }

    /// The midpoint sums of `c / k` over whole bands are exact to rounding.
    const SUM_TOL: f64 = 1e-9;

    #[test]
    fn a_sideband_carries_its_roughness_into_the_band_it_lands_in() {
        // S(k) = c / k on the 100 Hz band; the force line p = +1 at f + 1 kHz
        // (|D_1 / r| = 3) lands in the 1 kHz band, p = 0 (|D_0 / r| = 2) stays
        let centres = crate::math::bands::third_octave_centres_hz(100.0, 1000.0);
        let source = crate::math::bands::third_octave_centres_hz(100.0, 100.0);
        let zero = Complex64::new(0.0, 0.0);
        let b = fd_bands_sidebands::<()>(
            &centres,
            &source,
            30.0,
            1000.0,
            |k| 1e-12 / k,
            |_| {
                Ok(vec![
                    SidebandLine {
                        p: 0,
                        force: Complex64::new(2.0, 0.0),
                        wheel: zero,
                        rail: zero,
                    },
                    SidebandLine {
                        p: 1,
                        force: Complex64::new(0.0, 3.0),
                        wheel: zero,
                        rail: Complex64::new(1.0, 0.0),
                    },
                ])
            },
        )
        .unwrap();
        let want = 1e-12 * 0.1 * 10f64.ln();
        let last = centres.len() - 1;
        assert!((b[0].roughness_ms / want - 1.0).abs() < SUM_TOL);
        assert!((b[0].force_ms / (4.0 * want) - 1.0).abs() < SUM_TOL);
        assert!((b[last].force_ms / (9.0 * want) - 1.0).abs() < SUM_TOL);
        assert_eq!(b[last].roughness_ms, 0.0);
        assert_eq!(b[1].force_ms, 0.0);
        // the rail line is weighted by its own frequency, (2 pi (f + 1 kHz))^2
        let w2lo = (TWO_PI * (1000.0 + 100.0 / 10f64.powf(0.05))).powi(2);
        let w2hi = (TWO_PI * (1000.0 + 100.0 * 10f64.powf(0.05))).powi(2);
        assert!(b[last].rail_velocity_ms > want * w2lo && b[last].rail_velocity_ms < want * w2hi);
        // parametric lines are binned the same way
        let l = line_bands(&centres, &[(1000.0, 2.0), (100.0, 1.0), (1e5, 7.0)]);
        assert_eq!((l[0], l[last]), (1.0, 2.0));
        assert_eq!(l.iter().sum::<f64>(), 3.0);
    }

    #[test]
    fn fd_band_of_a_flat_transfer_is_the_roughness_band() {
        // S(k) = c / k: the band integral is c ln(10^0.1)
        let c = crate::math::bands::third_octave_centres_hz(100.0, 100.0);
        let b = fd_bands::<()>(
            &c,
            30.0,
            |k| 1e-12 / k,
            |_| {
                Ok((
                    Complex64::new(2.0, 0.0),
                    Complex64::new(0.0, 0.0),
                    Complex64::new(0.0, 0.0),
                ))
            },
        )
        .unwrap();
        let want = 1e-12 * 0.1 * 10f64.ln();
        assert!((b[0].roughness_ms / want - 1.0).abs() < 1e-9);
        assert!((b[0].force_ms / (4.0 * want) - 1.0).abs() < 1e-9);
    }
}
