//! Closed forms that verify the track models (docs/verification.md §1,
//! §2): independent of the residue code, used only by the validation
//! registry and the tests.

use num_complex::Complex64;

use crate::error::NumericalError;
use crate::math::poly::{eval, mul_into, roots};
use crate::track::{SlabTrackParams, WinklerBeam};

const I: Complex64 = Complex64::new(0.0, 1.0);

/// `(i/4) sum 1/k^3` over the roots of `k^4 = q` in the upper half plane:
/// `(1/2pi) int dk / (k^4 - q)` for `q` off the positive real axis.
fn quartic_integral(q: Complex64) -> Complex64 {
    let r = q.powf(0.25);
    let mut s = Complex64::new(0.0, 0.0);
    for m in [Complex64::new(1.0, 0.0), I, Complex64::new(-1.0, 0.0), -I] {
        let k = r * m;
        if k.im > 0.0 {
            s += 1.0 / (k * k * k);
        }
    }
    0.25 * I * s
}

/// The stationary point receptance of the slab track at `V = 0`, m/N, at
/// the angular frequency `w` (rad/s): with `q = k^4`,
/// `H11 = sum_j C_j / (q - q_j)`, each term integrated like the single beam.
pub fn slab_stationary_receptance(p: &SlabTrackParams, w: f64) -> Complex64 {
    let (ei1, ei2) = (p.rail_bending_stiffness_n_m2, p.slab_bending_stiffness_n_m2);
    let s1 = Complex64::new(p.pad_stiffness_n_per_m2, w * p.pad_damping_n_s_per_m2);
    let s2 = Complex64::new(p.ground_stiffness_n_per_m2, w * p.ground_damping_n_s_per_m2);
    let a1 = s1 - p.rail_mass_kg_per_m * w * w;
    let a2 = s1 + s2 - p.slab_mass_kg_per_m * w * w;
    let qa = Complex64::new(ei1 * ei2, 0.0);
    let qb = ei1 * a2 + ei2 * a1;
    let qc = a1 * a2 - s1 * s1;
    let disc = (qb * qb - 4.0 * qa * qc).sqrt();
    let (mut q1, mut q2) = ((-qb + disc) / (2.0 * qa), (-qb - disc) / (2.0 * qa));
    // the smaller root from the product, to avoid cancellation
    if q1.norm() < q2.norm() {
        q1 = qc / (qa * q2);
    } else {
        q2 = qc / (qa * q1);
    }
    let c1 = (ei2 * q1 + a2) / (ei1 * ei2 * (q1 - q2));
    let c2 = (ei2 * q2 + a2) / (ei1 * ei2 * (q2 - q1));
    c1 * quartic_integral(q1) + c2 * quartic_integral(q2)
}

/// The stationary point receptance of a beam on a Winkler foundation, m/N:
/// `alpha = i/(4 EI) sum_{Im k_r > 0} 1/k_r^3`, `k_r^4 = (m w^2 - k - i w c)/EI`.
pub fn winkler_stationary_receptance(beam: &WinklerBeam, w: f64) -> Complex64 {
    let (ei, m, k, c) = beam.params();
    let q = Complex64::new(m * w * w - k, -w * c) / ei;
    quartic_integral(q) / ei
}

/// The static point receptance (m/N) of the two-layer track at rest,
/// `V = 0`, `w = 0`, for an Euler-Bernoulli rail (`kga = None`) or a
/// Timoshenko rail of shear stiffness `kga` (N), and any slab bending
/// stiffness `EI_2 >= 0` (0: the locally reacting mass of the ballasted
/// track). The slab acts on the rail as the foundation
/// `kappa(k) = k_1 (EI_2 k^4 + k_2) / (EI_2 k^4 + k_1 + k_2)`, so that
/// `alpha = (1/2pi) int N(k) / D(k) dk` with
///
/// - Euler-Bernoulli: `N = E`, `D = EI_1 k^4 E + k_1 S`,
/// - Timoshenko: `N = (EI_1 k^2 + kGA) E`,
///   `D = kGA EI_1 k^4 E + k_1 S (EI_1 k^2 + kGA)`,
///
/// `E = EI_2 k^4 + k_1 + k_2`, `S = EI_2 k^4 + k_2`: `i` times the sum of
/// the residues `N / D'` in the upper half plane, at the roots of `D`
/// (companion matrix). Independent of the residue code of the track
/// models, which works in the moving frame at every frequency.
///
/// # Errors
/// [`NumericalError`] if the roots cannot be found or one lies on the
/// real axis (an unsupported rail).
pub fn two_layer_static_receptance(
    p: &SlabTrackParams,
    kga: Option<f64>,
) -> Result<f64, NumericalError> {
    let (ei1, ei2) = (p.rail_bending_stiffness_n_m2, p.slab_bending_stiffness_n_m2);
    let (k1, k2) = (p.pad_stiffness_n_per_m2, p.ground_stiffness_n_per_m2);
    // polynomials in k, ascending powers
    let c = |v: &[f64]| -> Vec<Complex64> { v.iter().map(|&x| Complex64::new(x, 0.0)).collect() };
    let mul = |a: &[Complex64], b: &[Complex64]| {
        let mut out = Vec::new();
        mul_into(a, b, &mut out);
        out
    };
    let e = c(&[k1 + k2, 0.0, 0.0, 0.0, ei2]);
    let s = c(&[k2, 0.0, 0.0, 0.0, ei2]);
    let (num, den) = match kga {
        None => (
            e.clone(),
            add(
                &mul(&c(&[0.0, 0.0, 0.0, 0.0, ei1]), &e),
                &mul(&c(&[k1]), &s),
            ),
        ),
        Some(g) => {
            let b = c(&[g, 0.0, ei1]);
            (
                mul(&b, &e),
                add(
                    &mul(&c(&[0.0, 0.0, 0.0, 0.0, g * ei1]), &e),
                    &mul(&mul(&c(&[k1]), &s), &b),
                ),
            )
        }
    };
    let deriv: Vec<Complex64> = den
        .iter()
        .enumerate()
        .skip(1)
        .map(|(j, a)| a * j as f64)
        .collect();
    let mut sum = Complex64::new(0.0, 0.0);
    for z in roots(&den)? {
        if z.im.abs() <= 1e-12 * z.norm() {
            return Err(NumericalError::CheckFailed {
                what: "static receptance closed form",
                detail: format!("root k = {z} on the real axis"),
            });
        }
        if z.im > 0.0 {
            sum += eval(&num, z) / eval(&deriv, z);
        }
    }
    Ok((I * sum).re)
}

/// The sum of two polynomials (ascending powers).
fn add(a: &[Complex64], b: &[Complex64]) -> Vec<Complex64> {
    let mut out = vec![Complex64::new(0.0, 0.0); a.len().max(b.len())];
    for (o, x) in out.iter_mut().zip(a) {
        *o += x;
    }
    for (o, x) in out.iter_mut().zip(b) {
        *o += x;
    }
    out
}
