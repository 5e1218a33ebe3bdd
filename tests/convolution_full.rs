//! `causal_convolution_full` versus the direct sum y[n] = sum_{j<=n} g[n-j] q[j].
//!
//! Pointwise criterion: |y_fft[n] - y[n]| <= 1e-12 S[n], S[n] = sum_{j<=n} |g[n-j]| |q[j]|.
//! A one-shot FFT only guarantees a norm-wise bound (error ~ eps log M ||g|| ||q|| / sqrt(M) at
//! every n), so for the growing kernel g[m] = m dt (where S[n] ~ n^2 dt is tiny at early n and
//! y[0] = 0 exactly) the pointwise criterion fails for the first few dozen n; there the test
//! checks the norm-wise bound 1e-14 max_n S[n] instead (and `FastConvolutionPlan::convolve`,
//! tested in accuracy.rs, is the pointwise-accurate alternative).

#[path = "conv_common/mod.rs"]
mod common;

use common::*;
use wheelrail::convolution::causal_convolution_full;

/// Direct reference and S[n]; kernel samples beyond kernel.len() count as 0.
fn direct_full(g: &[f64], q: &[f64]) -> (Vec<f64>, Vec<f64>) {
    (0..q.len())
        .map(|n| {
            let lo = (n + 1).saturating_sub(g.len());
            (lo..=n).fold((0.0, 0.0), |(s, a), j| {
                let p = g[n - j] * q[j];
                (s + p, a + p.abs())
            })
        })
        .unzip()
}

#[test]
fn full_matches_direct() {
    let sizes = [
        0usize, 1, 2, 3, 10, 64, 100, 255, 256, 257, 1000, 4097, 20000, 65537,
    ];
    for &n in sizes.iter().filter(|&&n| n <= MAX_N) {
        for (name, g) in kernels(n, 3 + n as u64) {
            let q = Rng::new(9 + n as u64).vec(n);
            let y = causal_convolution_full(&g, &q);
            assert_eq!(y.len(), n);
            let (r, s) = direct_full(&g, &q);
            let what = format!("full {name} N={n}");
            if name == "growing" {
                let smax = s.iter().copied().fold(0.0, f64::max);
                let scale = vec![smax; n];
                let w = assert_close(&y, &r, &scale, 1e-14, &what);
                println!("{what}: norm-wise {w:e}");
            } else {
                let w = assert_close(&y, &r, &s, 1e-12, &what);
                println!("{what}: pointwise {w:e}");
            }
        }
    }
}

#[test]
fn full_kernel_shorter_or_longer_than_q() {
    let mut rng = Rng::new(5);
    for &(n, m) in &[
        (1000usize, 7usize),
        (1000, 100),
        (3000, 2999),
        (500, 5000),
        (5, 0),
    ] {
        let g = rng.vec(m);
        let q = rng.vec(n);
        let y = causal_convolution_full(&g, &q);
        let (r, s) = direct_full(&g, &q);
        let s: Vec<f64> = s.iter().map(|v| v.max(f64::MIN_POSITIVE)).collect();
        assert_close(&y, &r, &s, 1e-12, &format!("full n={n} m={m}"));
    }
    assert!(causal_convolution_full(&[1.0, 2.0], &[]).is_empty());
}

#[test]
fn full_small_sizes_direct_fallback_exact() {
    // Small problems use the direct sum: identical to the reference, bit for bit.
    let mut rng = Rng::new(17);
    for n in 0..=40 {
        let g = rng.vec(n + 3);
        let q = rng.vec(n);
        let y = causal_convolution_full(&g, &q);
        let (r, _) = direct_full(&g, &q);
        assert_eq!(y, r, "n = {n}");
    }
}
