//! The contact response on the periodic (discretely supported) track
//! (docs/model.md §11.4): the combined kernel of the wheel and `g_0`, plus
//! the modulated harmonics `p = 1..M`,
//!
//! `z_r,n - z_w,n = sum_j (w_w + w^0)_{n-j} dq_j + 2 Re sum_{p>=1} e^{i p Omega_L t_n} sum_j w^p_{n-j} dq_j`,
//!
//! each harmonic as two real convolutions (its real and imaginary parts)
//! behind the same engine as the continuous track, so the compliance of a
//! step varies with the contact's position in the bay.

use num_complex::Complex64;

use super::march::ContactResponse;
use super::run::{TimeHistory, CONSISTENCY_POINTS};
use super::ParametricState;
use crate::analysis::SteadyState;
use crate::convolution::{
    ConvolutionError, FastConvolutionPlan, MultiCausalConvolution, MultiConvolutionPlan,
};
use crate::error::{Error, NumericalError};
use crate::frequency::sidebands::{balance_force, Sidebands};
use crate::green::PeriodicGreen;

/// The periodic-track response: one engine convolves the force increments
/// with the `1 + 2M` real kernels `[w_w + w^0, Re w^1, Im w^1, ..., Re w^M,
/// Im w^M]` (in this order).
#[derive(Debug)]
pub struct PeriodicResponse<E: MultiCausalConvolution> {
    engine: E,
    base_g0: f64,
    /// `w^p_0`, `p = 1..M`.
    g0: Vec<Complex64>,
    /// `Omega_L dt`, rad.
    phase_step: f64,
    /// `e^{i Omega_L dt}`.
    step_rotation: Complex64,
    /// `e^{i Omega_L t_n}` at the current step `n = len()`, carried by the
    /// rotation recurrence (re-computed every [`ROTATION_RENORMALISE`]
    /// steps).
    rotation_now: Complex64,
}

/// The support-passing rotation `e^{i Omega_L t_n}` of the march is carried
/// from step to step by one complex product and computed afresh (sine and
/// cosine) every this many steps: the product's rounding (a few ulp per
/// step, in modulus and phase) stays below 1e-13 in between.
pub const ROTATION_RENORMALISE: usize = 1024;

impl<E: MultiCausalConvolution> PeriodicResponse<E> {
    /// The response from the engine (on the `1 + 2M` kernels named above),
    /// the first weights `base_g0` (m/N) and `g0[p - 1] = w^p_0` (m/N), and
    /// the support-passing phase per step `Omega_L dt` (rad).
    ///
    /// # Panics
    /// If the engine's kernel count is not `1 + 2 g0.len()`.
    pub fn new(engine: E, base_g0: f64, g0: Vec<Complex64>, phase_step: f64) -> Self {
        assert_eq!(
            engine.kernels(),
            1 + 2 * g0.len(),
            "periodic response: kernels of the engine against harmonics"
        );
        PeriodicResponse {
            engine,
            base_g0,
            g0,
            phase_step,
            step_rotation: Complex64::from_polar(1.0, phase_step),
            rotation_now: Complex64::new(1.0, 0.0),
        }
    }

    /// `e^{i Omega_L t_n}`: the recurrence's value at the current step,
    /// else by sine and cosine.
    #[inline]
    fn rotation(&self, n: usize) -> Complex64 {
        if n == self.engine.len() {
            self.rotation_now
        } else {
            Complex64::from_polar(1.0, self.phase_step * n as f64)
        }
    }
}

impl<E: MultiCausalConvolution> ContactResponse for PeriodicResponse<E> {
    fn compliance(&self, n: usize) -> f64 {
        let z = self.rotation(n);
        let mut e = z;
        let mut s = self.base_g0;
        for w in &self.g0 {
            s += 2.0 * (e * w).re;
            e *= z;
        }
        s
    }

    fn history(&self) -> f64 {
        let z = self.rotation(self.engine.len());
        let mut e = z;
        let h = self.engine.histories();
        let mut s = h[0];
        for p in h[1..].chunks_exact(2) {
            let h = Complex64::new(p[0], p[1]);
            s += 2.0 * (e * h).re;
            e *= z;
        }
        s
    }

    fn push(&mut self, dq: f64) -> Result<(), ConvolutionError> {
        self.engine.push(dq)?;
        let n = self.engine.len();
        self.rotation_now = if n.is_multiple_of(ROTATION_RENORMALISE) {
            Complex64::from_polar(1.0, self.phase_step * n as f64)
        } else {
            self.rotation_now * self.step_rotation
        };
        Ok(())
    }

    fn len(&self) -> usize {
        self.engine.len()
    }

    fn reset(&mut self) {
        self.engine.reset();
        self.rotation_now = Complex64::new(1.0, 0.0);
    }
}

/// The parametric part of a run on the periodic track: the same case on a
/// smooth rail, by the run's [`ParametricState`] method.
#[derive(Debug, Clone)]
pub struct ParametricRun {
    /// How the state was obtained (a smooth march also when the harmonic
    /// balance was asked for but the corrugation frequency is a harmonic of
    /// the support passing, whose parametric part the run's fundamental
    /// must then lose).
    pub method: ParametricState,
    /// Largest contact force of the parametric steady state, N.
    pub q_max: f64,
    /// Smallest contact force of the parametric steady state, N.
    pub q_min: f64,
    /// Its phasor at the corrugation frequency, N (zero by harmonic
    /// balance: the parametric force has the support-passing harmonics
    /// only), taken out of the run's fundamental.
    pub force_fundamental: Complex64,
    /// The force harmonics of the harmonic balance, `Q(t) = Q0 + sum_n D_n
    /// e^{i n Omega_L t}`, N, `n = -P..P` (index `n + P`); empty after a
    /// smooth march.
    pub balance: Vec<Complex64>,
    /// The smooth-rail march ([`ParametricState::SmoothMarch`] only).
    pub smooth: Option<SmoothRail>,
    /// The frequency domain with sidebands at the corrugation frequency
    /// about the parametric state, per unit roughness phasor.
    pub sidebands: Sidebands,
}

/// The smooth-rail march of [`ParametricState::SmoothMarch`].
#[derive(Debug, Clone)]
pub struct SmoothRail {
    /// Its steady state (fundamental fitted at the corrugation frequency,
    /// as the run's).
    pub steady: SteadyState,
    /// Its time history.
    pub history: TimeHistory,
    /// Samples of one common period of its steady window: the first index
    /// and the length.
    pub window: (usize, usize),
}

impl ParametricRun {
    /// The parametric contact force at time `t` (s, the run's clock), N:
    /// the smooth march's sample nearest `t` (clamped to its record), or
    /// the harmonic balance's series at `Omega_L t`.
    pub fn force_at(&self, t: f64, q0: f64) -> f64 {
        match &self.smooth {
            Some(s) => {
                let h = &s.history;
                let i = (t / h.dt).round().max(0.0) as usize;
                h.q[i.min(h.q.len().saturating_sub(1))]
            }
            None => balance_force(&self.balance, q0, self.sidebands.omega_l * t),
        }
    }
}

/// Samples per force harmonic and bay of the search for the extrema of
/// the balance's force (then refined by a parabola through the three
/// samples about each: the error left is far below the balance's own).
const EXTREMA_SAMPLES_PER_HARMONIC: usize = 64;

/// The largest and smallest of [`balance_force`] over a bay, N.
pub fn balance_extrema(d: &[Complex64], q0: f64) -> (f64, f64) {
    let n = EXTREMA_SAMPLES_PER_HARMONIC * d.len().max(1);
    let h = std::f64::consts::TAU / n as f64;
    let q: Vec<f64> = (0..n).map(|i| balance_force(d, q0, i as f64 * h)).collect();
    let refine = |i: usize, sign: f64| -> f64 {
        let (a, b, c) = (q[(i + n - 1) % n], q[i], q[(i + 1) % n]);
        let den = a - 2.0 * b + c;
        if den * sign >= 0.0 {
            return b; // not a strict extremum of the parabola
        }
        let x = (0.5 * (a - c) / den).clamp(-1.0, 1.0);
        balance_force(d, q0, (i as f64 + x) * h)
    };
    let imax = (0..n).max_by(|&i, &j| q[i].total_cmp(&q[j])).unwrap_or(0);
    let imin = (0..n).min_by(|&i, &j| q[i].total_cmp(&q[j])).unwrap_or(0);
    (
        refine(imax, 1.0).max(q[imax]),
        refine(imin, -1.0).min(q[imin]),
    )
}

/// The periodic-track response of `pg` on `engine` (the combined kernel,
/// first weight `g00`, then the parts of `w^p`, `p = 1..M`).
pub(super) fn periodic_response<E: MultiCausalConvolution>(
    pg: &PeriodicGreen,
    engine: E,
    g00: f64,
    dt: f64,
) -> PeriodicResponse<E> {
    // a harmonic below the tail tolerance over its whole length has no
    // stored weights (support 0): its first weight is zero
    let g0 = (1..=pg.harmonics() as i64)
        .map(|p| pg.weights(p).first().copied().unwrap_or_default())
        .collect();
    PeriodicResponse::new(engine, g00, g0, pg.support_passing_rad_s() * dt)
}

/// The consistency check of the run (`rail_consistency` there) on the periodic track: `z_r` from the march
/// against the quasi-static variation plus the direct sums of every
/// modulated harmonic.
pub(super) fn periodic_consistency(
    pg: &PeriodicGreen,
    q: &[f64],
    q_ref: f64,
    z_rail: &[f64],
) -> f64 {
    let n = q.len();
    if n == 0 {
        return 0.0;
    }
    let dt = pg.time_step();
    let m = pg.harmonics() as i64;
    (1..=CONSISTENCY_POINTS)
        .map(|i| (i * (n - 1)) / CONSISTENCY_POINTS)
        .map(|k| {
            let t = k as f64 * dt;
            let mut direct = pg.quasi_static_variation(q_ref, t);
            for p in 0..=m {
                // w^p_i q_{k-i}, i <= k, over the stored support
                let w = pg.weights(p);
                let sum: Complex64 = w
                    .iter()
                    .take(k + 1)
                    .zip(q[..=k].iter().rev())
                    .map(|(g, qj)| g * (qj - q_ref))
                    .sum();
                let e = Complex64::from_polar(1.0, p as f64 * pg.support_passing_rad_s() * t);
                direct += if p == 0 { sum.re } else { 2.0 * (e * sum).re };
            }
            (z_rail[k] - direct).abs()
        })
        .fold(0.0, f64::max)
}

/// A harmonic's kernel part (real or imaginary part of `w^p`, `p >= 1`)
/// that vanishes from this many steps on is summed directly over its
/// support in the march ([`FastConvolutionPlan::with_short_direct`]): up
/// to here the direct sum costs no more per step than the FFT levels (about
/// `sum_l 8 log2(2 L_l)` operations per step for `L_l = 32 .. 16384`).
pub const SHORT_HARMONIC_SUPPORT: usize = 256;

/// The fast plan of a harmonic's kernel part over `capacity` steps (a
/// short kernel summed directly, [`SHORT_HARMONIC_SUPPORT`]).
pub(super) fn harmonic_plan(kernel: &[f64], capacity: usize) -> Result<FastConvolutionPlan, Error> {
    FastConvolutionPlan::with_short_direct(kernel, capacity, SHORT_HARMONIC_SUPPORT).map_err(|e| {
        NumericalError::CheckFailed {
            what: "fast convolution plan (periodic-track harmonic)",
            detail: e.to_string(),
        }
        .into()
    })
}

/// The multi-kernel plan of the combined kernel's plan and the harmonics'
/// (`[combined, Re w^1, Im w^1, ...]`).
pub(super) fn multi_plan(plans: Vec<FastConvolutionPlan>) -> Result<MultiConvolutionPlan, Error> {
    MultiConvolutionPlan::from_plans(plans).map_err(|e| {
        NumericalError::CheckFailed {
            what: "multi-kernel convolution plan (periodic track)",
            detail: e.to_string(),
        }
        .into()
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::convolution::{CausalConvolution, DirectConvolution, SeparateConvolutions};

    /// The recurrence's rotation against sine and cosine, relative (a few
    /// ulp per step over [`ROTATION_RENORMALISE`] steps).
    const ROTATION_REL: f64 = 1e-12;

    /// The compliance and history of the march, with the rotation carried
    /// by the recurrence, match the same sums with `e^{i Omega_L t_n}` by
    /// sine and cosine at every step of a long march (across several
    /// re-computations), and after a reset.
    #[test]
    fn rotation_recurrence_matches_sine_and_cosine() {
        let steps = 3 * ROTATION_RENORMALISE + 17;
        let padded = |w: &[f64]| {
            let mut k = w.to_vec();
            k.resize(steps, 0.0);
            k
        };
        let kernel = padded(&[2e-9, 1e-9, 5e-10]);
        let parts = (
            padded(&[1e-10, -2e-11, 0.0]),
            padded(&[3e-11, 4e-11, 1e-11]),
        );
        let phase_step = 0.0123;
        let g0 = vec![Complex64::new(parts.0[0], parts.1[0])];
        let build = || {
            PeriodicResponse::new(
                SeparateConvolutions::new(vec![
                    DirectConvolution::new(&kernel, steps).unwrap(),
                    DirectConvolution::new(&parts.0, steps).unwrap(),
                    DirectConvolution::new(&parts.1, steps).unwrap(),
                ]),
                kernel[0],
                g0.clone(),
                phase_step,
            )
        };
        let mut r = build();
        let mut worst: f64 = 0.0;
        for pass in 0..2 {
            for n in 0..steps {
                let z = Complex64::from_polar(1.0, phase_step * n as f64);
                let c = kernel[0] + 2.0 * (z * g0[0]).re;
                let h = {
                    let e = r.engine.engines();
                    e[0].history() + 2.0 * (z * Complex64::new(e[1].history(), e[2].history())).re
                };
                worst = worst.max((r.compliance(n) - c).abs() / c.abs());
                worst = worst.max((r.history() - h).abs() / c.abs() / 1e3);
                assert!((r.rotation(n) - z).norm() <= ROTATION_REL, "step {n}");
                r.push(1e3 * ((n % 7) as f64 - 3.0)).unwrap();
            }
            if pass == 0 {
                r.reset();
            }
        }
        assert!(worst <= ROTATION_REL, "{worst:e}");
        // a step other than the current one is computed afresh
        assert_eq!(r.rotation(5), Complex64::from_polar(1.0, phase_step * 5.0));
    }
}
