//! Complex polynomials (coefficients in ascending order) and their roots.
//!
//! Roots are found from scratch as eigenvalues of the companion matrix of
//! the balanced (variable-scaled) polynomial with faer, then polished by
//! Newton's method; along a smooth family of polynomials (the track
//! receptance swept in frequency) the previous roots seed an
//! Aberth-Ehrlich iteration, with the eigenvalue route as fallback. Every
//! root set is verified: `|p(z)| <= tol * sum |c_j| |z|^j`.

use num_complex::Complex64;

use crate::error::NumericalError;
use crate::math::numerics::cabs;

/// Backward-error bound accepted for a root: `|p(z)|` relative to
/// `sum |c_j| |z|^j` (a few hundred ulps for degree 8).
pub const ROOT_RESIDUAL_TOL: f64 = 1e-12;

/// Value of `p` at `z` (Horner).
#[inline]
pub fn eval(p: &[Complex64], z: Complex64) -> Complex64 {
    let mut acc = Complex64::new(0.0, 0.0);
    for c in p.iter().rev() {
        acc = acc * z + c;
    }
    acc
}

/// Value of `p` and of its derivative at `z`.
#[inline]
pub fn eval_with_derivative(p: &[Complex64], z: Complex64) -> (Complex64, Complex64) {
    let mut v = Complex64::new(0.0, 0.0);
    let mut d = Complex64::new(0.0, 0.0);
    for c in p.iter().rev() {
        d = d * z + v;
        v = v * z + c;
    }
    (v, d)
}

/// `sum |c_j| |z|^j`: the scale of the rounding error of `eval(p, z)`.
#[inline]
pub fn eval_scale(p: &[Complex64], z: Complex64) -> f64 {
    let r = z.norm();
    let mut acc = 0.0;
    for c in p.iter().rev() {
        acc = acc * r + c.norm();
    }
    acc
}

/// [`eval_scale`] with the coefficients' magnitudes `|c_j|` given (the
/// same value: one `hypot` per coefficient per polynomial instead of per
/// point).
#[inline]
fn eval_scale_with(abs_p: &[f64], z: Complex64) -> f64 {
    let r = cabs(z);
    let mut acc = 0.0;
    for c in abs_p.iter().rev() {
        acc = acc * r + c;
    }
    acc
}

/// Product of two polynomials, written into `out` (cleared first).
pub fn mul_into(a: &[Complex64], b: &[Complex64], out: &mut Vec<Complex64>) {
    out.clear();
    if a.is_empty() || b.is_empty() {
        return;
    }
    out.resize(a.len() + b.len() - 1, Complex64::new(0.0, 0.0));
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
}

/// Degree after dropping exactly-zero leading coefficients.
fn effective_degree(p: &[Complex64]) -> usize {
    let mut n = p.len();
    while n > 1 && p[n - 1] == Complex64::new(0.0, 0.0) {
        n -= 1;
    }
    n.saturating_sub(1)
}

/// Relative residual of a root.
#[inline]
fn residual(p: &[Complex64], z: Complex64) -> f64 {
    residual_of(eval(p, z), eval_scale(p, z))
}

/// `|p(z)| / scale`, 0 where the scale is 0.
#[inline]
fn residual_of(value: Complex64, scale: f64) -> f64 {
    if scale == 0.0 {
        0.0
    } else {
        cabs(value) / scale
    }
}

fn polish(p: &[Complex64], z: &mut Complex64) {
    for _ in 0..4 {
        let (v, d) = eval_with_derivative(p, *z);
        if d == Complex64::new(0.0, 0.0) {
            return;
        }
        let step = v / d;
        let zn = *z - step;
        if residual(p, zn) <= residual(p, *z) {
            *z = zn;
        } else {
            return;
        }
        if step.norm() <= 4.0 * f64::EPSILON * z.norm() {
            return;
        }
    }
}

fn verify(p: &[Complex64], roots: &[Complex64]) -> Result<(), NumericalError> {
    let abs_p: Vec<f64> = p.iter().map(|c| c.norm()).collect();
    for z in roots {
        if !(z.re.is_finite() && z.im.is_finite()) {
            return Err(NumericalError::NonFinite {
                what: "polynomial roots",
                detail: format!("root {z}"),
            });
        }
        let r = residual_of(eval(p, *z), eval_scale_with(&abs_p, *z));
        if !(r <= ROOT_RESIDUAL_TOL) {
            return Err(NumericalError::CheckFailed {
                what: "polynomial roots",
                detail: format!(
                    "|p(z)| / sum|c_j||z|^j = {r:e} > {ROOT_RESIDUAL_TOL:e} at z = {z}"
                ),
            });
        }
    }
    Ok(())
}

/// All roots of `p` from scratch: companion-matrix eigenvalues (faer) of the
/// polynomial in the balanced variable `u = z / s`,
/// `s = (|c_0| / |c_n|)^(1/n)`, polished by Newton on `p`, verified.
///
/// # Errors
/// [`NumericalError`] if the eigensolver fails, `p` is constant or zero at
/// the origin in a way that makes the scaling undefined, or a root fails
/// verification.
pub fn roots(p: &[Complex64]) -> Result<Vec<Complex64>, NumericalError> {
    let n = effective_degree(p);
    if n == 0 {
        return Err(NumericalError::CheckFailed {
            what: "polynomial roots",
            detail: "constant polynomial".into(),
        });
    }
    let lead = p[n];
    let c0 = p[0].norm();
    let s = if c0 > 0.0 {
        (c0 / lead.norm()).powf(1.0 / n as f64)
    } else {
        1.0
    };
    // monic scaled coefficients a_j = c_j s^j / (c_n s^n)
    let mut a = vec![Complex64::new(0.0, 0.0); n];
    for (j, aj) in a.iter_mut().enumerate() {
        *aj = p[j] * s.powi(j as i32 - n as i32) / lead;
    }
    let comp = faer::Mat::<faer::c64>::from_fn(n, n, |r, c| {
        let v = if c == n - 1 {
            -a[r]
        } else if r == c + 1 {
            Complex64::new(1.0, 0.0)
        } else {
            Complex64::new(0.0, 0.0)
        };
        faer::c64::new(v.re, v.im)
    });
    let ev = comp
        .eigenvalues()
        .map_err(|e| NumericalError::NoConvergence {
            what: "companion-matrix eigenvalues",
            detail: format!("{e:?}"),
        })?;
    let mut out: Vec<Complex64> = ev.iter().map(|z| Complex64::new(z.re, z.im) * s).collect();
    for z in out.iter_mut() {
        polish(&p[..=n], z);
    }
    verify(&p[..=n], &out)?;
    Ok(out)
}

/// The Aberth iteration counts as converged when its largest relative step
/// stops halving below this: the rounding level of ill-conditioned roots
/// (the residual check of every root still decides).
const STALL_REL: f64 = 1e-11;

/// Refines `guess` (one entry per root, from a nearby polynomial) to the
/// roots of `p` by the Aberth-Ehrlich iteration; falls back to [`roots`]
/// if the iteration does not converge or a root fails verification.
///
/// # Errors
/// As [`roots`].
pub fn roots_continued(p: &[Complex64], guess: &mut Vec<Complex64>) -> Result<(), NumericalError> {
    let n = effective_degree(p);
    if guess.len() != n {
        *guess = roots(p)?;
        return Ok(());
    }
    let p = &p[..=n];
    let mut converged = false;
    let mut last_rel = f64::INFINITY;
    for _ in 0..30 {
        let mut max_rel = 0.0f64;
        for i in 0..n {
            let zi = guess[i];
            let (v, d) = eval_with_derivative(p, zi);
            if v == Complex64::new(0.0, 0.0) {
                continue;
            }
            let w = v / d;
            let mut sum = Complex64::new(0.0, 0.0);
            for (j, zj) in guess.iter().enumerate() {
                if j != i {
                    sum += 1.0 / (zi - zj);
                }
            }
            let step = w / (1.0 - w * sum);
            if !(step.re.is_finite() && step.im.is_finite()) {
                max_rel = f64::INFINITY;
                break;
            }
            guess[i] = zi - step;
            max_rel = max_rel.max(step.norm_sqr() / zi.norm_sqr().max(f64::MIN_POSITIVE));
        }
        // (compared squared above: no hypot in the loop)
        let max_rel = max_rel.sqrt();
        // converged, or stalled at the rounding level of ill-conditioned
        // roots (a close pair of large wavenumbers stalls near 1e-13)
        if max_rel <= 1e-14 || (max_rel <= STALL_REL && max_rel > 0.5 * last_rel) {
            converged = true;
            break;
        }
        last_rel = max_rel;
        if !max_rel.is_finite() {
            break;
        }
    }
    if converged && verify(p, guess).is_ok() && distinct(guess) {
        return Ok(());
    }
    *guess = roots(p)?;
    Ok(())
}

/// No two roots coincide (relative separation above 1e-10).
fn distinct(z: &[Complex64]) -> bool {
    // squared magnitudes (no hypot): |z_i - z_j|^2 <= 1e-20 max |z|^2
    let abs2_z: Vec<f64> = z.iter().map(|x| x.norm_sqr()).collect();
    for i in 0..z.len() {
        for j in (i + 1)..z.len() {
            if (z[i] - z[j]).norm_sqr() <= 1e-20 * abs2_z[i].max(abs2_z[j]) {
                return false;
            }
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(re: f64, im: f64) -> Complex64 {
        Complex64::new(re, im)
    }

    #[test]
    fn roots_of_x4_plus_1() {
        // the companion matrix that hangs nalgebra's Schur (NOTES.md)
        let p = [
            c(1.0, 0.0),
            c(0.0, 0.0),
            c(0.0, 0.0),
            c(0.0, 0.0),
            c(1.0, 0.0),
        ];
        let r = roots(&p).unwrap();
        assert_eq!(r.len(), 4);
        for z in r {
            assert!((z.powi(4) + 1.0).norm() < 1e-14);
        }
    }

    #[test]
    fn roots_of_badly_scaled_product() {
        // (z - 1e3)(z - 2e3 i)(z + 1e-2)(z - 3) with coefficients spanning decades
        let want = [c(1e3, 0.0), c(0.0, 2e3), c(-1e-2, 0.0), c(3.0, 0.5)];
        let mut p = vec![c(1.0, 0.0)];
        let mut tmp = Vec::new();
        for w in want {
            mul_into(&p, &[-w, c(1.0, 0.0)], &mut tmp);
            std::mem::swap(&mut p, &mut tmp);
        }
        let r = roots(&p).unwrap();
        for w in want {
            let best = r
                .iter()
                .map(|z| (z - w).norm() / w.norm())
                .fold(f64::INFINITY, f64::min);
            assert!(best < 1e-12, "{w}: {best:e}");
        }
        // continuation from perturbed guesses
        let mut g: Vec<Complex64> = r.iter().map(|z| z * c(1.001, 0.001)).collect();
        roots_continued(&p, &mut g).unwrap();
        for w in want {
            let best = g
                .iter()
                .map(|z| (z - w).norm() / w.norm())
                .fold(f64::INFINITY, f64::min);
            assert!(best < 1e-12, "{w}: {best:e}");
        }
    }
}
