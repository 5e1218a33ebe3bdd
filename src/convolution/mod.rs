//! Exact fast *causal* (online, "relaxed") discrete convolution.
//!
//! A time-stepping solver with a memory kernel needs, at every step `n`, the history term
//!
//! ```text
//!     h[n] = sum_{j=0}^{n-1} g[n-j] * q[j]
//! ```
//!
//! *before* it can compute `q[n]` (typically from a nonlinear equation that involves
//! `h[n] + g[0] * q[n]`; the `j = n` term is the caller's business). Because `q[n]` is only
//! known after `h[n]` has been used, a whole-record FFT is impossible and the direct sum costs
//! `O(N^2)` over `N` steps.
//!
//! This module provides
//!
//! * [`DirectConvolution`]: the `O(N^2)` reference engine;
//! * [`FastConvolution`] (with its reusable [`FastConvolutionPlan`]): the algorithm of
//!   Hairer, Lubich & Schlichte, *Fast numerical solution of nonlinear Volterra convolution
//!   equations*, SIAM J. Sci. Stat. Comput. 6 (1985) 532–541, generalised to radix `r`, costing
//!   `O(N log N log_r N)` operations and `O(N)` memory, and computing the same sum up to
//!   floating-point rounding (no approximation of the kernel);
//! * [`MultiConvolution`] (with [`MultiConvolutionPlan`]): the fast engine for `K` kernels and
//!   one input, one forward FFT per completed sub-block for all kernels and the in-block sums
//!   as one matrix-vector product; every kernel's history bit-identical to its own
//!   [`FastConvolution`]. It and [`SeparateConvolutions`] (`K` single-kernel engines)
//!   implement [`MultiCausalConvolution`];
//! * [`causal_convolution_full`]: the ordinary, non-online `y[n] = sum_{j<=n} g[n-j] q[j]` by a
//!   single real FFT (with a direct fallback for small sizes).
//!
//! Both engines implement the small trait [`CausalConvolution`].
//!
//! The module is unit-agnostic: with the kernel `g` in m/N and forces `q` in N, the history `h`
//! is in m.
//!
//! # The fast algorithm
//!
//! Steps are grouped in *base blocks* of `B` steps; sub-block sizes grow geometrically,
//! `L_0 = B`, `L_{l+1} = r L_l`. At level `l` a *parent* block of `r_l L_l` steps is split into
//! `r_l` sub-blocks of `L_l` steps (`r_l = r` except at the top level, whose radix is shrunk to
//! `ceil(N / L_top)` so that the single top parent covers all `N` steps). Every pair `(n, j)`
//! with `j < n` is counted exactly once:
//!
//! * directly, if `n` and `j` lie in the same base block;
//! * otherwise at the lowest level `l` at which they share a parent; there `j` lies in sub-block
//!   `a` and `n` in a later sibling `b = a + d`, `d >= 1`.
//!
//! For a sub-block pair `(a, b)` at level `l` (size `L`), with `x = q[aL .. aL+L)` zero padded to
//! `2L` and the kernel segment `k[m] = g[(d-1)L + m]`, `m in 0..2L`, the circular convolution
//! `(k ⊛ x)[i]` for `i in L..2L` equals `sum_j g[bL + (i-L) - j] q[j]` over `j` in sub-block `a`
//! exactly: those indices suffer no wrap-around and never touch `g[0]`. Hence, when sub-block
//! `a` is complete, one real FFT `X_a` of its (padded) values is taken and `X_a · G_{l,d}` is
//! accumulated into the frequency-domain accumulator of every later sibling `b = a + d`; when
//! sub-block `b` is about to start (i.e. when `b - 1` completes), one inverse FFT of its
//! accumulator yields, in its upper half, the contribution of all earlier siblings to
//! `h[bL .. bL+L)`, which is added to a "future history" buffer. The kernel spectra
//! `G_{l,d} = rFFT(g[(d-1)L .. (d+1)L)) / (2L)` are computed once in the
//! [`FastConvolutionPlan`].
//!
//! # Accuracy
//!
//! Each sub-block product is exact up to FFT rounding, which is of order
//! `eps · log2(2L) · ||k||_2 ||x||_2` for that pair only. Because the blocks grow only by the
//! factor `r` per level, this is small relative to `sum_j |g[n-j]| |q[j]|` for ordinary data;
//! the tests check `|h_fast[n] - h_direct[n]| <= 1e-12 · sum_{j<n} |g[n-j]| |q[j]|` at every `n`.
//! (No FFT method can guarantee a *pointwise* relative bound for adversarial data, e.g. a single
//! spike convolved with a kernel that decays to `1e-40`.)

#![warn(missing_docs)]

use std::sync::Arc;

use realfft::{ComplexToReal, FftError, RealFftPlanner, RealToComplex};

/// The forward real FFT plan of length `lengths[last]` exactly as a fresh
/// planner builds it after planning the forward FFTs of the earlier
/// `lengths`, shared by the whole process: a plan is built once and reused by
/// every convolution plan, track Green's function and run of a sweep.
/// (rustfft builds a plan from the sub-plans it has cached, so plans of one
/// length built after different lengths may round differently; keyed by the
/// whole sequence, a plan never depends on what else the process planned,
/// and the results are those of a plan object with its own planner.)
///
/// # Panics
/// If `lengths` is empty.
pub fn real_fft_forward_after(lengths: &[usize]) -> Arc<dyn RealToComplex<f64>> {
    with_plan_cache(|c| {
        if let Some(p) = c.forward.get(lengths) {
            return p.clone();
        }
        let mut planner = RealFftPlanner::<f64>::new();
        for i in 0..lengths.len() {
            let plan = planner.plan_fft_forward(lengths[i]);
            c.forward.entry(lengths[..=i].to_vec()).or_insert(plan);
        }
        c.forward[lengths].clone()
    })
}

/// The inverse real FFT plan of length `lengths[last]` as a fresh planner
/// builds it after planning the inverse FFTs of the earlier `lengths` (see
/// [`real_fft_forward_after`]).
///
/// # Panics
/// If `lengths` is empty.
pub fn real_fft_inverse_after(lengths: &[usize]) -> Arc<dyn ComplexToReal<f64>> {
    with_plan_cache(|c| {
        if let Some(p) = c.inverse.get(lengths) {
            return p.clone();
        }
        let mut planner = RealFftPlanner::<f64>::new();
        for i in 0..lengths.len() {
            let plan = planner.plan_fft_inverse(lengths[i]);
            c.inverse.entry(lengths[..=i].to_vec()).or_insert(plan);
        }
        c.inverse[lengths].clone()
    })
}

/// The process-wide plans of [`real_fft_forward_after`] and
/// [`real_fft_inverse_after`], keyed by the planning sequence.
#[derive(Default)]
struct PlanCache {
    forward: std::collections::HashMap<Vec<usize>, Arc<dyn RealToComplex<f64>>>,
    inverse: std::collections::HashMap<Vec<usize>, Arc<dyn ComplexToReal<f64>>>,
}

fn with_plan_cache<T>(f: impl FnOnce(&mut PlanCache) -> T) -> T {
    static CACHE: std::sync::OnceLock<std::sync::Mutex<PlanCache>> = std::sync::OnceLock::new();
    let mut cache = CACHE
        .get_or_init(|| std::sync::Mutex::new(PlanCache::default()))
        .lock()
        .unwrap_or_else(|p| p.into_inner());
    f(&mut cache)
}

/// Default base-block size `B` of [`FastConvolutionPlan::new`] (steps summed directly).
pub const DEFAULT_BASE_BLOCK: usize = 32;

/// Default radix `r` of [`FastConvolutionPlan::new`] (`L_{l+1} = r L_l`).
pub const DEFAULT_RADIX: usize = 8;

/// Errors of the convolution engines.
#[derive(thiserror::Error, Debug)]
#[non_exhaustive]
pub enum ConvolutionError {
    /// The capacity (maximum number of steps `N`) was 0; it must be at least 1.
    #[error("capacity (maximum number of steps) must be at least 1")]
    ZeroCapacity,
    /// The kernel has fewer samples than the capacity; `g[0..N)` is needed.
    #[error("kernel has {len} samples but capacity {capacity} needs at least {capacity}")]
    KernelTooShort {
        /// Number of kernel samples supplied.
        len: usize,
        /// Requested capacity `N`.
        capacity: usize,
    },
    /// A kernel sample that the engine uses (`g[1..N)`) is NaN or infinite.
    #[error("kernel sample g[{index}] = {value} is not finite")]
    NonFiniteKernel {
        /// Index `m` of the offending sample `g[m]`.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// The base-block size `B` was 0; it must be at least 1.
    #[error("base block size must be at least 1 (got {base_block})")]
    InvalidBaseBlock {
        /// The rejected base-block size.
        base_block: usize,
    },
    /// The radix `r` was below 2.
    #[error("radix must be at least 2 (got {radix})")]
    InvalidRadix {
        /// The rejected radix.
        radix: usize,
    },
    /// [`CausalConvolution::push`] was called after `capacity` values had been pushed.
    #[error("capacity of {capacity} steps exceeded")]
    CapacityExceeded {
        /// The engine's capacity `N`.
        capacity: usize,
    },
    /// [`MultiConvolutionPlan::from_plans`] was given no plan.
    #[error("a multi-kernel convolution plan needs at least one kernel")]
    NoKernels,
    /// A plan given to [`MultiConvolutionPlan::from_plans`] differs from the first one in
    /// capacity (any plan), or in base block or radix (plans with FFT levels).
    #[error("kernel plan {index}: {parameter} {got} differs from the first plan's {expected}")]
    MismatchedPlans {
        /// Index of the offending plan.
        index: usize,
        /// The parameter that differs: "capacity", "base block" or "radix".
        parameter: &'static str,
        /// The first plan's value.
        expected: usize,
        /// The offending plan's value.
        got: usize,
    },
    /// The FFT library reported an error. This indicates an internal bug (buffer sizes are
    /// fixed by the plan); if it is returned by `push`, the engine must be [`reset`].
    ///
    /// [`reset`]: CausalConvolution::reset
    #[error("internal FFT error: {0}")]
    Fft(#[from] FftError),
}

/// Checks `capacity >= 1`, `kernel.len() >= capacity` and that `g[1..capacity)` is finite.
fn validate_kernel(kernel: &[f64], capacity: usize) -> Result<(), ConvolutionError> {
    if capacity == 0 {
        return Err(ConvolutionError::ZeroCapacity);
    }
    if kernel.len() < capacity {
        return Err(ConvolutionError::KernelTooShort {
            len: kernel.len(),
            capacity,
        });
    }
    match kernel[..capacity]
        .iter()
        .enumerate()
        .skip(1)
        .find(|(_, v)| !v.is_finite())
    {
        Some((index, &value)) => Err(ConvolutionError::NonFiniteKernel { index, value }),
        None => Ok(()),
    }
}

/// `sum_i a[i] * b[i]` with four partial sums (fixed order, hence deterministic).
#[inline]
/// The support `S` of the kernel `g` as the engines see it: `g[k] = 0` for `S <= k < g.len()`,
/// `k >= 1` (`g[0]` is never used); 0 if `g[1..]` vanishes.
fn support(g: &[f64]) -> usize {
    g.iter()
        .skip(1)
        .rposition(|&x| x != 0.0)
        .map_or(0, |i| i + 2)
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut s = [0.0f64; 4];
    let mut ca = a.chunks_exact(4);
    let mut cb = b.chunks_exact(4);
    for (x, y) in (&mut ca).zip(&mut cb) {
        s[0] += x[0] * y[0];
        s[1] += x[1] * y[1];
        s[2] += x[2] * y[2];
        s[3] += x[3] * y[3];
    }
    let mut tail = 0.0;
    for (x, y) in ca.remainder().iter().zip(cb.remainder()) {
        tail += x * y;
    }
    (s[0] + s[1]) + (s[2] + s[3]) + tail
}

/// The spectrum of a completed sub-block of `L = block.len()` inputs zero-padded to `2L`,
/// by `forward` (length `2L`), into split storage `x_re`, `x_im` (`L + 1` values each);
/// `buf` (`2L`), `spec` (`L + 1`) and `scratch` are work space.
#[inline(always)]
fn sub_block_spectrum(
    forward: &dyn RealToComplex<f64>,
    block: &[f64],
    buf: &mut [f64],
    spec: &mut [realfft::num_complex::Complex<f64>],
    scratch: &mut [realfft::num_complex::Complex<f64>],
    x_re: &mut [f64],
    x_im: &mut [f64],
) -> Result<(), FftError> {
    let l = block.len();
    buf[..l].copy_from_slice(block);
    buf[l..].fill(0.0);
    forward.process_with_scratch(buf, spec, &mut scratch[..forward.get_scratch_len()])?;
    for ((c, r), i) in spec.iter().zip(x_re.iter_mut()).zip(x_im.iter_mut()) {
        *r = c.re;
        *i = c.im;
    }
    Ok(())
}

/// Moves a finished accumulator (split storage `t_re`, `t_im`, `L + 1` values, cleared) into
/// `spec` and transforms it back by `inverse` (length `2L`) into `out` (`2L` values); the DC
/// and Nyquist bins of a real signal are made real.
#[inline(always)]
fn accumulator_to_time(
    inverse: &dyn ComplexToReal<f64>,
    t_re: &mut [f64],
    t_im: &mut [f64],
    spec: &mut [realfft::num_complex::Complex<f64>],
    scratch: &mut [realfft::num_complex::Complex<f64>],
    out: &mut [f64],
) -> Result<(), FftError> {
    for ((c, r), i) in spec.iter_mut().zip(t_re.iter_mut()).zip(t_im.iter_mut()) {
        *c = realfft::num_complex::Complex::new(*r, *i);
        *r = 0.0;
        *i = 0.0;
    }
    let l = spec.len() - 1;
    spec[0].im = 0.0;
    spec[l].im = 0.0;
    inverse.process_with_scratch(spec, out, &mut scratch[..inverse.get_scratch_len()])
}

/// `t += x * g` elementwise for complex numbers in split (real, imaginary) storage.
#[inline(always)]
fn multiply_accumulate(
    t_re: &mut [f64],
    t_im: &mut [f64],
    x_re: &[f64],
    x_im: &[f64],
    g_re: &[f64],
    g_im: &[f64],
) {
    let w = t_re.len();
    let (t_im, x_re, x_im, g_re, g_im) = (
        &mut t_im[..w],
        &x_re[..w],
        &x_im[..w],
        &g_re[..w],
        &g_im[..w],
    );
    for k in 0..w {
        let (a, b, c, d) = (x_re[k], x_im[k], g_re[k], g_im[k]);
        t_re[k] += a * c - b * d;
        t_im[k] += a * d + b * c;
    }
}

/// The small interface shared by [`DirectConvolution`] and [`FastConvolution`].
///
/// After `n` calls of [`push`](Self::push) with `q[0], ..., q[n-1]`, [`history`](Self::history)
/// returns `h[n] = sum_{j=0}^{n-1} g[n-j] q[j]` (so `h[0] = 0`; `g[0]` is never used).
pub trait CausalConvolution {
    /// The history term `h[n] = sum_{j<n} g[n-j] q[j]` for `n =` [`len`](Self::len), valid for
    /// `n < capacity`. Once `capacity` values have been pushed it returns `NaN`.
    fn history(&self) -> f64;
    /// Appends `q[n]` (`n =` [`len`](Self::len)). Returns
    /// [`ConvolutionError::CapacityExceeded`] (and changes nothing) if `capacity` values have
    /// already been pushed. Non-finite values are accepted and propagate into later history.
    fn push(&mut self, q: f64) -> Result<(), ConvolutionError>;
    /// The number `n` of values pushed so far.
    fn len(&self) -> usize;
    /// `true` if nothing has been pushed (`len() == 0`).
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Back to `n = 0`, keeping all allocations. A re-run gives bit-identical results.
    fn reset(&mut self);
}

mod direct;
mod fast;
mod full;
mod multi;

pub use direct::DirectConvolution;
pub use fast::{FastConvolution, FastConvolutionPlan};
pub use full::causal_convolution_full;
pub use multi::{
    MultiCausalConvolution, MultiConvolution, MultiConvolutionPlan, SeparateConvolutions,
};

#[cfg(test)]
mod tests {
    use super::full::{fft_size, full_direct, full_fft};
    use super::*;

    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    fn naive_full(g: &[f64], q: &[f64]) -> (Vec<f64>, Vec<f64>) {
        (0..q.len())
            .map(|n| {
                let mut s = 0.0;
                let mut a = 0.0;
                for (j, qj) in q[..=n].iter().enumerate() {
                    if let Some(gv) = g.get(n - j) {
                        s += gv * qj;
                        a += (gv * qj).abs();
                    }
                }
                (s, a)
            })
            .unzip()
    }

    #[test]
    fn full_paths_agree_with_naive() {
        let mut seed = 7;
        for &(n, m) in &[
            (1, 1),
            (2, 5),
            (17, 17),
            (100, 3),
            (300, 300),
            (1000, 1000),
            (777, 50),
            (2049, 4000),
        ] {
            let g: Vec<f64> = (0..m).map(|_| lcg(&mut seed)).collect();
            let q: Vec<f64> = (0..n).map(|_| lcg(&mut seed)).collect();
            let (y, s) = naive_full(&g, &q);
            let mm = m.min(n);
            let direct = full_direct(&g[..mm], &q);
            let fft = full_fft(&g[..mm], &q).expect("fft");
            let public = causal_convolution_full(&g, &q);
            for i in 0..n {
                let tol = 1e-12 * s[i];
                assert!((direct[i] - y[i]).abs() <= tol, "direct n={n} i={i}");
                assert!((fft[i] - y[i]).abs() <= tol, "fft n={n} m={m} i={i}");
                assert!((public[i] - y[i]).abs() <= tol, "public n={n} i={i}");
            }
        }
    }

    #[test]
    fn fft_sizes() {
        assert_eq!(fft_size(1), 1);
        assert_eq!(fft_size(3), 3);
        assert_eq!(fft_size(5), 6);
        assert_eq!(fft_size(7), 8);
        assert_eq!(fft_size(13), 16);
        assert_eq!(fft_size(1000), 1024);
        assert_eq!(fft_size(700), 768);
    }

    #[test]
    fn level_structure() {
        let g = vec![1.0; 5000];
        let p = FastConvolutionPlan::with_parameters(&g, 5000, 64, 16).expect("plan");
        assert_eq!(p.levels(), vec![(64, 16), (1024, 5)]);
        let p = FastConvolutionPlan::with_parameters(&g, 4096, 64, 16).expect("plan");
        assert_eq!(p.levels(), vec![(64, 16), (1024, 4)]);
        let p = FastConvolutionPlan::with_parameters(&g, 1024, 64, 16).expect("plan");
        assert_eq!(p.levels(), vec![(64, 16)]);
        let p = FastConvolutionPlan::with_parameters(&g, 64, 64, 16).expect("plan");
        assert!(p.levels().is_empty());
        let p = FastConvolutionPlan::with_parameters(&g, 65, 64, 16).expect("plan");
        assert_eq!(p.levels(), vec![(64, 2)]);
        let p =
            FastConvolutionPlan::with_parameters(&g, 100, usize::MAX, usize::MAX).expect("plan");
        assert!(p.levels().is_empty());
        let p = FastConvolutionPlan::with_parameters(&g, 100, 3, usize::MAX).expect("plan");
        assert_eq!(p.levels(), vec![(3, 34)]);
    }

    /// Online `h[n]` of `plan` over `q` against the naive sum, relative to
    /// the largest `sum_j |g[n-j] q[j]|` (norm-wise: a kernel of one or two
    /// taps has FFT rounding from the whole block, not from its own terms).
    fn online_error(plan: &FastConvolutionPlan, g: &[f64], q: &[f64]) -> f64 {
        let mut g1 = g.to_vec();
        g1[0] = 0.0;
        let (y, a) = naive_full(&g1, q);
        let scale = a.iter().copied().fold(f64::MIN_POSITIVE, f64::max);
        let mut e = FastConvolution::new(plan);
        let mut worst: f64 = 0.0;
        for (n, &qn) in q.iter().enumerate() {
            let h = e.history();
            worst = worst.max((h - y[n]).abs() / scale);
            e.push(qn).expect("push");
        }
        worst
    }

    /// Norm-wise accuracy of the online engines against the naive sum
    /// (rounding of FFTs up to 2^12 points: about 1e-15; a wrongly skipped
    /// segment costs O(1)).
    const ONLINE_REL: f64 = 1e-12;

    #[test]
    fn kernels_with_a_short_support_skip_only_zero_segments() {
        let mut seed = 11;
        let n = 5000;
        let q: Vec<f64> = (0..n).map(|_| lcg(&mut seed)).collect();
        // supports at and around the level boundaries (B = 32, r = 8: L = 32, 256, 2048)
        for support in [2, 3, 32, 33, 64, 65, 256, 257, 513, 2048, 2049, 4097, n] {
            let g: Vec<f64> = (0..n)
                .map(|k| if k < support { lcg(&mut seed) } else { 0.0 })
                .collect();
            let plan = FastConvolutionPlan::new(&g, n).expect("plan");
            for l in &plan.levels {
                assert_eq!(l.live, (l.radix - 1).min(support.div_ceil(l.block)));
            }
            let e = online_error(&plan, &g, &q);
            assert!(e <= ONLINE_REL, "support {support}: {e:e}");
        }
        // a kernel vanishing beyond g[0]: every level is dead, h = 0
        let mut g = vec![0.0; n];
        g[0] = 1.0;
        let plan = FastConvolutionPlan::new(&g, n).expect("plan");
        assert!(plan.levels.iter().all(|l| l.live == 0));
        let mut e = FastConvolution::new(&plan);
        for &qn in &q {
            assert_eq!(e.history(), 0.0);
            e.push(qn).expect("push");
        }
    }

    #[test]
    fn short_direct_plans_sum_over_the_support() {
        let mut seed = 5;
        let n = 3000;
        let q: Vec<f64> = (0..n).map(|_| lcg(&mut seed)).collect();
        for support in [0, 1, 2, 40, 64] {
            let g: Vec<f64> = (0..n)
                .map(|k| if k < support { lcg(&mut seed) } else { 0.0 })
                .collect();
            let plan = FastConvolutionPlan::with_short_direct(&g, n, 64).expect("plan");
            assert!(
                plan.is_short() && plan.levels().is_empty(),
                "support {support}"
            );
            let e = online_error(&plan, &g, &q);
            assert!(e <= ONLINE_REL, "support {support}: {e:e}");
        }
        // longer than the limit: the FFT levels
        let g: Vec<f64> = (0..n).map(|k| if k < 65 { 1.0 } else { 0.0 }).collect();
        let plan = FastConvolutionPlan::with_short_direct(&g, n, 64).expect("plan");
        assert!(!plan.is_short() && !plan.levels().is_empty());
        assert!(online_error(&plan, &g, &q) <= ONLINE_REL);
    }
}
