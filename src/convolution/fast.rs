//! The fast engine of Hairer, Lubich & Schlichte and its reusable plan (see the module docs).

use std::fmt;
use std::sync::Arc;

use rayon::prelude::*;
use realfft::num_complex::Complex;
use realfft::{ComplexToReal, RealToComplex};

use super::{
    accumulator_to_time, dot, multiply_accumulate, real_fft_forward_after, real_fft_inverse_after,
    sub_block_spectrum, support, validate_kernel, CausalConvolution, ConvolutionError,
    DEFAULT_BASE_BLOCK, DEFAULT_RADIX,
};

// ---------------------------------------------------------------------------------------------
// Fast engine: plan
// ---------------------------------------------------------------------------------------------

/// One level `l` of the block hierarchy.
pub(super) struct Level {
    /// Sub-block size `L_l`.
    pub(super) block: usize,
    /// Number of sub-blocks per parent, `r_l`.
    pub(super) radix: usize,
    /// Real parts of `G_{l,d}` for `d = 1..r_l`, each `L_l + 1` values, stored consecutively
    /// (`d - 1` major): `G_{l,d} = rFFT(g[(d-1)L .. (d+1)L)) / (2L)`.
    pub(super) spectra_re: Vec<f64>,
    /// Imaginary parts of `G_{l,d}`, same layout as `spectra_re`.
    pub(super) spectra_im: Vec<f64>,
    /// The `d` whose kernel segment is not identically zero: `1..=live` (the kernel vanishes
    /// from its support on, so `G_{l,d} = 0` for `(d - 1) L >= support`; only these are stored
    /// and accumulated).
    pub(super) live: usize,
    /// Forward real FFT of length `2 L_l`.
    pub(super) forward: Arc<dyn RealToComplex<f64>>,
    /// Inverse real FFT of length `2 L_l`.
    pub(super) inverse: Arc<dyn ComplexToReal<f64>>,
}

/// Kernel spectra and FFT plans for [`FastConvolution`], built once per (kernel, capacity) and
/// shared (by reference) by any number of engines and runs. `Send + Sync`.
///
/// Memory: about `sum_l (r_l - 1)(L_l + 1)` complex numbers, i.e. `O(N)`.
pub struct FastConvolutionPlan {
    pub(super) capacity: usize,
    /// Requested base-block size `B`.
    base_block: usize,
    /// Requested radix `r`.
    radix: usize,
    /// Effective base block `min(B, N)`.
    pub(super) base: usize,
    /// `[g[base-1], g[base-2], ..., g[1]]` (length `base - 1`) for the in-block direct sums.
    pub(super) head_rev: Vec<f64>,
    /// Short-support plan ([`Self::with_short_direct`]): no levels, `base` is the support and
    /// every `h[n]` is the direct sum over it.
    pub(super) short: bool,
    pub(super) levels: Vec<Level>,
    /// Largest sub-block size (0 if there are no levels).
    pub(super) max_block: usize,
    /// Scratch length sufficient for every FFT of every level.
    pub(super) scratch_len: usize,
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

/// The top level of [`level_shapes`] may take up to this many times the
/// radix in blocks before a further level is added.
const TOP_RADIX_FACTOR: usize = 2;

/// The levels `(L_l, r_l)` of the hierarchy over `capacity` steps from the
/// base block `base` (`<= capacity`) and the radix `radix >= 2`: `L_{l+1} =
/// r L_l` while the parent block fits and the rest needs more than
/// `TOP_RADIX_FACTOR r` blocks, the top level's radix covering the rest
/// (a capacity just above `base r^k` then gets a top radix of `r + 1`, not
/// a further level of blocks of `base r^k`, whose transforms of twice that
/// length doubled the memory of a run just above 2^20 steps).
fn level_shapes(capacity: usize, base: usize, radix: usize) -> Vec<(usize, usize)> {
    let mut shapes = Vec::new();
    let mut block = base;
    while block < capacity {
        match block.checked_mul(radix) {
            Some(parent)
                if parent < capacity && capacity.div_ceil(block) > TOP_RADIX_FACTOR * radix =>
            {
                shapes.push((block, radix));
                block = parent;
            }
            _ => {
                shapes.push((block, capacity.div_ceil(block)));
                break;
            }
        }
    }
    shapes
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

        // each level with the FFT lengths planned up to it (the plans depend
        // on the sequence); in parallel when called from outside the rayon
        // pool (a single run; inside a sweep's task the pool is busy with
        // the other points, and a caller may hold a lock): the same levels
        // as in turn
        let shapes = level_shapes(capacity, base, radix);
        let lengths: Vec<usize> = shapes.iter().map(|&(block, _)| 2 * block).collect();
        let parallel = rayon::current_thread_index().is_none();
        let build = |(i, &(block, level_radix)): (usize, &(usize, usize))| {
            Self::build_level(g, block, level_radix, support, &lengths[..=i], parallel)
        };
        let levels = if parallel {
            shapes
                .par_iter()
                .enumerate()
                .map(build)
                .collect::<Result<Vec<_>, _>>()?
        } else {
            shapes
                .iter()
                .enumerate()
                .map(build)
                .collect::<Result<Vec<_>, _>>()?
        };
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

    /// Plans (into the process-wide cache) the FFTs that a plan of
    /// [`new`](Self::new) over `capacity` steps uses, so that a later
    /// [`new`](Self::new) finds them built: the same plans, e.g. built on
    /// another thread while the kernel is still being computed.
    pub fn prepare_fft_plans(capacity: usize) {
        let base = DEFAULT_BASE_BLOCK.min(capacity);
        let lengths: Vec<usize> = level_shapes(capacity, base, DEFAULT_RADIX)
            .into_iter()
            .map(|(block, _)| 2 * block)
            .collect();
        if !lengths.is_empty() {
            real_fft_forward_after(&lengths);
            real_fft_inverse_after(&lengths);
        }
    }

    /// Builds level data: FFT plans of length `2L` and `G_{l,d}`, `d = 1..radix`, those not
    /// identically zero (`(d - 1) L < support`, `g[k] = 0` for `k >= support`).
    fn build_level(
        g: &[f64],
        block: usize,
        radix: usize,
        support: usize,
        lengths: &[usize],
        parallel: bool,
    ) -> Result<Level, ConvolutionError> {
        let live = (radix - 1).min(support.div_ceil(block));
        let len = 2 * block;
        let forward = real_fft_forward_after(lengths);
        let inverse = real_fft_inverse_after(lengths);
        let width = block + 1;
        let scale = 1.0 / len as f64;
        let mut spectra_re = vec![0.0; live * width];
        let mut spectra_im = vec![0.0; live * width];
        // the segments' spectra (independent transforms), in parallel if
        // `parallel`
        let segment_spectrum =
            |(i, (re, im)): (usize, (&mut [f64], &mut [f64]))| -> Result<(), ConvolutionError> {
                let d = i + 1;
                let start = (d - 1) * block;
                // segment[m] = g[start + m] for 1 <= start + m < N, else 0 (g[0] is never used).
                let mut segment = vec![0.0; len];
                let end = (start + len).min(g.len());
                if start < end {
                    segment[..end - start].copy_from_slice(&g[start..end]);
                }
                if start == 0 {
                    segment[0] = 0.0;
                }
                let mut spectrum = vec![Complex::new(0.0, 0.0); width];
                let mut scratch = forward.make_scratch_vec();
                forward.process_with_scratch(&mut segment, &mut spectrum, &mut scratch)?;
                for ((c, r), m) in spectrum.iter().zip(re.iter_mut()).zip(im.iter_mut()) {
                    *r = c.re * scale;
                    *m = c.im * scale;
                }
                Ok(())
            };
        if parallel {
            spectra_re
                .par_chunks_mut(width)
                .zip(spectra_im.par_chunks_mut(width))
                .enumerate()
                .try_for_each(segment_spectrum)?;
        } else {
            spectra_re
                .chunks_mut(width)
                .zip(spectra_im.chunks_mut(width))
                .enumerate()
                .try_for_each(segment_spectrum)?;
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
        let (xr, xi) = (&mut x_re[..w], &mut x_im[..w]);
        sub_block_spectrum(
            level.forward.as_ref(),
            &q[a * l..(a + 1) * l],
            buf,
            spec,
            scratch,
            xr,
            xi,
        )?;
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
        accumulator_to_time(level.inverse.as_ref(), tr, ti, spec, scratch, buf)?;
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
