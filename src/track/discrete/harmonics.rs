//! Moving-load receptance harmonics `alpha_p(Omega, V)` of the periodic
//! track (docs/model.md §11.3).
//!
//! The moving load `e^{i Omega t} delta(x - V t)` is a superposition of
//! waves `e^{-i k x}` at `w = Omega + k V`. The periodic track answers one
//! such wave with the Floquet series `sum_j U_j e^{-i (k + 2 pi j / L) x}`,
//! `U_j = (delta_j0 - K_s u_0 / L) H0(k + 2 pi j / L, w)`,
//! `u_0 = H0(k, w) / (1 + K_s S0(k, w))`, where `H0 = 1 / D_rail` and
//! `S0(k, w) = (1/L) sum_j H0(k + 2 pi j / L, w) = sum_n G0(n L, w) e^{-i k n L}`
//! (closed form: geometric series of the two free waves). At the load,
//! `x = V t`, the harmonic `p = -j` appears:
//!
//! `alpha_p = (1/2pi) int [delta_p0 H0(k) - K_s H0(k) H0(k - 2 pi p / L) / (L (1 + K_s S0))] dk`.
//!
//! For `p = 0` the two parts are combined into one integrand,
//! `H0 (1 + K_s S0 - K_s H0 / L) / (1 + K_s S0)`, finite where `H0` is not
//! (at `k = 0` when `w = 0`, at the free-rail poles of an undamped rail).
//! The integral runs over the real line split at the Brillouin-zone edges
//! `(2 n + 1) pi / L`, `|n| <= M + 2`, at `k = 0`, at `w = 0`
//! (`k = -Omega / V`) and, at `V = 0`, at the real parts of the Floquet
//! wavenumbers in every zone; the tails are mapped to finite intervals
//! (the Timoshenko integrand decays only like `k^-2`: its leading term,
//! `Tail`, is integrated over the tails in closed form and only the
//! remainder by quadrature; on a Timoshenko rail the zones `|n| <= M`
//! start in `TIMOSHENKO_ZONE_SPLIT` parts). Adaptive
//! Gauss-Kronrod 7/15, all harmonics from the same evaluations, to the
//! relative tolerance [`HarmonicsOptions::rel_tol`] of `max_p |alpha_p|`.
//!
//! Cost: the integrand ([`super::integrand`]) computes what depends on `w`
//! alone once per evaluation point at `V > 0` (for the rule's 15 points
//! side by side) and once per call at `V = 0`; the lattice sum then needs
//! one cosine and the harmonics one quotient each.
//! [`receptance_harmonics_grid`] computes a
//! frequency grid in parallel blocks, each frequency of a block after the
//! first starting from the first one's converged partition (it skips the
//! coarse levels of the bisection).

// Index loops over small fixed-size matrices read as the formulas they code.
#![allow(clippy::needless_range_loop)]

use std::f64::consts::PI;

use num_complex::Complex64;

use super::integrand::{clamp_frequency, AtFrequency, Integrand};
use super::quadrature::{integrate_pieces, partition, split_at, Kind, Partition};
use super::tail::Tail;
use super::{names, DiscreteTrack};
use crate::error::{Error, ParameterError};
use crate::track::check_velocity_below;

/// Largest accepted harmonic count `M`.
pub const MAX_HARMONICS: usize = 64;

/// `|w|` (rad/s) below which the integrand is evaluated at this frequency
/// instead (the free-wave closed form of `S0` is singular at `w = 0`, the
/// integrand is not): an `O(1e-3 / w_track)` relative effect on a point of
/// zero measure.
pub(super) const W_MIN: f64 = 1e-3;

/// Zones beyond `M` on each side that carry break points.
const EXTRA_ZONES: usize = 2;

/// Accuracy controls of the harmonics quadrature.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HarmonicsOptions {
    /// Relative tolerance of the summed error estimate, of `max_p |alpha_p|`.
    pub rel_tol: f64,
    /// Largest number of integrand evaluations.
    pub max_evaluations: usize,
}

impl Default for HarmonicsOptions {
    /// `rel_tol = 1e-5` (on the conservative `|K15 - G7|` estimate; the
    /// actual error, measured against `rel_tol = 1e-10`, was at most
    /// 3.5e-7 of `alpha_0` for UIC60 on pads and sleepers, 0..2 kHz, 30 m/s;
    /// over 1080 cases of four discrete tracks, both rail beams,
    /// `|f| <= 5` kHz, `V = 0..100` m/s, at most 1.1e-6, Timoshenko 5.5e-7;
    /// over another 1080, six tracks, 36 frequencies `-4..5` kHz and around
    /// the pinned-pinned one, five speeds `0..100` m/s, at most 7.4e-7 of
    /// `max_p |alpha_p|`, Timoshenko 5.4e-7),
    /// `max_evaluations = 400_000`.
    fn default() -> Self {
        HarmonicsOptions {
            rel_tol: 1e-5,
            max_evaluations: 400_000,
        }
    }
}

/// The harmonics `alpha_p(Omega, V)`, `p = -M..M` (index `p + M`), m/N, of
/// the track at `Omega` (rad/s, any sign) and `V` (m/s, `0 <= V < V_cr`).
///
/// # Errors
/// [`ParameterError`] for `V` not finite, negative or not below the
/// critical speed, `M > MAX_HARMONICS`, `Omega` not finite, or a lossless
/// track (the integrand then has poles on the real axis: give the pads or
/// the rail some damping); [`crate::NumericalError`] if the quadrature
/// does not converge.
pub fn receptance_harmonics(
    track: &DiscreteTrack,
    omega: f64,
    v: f64,
    m: usize,
    opts: &HarmonicsOptions,
) -> Result<Vec<Complex64>, Error> {
    harmonics_with_estimate(track, omega, v, m, opts).map(|h| h.values)
}

/// The harmonics with the quadrature's error estimate and cost.
#[derive(Debug, Clone, PartialEq)]
pub struct Harmonics {
    /// `alpha_p(Omega, V)`, `p = -M..M` (index `p + M`), m/N.
    pub values: Vec<Complex64>,
    /// Summed error estimate (largest over `p`), m/N.
    pub error_estimate: f64,
    /// Integrand evaluations used.
    pub evaluations: usize,
}

/// As [`receptance_harmonics`], with the error estimate and the cost.
///
/// # Errors
/// As [`receptance_harmonics`].
pub fn harmonics_with_estimate(
    track: &DiscreteTrack,
    omega: f64,
    v: f64,
    m: usize,
    opts: &HarmonicsOptions,
) -> Result<Harmonics, Error> {
    check_arguments(track, v, m)?;
    harmonics_from(track, omega, v, m, opts, None).map(|(h, _)| h)
}

/// Frequencies per block of [`receptance_harmonics_grid`]: a block is
/// computed in order by one thread, every frequency after the first
/// starting from the first one's converged partition.
pub const GRID_BLOCK: usize = 8;

/// The harmonics `alpha_p(Omega_i, V)`, `p = -M..M` (index `p + M`), m/N,
/// at every frequency of `omegas` (rad/s, any sign and order) for one
/// velocity `V` (m/s): element `i` of the result belongs to `omegas[i]`.
///
/// The frequencies are taken in blocks of [`GRID_BLOCK`] consecutive
/// entries, in parallel (rayon); within a block every frequency after the
/// first starts its adaptive quadrature from the first one's converged
/// partition instead of the break points alone (at `V > 0`; at `V = 0`
/// every frequency starts afresh). Each result meets the same tolerance as
/// [`receptance_harmonics`] (it agrees with it to that tolerance, not
/// bit for bit), and the results do not depend on the number of threads.
/// Neighbouring frequencies (a sorted grid) profit most.
///
/// # Errors
/// As [`receptance_harmonics`], for the first failing frequency in
/// `omegas`' order.
pub fn receptance_harmonics_grid(
    track: &DiscreteTrack,
    omegas: &[f64],
    v: f64,
    m: usize,
    opts: &HarmonicsOptions,
) -> Result<Vec<Vec<Complex64>>, Error> {
    use rayon::prelude::*;
    check_arguments(track, v, m)?;
    let blocks: Vec<Result<Vec<Vec<Complex64>>, Error>> = omegas
        .par_chunks(GRID_BLOCK)
        .map(|block| {
            let mut out = Vec::with_capacity(block.len());
            let mut start: Option<Partition> = None;
            for &omega in block {
                let (h, part) = harmonics_from(track, omega, v, m, opts, start.as_ref())?;
                if v > 0.0 && start.is_none() {
                    start = Some(part);
                }
                out.push(h.values);
            }
            Ok(out)
        })
        .collect();
    let mut all = Vec::with_capacity(omegas.len());
    for b in blocks {
        all.extend(b?);
    }
    Ok(all)
}

/// The checks of [`receptance_harmonics`] that do not depend on `Omega`.
fn check_arguments(track: &DiscreteTrack, v: f64, m: usize) -> Result<(), Error> {
    check_velocity_below(v, track.v_cr)?;
    if m > MAX_HARMONICS {
        return Err(ParameterError::OutOfRange {
            parameter: names::HARMONICS.into(),
            value: m as f64,
            unit: "",
            min: 0.0,
            max: MAX_HARMONICS as f64,
        }
        .into());
    }
    if track.lossless {
        return Err(ParameterError::Inconsistent {
            parameter: names::PAD_DAMPING.into(),
            reason: "the moving-load harmonics need a damped track (pad, foundation or rail \
                     damping > 0): on a lossless track the wavenumber integrand has poles on \
                     the real axis"
                .into(),
        }
        .into());
    }
    Ok(())
}

/// The harmonics at one frequency (arguments checked by
/// [`check_arguments`]), starting from the break points or, when given,
/// from `start` (a converged partition of a neighbouring frequency at the
/// same `V` and `M`; the break at `w = 0` is added to it); also returns
/// the converged partition. The quadrature runs compiled for the widest
/// instruction set the CPU has ([`crate::math::simd::dispatch`]: the same
/// results bit for bit).
fn harmonics_from(
    track: &DiscreteTrack,
    omega: f64,
    v: f64,
    m: usize,
    opts: &HarmonicsOptions,
    start: Option<&Partition>,
) -> Result<(Harmonics, Partition), Error> {
    /// The arguments, in order, run by [`crate::math::simd::dispatch`].
    struct Job<'a>(
        &'a DiscreteTrack,
        f64,
        f64,
        usize,
        &'a HarmonicsOptions,
        Option<&'a Partition>,
    );
    impl pulp::WithSimd for Job<'_> {
        type Output = Result<(Harmonics, Partition), Error>;
        #[inline(always)]
        fn with_simd<S: pulp::Simd>(self, _: S) -> Self::Output {
            let Job(track, omega, v, m, opts, start) = self;
            harmonics_from_body(track, omega, v, m, opts, start)
        }
    }
    crate::math::simd::dispatch(Job(track, omega, v, m, opts, start))
}

/// [`harmonics_from`]'s work, inlined into its dispatch.
#[inline(always)]
fn harmonics_from_body(
    track: &DiscreteTrack,
    omega: f64,
    v: f64,
    m: usize,
    opts: &HarmonicsOptions,
    start: Option<&Partition>,
) -> Result<(Harmonics, Partition), Error> {
    if !omega.is_finite() {
        return Err(ParameterError::NotFinite {
            parameter: "frequency Omega".into(),
            value: omega,
            unit: "rad/s",
        }
        .into());
    }
    let l = track.p.spacing_m;
    let g = 2.0 * PI / l;

    let n = 2 * m + 1;
    let kmax = (2 * (m + EXTRA_ZONES) + 1) as f64 * PI / l;
    let ends = (-kmax, kmax);
    let part = match start {
        Some(p) => {
            let mut p = p.clone();
            if v > 0.0 {
                split_at(&mut p, -omega / v);
            }
            p
        }
        None => {
            let part = partition(&break_points(track, omega, v, m));
            if track.p.rail.shear.is_some() {
                split_zones(part, (2 * m + 1) as f64 * PI / l, TIMOSHENKO_ZONE_SPLIT)
            } else {
                part
            }
        }
    };
    let inv2pi = 1.0 / (2.0 * PI);
    // at V = 0 the frequency, so everything but the lattice sum, is fixed
    let fixed = (v == 0.0).then(|| AtFrequency::new(track, clamp_frequency(omega)));
    // the rail's own decay (k^-2 Timoshenko, k^-4 Euler-Bernoulli),
    // integrated over the tails in closed form
    let tail = Tail::new(track, omega, v, kmax);
    let integrand = Integrand {
        track,
        omega,
        v,
        m,
        g,
        kmax,
        fixed,
        tail: &tail,
    };
    let (r, part) = integrate_pieces(
        integrand,
        n,
        ends,
        &part,
        opts.rel_tol,
        0.0,
        opts.max_evaluations,
    )?;
    let mut values = r.value;
    values[m] += inv2pi * tail.integral();
    Ok((
        Harmonics {
            values,
            error_estimate: r.error,
            evaluations: r.evaluations,
        },
        part,
    ))
}

/// Equal parts into which the starting pieces of the zones `|n| <= M` are
/// split on a Timoshenko rail: there each zone holds the peak of its own
/// harmonic `H0(k - 2 pi n / L)` (decaying only like `k^-2`) and was
/// bisected to 5..12 pieces at 1..2 kHz, so the coarse first levels were
/// evaluated in vain (measured: 5 % fewer evaluations over 0..5 kHz,
/// 0..100 m/s; on an Euler-Bernoulli rail the outer zones converge at one
/// piece and a split costs more than it saves).
const TIMOSHENKO_ZONE_SPLIT: usize = 3;

/// `part` with every plain piece inside `|k| <= k_m` (1/m) split into
/// `parts` equal pieces (the ends kept exactly).
fn split_zones(part: Partition, k_m: f64, parts: usize) -> Partition {
    let inner = k_m * (1.0 + 1e-12);
    let mut out = Vec::with_capacity(part.len() * parts);
    for (a, b, kind) in part {
        if kind == Kind::Plain && a.abs() <= inner && b.abs() <= inner {
            let at = |i: usize| match i {
                0 => a,
                i if i == parts => b,
                i => a + (b - a) * i as f64 / parts as f64,
            };
            out.extend((0..parts).map(|i| (at(i), at(i + 1), kind)));
        } else {
            out.push((a, b, kind));
        }
    }
    out
}

/// The break points of the wavenumber integral (1/m, sorted): the
/// Brillouin-zone edges `(2 n + 1) pi / L`, `|n| <= M + 2`, `k = 0`, the
/// wavenumber of `w = 0` (`k = -Omega / V`) and, at `V = 0`, the real parts
/// of the Floquet wavenumbers in every zone.
fn break_points(track: &DiscreteTrack, omega: f64, v: f64, m: usize) -> Vec<f64> {
    let l = track.p.spacing_m;
    let g = 2.0 * PI / l;
    let zones = m + EXTRA_ZONES;
    let mut breaks: Vec<f64> = (0..=zones)
        .flat_map(|j| {
            let e = (2 * j + 1) as f64 * PI / l;
            [e, -e]
        })
        .collect();
    breaks.push(0.0);
    let kmax = (2 * zones + 1) as f64 * PI / l;
    if v > 0.0 {
        let k0 = -omega / v;
        if k0.abs() < kmax {
            breaks.push(k0);
        }
    } else if omega.abs() >= W_MIN {
        let mu = track.floquet_waves(omega).mu;
        for mr in mu {
            let kr = mr.im / l;
            for j in -(zones as i64)..=(zones as i64) {
                for s in [kr, -kr] {
                    let kk = s + j as f64 * g;
                    if kk.abs() < kmax {
                        breaks.push(kk);
                    }
                }
            }
        }
    }
    breaks.sort_by(f64::total_cmp);
    breaks.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * kmax);
    breaks
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use crate::track::discrete::lattice::{csqrt, lattice_regular, Flexibility};

    /// The dispatched quadrature ([`crate::math::simd::dispatch`], AVX2 on
    /// a CPU that has it) against its body compiled for the baseline: the
    /// same harmonics, error estimate and evaluations, bit for bit, on both
    /// rails and supports, at rest and moving, both signs of `Omega`.
    #[test]
    fn dispatched_harmonics_are_bit_identical_to_the_baseline() {
        let opts = HarmonicsOptions::default();
        for (name, track) in presets() {
            for (f, v) in [(300.0, 84.0), (-1200.0, 40.0), (950.0, 0.0)] {
                let w = 2.0 * PI * f;
                let (a, pa) = harmonics_from(&track, w, v, 4, &opts, None).unwrap();
                let (b, pb) = harmonics_from_body(&track, w, v, 4, &opts, None).unwrap();
                let bits = |h: &Harmonics| -> Vec<u64> {
                    h.values
                        .iter()
                        .flat_map(|c| [c.re.to_bits(), c.im.to_bits()])
                        .chain([h.error_estimate.to_bits(), h.evaluations as u64])
                        .collect()
                };
                assert_eq!(bits(&a), bits(&b), "{name} at {f} Hz, {v} m/s");
                assert_eq!(pa, pb, "{name} at {f} Hz, {v} m/s: partitions");
            }
        }
    }
    use crate::track::discrete::{DiscreteTrackParams, SupportMass};
    use crate::track::rail::RailBeam;

    /// Harmonics of the quadrature against the `rel_tol = 1e-10` reference,
    /// relative to `|alpha_0|`: the bound of `tests/discrete_track.rs`
    /// (the default tolerance 1e-5 is on the conservative `|K15 - G7|`
    /// estimate; the largest actual error observed on these tracks,
    /// 0..5 kHz, 0..100 m/s, was 9.3e-7).
    const HARMONICS_ACTUAL_REL: f64 = 1e-6;

    /// The rails and supports of `wheelrail params --preset slab-discrete`
    /// and `--preset ballasted-discrete`, each with both rail beams (also
    /// the table's tests).
    pub(in crate::track::discrete) fn presets() -> Vec<(&'static str, DiscreteTrack)> {
        let eb = RailBeam::euler_bernoulli(60.0, 6.4e6)
            .unwrap()
            .with_damping_time(3e-6)
            .unwrap();
        let ti = RailBeam::timoshenko(60.0, 6.4e6, 2.49e8, 0.24)
            .unwrap()
            .with_damping_time(3e-6)
            .unwrap();
        let slab = |rail| DiscreteTrackParams {
            rail,
            spacing_m: 0.65,
            pad_stiffness_n_per_m: 9.1e7,
            pad_damping_n_s_per_m: 43550.0,
            support_mass: Some(SupportMass {
                mass_kg: 585.0,
                foundation_stiffness_n_per_m: 9.75e7,
                foundation_damping_n_s_per_m: 65000.0,
            }),
        };
        let ballasted = |rail| DiscreteTrackParams {
            rail,
            spacing_m: 0.6,
            pad_stiffness_n_per_m: 2e8,
            pad_damping_n_s_per_m: 30000.0,
            support_mass: Some(SupportMass {
                mass_kg: 150.0,
                foundation_stiffness_n_per_m: 1e8,
                foundation_damping_n_s_per_m: 80000.0,
            }),
        };
        vec![
            ("slab-discrete EB", DiscreteTrack::new(&slab(eb)).unwrap()),
            (
                "slab-discrete Timoshenko",
                DiscreteTrack::new(&slab(ti)).unwrap(),
            ),
            (
                "ballasted-discrete EB",
                DiscreteTrack::new(&ballasted(eb)).unwrap(),
            ),
            (
                "ballasted-discrete Timoshenko",
                DiscreteTrack::new(&ballasted(ti)).unwrap(),
            ),
        ]
    }

    fn max_rel(h: &[Complex64], r: &[Complex64], m: usize) -> f64 {
        h.iter()
            .zip(r)
            .map(|(a, b)| (a - b).norm())
            .fold(0.0, f64::max)
            / r[m].norm()
    }

    #[test]
    fn csqrt_is_the_principal_root() {
        for z in [
            Complex64::new(3.0, 4.0),
            Complex64::new(-3.0, 4.0),
            Complex64::new(-3.0, -4.0),
            Complex64::new(-2.0, 0.0),
            Complex64::new(-2.0, -0.0),
            Complex64::new(1e-30, -5e20),
            Complex64::new(0.0, 0.0),
        ] {
            let (a, b) = (csqrt(z), z.sqrt());
            assert!((a - b).norm() <= 1e-15 * b.norm(), "{z}: {a} vs {b}");
            assert_eq!(a.im.is_sign_negative(), b.im.is_sign_negative(), "{z}");
        }
    }

    /// The stated accuracy of the default options, single frequency and
    /// grid, on the discrete presets against `rel_tol = 1e-10`: both rail
    /// beams, `V = 0, 10, 50, 100` m/s, 0..5 kHz and around the
    /// pinned-pinned frequency; the error estimate bounds the error.
    #[test]
    fn harmonics_meet_the_stated_accuracy_on_the_discrete_presets() {
        let m = 8;
        let fine = HarmonicsOptions {
            rel_tol: 1e-10,
            max_evaluations: 4_000_000,
        };
        let opts = HarmonicsOptions::default();
        let mut worst: f64 = 0.0;
        for (name, t) in presets() {
            let fpp = t.pinned_pinned_frequency_hz();
            for v in [0.0, 10.0, 50.0, 100.0] {
                for f in [
                    0.0,
                    30.0,
                    250.0,
                    800.0,
                    0.995 * fpp,
                    1.005 * fpp,
                    2500.0,
                    5000.0,
                ] {
                    let w = 2.0 * PI * f;
                    let r = harmonics_with_estimate(&t, w, v, m, &fine).unwrap();
                    let h = harmonics_with_estimate(&t, w, v, m, &opts).unwrap();
                    let e = max_rel(&h.values, &r.values, m);
                    assert!(e <= HARMONICS_ACTUAL_REL, "{name} V = {v} f = {f}: {e:e}");
                    assert!(
                        h.error_estimate >= e * r.values[m].norm(),
                        "{name} V = {v} f = {f}: the estimate bounds the error"
                    );
                    // the same frequency as the second of a grid block
                    let g = receptance_harmonics_grid(&t, &[w - 40.0, w], v, m, &opts).unwrap();
                    let eg = max_rel(&g[1], &r.values, m);
                    assert!(
                        eg <= HARMONICS_ACTUAL_REL,
                        "{name} V = {v} f = {f}: grid {eg:e}"
                    );
                    worst = worst.max(e).max(eg);
                }
            }
        }
        eprintln!("largest error of the harmonics against rel_tol = 1e-10: {worst:e}");
    }

    /// The grid equals the single-frequency harmonics to the quadrature
    /// tolerance, and does not depend on the number of threads (bit for
    /// bit).
    #[test]
    fn grid_agrees_with_single_frequencies_for_any_thread_count() {
        let (_, t) = presets().swap_remove(3);
        let m = 4;
        let opts = HarmonicsOptions::default();
        let ws: Vec<f64> = (0..21)
            .map(|i| 2.0 * PI * (10.0 + 97.0 * i as f64))
            .collect();
        let run = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| receptance_harmonics_grid(&t, &ws, 40.0, m, &opts).unwrap())
        };
        let one = run(1);
        assert_eq!(one, run(3), "thread count changed the grid");
        assert_eq!(one.len(), ws.len());
        for (w, g) in ws.iter().zip(&one) {
            let h = receptance_harmonics(&t, *w, 40.0, m, &opts).unwrap();
            assert_eq!(g.len(), 2 * m + 1);
            // each within the tolerance of the truth
            assert!(max_rel(g, &h, m) <= 2.0 * HARMONICS_ACTUAL_REL, "{w}");
        }
        // errors: as the single-frequency call, the first failing frequency
        assert!(receptance_harmonics_grid(&t, &[1.0, f64::NAN], 40.0, m, &opts).is_err());
        assert!(receptance_harmonics_grid(&t, &ws, 40.0, MAX_HARMONICS + 1, &opts).is_err());
        assert_eq!(
            receptance_harmonics_grid(&t, &[], 40.0, m, &opts).unwrap(),
            Vec::<Vec<Complex64>>::new()
        );
    }

    /// The closed-form tail integral of [`Tail`] against adaptive
    /// quadrature of its integrand (`rel_tol` 1e-12 of the quadrature, a
    /// margin for its rounding over the mapped tails).
    const TAIL_CLOSED_VS_QUADRATURE: f64 = 1e-10;

    /// `H_inf` against the rail flexibility at `|k| = 1000 K`: the next
    /// terms are `O(w / (V k))` and `O(1 / (k^2 L_shear^2))` relative, there
    /// below 1e-6.
    const TAIL_ASYMPTOTE: f64 = 1e-5;

    #[test]
    fn tail_integral_matches_quadrature() {
        let mut rails = vec![];
        for (name, t) in presets().into_iter().take(2) {
            rails.push((name, t.p));
            // no rail damping (b = 0)
            let mut p = t.p;
            p.rail.damping_time_s = 0.0;
            rails.push((name, p));
        }
        for (name, p) in rails {
            let track = DiscreteTrack::new(&p).unwrap();
            let kk = 21.0 * PI / p.spacing_m;
            for (omega, v) in [
                (2.0 * PI * 800.0, 30.0),
                (-2.0 * PI * 3000.0, 100.0),
                (2.0 * PI * 20.0, 300.0),
                (2.0 * PI * 1500.0, 0.0),
                (0.0, 1e-3),
            ] {
                let tail = Tail::new(&track, omega, v, kk);
                let f = |k: f64| {
                    if k.abs() > kk {
                        tail.leading(k)
                    } else {
                        Complex64::new(0.0, 0.0)
                    }
                };
                let q = crate::math::quad::integrate(f, &[-kk, kk], true, 1e-12, 0.0, 1_000_000)
                    .unwrap();
                let c = tail.integral();
                let tau = p.rail.damping_time_s;
                assert!(
                    (c - q.value).norm() <= TAIL_CLOSED_VS_QUADRATURE * c.norm(),
                    "{name} tau = {tau} Omega = {omega} V = {v}: {c} vs {}",
                    q.value
                );
                // and it is the rail's flexibility far out
                for k in [1e3 * kk, -1e3 * kk] {
                    let h0 = Flexibility::new(&p.rail, omega + k * v).at(k);
                    let e = (tail.leading(k) - h0).norm() / h0.norm();
                    assert!(e <= TAIL_ASYMPTOTE, "{name} tau = {tau} k = {k}: {e:e}");
                }
            }
        }
    }

    /// The series and the closed form of `D(u, v)` agree where both are
    /// accurate (near the series radius the closed form loses about
    /// `1e-16 / |v^2 - u^2|^2` relative).
    const SERIES_VS_CLOSED: f64 = 1e-11;

    #[test]
    fn lattice_regular_series_matches_the_closed_form() {
        for (u, v) in [
            (Complex64::new(0.55, -0.02), 0.3),
            (Complex64::new(0.4, -0.3), -0.58),
            (Complex64::new(0.1, -0.5), 0.2),
        ] {
            let series = lattice_regular(u, v);
            let vc = Complex64::new(v, 0.0);
            let closed = u.sin() / (u.cos() - vc.cos()) - 2.0 * u / (vc * vc - u * u);
            assert!(
                (series - closed).norm() <= SERIES_VS_CLOSED * closed.norm(),
                "{u} {v}: {series} vs {closed}"
            );
        }
        // the limit u, v -> 0: D -> u / 6
        let u = Complex64::new(1e-6, -1e-7);
        let d = lattice_regular(u, 2e-6);
        assert!((d - u / 6.0).norm() <= 1e-9 * (u / 6.0).norm());
    }
}
