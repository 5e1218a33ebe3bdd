//! The pieces of the discrete track's harmonics integrand
//! ([`super::harmonics`]): the regular part of a free wave's lattice sum
//! over the supports, the rail flexibility as polynomials in `k^2`, and the
//! complex division and square root they use.

use num_complex::Complex64;

const I: Complex64 = Complex64::new(0.0, 1.0);
const ONE: Complex64 = Complex64::new(1.0, 0.0);

/// Below this `|u|` and `|v|` the regular part [`lattice_regular`] is
/// summed as a power series (the closed form cancels there).
pub(super) const SERIES_RADIUS: f64 = 0.6;

/// Terms of that series (`|u|^2, |v|^2 < 0.36`: the terms fall faster than
/// `0.36^m / (2m + 2)!`, 10 terms reach rounding).
const SERIES_TERMS: usize = 10;

/// `D(u, v) = sin u / (cos u - cos v) - 2 u / (v^2 - u^2)`, the regular part
/// of one free wave's lattice sum: with `u = k_j L`, `v = k L`,
/// `sum_n a_j e^{-i k_j |n| L} e^{-i k n L} = i a_j sin u / (cos u - cos v)`
/// and the `j = 0` term of its Poisson series is `i a_j 2u / (v^2 - u^2)`
/// (`H0(k) = sum_j 2 i k_j a_j / (k^2 - k_j^2)`).
pub(crate) fn lattice_regular(u: Complex64, v: f64) -> Complex64 {
    let vc = Complex64::new(v, 0.0);
    if u.norm() < SERIES_RADIUS && v.abs() < SERIES_RADIUS {
        // cos u - cos v = (u^2 - v^2) C, C = sum_{n>=1} (-1)^n P_n / (2n)!,
        // P_n = (u^{2n} - v^{2n}) / (u^2 - v^2);
        // D = 2u sum_{m>=1} (-1)^m [sum_{i<m} u^{2i} P_{m-i}] / (2m+2)! / C
        let (uu, vv) = (u * u, vc * vc);
        let mut p = [Complex64::new(0.0, 0.0); SERIES_TERMS + 2];
        p[1] = ONE;
        let mut upow = uu;
        for n in 1..=SERIES_TERMS {
            p[n + 1] = upow + vv * p[n];
            upow *= uu;
        }
        let mut c = Complex64::new(0.0, 0.0);
        let mut fact = 1.0; // (2n)!
        for (n, pn) in p.iter().enumerate().skip(1).take(SERIES_TERMS) {
            fact *= ((2 * n - 1) * (2 * n)) as f64;
            let sign = if n % 2 == 1 { -1.0 } else { 1.0 };
            c += sign * pn / fact;
        }
        let mut d = Complex64::new(0.0, 0.0);
        let mut fact = 2.0; // (2m+2)! from m = 0
        for m in 1..SERIES_TERMS {
            fact *= ((2 * m + 1) * (2 * m + 2)) as f64;
            let mut inner = Complex64::new(0.0, 0.0);
            let mut ui = ONE;
            for i in 0..m {
                inner += ui * p[m - i];
                ui *= uu;
            }
            let sign = if m % 2 == 1 { -1.0 } else { 1.0 };
            d += sign * inner / fact;
        }
        2.0 * u * d / c
    } else {
        // lambda = e^{-iu} on the decaying branch (the sum is even in u)
        let uu = if u.im > 0.0 { -u } else { u };
        let lam = (-I * uu).exp();
        let z = Complex64::from_polar(1.0, -v);
        let r = -I * (ONE - lam * lam) / ((ONE - lam * z) * (ONE - lam * z.conj()));
        let r = if u.im > 0.0 { -r } else { r };
        r - 2.0 * u / (vc * vc - u * u)
    }
}

/// The rail flexibility `H0(k, w) = B / A` at one frequency as
/// polynomials in `s = k^2`: `A = a2 s^2 + a1 s + a0`, `B = b1 s + b0`.
pub(super) struct Flexibility {
    pub(super) a: [Complex64; 3],
    pub(super) b: [Complex64; 2],
}

impl Flexibility {
    /// At the real frequency `w` (rad/s).
    #[inline(always)]
    pub(super) fn new(rail: &crate::track::rail::RailBeam, w: f64) -> Self {
        let d = Complex64::new(1.0, w * rail.damping_time_s);
        let ei = rail.bending_stiffness_n_m2 * d;
        let m = rail.mass_kg_per_m;
        let w2 = w * w;
        match rail.shear {
            None => Flexibility {
                a: [Complex64::new(-m * w2, 0.0), Complex64::new(0.0, 0.0), ei],
                b: [ONE, Complex64::new(0.0, 0.0)],
            },
            Some(sh) => {
                let kga = sh.shear_stiffness_n * d;
                let ri = sh.rotary_inertia_kg_m;
                Flexibility {
                    a: [
                        -m * w2 * (kga - ri * w2),
                        -(kga * ri + m * ei) * w2,
                        kga * ei,
                    ],
                    b: [kga - ri * w2, ei],
                }
            }
        }
    }

    /// `out[i] = c H0(k - (i - m) g)` for every `i`: the arithmetic of
    /// `c * self.at(k - (i - m) g)` (bit for bit) on real and imaginary
    /// parts, in a loop without branches that the compiler vectorises.
    #[inline(always)]
    pub(super) fn shifted(&self, c: Complex64, k: f64, m: f64, g: f64, out: &mut [Complex64]) {
        let [a0, a1, a2] = self.a;
        let [b0, b1] = self.b;
        for (i, o) in out.iter_mut().enumerate() {
            let kk = k - (i as f64 - m) * g;
            let s = kk * kk;
            let (nr, ni) = (b1.re * s + b0.re, b1.im * s + b0.im);
            let (tr, ti) = (a2.re * s + a1.re, a2.im * s + a1.im);
            let (dr, di) = (tr * s + a0.re, ti * s + a0.im);
            let r = 1.0 / (dr * dr + di * di);
            let (hr, hi) = ((nr * dr + ni * di) * r, (ni * dr - nr * di) * r);
            *o = Complex64::new(c.re * hr - c.im * hi, c.re * hi + c.im * hr);
        }
    }

    #[inline(always)]
    pub(super) fn at(&self, k: f64) -> Complex64 {
        let s = k * k;
        cdiv(
            self.b[1] * s + self.b[0],
            (self.a[2] * s + self.a[1]) * s + self.a[0],
        )
    }
}

/// `a / b` with one real division (the same unscaled `|b|^2` as
/// [`Complex64`]'s division; the magnitudes here stay far from overflow).
#[inline(always)]
pub(super) fn cdiv(a: Complex64, b: Complex64) -> Complex64 {
    let r = 1.0 / b.norm_sqr();
    Complex64::new(
        (a.re * b.re + a.im * b.im) * r,
        (a.im * b.re - a.re * b.im) * r,
    )
}

pub(crate) use crate::math::numerics::csqrt;
