//! Inline trigonometry for hot loops (the discrete track's harmonics
//! integrand, src/track/discrete/harmonics.rs).

/// Largest `|x|` (rad) that [`sin_cos`] reduces itself (`|n| < 2^16`
/// quadrants: `n PIO2_1` is exact, the reduction error below
/// `|n| 2.1e-21`, 1.4e-16); beyond it (and for non-finite `x`) the
/// library's.
const SIN_COS_MAX_ARG: f64 = 1e5;

/// `1.5 * 2^52`: adding and subtracting it rounds to the nearest integer
/// (baseline x86-64 has no rounding instruction; `f64::round` is a call).
const ROUND_SHIFT: f64 = 6_755_399_441_055_744.0;

/// `pi / 2` in two parts (fdlibm's `pio2_1`, 33 bits, and `pio2_1t`).
const PIO2_1: f64 = 1.5707963267341256;
const PIO2_1T: f64 = 6.077100506506192e-11;

/// fdlibm's minimax coefficients of `sin` and `cos` on `|r| <= pi / 4`.
const SIN_C: [f64; 6] = [
    -0.16666666666666632,
    0.00833333333332249,
    -0.0001984126982985795,
    2.7557313707070068e-06,
    -2.5050760253406863e-08,
    1.58969099521155e-10,
];
const COS_C: [f64; 6] = [
    0.0416666666666666,
    -0.001388888888887411,
    2.480158728947673e-05,
    -2.7557314351390663e-07,
    2.087572321298175e-09,
    -1.1359647557788195e-11,
];

/// `(sin x, cos x)` inline (the integrand's per-point trigonometry was a
/// sixth of its cost as library calls): reduction to `|r| <= pi / 4` by
/// two-part Cody-Waite and fdlibm's kernels; absolute error within
/// 4.5e-16 of the library's (tested: `SIN_COS_VS_LIBRARY`).
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if !(x.abs() < SIN_COS_MAX_ARG) {
        return x.sin_cos();
    }
    let n = (x * std::f64::consts::FRAC_2_PI + ROUND_SHIFT) - ROUND_SHIFT;
    let r = (x - n * PIO2_1) - n * PIO2_1T;
    let z = r * r;
    let [s1, s2, s3, s4, s5, s6] = SIN_C;
    let [c1, c2, c3, c4, c5, c6] = COS_C;
    let ps = s2 + z * (s3 + z * (s4 + z * (s5 + z * s6)));
    let sn = r + z * r * (s1 + z * ps);
    let pc = z * (c1 + z * (c2 + z * (c3 + z * (c4 + z * (c5 + z * c6)))));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    let cs = w + (((1.0 - w) - hz) + z * pc);
    match (n as i64) & 3 {
        0 => (sn, cs),
        1 => (cs, -sn),
        2 => (-sn, -cs),
        _ => (-cs, sn),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// [`sin_cos`] against the library: two ulp of 1 (the kernels' and the
    /// reduction's rounding; measured 1.1e-16 on |x| <= 2000).
    const SIN_COS_VS_LIBRARY: f64 = 4.5e-16;

    #[test]
    fn inline_sin_cos_matches_the_library() {
        let mut x = -SIN_COS_MAX_ARG * 1.01;
        let mut worst: f64 = 0.0;
        while x < SIN_COS_MAX_ARG * 1.01 {
            for y in [x, x * 1e-3, x * 1e-6] {
                let ((s, c), (s0, c0)) = (sin_cos(y), y.sin_cos());
                worst = worst.max((s - s0).abs()).max((c - c0).abs());
            }
            x += 0.987_654_321;
        }
        assert!(worst <= SIN_COS_VS_LIBRARY, "{worst:e}");
        // quadrant edges, signed zero, the fallback beyond the range
        for y in [
            0.0,
            -0.0,
            1e-300,
            PI / 4.0,
            PI / 2.0,
            PI,
            -PI,
            3.0 * PI / 2.0,
            1e6,
            -3e7,
        ] {
            let ((s, c), (s0, c0)) = (sin_cos(y), y.sin_cos());
            assert!(
                (s - s0).abs() <= SIN_COS_VS_LIBRARY && (c - c0).abs() <= SIN_COS_VS_LIBRARY,
                "{y}"
            );
        }
        let (s, c) = sin_cos(f64::NAN);
        assert!(s.is_nan() && c.is_nan());
        assert!(sin_cos(f64::INFINITY).0.is_nan());
    }
}
