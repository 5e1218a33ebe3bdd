//! Shared helpers for the integration tests: a tiny deterministic PRNG, test kernels and the
//! reference computations.
#![allow(dead_code)]

use wheelrail::convolution::{
    CausalConvolution, DirectConvolution, FastConvolution, FastConvolutionPlan,
};

/// Largest capacity used by the O(N^2)-reference tests: everything in release builds
/// (`cargo test --release`, the intended mode), only up to 4097 in unoptimised builds so that a
/// plain `cargo test` stays quick.
pub const MAX_N: usize = if cfg!(debug_assertions) {
    4097
} else {
    1 << 40
};

/// SplitMix64-based uniform generator on [-1, 1).
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [-1, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
    pub fn vec(&mut self, n: usize) -> Vec<f64> {
        (0..n).map(|_| self.uniform()).collect()
    }
}

/// The test kernels: (name, g[0..n)).
pub fn kernels(n: usize, seed: u64) -> Vec<(&'static str, Vec<f64>)> {
    let dt = 1e-3;
    let mut rng = Rng::new(seed);
    vec![
        ("random", rng.vec(n)),
        (
            "decaying-oscillatory",
            (0..n)
                .map(|m| {
                    let t = m as f64 * dt;
                    (-t / 0.3).exp() * (40.0 * t).cos()
                })
                .collect(),
        ),
        ("growing", (0..n).map(|m| m as f64 * dt).collect()),
    ]
}

/// Level sizes of a plan, base block included: B, L_1, ..., L_top.
pub fn edge_sizes(plan: &FastConvolutionPlan) -> Vec<usize> {
    let mut sizes = vec![plan.base_block().min(plan.capacity())];
    sizes.extend(plan.levels().iter().map(|&(l, _)| l));
    sizes
}

/// Random q in [-1, 1) plus spikes of 1e3 at both sides (k L - 1, k L) of every block edge of
/// every level of `plan`.
pub fn spiky_q(n: usize, plan: &FastConvolutionPlan, seed: u64) -> Vec<f64> {
    let mut q = Rng::new(seed).vec(n);
    for l in edge_sizes(plan) {
        let mut e = l;
        while e <= n {
            q[e - 1] = 1e3;
            if e < n {
                q[e] = -1e3;
            }
            e += l;
        }
    }
    q
}

/// h[n] from the reference engine, n < q.len() <= kernel.len().
pub fn direct_history(kernel: &[f64], q: &[f64]) -> Vec<f64> {
    let mut e = DirectConvolution::new(kernel, q.len()).expect("direct engine");
    q.iter()
        .map(|&qn| {
            let h = e.history();
            e.push(qn).expect("push");
            h
        })
        .collect()
}

/// h[n] from the fast engine.
pub fn fast_history(plan: &FastConvolutionPlan, q: &[f64]) -> Vec<f64> {
    let mut e = FastConvolution::new(plan);
    q.iter()
        .map(|&qn| {
            let h = e.history();
            e.push(qn).expect("push");
            h
        })
        .collect()
}

/// S[n] = sum_{j<n} |g[n-j]| |q[j]| (the scale of the tolerance). With `include_diag`, the
/// j = n term |g[0] q[n]| is added.
pub fn abs_sums(kernel: &[f64], q: &[f64], include_diag: bool) -> Vec<f64> {
    (0..q.len())
        .map(|n| {
            let gs = &kernel[1..=n];
            let qs = &q[..n];
            let mut s = [0.0f64; 4];
            let mut i = 0;
            while i + 4 <= n {
                for k in 0..4 {
                    s[k] += (gs[n - 1 - i - k] * qs[i + k]).abs();
                }
                i += 4;
            }
            let mut t = (s[0] + s[1]) + (s[2] + s[3]);
            while i < n {
                t += (gs[n - 1 - i] * qs[i]).abs();
                i += 1;
            }
            if include_diag {
                t += (kernel[0] * q[n]).abs();
            }
            t
        })
        .collect()
}

/// Largest |a - b| / s over all n (with 0/0 = 0); panics with context if any exceeds `tol`.
pub fn assert_close(a: &[f64], b: &[f64], s: &[f64], tol: f64, what: &str) -> f64 {
    assert_eq!(a.len(), b.len());
    let mut worst: f64 = 0.0;
    for n in 0..a.len() {
        let err = (a[n] - b[n]).abs();
        let ratio = if err == 0.0 { 0.0 } else { err / s[n] };
        assert!(
            ratio <= tol,
            "{what}: n = {n}: {} vs {} (|diff| = {err:e}, scale = {:e}, ratio {ratio:e})",
            a[n],
            b[n],
            s[n]
        );
        worst = worst.max(ratio);
    }
    worst
}
