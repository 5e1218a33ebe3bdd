//! The residue machinery shared by every track whose rail flexibility is
//! rational in the wavenumber (docs/model.md §3).
//!
//! For a load `F e^{i Omega t}` moving at `V`,
//! `alpha_r(Omega, V) = (1/2pi) int H11(k, Omega + k V) dk`; with
//! `H11 = N(k) / P(k)` and `P` without real roots (positive damping, `V`
//! below the critical speed) the integral is `i` times the sum of the
//! residues `N(z) / P'(z)` at the roots `z` of `P` in the upper half plane,
//! or, since `deg P >= deg N + 2` (the arc at infinity contributes nothing
//! either way), `-i` times the sum over the lower half plane. The evaluator
//! sums over the half plane with fewer roots: where `V > 0` brings roots in
//! from infinity (Kelvin-Voigt rail, a massive layer without bending
//! stiffness), they all lie in the upper half plane, at `|k| ~ 1 / (V tau)`
//! and in near-coincident pairs for a Timoshenko rail, whose residues are
//! large and cancel; the lower half plane holds only the ordinary roots.
//! The roots come from [`crate::math::poly`] (companion eigenvalues, then
//! Aberth continuation from the previous frequency), each checked by its
//! scaled residual; a root on the real axis or a wrong count of upper roots
//! is an error, never a silent number. [`quadrature`] integrates the same
//! integrand over real `k` as an independent check.

use num_complex::Complex64;

use super::{MovingResponse, Track};
use crate::error::{Error, NumericalError, ParameterError};
use crate::math::{poly, quad};

const I: Complex64 = Complex64::new(0.0, 1.0);

/// A real root of the denominator at which the numerator is below this
/// fraction of its rounding scale `sum |c_j| |z|^j` is a common root
/// (removable): a real root with a numerator as small arises only from an
/// exact pole-zero cancellation, whose numerator then is a few ulps.
pub const REMOVABLE_REL: f64 = 1e-10;

/// A track whose rail flexibility `H11(k, omega)` is a rational function of
/// the wavenumber.
pub trait RationalTrack: Track {
    /// Rail flexibility `H11(k, omega)`, m/N per unit length of wavenumber,
    /// for complex `k` and `omega`.
    fn flexibility(&self, k: Complex64, omega: Complex64) -> Complex64;
    /// Numerator and denominator of `H11(k, Omega + k V)` as polynomials in
    /// `k` (ascending coefficients), written into `num`, `den`.
    fn moving_polynomials(
        &self,
        omega: f64,
        v: f64,
        num: &mut Vec<Complex64>,
        den: &mut Vec<Complex64>,
    );
    /// Number of roots of the denominator in the upper half plane below the
    /// critical speed (half its degree).
    fn upper_roots(&self) -> usize;
    /// Number of roots in the upper half plane of the denominator of
    /// `degree` (its degree after trimming) at velocity `v` (m/s); by
    /// default [`Self::upper_roots`]. Tracks whose degree changes with `V`
    /// (Kelvin-Voigt rail, massive layer without bending stiffness) count
    /// the roots that come in from infinity as `V` leaves 0.
    fn upper_roots_at(&self, v: f64, degree: usize) -> usize {
        let _ = (v, degree);
        self.upper_roots()
    }
}

/// Evaluator of `alpha_r(Omega, V)` by residues at one velocity along a
/// sequence of frequencies: the roots of the previous frequency seed the
/// next (Aberth-Ehrlich), buffers are reused.
pub struct ResidueReceptance<'a, T: RationalTrack + ?Sized> {
    track: &'a T,
    v: f64,
    num: Vec<Complex64>,
    den: Vec<Complex64>,
    roots: Vec<Complex64>,
}

impl<'a, T: RationalTrack + ?Sized> ResidueReceptance<'a, T> {
    /// Prepares the evaluation at velocity `v` (m/s).
    ///
    /// # Errors
    /// [`ParameterError::AboveCriticalSpeed`] for `v >= V_cr`.
    pub fn new(track: &'a T, v: f64) -> Result<Self, ParameterError> {
        track.check_velocity(v)?;
        Ok(ResidueReceptance {
            track,
            v,
            num: Vec::with_capacity(11),
            den: Vec::with_capacity(11),
            roots: Vec::with_capacity(10),
        })
    }

    /// The current roots of the denominator (after an evaluation).
    pub fn roots(&self) -> &[Complex64] {
        &self.roots
    }
}

impl<T: RationalTrack + ?Sized> MovingResponse for ResidueReceptance<'_, T> {
    fn velocity(&self) -> f64 {
        self.v
    }

    /// # Errors
    /// [`Error::Numerical`] if the roots fail their check or the half-plane
    /// count is wrong (a root on the real axis).
    fn evaluate(&mut self, omega: f64) -> Result<Complex64, Error> {
        if !omega.is_finite() {
            return Err(NumericalError::NonFinite {
                what: "track receptance",
                detail: format!("frequency {omega}"),
            }
            .into());
        }
        self.track
            .moving_polynomials(omega, self.v, &mut self.num, &mut self.den);
        poly::roots_continued(&self.den, &mut self.roots)?;
        let expected = self.track.upper_roots_at(self.v, self.roots.len());
        // the half plane with fewer roots (module documentation)
        let use_lower = expected <= self.roots.len() && 2 * expected > self.roots.len();
        let mut sum = Complex64::new(0.0, 0.0);
        let mut upper = 0;
        let mut removable = 0;
        for &z in &self.roots {
            // |Im z| <= 1e-13 |z|, compared squared (no hypot per root)
            if z.im * z.im <= 1e-26 * z.norm_sqr() {
                // a real root that the numerator shares (a wave that does not
                // move the rail at the load, e.g. the rotation of a
                // Timoshenko rail at k = 0 and its cut-on frequency) is a
                // removable singularity: no residue, counted on either side
                if poly::eval(&self.num, z).norm() <= REMOVABLE_REL * poly::eval_scale(&self.num, z)
                {
                    removable += 1;
                    continue;
                }
                return Err(NumericalError::CheckFailed {
                    what: "track receptance",
                    detail: format!(
                        "root k = {z} on the real axis at Omega = {omega:e} rad/s, V = {} m/s (undamped wave)",
                        self.v
                    ),
                }
                .into());
            }
            if z.im > 0.0 {
                if !use_lower {
                    let (_, d) = poly::eval_with_derivative(&self.den, z);
                    sum += poly::eval(&self.num, z) / d;
                }
                upper += 1;
            } else if use_lower {
                let (_, d) = poly::eval_with_derivative(&self.den, z);
                sum -= poly::eval(&self.num, z) / d;
            }
        }
        if !(upper <= expected && expected <= upper + removable) {
            return Err(NumericalError::CheckFailed {
                what: "track receptance",
                detail: format!(
                    "{upper} roots in the upper half plane, expected {expected} (degree {}, Omega = {omega:e} rad/s, V = {} m/s)",
                    self.roots.len(),
                    self.v
                ),
            }
            .into());
        }
        let a = I * sum;
        if !(a.re.is_finite() && a.im.is_finite()) {
            return Err(NumericalError::NonFinite {
                what: "track receptance",
                detail: format!("Omega = {omega:e} rad/s"),
            }
            .into());
        }
        Ok(a)
    }
}

/// `alpha_r(Omega, V)` by adaptive Gauss-Kronrod quadrature over real `k`,
/// the range split at the real parts of the roots (the peaks) and at 0, the
/// tails mapped: an independent check of the residues.
///
/// # Errors
/// As [`ResidueReceptance::new`], and if the roots or the quadrature fail.
pub fn quadrature<T: RationalTrack + ?Sized>(
    track: &T,
    omega: f64,
    v: f64,
    rel_tol: f64,
) -> Result<quad::Integral, Error> {
    track.check_velocity(v)?;
    let mut num = Vec::new();
    let mut den = Vec::new();
    track.moving_polynomials(omega, v, &mut num, &mut den);
    let roots = poly::roots(&den)?;
    let mut breaks: Vec<f64> = roots.iter().map(|z| z.re).collect();
    breaks.push(0.0);
    let c = |re: f64| Complex64::new(re, 0.0);
    let r = quad::integrate(
        |k| track.flexibility(c(k), c(omega + k * v)) / (2.0 * std::f64::consts::PI),
        &breaks,
        true,
        rel_tol,
        0.0,
        20_000_000,
    )?;
    Ok(r)
}

/// The free waves of the track at rest at the frequency `w` (rad/s): the
/// roots `k` (1/m) of the denominator of `H11(k, w)` with `Im k < 0` (waves
/// `e^{i(w t - k x)}` decaying in `+x`), in ascending `|Im k|`.
///
/// # Errors
/// [`Error::Numerical`] if the roots fail their check.
pub fn free_wavenumbers<T: RationalTrack + ?Sized>(
    track: &T,
    w: f64,
) -> Result<Vec<Complex64>, Error> {
    let mut num = Vec::new();
    let mut den = Vec::new();
    track.moving_polynomials(w, 0.0, &mut num, &mut den);
    let mut k: Vec<Complex64> = poly::roots(&den)?
        .into_iter()
        .filter(|z| z.im < 0.0)
        .collect();
    k.sort_by(|a, b| a.im.abs().total_cmp(&b.im.abs()));
    Ok(k)
}

/// `20 log10(e)`: dB per neper.
pub const DB_PER_NEPER: f64 = 8.685_889_638_065_037;

/// Decay rate of the rail vibration along the track at rest, dB/m, at the
/// frequency `w` (rad/s): `20 log10(e) |Im k_d|` of the wave `k_d` that
/// carries most of the rail's vibration energy along the track. The rail's
/// response to a unit force at `x = 0` is `G(x) = sum_j b_j e^{-i k_j x}`
/// (`b_j = -i N(k_j) / P'(k_j)` over the roots with `Im k_j < 0`); wave `j`
/// contributes `|b_j|^2 / (2 |Im k_j|)` to `int_0^inf |G|^2 dx`, and `k_d`
/// is the largest contributor. The rail's own response weights the waves:
/// on a slab track the slab's bending wave is the least attenuated free wave
/// but hardly moves the rail, and the near field of the rail is excluded
/// (at the driving point it is as large as the propagating wave, so the
/// integral of the EN 15461 definition normalised by `|G(0)|^2` would
/// report up to twice the decay of the wave).
///
/// # Errors
/// [`Error::Numerical`] if the roots fail their check or no wave decays
/// (an undamped track).
pub fn decay_rate_db_per_m<T: RationalTrack + ?Sized>(track: &T, w: f64) -> Result<f64, Error> {
    let mut num = Vec::new();
    let mut den = Vec::new();
    track.moving_polynomials(w, 0.0, &mut num, &mut den);
    let roots = poly::roots(&den)?;
    let waves: Vec<(Complex64, Complex64)> = roots
        .into_iter()
        .filter(|z| z.im < 0.0)
        .map(|k| {
            let (_, d) = poly::eval_with_derivative(&den, k);
            (k, -I * poly::eval(&num, k) / d)
        })
        .collect();
    let dominant = waves
        .iter()
        .filter(|(k, _)| k.im < 0.0)
        .map(|(k, b)| (k.im.abs(), b.norm_sqr() / (2.0 * k.im.abs())))
        .max_by(|a, b| a.1.total_cmp(&b.1));
    let delta = dominant.map_or(f64::NAN, |(beta, _)| DB_PER_NEPER * beta);
    if !(delta.is_finite() && delta > 0.0) {
        return Err(NumericalError::CheckFailed {
            what: "track decay rate",
            detail: format!(
                "no decaying wave at w = {w:e} rad/s (an undamped track has no decay rate)"
            ),
        }
        .into());
    }
    Ok(delta)
}
