//! Small numerical building blocks shared by the physical models:
//! Gauss-Legendre rules, bracketed scalar root finding and maximisation,
//! the exponential of a small real matrix.
//!
//! Everything here is deterministic and allocation-light; each routine
//! returns a [`NumericalError`] instead of an unverified number.

use num_complex::Complex64;

use crate::error::NumericalError;

/// Nodes and weights of the `n`-point Gauss-Legendre rule on `[-1, 1]`
/// (exact for polynomials of degree `2n - 1`), by Newton iteration on the
/// Legendre polynomial from the Chebyshev-like initial guess.
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    let m = n.div_ceil(2);
    for i in 0..m {
        let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            // Legendre recurrence P_j(z)
            let (mut p0, mut p1) = (1.0, z);
            for j in 2..=n {
                let p2 = ((2 * j - 1) as f64 * z * p1 - (j - 1) as f64 * p0) / j as f64;
                p0 = p1;
                p1 = p2;
            }
            // p1 = P_n(z), p0 = P_{n-1}(z)
            dp = n as f64 * (z * p1 - p0) / (z * z - 1.0);
            let dz = p1 / dp;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        x[i] = -z;
        x[n - 1 - i] = z;
        let wi = 2.0 / ((1.0 - z * z) * dp * dp);
        w[i] = wi;
        w[n - 1 - i] = wi;
    }
    (x, w)
}

/// Finds a root of `f` in `[a, b]` where `f(a)` and `f(b)` have opposite
/// signs, by Brent's method (bisection safeguard), to the absolute
/// tolerance `xtol` in `x`.
///
/// # Errors
/// [`NumericalError::CheckFailed`] if the end values do not bracket a root,
/// [`NumericalError::NonFinite`] if `f` returns a non-finite value,
/// [`NumericalError::NoConvergence`] after 200 iterations.
pub fn brent_root<F: FnMut(f64) -> f64>(
    mut f: F,
    mut a: f64,
    mut b: f64,
    xtol: f64,
    what: &'static str,
) -> Result<f64, NumericalError> {
    let mut fa = f(a);
    let mut fb = f(b);
    if !fa.is_finite() || !fb.is_finite() {
        return Err(NumericalError::NonFinite {
            what,
            detail: format!("f({a:e}) = {fa:e}, f({b:e}) = {fb:e}"),
        });
    }
    if fa == 0.0 {
        return Ok(a);
    }
    if fb == 0.0 {
        return Ok(b);
    }
    if fa.signum() == fb.signum() {
        return Err(NumericalError::CheckFailed {
            what,
            detail: format!("no sign change on [{a:e}, {b:e}]"),
        });
    }
    let mut c = a;
    let mut fc = fa;
    let mut d = b - a;
    let mut e = d;
    for _ in 0..200 {
        if fb.signum() == fc.signum() {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 0.5 * xtol;
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return Ok(b);
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b);
        if !fb.is_finite() {
            return Err(NumericalError::NonFinite {
                what,
                detail: format!("f({b:e}) = {fb:e}"),
            });
        }
    }
    Err(NumericalError::NoConvergence {
        what,
        detail: format!("Brent's method after 200 iterations near {b:e}"),
    })
}

/// Maximises a unimodal `f` on `[a, b]` by golden-section search to the
/// absolute tolerance `xtol`; returns `(x_max, f(x_max))`.
///
/// The caller brackets the maximum first (e.g. with a coarse scan); the
/// result is the bracketed local maximum, not a grid value.
///
/// # Errors
/// [`NumericalError::NonFinite`] if `f` returns a non-finite value.
pub fn golden_max<F: FnMut(f64) -> f64>(
    mut f: F,
    mut a: f64,
    mut b: f64,
    xtol: f64,
    what: &'static str,
) -> Result<(f64, f64), NumericalError> {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let mut x1 = b - g * (b - a);
    let mut x2 = a + g * (b - a);
    let mut f1 = f(x1);
    let mut f2 = f(x2);
    let mut iter = 0;
    while (b - a).abs() > xtol && iter < 300 {
        if !f1.is_finite() || !f2.is_finite() {
            return Err(NumericalError::NonFinite {
                what,
                detail: format!("near x = {x1:e}"),
            });
        }
        if f1 < f2 {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + g * (b - a);
            f2 = f(x2);
        } else {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - g * (b - a);
            f1 = f(x1);
        }
        iter += 1;
    }
    let (x, fx) = if f1 > f2 { (x1, f1) } else { (x2, f2) };
    if !fx.is_finite() {
        return Err(NumericalError::NonFinite {
            what,
            detail: format!("at x = {x:e}"),
        });
    }
    Ok((x, fx))
}

/// Maximises `f` over `[a, b]`: a scan on `n` points brackets the largest
/// sample, golden-section search refines it. Returns `(x_max, f(x_max))`.
///
/// # Errors
/// [`NumericalError::NonFinite`] if `f` returns a non-finite value.
pub fn bracketed_max<F: FnMut(f64) -> f64>(
    mut f: F,
    a: f64,
    b: f64,
    n: usize,
    xtol: f64,
    what: &'static str,
) -> Result<(f64, f64), NumericalError> {
    let n = n.max(3);
    let h = (b - a) / (n - 1) as f64;
    let mut samples = Vec::with_capacity(n);
    for i in 0..n {
        let v = f(a + h * i as f64);
        samples.push(v);
        if !v.is_finite() {
            break;
        }
    }
    bracketed_max_sampled(f, &samples, a, b, n, xtol, what)
}

/// [`bracketed_max`] with its scan already evaluated: `samples[i] =
/// f(a + h i)`, `h = (b - a) / (n - 1)`, `n >= 3` points (`n` samples, or
/// fewer when the scan stopped at its first non-finite sample).
///
/// # Errors
/// [`NumericalError::NonFinite`] at the first non-finite sample or value.
pub fn bracketed_max_sampled<F: FnMut(f64) -> f64>(
    mut f: F,
    samples: &[f64],
    a: f64,
    b: f64,
    n: usize,
    xtol: f64,
    what: &'static str,
) -> Result<(f64, f64), NumericalError> {
    let h = (b - a) / (n.max(3) - 1) as f64;
    let mut best = (0usize, f64::NEG_INFINITY);
    for (i, &v) in samples.iter().enumerate() {
        if !v.is_finite() {
            return Err(NumericalError::NonFinite {
                what,
                detail: format!("at x = {:e}", a + h * i as f64),
            });
        }
        if v > best.1 {
            best = (i, v);
        }
    }
    let lo = a + h * best.0.saturating_sub(1) as f64;
    let hi = (a + h * (best.0 + 1) as f64).min(b);
    let (x, v) = golden_max(&mut f, lo, hi, xtol, what)?;
    // golden search never leaves [lo, hi]; keep the sample if it is better
    // (a maximum at an end point of the scan)
    let xs = a + h * best.0 as f64;
    if best.1 > v {
        Ok((xs, best.1))
    } else {
        Ok((x, v))
    }
}

/// A 4x4 real matrix, row major.
pub type Mat4 = [[f64; 4]; 4];

/// Product of two 4x4 matrices.
pub fn mat4_mul(a: &Mat4, b: &Mat4) -> Mat4 {
    let mut c = [[0.0; 4]; 4];
    for i in 0..4 {
        for k in 0..4 {
            let aik = a[i][k];
            for j in 0..4 {
                c[i][j] += aik * b[k][j];
            }
        }
    }
    c
}

/// The 4x4 identity.
pub const MAT4_IDENTITY: Mat4 = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];

/// Matrix exponential `exp(A)` of a 4x4 real matrix by scaling and
/// squaring with a degree-18 Taylor polynomial (truncation below 1e-20 for
/// the scaled norm <= 1/2), accurate to a few ulps relative to `|exp(A)|`.
pub fn expm4(a: &Mat4) -> Mat4 {
    let norm = (0..4)
        .map(|j| (0..4).map(|i| a[i][j].abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let mut s = 0i32;
    if norm > 0.5 {
        s = (norm / 0.5).log2().ceil() as i32;
    }
    let scale = 0.5f64.powi(s);
    let mut x = *a;
    for row in x.iter_mut() {
        for v in row.iter_mut() {
            *v *= scale;
        }
    }
    // Horner: I + X (I + X/2 (I + X/3 ( ... )))
    let mut r = MAT4_IDENTITY;
    for k in (1..=18).rev() {
        let mut t = mat4_mul(&x, &r);
        for (i, row) in t.iter_mut().enumerate() {
            for v in row.iter_mut() {
                *v /= k as f64;
            }
            row[i] += 1.0;
        }
        r = t;
    }
    for _ in 0..s {
        r = mat4_mul(&r, &r);
    }
    r
}

/// `|z|` as `sqrt(re^2 + im^2)`, without `hypot`'s guard against overflow
/// and underflow (several times faster; for magnitudes between about
/// `1e-150` and `1e150`, where the two agree to an ulp).
#[inline]
pub fn cabs(z: Complex64) -> f64 {
    z.norm_sqr().sqrt()
}

/// Principal square root by the real formula (no polar form; the branch
/// of [`Complex64::sqrt`], the cut on the negative real axis following the
/// sign of the imaginary part). For magnitudes far below overflow
/// (`|z| < 1e100`: `|z|` is not scaled).
#[inline]
pub fn csqrt(z: Complex64) -> Complex64 {
    let r = (z.re * z.re + z.im * z.im).sqrt();
    if r == 0.0 {
        return Complex64::new(0.0, z.im);
    }
    let t = (0.5 * (z.re.abs() + r)).sqrt();
    if z.re >= 0.0 {
        Complex64::new(t, z.im / (2.0 * t))
    } else {
        Complex64::new(z.im.abs() / (2.0 * t), t.copysign(z.im))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Gauss-Legendre rules are exact to rounding for their polynomial degree.
    const GAUSS_EXACT_TOL: f64 = 1e-14;

    #[test]
    fn gauss_legendre_integrates_polynomials_exactly() {
        for n in 1..12 {
            let (x, w) = gauss_legendre(n);
            for deg in 0..(2 * n) {
                let got: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(deg as i32)).sum();
                let exact = if deg % 2 == 1 {
                    0.0
                } else {
                    2.0 / (deg as f64 + 1.0)
                };
                assert!((got - exact).abs() < GAUSS_EXACT_TOL, "n={n} deg={deg}");
            }
        }
    }

    #[test]
    fn brent_finds_cube_root() {
        let r = brent_root(|x| x * x * x - 2.0, 0.0, 2.0, 1e-15, "test").unwrap();
        assert!((r - 2f64.cbrt()).abs() < 1e-14);
        assert!(brent_root(|x| x * x + 1.0, -1.0, 1.0, 1e-12, "test").is_err());
    }

    #[test]
    fn golden_and_bracketed_max() {
        let (x, v) = bracketed_max(|x| -(x - 0.3).powi(2) + 1.0, 0.0, 1.0, 11, 1e-10, "t").unwrap();
        assert!((x - 0.3).abs() < 1e-8 && (v - 1.0).abs() < 1e-15);
    }

    #[test]
    fn expm_of_rotation_and_nilpotent() {
        // exp of [[0, t], [-t, 0]] block = rotation
        let t = 3.7;
        let a = [
            [0.0, t, 0.0, 0.0],
            [-t, 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
            [0.0, 0.0, 0.0, 0.0],
        ];
        let e = expm4(&a);
        assert!((e[0][0] - t.cos()).abs() < 1e-14);
        assert!((e[0][1] - t.sin()).abs() < 1e-14);
        assert!((e[2][3] - 1.0).abs() < 1e-14 && (e[3][3] - 1.0).abs() < 1e-15);
    }
}
