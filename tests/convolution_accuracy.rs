//! Fast engine versus the direct reference engine: |h_fast[n] - h_direct[n]| <= 1e-12 S[n] with
//! S[n] = sum_{j<n} |g[n-j]| |q[j]|, at every n, for many capacities, kernels and parameters.

#[path = "conv_common/mod.rs"]
mod common;

use common::*;
use wheelrail::convolution::{
    CausalConvolution, DirectConvolution, FastConvolution, FastConvolutionPlan,
};

const TOL: f64 = 1e-12;

/// Capacities: small, powers of two, primes, default block boundaries +-1.
const CAPACITIES: &[usize] = &[
    1, 2, 3, 4, 5, 7, 8, 13, 16, 31, 32, 33, 63, 64, 65, 97, 127, 128, 129, 255, 256, 257, 512,
    1000, 1009, 1023, 1024, 1025, 2047, 2048, 2049, 4093, 4095, 4096, 4097, 8191, 8192, 16383,
    16384, 16385,
];

/// (base block, radix) sets exercised besides the default.
const PARAMS: &[(usize, usize)] = &[
    (1, 2),
    (2, 2),
    (4, 2),
    (3, 5),
    (5, 7),
    (8, 8),
    (16, 4),
    (32, 8),
    (64, 8),
    (64, 16),
    (128, 16),
];

fn check(kernel: &[f64], q: &[f64], params: &[(usize, usize)], what: &str) -> f64 {
    let n = q.len();
    let direct = direct_history(kernel, q);
    let s = abs_sums(kernel, q, false);
    let mut worst: f64 = 0.0;
    for &(b, r) in params {
        let plan = FastConvolutionPlan::with_parameters(kernel, n, b, r).expect("plan");
        let fast = fast_history(&plan, q);
        assert_eq!(fast[0], 0.0);
        let w = assert_close(
            &fast,
            &direct,
            &s,
            TOL,
            &format!("{what} N={n} B={b} r={r}"),
        );
        worst = worst.max(w);
    }
    worst
}

#[test]
fn default_plan_is_32_8() {
    let g = vec![0.5; 10];
    let p = FastConvolutionPlan::new(&g, 10).expect("plan");
    assert_eq!((p.base_block(), p.radix()), (32, 8));
    assert_eq!(p.capacity(), 10);
}

#[test]
fn many_capacities_random_q() {
    let mut worst: f64 = 0.0;
    for &n in CAPACITIES.iter().filter(|&&n| n <= MAX_N) {
        for (name, g) in kernels(n, 11 + n as u64) {
            let q = Rng::new(3 * n as u64 + 1).vec(n);
            let params: &[(usize, usize)] = if n <= 4097 {
                PARAMS
            } else {
                &[(32, 8), (64, 16), (4, 2), (5, 7)]
            };
            worst = worst.max(check(&g, &q, params, name));
        }
    }
    println!("worst relative error (random q): {worst:e}");
}

/// A capacity just above `B r^k` gets a top radix of `r + 1` instead of a
/// further level of blocks of `B r^k` (whose transforms of twice that
/// length doubled the memory of a run just above 2^20 steps: 238 against
/// 121 MB); the top level takes up to `2 r` blocks before the level is
/// added. (The fast-vs-direct checks above cover these capacities.)
#[test]
fn top_level_takes_up_to_twice_the_radix() {
    let g = vec![0.5; 40000];
    let levels = |n| FastConvolutionPlan::new(&g, n).expect("plan").levels();
    assert_eq!(levels(16384), vec![(32, 8), (256, 8), (2048, 8)]);
    assert_eq!(levels(16385), vec![(32, 8), (256, 8), (2048, 9)]);
    assert_eq!(levels(32768), vec![(32, 8), (256, 8), (2048, 16)]);
    assert_eq!(
        levels(32769),
        vec![(32, 8), (256, 8), (2048, 8), (16384, 3)]
    );
}

#[test]
fn spikes_at_every_block_edge() {
    let mut worst: f64 = 0.0;
    for &(b, r) in PARAMS {
        // Capacities at and around the edges of this parameter set's levels.
        let mut caps = vec![1, 2, 1000, 4097];
        let mut l = b;
        while l <= 5000 {
            caps.extend([l.saturating_sub(1).max(1), l, l + 1, r * l + 1]);
            l *= r;
        }
        caps.retain(|&c| c <= 6000.min(MAX_N));
        caps.sort_unstable();
        caps.dedup();
        for &n in &caps {
            for (name, g) in kernels(n, 5 + n as u64) {
                let plan = FastConvolutionPlan::with_parameters(&g, n, b, r).expect("plan");
                let q = spiky_q(n, &plan, 77 + n as u64);
                worst = worst.max(check(&g, &q, &[(b, r)], name));
            }
        }
    }
    println!("worst relative error (spiky q): {worst:e}");
}

#[test]
fn large_65537() {
    let n = 65537;
    if n > MAX_N {
        eprintln!("large_65537 skipped in an unoptimised build: use cargo test --release");
        return;
    }
    let mut worst: f64 = 0.0;
    for (name, g) in kernels(n, 99) {
        let plan = FastConvolutionPlan::new(&g, n).expect("plan");
        let q = spiky_q(n, &plan, 1234);
        worst = worst.max(check(&g, &q, &[(32, 8), (64, 16)], name));
    }
    println!("worst relative error (N = 65537): {worst:e}");
}

/// q[n] = max(0, 1 - h[n] + sin(0.1 n))^1.5 marched through an engine; returns (q, h).
fn march(engine: &mut dyn CausalConvolution, n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut qs = Vec::with_capacity(n);
    let mut hs = Vec::with_capacity(n);
    for i in 0..n {
        let h = engine.history();
        let q = (1.0 - h + (0.1 * i as f64).sin()).max(0.0).powf(1.5);
        engine.push(q).expect("push");
        qs.push(q);
        hs.push(h);
    }
    (qs, hs)
}

#[test]
fn march_like_nonlinear_feedback() {
    let mut worst: f64 = 0.0;
    for &n in [1usize, 64, 65, 1000, 4097, 20000]
        .iter()
        .filter(|&&n| n <= MAX_N)
    {
        let tau = 300.0;
        let kernels: Vec<(&str, Vec<f64>)> = vec![
            (
                "decaying-oscillatory",
                (0..n)
                    .map(|m| 0.2 / tau * (-(m as f64) / tau).exp() * (0.05 * m as f64).cos())
                    .collect(),
            ),
            ("growing", (0..n).map(|m| 1e-6 * m as f64).collect()),
        ];
        for (name, g) in kernels {
            let mut direct = DirectConvolution::new(&g, n).expect("direct");
            let (qd, hd) = march(&mut direct, n);
            let s = abs_sums(&g, &qd, false);
            for &(b, r) in &[(32, 8), (64, 16), (4, 3), (1, 2)] {
                let plan = FastConvolutionPlan::with_parameters(&g, n, b, r).expect("plan");
                let mut fast = FastConvolution::new(&plan);
                let (qf, hf) = march(&mut fast, n);
                let what = format!("march {name} N={n} B={b} r={r}");
                worst = worst.max(assert_close(&hf, &hd, &s, TOL, &what));
                let qscale: Vec<f64> = qd.iter().map(|q| q.abs().max(1.0)).collect();
                assert_close(&qf, &qd, &qscale, TOL, &format!("{what} (q)"));
            }
        }
    }
    println!("worst relative error (march): {worst:e}");
}

#[test]
fn plan_convolve_matches_direct_full() {
    for &n in &[1usize, 2, 65, 1000, 4097] {
        for (name, g) in kernels(n, 42) {
            let q = Rng::new(n as u64).vec(n);
            let plan = FastConvolutionPlan::new(&g, n).expect("plan");
            let y = plan.convolve(g[0], &q).expect("convolve");
            let h = direct_history(&g, &q);
            let reference: Vec<f64> = h.iter().zip(&q).map(|(h, q)| h + g[0] * q).collect();
            let s = abs_sums(&g, &q, true);
            assert_close(&y, &reference, &s, TOL, &format!("convolve {name} N={n}"));
        }
    }
    let g = vec![1.0; 4];
    let plan = FastConvolutionPlan::new(&g, 4).expect("plan");
    assert!(plan.convolve(1.0, &[1.0; 5]).is_err());
}
