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

use std::fmt;
use std::sync::Arc;

use realfft::num_complex::Complex;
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

/// `t += x * g` elementwise for complex numbers in split (real, imaginary) storage.
#[inline]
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

// ---------------------------------------------------------------------------------------------
// Direct reference engine
// ---------------------------------------------------------------------------------------------

/// Reference `O(N^2)` engine: [`history`](CausalConvolution::history) evaluates
/// `h[n] = sum_{j<n} g[n-j] q[j]` directly in `O(n)` operations.
#[derive(Debug, Clone)]
pub struct DirectConvolution<'a> {
    /// `g[0..capacity)`.
    kernel: &'a [f64],
    /// Forces pushed so far, `q[0..n)`, allocated with capacity `N`.
    q: Vec<f64>,
    capacity: usize,
}

impl<'a> DirectConvolution<'a> {
    /// Creates an engine for at most `capacity` steps with kernel `g = kernel`.
    ///
    /// Requires `capacity >= 1`, `kernel.len() >= capacity` and finite `g[1..capacity)`
    /// (`g[0]` is ignored, samples beyond `capacity` are never read).
    pub fn new(kernel: &'a [f64], capacity: usize) -> Result<Self, ConvolutionError> {
        validate_kernel(kernel, capacity)?;
        Ok(Self {
            kernel: &kernel[..capacity],
            q: Vec::with_capacity(capacity),
            capacity,
        })
    }

    /// The maximum number of steps `N`.
    pub fn capacity(&self) -> usize {
        self.capacity
    }
}

impl CausalConvolution for DirectConvolution<'_> {
    fn history(&self) -> f64 {
        let n = self.q.len();
        if n >= self.capacity {
            return f64::NAN;
        }
        // sum_{j<n} g[n-j] q[j], summed in order of increasing j.
        self.kernel[1..=n]
            .iter()
            .rev()
            .zip(&self.q)
            .fold(0.0, |s, (g, q)| s + g * q)
    }

    fn push(&mut self, q: f64) -> Result<(), ConvolutionError> {
        if self.q.len() >= self.capacity {
            return Err(ConvolutionError::CapacityExceeded {
                capacity: self.capacity,
            });
        }
        self.q.push(q); // never reallocates: capacity reserved in `new`
        Ok(())
    }

    fn len(&self) -> usize {
        self.q.len()
    }

    fn reset(&mut self) {
        self.q.clear();
    }
}

// ---------------------------------------------------------------------------------------------
// Fast engine: plan
// ---------------------------------------------------------------------------------------------

/// One level `l` of the block hierarchy.
struct Level {
    /// Sub-block size `L_l`.
    block: usize,
    /// Number of sub-blocks per parent, `r_l`.
    radix: usize,
    /// Real parts of `G_{l,d}` for `d = 1..r_l`, each `L_l + 1` values, stored consecutively
    /// (`d - 1` major): `G_{l,d} = rFFT(g[(d-1)L .. (d+1)L)) / (2L)`.
    spectra_re: Vec<f64>,
    /// Imaginary parts of `G_{l,d}`, same layout as `spectra_re`.
    spectra_im: Vec<f64>,
    /// The `d` whose kernel segment is not identically zero: `1..=live` (the kernel vanishes
    /// from its support on, so `G_{l,d} = 0` for `(d - 1) L >= support`; only these are stored
    /// and accumulated).
    live: usize,
    /// Forward real FFT of length `2 L_l`.
    forward: Arc<dyn RealToComplex<f64>>,
    /// Inverse real FFT of length `2 L_l`.
    inverse: Arc<dyn ComplexToReal<f64>>,
}

/// Kernel spectra and FFT plans for [`FastConvolution`], built once per (kernel, capacity) and
/// shared (by reference) by any number of engines and runs. `Send + Sync`.
///
/// Memory: about `sum_l (r_l - 1)(L_l + 1)` complex numbers, i.e. `O(N)`.
pub struct FastConvolutionPlan {
    capacity: usize,
    /// Requested base-block size `B`.
    base_block: usize,
    /// Requested radix `r`.
    radix: usize,
    /// Effective base block `min(B, N)`.
    base: usize,
    /// `[g[base-1], g[base-2], ..., g[1]]` (length `base - 1`) for the in-block direct sums.
    head_rev: Vec<f64>,
    /// Short-support plan ([`Self::with_short_direct`]): no levels, `base` is the support and
    /// every `h[n]` is the direct sum over it.
    short: bool,
    levels: Vec<Level>,
    /// Largest sub-block size (0 if there are no levels).
    max_block: usize,
    /// Scratch length sufficient for every FFT of every level.
    scratch_len: usize,
}

impl fmt::Debug for FastConvolutionPlan {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("FastConvolutionPlan")
            .field("capacity", &self.capacity)
            .field("base_block", &self.base_block)
            .field("radix", &self.radix)
            .field("levels", &self.levels())
            .finish_non_exhaustive()
    }
}

impl FastConvolutionPlan {
    /// Plan with the default base block [`DEFAULT_BASE_BLOCK`] and radix [`DEFAULT_RADIX`].
    ///
    /// `kernel` is `g[0..]`; it must have `len >= capacity`, and `g[1..capacity)` must be finite
    /// (`g[0]` is ignored by the engine; samples at `capacity` and beyond are never read).
    /// `capacity` is the maximum number of steps `N >= 1`.
    pub fn new(kernel: &[f64], capacity: usize) -> Result<Self, ConvolutionError> {
        Self::with_parameters(kernel, capacity, DEFAULT_BASE_BLOCK, DEFAULT_RADIX)
    }

    /// As [`new`](Self::new), except that a kernel vanishing from `max_support` on
    /// (`g[k] = 0` for `max_support <= k < capacity`) gets no FFT levels: every `h[n]` is then
    /// the direct sum over the kernel's support `S`, `O(S)` operations per step (cheaper than
    /// the FFT levels for a short kernel). Results agree with [`new`](Self::new)'s up to
    /// rounding (not bit for bit: the sums are ordered differently).
    ///
    /// See [`new`](Self::new) for the kernel requirements.
    pub fn with_short_direct(
        kernel: &[f64],
        capacity: usize,
        max_support: usize,
    ) -> Result<Self, ConvolutionError> {
        validate_kernel(kernel, capacity)?;
        let g = &kernel[..capacity];
        let support = support(g);
        if support > max_support {
            return Self::new(kernel, capacity);
        }
        let base = support.max(1);
        Ok(Self {
            capacity,
            base_block: DEFAULT_BASE_BLOCK,
            radix: DEFAULT_RADIX,
            base,
            head_rev: g[1..base].iter().rev().copied().collect(),
            short: true,
            levels: Vec::new(),
            max_block: 0,
            scratch_len: 0,
        })
    }

    /// Whether the engines sum every `h[n]` directly over a short kernel support
    /// ([`with_short_direct`](Self::with_short_direct)).
    pub fn is_short(&self) -> bool {
        self.short
    }

    /// Plan with base-block size `base_block = B >= 1` (steps summed directly inside a block)
    /// and radix `radix = r >= 2` (`L_{l+1} = r L_l`). Any values are exact; powers of two are
    /// fastest. Cost per run is about `N (B/2 + sum_l [c log2(2 L_l) + r_l / 2])` operations.
    ///
    /// See [`new`](Self::new) for the kernel requirements.
    pub fn with_parameters(
        kernel: &[f64],
        capacity: usize,
        base_block: usize,
        radix: usize,
    ) -> Result<Self, ConvolutionError> {
        validate_kernel(kernel, capacity)?;
        if base_block == 0 {
            return Err(ConvolutionError::InvalidBaseBlock { base_block });
        }
        if radix < 2 {
            return Err(ConvolutionError::InvalidRadix { radix });
        }
        let g = &kernel[..capacity];
        let base = base_block.min(capacity);
        let head_rev: Vec<f64> = g[1..base].iter().rev().copied().collect();
        let support = support(g);

        let mut levels = Vec::new();
        // FFT lengths planned so far (the plans depend on the sequence)
        let mut lengths = Vec::new();
        let mut block = base;
        while block < capacity {
            let (level_radix, top) = match block.checked_mul(radix) {
                Some(parent) if parent < capacity => (radix, false),
                _ => (capacity.div_ceil(block), true),
            };
            lengths.push(2 * block);
            levels.push(Self::build_level(g, block, level_radix, support, &lengths)?);
            if top {
                break;
            }
            block *= radix; // < capacity, checked above
        }
        let max_block = levels.iter().map(|l| l.block).max().unwrap_or(0);
        let scratch_len = levels
            .iter()
            .map(|l| l.forward.get_scratch_len().max(l.inverse.get_scratch_len()))
            .max()
            .unwrap_or(0);
        Ok(Self {
            capacity,
            base_block,
            radix,
            base,
            head_rev,
            short: false,
            levels,
            max_block,
            scratch_len,
        })
    }

    /// Builds level data: FFT plans of length `2L` and `G_{l,d}`, `d = 1..radix`, those not
    /// identically zero (`(d - 1) L < support`, `g[k] = 0` for `k >= support`).
    fn build_level(
        g: &[f64],
        block: usize,
        radix: usize,
        support: usize,
        lengths: &[usize],
    ) -> Result<Level, ConvolutionError> {
        let live = (radix - 1).min(support.div_ceil(block));
        let len = 2 * block;
        let forward = real_fft_forward_after(lengths);
        let inverse = real_fft_inverse_after(lengths);
        let mut segment = vec![0.0; len];
        let mut scratch = forward.make_scratch_vec();
        let width = block + 1;
        let scale = 1.0 / len as f64;
        let mut spectrum = vec![Complex::new(0.0, 0.0); width];
        let mut spectra_re = Vec::with_capacity(live * width);
        let mut spectra_im = Vec::with_capacity(live * width);
        for i in 0..live {
            let d = i + 1;
            let start = (d - 1) * block;
            // segment[m] = g[start + m] for 1 <= start + m < N, else 0 (g[0] is never used).
            segment.fill(0.0);
            let end = (start + len).min(g.len());
            if start < end {
                segment[..end - start].copy_from_slice(&g[start..end]);
            }
            if start == 0 {
                segment[0] = 0.0;
            }
            forward.process_with_scratch(&mut segment, &mut spectrum, &mut scratch)?;
            spectra_re.extend(spectrum.iter().map(|c| c.re * scale));
            spectra_im.extend(spectrum.iter().map(|c| c.im * scale));
        }
        Ok(Level {
            block,
            radix,
            spectra_re,
            spectra_im,
            live,
            forward,
            inverse,
        })
    }

    /// The maximum number of steps `N`.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// The requested base-block size `B`.
    pub fn base_block(&self) -> usize {
        self.base_block
    }

    /// The requested radix `r`.
    pub fn radix(&self) -> usize {
        self.radix
    }

    /// The hierarchy as `(L_l, r_l)` pairs, lowest level first (empty if `B >= N`).
    pub fn levels(&self) -> Vec<(usize, usize)> {
        self.levels.iter().map(|l| (l.block, l.radix)).collect()
    }
}

// ---------------------------------------------------------------------------------------------
// Fast engine: state
// ---------------------------------------------------------------------------------------------

/// The fast online engine (Hairer–Lubich–Schlichte, radix `r`): same results as
/// [`DirectConvolution`] up to rounding, in `O(N log N log_r N)` total operations.
///
/// All buffers (`O(N)` memory) are allocated in [`new`](Self::new); [`push`] and
/// [`history`] never allocate. [`history`] costs `O(B)`; [`push`] is `O(1)` except at sub-block
/// boundaries, where the FFT work of the completed sub-blocks is done. The cost of single
/// steps is therefore uneven: the step that completes a sub-block of every level does, per
/// level, one forward and one inverse FFT of size `2 L_l` and up to `(r_l - 1)(L_l + 1)`
/// complex multiply-adds (at `N = 2^18` with the defaults: about 4 ms once, at `n = N / 2`,
/// every other step below 0.7 ms).
///
/// With the defaults (`B = 32`, `r = 8`) a full run of `N = 2^18` steps takes about 16-20 ms
/// on a 2-core x86-64 machine, against about 20 s for [`DirectConvolution`].
///
/// [`push`]: CausalConvolution::push
/// [`history`]: CausalConvolution::history
pub struct FastConvolution<'a> {
    plan: &'a FastConvolutionPlan,
    len: usize,
    /// `q[0..N)`; entries at `len..` are stale.
    q: Vec<f64>,
    /// Far-field part of `h[n]` (pairs not in the same base block), completed for the current
    /// base block before it starts.
    future: Vec<f64>,
    /// Per level: real parts of the frequency-domain accumulators of sub-blocks `b = 1..r_l`
    /// of the current parent, `L_l + 1` values each (`b - 1` major).
    acc_re: Vec<Vec<f64>>,
    /// Per level: imaginary parts of the accumulators, same layout as `acc_re`.
    acc_im: Vec<Vec<f64>>,
    /// Real work buffer, `2 max L`.
    real_buf: Vec<f64>,
    /// Spectrum work buffer, `max L + 1`.
    spec_buf: Vec<Complex<f64>>,
    /// Real parts of the spectrum `X_a` of the completed sub-block, `max L + 1`.
    x_re: Vec<f64>,
    /// Imaginary parts of `X_a`, `max L + 1`.
    x_im: Vec<f64>,
    /// FFT scratch.
    scratch: Vec<Complex<f64>>,
}

impl fmt::Debug for FastConvolution<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("FastConvolution")
            .field("plan", self.plan)
            .field("len", &self.len)
            .finish_non_exhaustive()
    }
}

impl<'a> FastConvolution<'a> {
    /// Creates an engine (at `n = 0`) using `plan`; allocates all working memory.
    pub fn new(plan: &'a FastConvolutionPlan) -> Self {
        let zero = Complex::new(0.0, 0.0);
        let acc = || -> Vec<Vec<f64>> {
            plan.levels
                .iter()
                .map(|l| vec![0.0; (l.radix - 1) * (l.block + 1)])
                .collect()
        };
        let width = plan.max_block + usize::from(plan.max_block > 0);
        Self {
            plan,
            len: 0,
            q: vec![0.0; plan.capacity],
            future: vec![0.0; plan.capacity],
            acc_re: acc(),
            acc_im: acc(),
            real_buf: vec![0.0; 2 * plan.max_block],
            spec_buf: vec![zero; width],
            x_re: vec![0.0; width],
            x_im: vec![0.0; width],
            scratch: vec![zero; plan.scratch_len],
        }
    }

    /// The plan this engine uses.
    pub fn plan(&self) -> &'a FastConvolutionPlan {
        self.plan
    }

    /// The maximum number of steps `N`.
    pub fn capacity(&self) -> usize {
        self.plan.capacity
    }

    /// Sub-block `a` (global index) of level `li` has just been completed (and
    /// `(a + 1) L < N`): transform it, accumulate `X_a G_{l,d}` into the later siblings
    /// `b = a + d` of the same parent that start before `N`, and move the finished accumulator
    /// of sub-block `a + 1` into `future[(a+1)L .. (a+2)L)`.
    fn complete_sub_block(&mut self, li: usize, a: usize) -> Result<(), ConvolutionError> {
        let plan = self.plan;
        let level = &plan.levels[li];
        let (l, r, w) = (level.block, level.radix, level.block + 1);
        let a_local = a % r;
        if a_local + 1 >= r {
            return Ok(()); // last sub-block of its parent: no later sibling at this level
        }
        let parent_start = (a - a_local) * l;
        // Siblings of this parent that start before N.
        let siblings = r.min((plan.capacity - parent_start).div_ceil(l));
        if a_local + 1 >= siblings || level.live == 0 {
            // no later sibling, or a kernel that vanishes at this level: nothing to add
            return Ok(());
        }
        let Self {
            q,
            future,
            acc_re,
            acc_im,
            real_buf,
            spec_buf,
            x_re,
            x_im,
            scratch,
            ..
        } = self;
        let buf = &mut real_buf[..2 * l];
        let spec = &mut spec_buf[..w];
        let fwd_scratch = &mut scratch[..level.forward.get_scratch_len()];
        buf[..l].copy_from_slice(&q[a * l..(a + 1) * l]);
        buf[l..].fill(0.0);
        level.forward.process_with_scratch(buf, spec, fwd_scratch)?;

        let (xr, xi) = (&mut x_re[..w], &mut x_im[..w]);
        for ((c, r), i) in spec.iter().zip(xr.iter_mut()).zip(xi.iter_mut()) {
            *r = c.re;
            *i = c.im;
        }
        let (acc_re, acc_im) = (&mut acc_re[li], &mut acc_im[li]);
        // siblings beyond the kernel's support would add X_a 0
        for b_local in a_local + 1..siblings.min(a_local + 1 + level.live) {
            let d = b_local - a_local;
            let range = (b_local - 1) * w..b_local * w;
            let grange = (d - 1) * w..d * w;
            multiply_accumulate(
                &mut acc_re[range.clone()],
                &mut acc_im[range],
                xr,
                xi,
                &level.spectra_re[grange.clone()],
                &level.spectra_im[grange],
            );
        }

        // Sub-block b = a + 1 starts now: its accumulator is complete.
        let range = a_local * w..(a_local + 1) * w;
        let (tr, ti) = (&mut acc_re[range.clone()], &mut acc_im[range]);
        for ((c, r), i) in spec.iter_mut().zip(tr.iter_mut()).zip(ti.iter_mut()) {
            *c = Complex::new(*r, *i);
            *r = 0.0;
            *i = 0.0;
        }
        // DC and Nyquist bins of a real signal are real.
        spec[0].im = 0.0;
        spec[l].im = 0.0;
        let inv_scratch = &mut scratch[..level.inverse.get_scratch_len()];
        level.inverse.process_with_scratch(spec, buf, inv_scratch)?;
        let b_local = a_local + 1;
        let start = parent_start + b_local * l;
        let end = (start + l).min(plan.capacity);
        for (f, y) in future[start..end].iter_mut().zip(&buf[l..]) {
            *f += y;
        }
        Ok(())
    }
}

impl CausalConvolution for FastConvolution<'_> {
    /// `h[n] = future[n] + sum_{j = start}^{n-1} g[n-j] q[j]`, `start = B floor(n / B)`:
    /// `O(B)` operations, no allocation.
    fn history(&self) -> f64 {
        let n = self.len;
        if n >= self.plan.capacity {
            return f64::NAN;
        }
        let base = self.plan.base;
        let t = if self.plan.short {
            n.min(base - 1)
        } else {
            n % base
        };
        // head_rev[base-1-t+i] = g[t-i] pairs with q[n-t+i], i = 0..t.
        let near = dot(&self.plan.head_rev[base - 1 - t..], &self.q[n - t..n]);
        self.future[n] + near
    }

    /// Stores `q[n]` and, when `n + 1` ends sub-blocks, does their FFT work. No allocation.
    fn push(&mut self, q: f64) -> Result<(), ConvolutionError> {
        let n = self.len;
        let capacity = self.plan.capacity;
        if n >= capacity {
            return Err(ConvolutionError::CapacityExceeded { capacity });
        }
        self.q[n] = q;
        self.len = n + 1;
        let count = n + 1;
        if count < capacity {
            for li in 0..self.plan.levels.len() {
                let l = self.plan.levels[li].block;
                if !count.is_multiple_of(l) {
                    break; // L_{l+1} is a multiple of L_l
                }
                self.complete_sub_block(li, count / l - 1)?;
            }
        }
        Ok(())
    }

    fn len(&self) -> usize {
        self.len
    }

    fn reset(&mut self) {
        self.len = 0;
        self.q.fill(0.0);
        self.future.fill(0.0);
        for a in self.acc_re.iter_mut().chain(self.acc_im.iter_mut()) {
            a.fill(0.0);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// One-shot full convolution
// ---------------------------------------------------------------------------------------------

/// Below this many multiply-adds (`~ n * min(n, kernel.len()) / 2` ) the direct sum is used.
const FULL_DIRECT_WORK: usize = 1 << 15;

/// Ordinary (non-online) causal convolution `y[n] = sum_{j=0}^{n} g[n-j] q[j]` for
/// `n < q.len()` (`g = kernel`; samples `g[m]` with `m >= kernel.len()` are taken as 0, so
/// `g[0]` *is* used here).
///
/// Computed with one zero-padded real FFT of size `>= q.len() + min(kernel.len(), q.len()) - 1`
/// (a power of two or three times one), or by the direct sum when the problem is small.
/// The FFT result is accurate in the norm-wise sense,
/// `|y_fft[n] - y[n]| ~ eps log2(M) ||g||_2 ||q||_2 / sqrt(M)`; unlike [`FastConvolution`] it is
/// *not* accurate relative to `sum_j |g[n-j]| |q[j]|` at early `n` when the kernel or the data
/// grow strongly (e.g. `g[m] = m dt`): use [`FastConvolutionPlan::convolve`] then.
/// Non-finite inputs make (at least) the affected outputs non-finite; with the FFT path all of
/// them.
pub fn causal_convolution_full(kernel: &[f64], q: &[f64]) -> Vec<f64> {
    let n = q.len();
    let m = kernel.len().min(n);
    if m == 0 {
        return vec![0.0; n];
    }
    let g = &kernel[..m];
    if n.saturating_mul(m) / 2 <= FULL_DIRECT_WORK || m <= 16 {
        return full_direct(g, q);
    }
    full_fft(g, q).unwrap_or_else(|_| full_direct(g, q))
}

/// Direct `y[n] = sum_{j = max(0, n-m+1)}^{n} g[n-j] q[j]`, `m = g.len()`.
fn full_direct(g: &[f64], q: &[f64]) -> Vec<f64> {
    let m = g.len();
    (0..q.len())
        .map(|n| {
            let lo = (n + 1).saturating_sub(m);
            g[..=n - lo]
                .iter()
                .rev()
                .zip(&q[lo..=n])
                .fold(0.0, |s, (g, q)| s + g * q)
        })
        .collect()
}

/// Smallest `2^k` or `3 * 2^k` that is `>= n` (`n >= 1`).
fn fft_size(n: usize) -> usize {
    let p = n.next_power_of_two();
    if p.is_multiple_of(4) && 3 * (p / 4) >= n {
        3 * (p / 4)
    } else {
        p
    }
}

/// FFT path of [`causal_convolution_full`] (`g.len() <= q.len()`, both non-empty).
fn full_fft(g: &[f64], q: &[f64]) -> Result<Vec<f64>, FftError> {
    let (n, m) = (q.len(), g.len());
    let size = fft_size(n + m - 1);
    let forward = real_fft_forward_after(&[size]);
    let inverse = real_fft_inverse_after(&[size]);
    let mut scratch =
        vec![Complex::new(0.0, 0.0); forward.get_scratch_len().max(inverse.get_scratch_len())];
    let mut a = vec![0.0; size];
    a[..n].copy_from_slice(q);
    let mut b = vec![0.0; size];
    b[..m].copy_from_slice(g);
    let mut sa = forward.make_output_vec();
    let mut sb = forward.make_output_vec();
    forward.process_with_scratch(&mut a, &mut sa, &mut scratch)?;
    forward.process_with_scratch(&mut b, &mut sb, &mut scratch)?;
    let scale = 1.0 / size as f64;
    for (x, y) in sa.iter_mut().zip(&sb) {
        *x = *x * *y * scale;
    }
    // Bins that are real for a real signal: DC, and Nyquist for even sizes.
    sa[0].im = 0.0;
    if size.is_multiple_of(2) {
        let last = sa.len() - 1;
        sa[last].im = 0.0;
    }
    inverse.process_with_scratch(&mut sa, &mut a, &mut scratch)?;
    a.truncate(n);
    Ok(a)
}

impl FastConvolutionPlan {
    /// Offline full causal convolution `y[n] = g[0] q[n] + h[n]`, `n < q.len()`, computed with
    /// a temporary [`FastConvolution`] engine, i.e. with the same `O(N log N log_r N)` cost and
    /// the same pointwise accuracy relative to `sum_{j<=n} |g[n-j]| |q[j]|` (several times
    /// slower than [`causal_convolution_full`], but robust for growing kernels).
    ///
    /// `g0` is the kernel value `g[0]` (the plan itself ignores it). Errors with
    /// [`ConvolutionError::CapacityExceeded`] if `q.len() > capacity`.
    pub fn convolve(&self, g0: f64, q: &[f64]) -> Result<Vec<f64>, ConvolutionError> {
        if q.len() > self.capacity {
            return Err(ConvolutionError::CapacityExceeded {
                capacity: self.capacity,
            });
        }
        let mut engine = FastConvolution::new(self);
        let mut y = Vec::with_capacity(q.len());
        for &qn in q {
            y.push(engine.history() + g0 * qn);
            engine.push(qn)?;
        }
        Ok(y)
    }
}

#[cfg(test)]
mod tests {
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
