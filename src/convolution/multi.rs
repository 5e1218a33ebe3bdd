//! One input convolved with `K` kernels at once: [`MultiConvolution`] and its plan
//! [`MultiConvolutionPlan`], the fast engine of [`FastConvolution`](super::FastConvolution)
//! sharing what depends on the input alone.
//!
//! Per completed sub-block the engine does one forward FFT of the input (the `K` separate
//! engines would do `K` of the same), then per kernel its multiply-accumulate into the
//! frequency-domain accumulators and its inverse FFT; the in-block (head) sums of all kernels
//! are one small matrix-vector product over contiguous memory. Every kernel's arithmetic is
//! that of its own [`FastConvolution`](super::FastConvolution) on the same plan, operation for
//! operation: the histories are bit-identical to `K` separate engines (the tests check it).
//!
//! [`SeparateConvolutions`] puts `K` single-kernel engines (direct or fast) behind the same
//! [`MultiCausalConvolution`] interface (the reference path).

use std::fmt;

use realfft::num_complex::Complex;

use super::fast::Level;
use super::{
    accumulator_to_time, dot, multiply_accumulate, sub_block_spectrum, CausalConvolution,
    ConvolutionError, FastConvolutionPlan,
};

/// `K` causal convolutions of one input: after `n` calls of [`push`](Self::push) with `q[0],
/// ..., q[n-1]`, [`histories`](Self::histories) holds `h_k[n] = sum_{j<n} g_k[n-j] q[j]`,
/// `k = 0..K` (so `h_k[0] = 0`; `g_k[0]` is never used).
pub trait MultiCausalConvolution {
    /// The number of kernels `K`.
    fn kernels(&self) -> usize;
    /// `h_k[n]`, `k = 0..K`, for `n =` [`len`](Self::len) (`K` values in the kernels' order),
    /// valid for `n < capacity`; every entry is `NaN` once `capacity` values have been pushed.
    fn histories(&self) -> &[f64];
    /// Appends `q[n]` (`n =` [`len`](Self::len)). Returns
    /// [`ConvolutionError::CapacityExceeded`] (and changes nothing) if `capacity` values have
    /// already been pushed.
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
// K separate engines
// ---------------------------------------------------------------------------------------------

/// `K` single-kernel engines of one capacity behind [`MultiCausalConvolution`]: each engine
/// gets every input value, `histories()[k]` is engine `k`'s history (evaluated after each push,
/// so each engine's history is evaluated once per step).
#[derive(Debug)]
pub struct SeparateConvolutions<E: CausalConvolution> {
    engines: Vec<E>,
    histories: Vec<f64>,
    len: usize,
}

impl<E: CausalConvolution> SeparateConvolutions<E> {
    /// The engines (each at `n = 0`, all of the same capacity), kernel `k` in `engines[k]`.
    pub fn new(engines: Vec<E>) -> Self {
        let histories = engines.iter().map(CausalConvolution::history).collect();
        Self {
            engines,
            histories,
            len: 0,
        }
    }

    /// The engines.
    pub fn engines(&self) -> &[E] {
        &self.engines
    }
}

impl<E: CausalConvolution> MultiCausalConvolution for SeparateConvolutions<E> {
    fn kernels(&self) -> usize {
        self.engines.len()
    }

    fn histories(&self) -> &[f64] {
        &self.histories
    }

    fn push(&mut self, q: f64) -> Result<(), ConvolutionError> {
        // engines of one capacity and length: the first refuses before any changes
        for e in &mut self.engines {
            e.push(q)?;
        }
        for (h, e) in self.histories.iter_mut().zip(&self.engines) {
            *h = e.history();
        }
        self.len += 1;
        Ok(())
    }

    fn len(&self) -> usize {
        self.len
    }

    fn reset(&mut self) {
        for e in &mut self.engines {
            e.reset();
        }
        for (h, e) in self.histories.iter_mut().zip(&self.engines) {
            *h = e.history();
        }
        self.len = 0;
    }
}

// ---------------------------------------------------------------------------------------------
// The multi-kernel plan
// ---------------------------------------------------------------------------------------------

/// The plans of `K` kernels of one capacity, arranged for [`MultiConvolution`]: built once and
/// shared (by reference) by any number of engines and runs. `Send + Sync`.
///
/// Kernels with FFT levels ("long": [`FastConvolutionPlan::new`] or
/// [`FastConvolutionPlan::with_parameters`], one base block and radix for all) share the
/// levels' FFTs; short kernels ([`FastConvolutionPlan::with_short_direct`]) are summed
/// directly over their support.
pub struct MultiConvolutionPlan {
    capacity: usize,
    /// The kernels' own plans (their spectra and heads), kernel order.
    plans: Vec<FastConvolutionPlan>,
    /// The kernels with FFT levels (indices into `plans`).
    long: Vec<usize>,
    /// The short kernels (summed directly over their support).
    short: Vec<usize>,
    /// The base block of the long kernels, `min(B, N)` (0 without long kernels).
    base: usize,
    /// The long kernels' in-block weights, lag major: `head[(m - 1) K_long + j] = g_{long[j]}[m]`,
    /// `m = 1..base`.
    head: Vec<f64>,
    /// Per level: whether any long kernel is not identically zero there.
    any_live: Vec<bool>,
    /// Largest sub-block size (0 if there are no levels).
    max_block: usize,
    /// Scratch length sufficient for every FFT of every level.
    scratch_len: usize,
}

impl fmt::Debug for MultiConvolutionPlan {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("MultiConvolutionPlan")
            .field("capacity", &self.capacity)
            .field("kernels", &self.plans.len())
            .field("long", &self.long)
            .field("short", &self.short)
            .field("levels", &self.levels_shape())
            .finish_non_exhaustive()
    }
}

impl MultiConvolutionPlan {
    /// The plan of `kernels` (each as for [`FastConvolutionPlan::new`]) over `capacity` steps
    /// with the default base block [`DEFAULT_BASE_BLOCK`](super::DEFAULT_BASE_BLOCK) and radix
    /// [`DEFAULT_RADIX`](super::DEFAULT_RADIX).
    ///
    /// # Errors
    /// As [`FastConvolutionPlan::new`] for any kernel; [`ConvolutionError::NoKernels`] for an
    /// empty `kernels`.
    pub fn new(kernels: &[&[f64]], capacity: usize) -> Result<Self, ConvolutionError> {
        let plans = kernels
            .iter()
            .map(|g| FastConvolutionPlan::new(g, capacity))
            .collect::<Result<Vec<_>, _>>()?;
        Self::from_plans(plans)
    }

    /// As [`new`](Self::new), each kernel planned by [`FastConvolutionPlan::with_short_direct`]
    /// (a kernel vanishing from `max_support` on is summed directly over its support).
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn with_short_direct(
        kernels: &[&[f64]],
        capacity: usize,
        max_support: usize,
    ) -> Result<Self, ConvolutionError> {
        let plans = kernels
            .iter()
            .map(|g| FastConvolutionPlan::with_short_direct(g, capacity, max_support))
            .collect::<Result<Vec<_>, _>>()?;
        Self::from_plans(plans)
    }

    /// The plan of the kernels of `plans` (kernel `k` planned by `plans[k]`), taking them over.
    /// The results are bit-identical to those of a [`FastConvolution`](super::FastConvolution)
    /// per plan.
    ///
    /// # Errors
    /// [`ConvolutionError::NoKernels`] for no plan; [`ConvolutionError::MismatchedPlans`] if a
    /// plan's capacity differs from the first's, or if two plans with FFT levels differ in
    /// base block or radix.
    pub fn from_plans(plans: Vec<FastConvolutionPlan>) -> Result<Self, ConvolutionError> {
        let first = plans.first().ok_or(ConvolutionError::NoKernels)?;
        let capacity = first.capacity;
        let (long, short): (Vec<usize>, Vec<usize>) =
            (0..plans.len()).partition(|&k| !plans[k].short);
        let mismatch = |index: usize, parameter: &'static str, expected: usize, got: usize| {
            ConvolutionError::MismatchedPlans {
                index,
                parameter,
                expected,
                got,
            }
        };
        for (index, p) in plans.iter().enumerate() {
            if p.capacity != capacity {
                return Err(mismatch(index, "capacity", capacity, p.capacity));
            }
        }
        if let Some(&l0) = long.first() {
            let f = &plans[l0];
            for &k in &long[1..] {
                let p = &plans[k];
                if p.base_block() != f.base_block() {
                    return Err(mismatch(k, "base block", f.base_block(), p.base_block()));
                }
                if p.radix() != f.radix() {
                    return Err(mismatch(k, "radix", f.radix(), p.radix()));
                }
            }
        }
        // same capacity, base block and radix: the same levels and the same FFT plans (from
        // the process-wide cache, keyed by the lengths planned)
        let base = long.first().map_or(0, |&k| plans[k].base);
        let nl = long.len();
        let mut head = vec![0.0; base.saturating_sub(1) * nl];
        for (j, &k) in long.iter().enumerate() {
            // head_rev[i] = g[base - 1 - i]
            for (i, g) in plans[k].head_rev.iter().enumerate() {
                let m = base - 1 - i;
                head[(m - 1) * nl + j] = *g;
            }
        }
        let shape: &[Level] = long.first().map_or(&[], |&k| &plans[k].levels);
        let any_live = (0..shape.len())
            .map(|li| long.iter().any(|&k| plans[k].levels[li].live > 0))
            .collect();
        let max_block = long.first().map_or(0, |&k| plans[k].max_block);
        let scratch_len = long.first().map_or(0, |&k| plans[k].scratch_len);
        Ok(Self {
            capacity,
            plans,
            long,
            short,
            base,
            head,
            any_live,
            max_block,
            scratch_len,
        })
    }

    /// The levels shared by the long kernels (empty without them).
    fn shape(&self) -> &[Level] {
        self.long.first().map_or(&[], |&k| &self.plans[k].levels)
    }

    fn levels_shape(&self) -> Vec<(usize, usize)> {
        self.shape().iter().map(|l| (l.block, l.radix)).collect()
    }

    /// The maximum number of steps `N`.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// The number of kernels `K`.
    pub fn kernels(&self) -> usize {
        self.plans.len()
    }

    /// The plan of kernel `k` (`None` for `k >= K`).
    pub fn plan(&self, k: usize) -> Option<&FastConvolutionPlan> {
        self.plans.get(k)
    }
}

// ---------------------------------------------------------------------------------------------
// The multi-kernel engine
// ---------------------------------------------------------------------------------------------

/// The fast online engine for `K` kernels and one input (see [`MultiConvolutionPlan`]): the
/// histories of every kernel bit-identical to a [`FastConvolution`](super::FastConvolution)
/// per kernel, with one forward FFT per completed sub-block for all kernels.
///
/// All buffers (`O(K N)` memory) are allocated in [`new`](Self::new); `push`, `histories` and
/// `reset` never allocate. The histories of the next step are evaluated in `push` (`O(K B)`
/// for the in-block sums).
pub struct MultiConvolution<'a> {
    plan: &'a MultiConvolutionPlan,
    len: usize,
    /// `q[0..N)`; entries at `len..` are stale.
    q: Vec<f64>,
    /// Far-field part of `h_k[n]` of long kernel `j` (index into `long`) at
    /// `future[j N + n]`.
    future: Vec<f64>,
    /// Per level, per long kernel: the real parts of the frequency-domain accumulators of the
    /// sub-blocks that kernel's segments reach, a ring of `live` slots of `L_l + 1` values
    /// (sub-block `b` of its parent, `b = 1..r_l`, in slot `(b - 1) mod live`).
    acc_re: Vec<Vec<Vec<f64>>>,
    /// The imaginary parts, same layout as `acc_re`.
    acc_im: Vec<Vec<Vec<f64>>>,
    /// The forward FFT's input, `2 max L`.
    real_buf: Vec<f64>,
    /// The inverse FFT's output, `2 max L`.
    out_buf: Vec<f64>,
    /// Spectrum work buffer, `max L + 1`.
    spec_buf: Vec<Complex<f64>>,
    /// Real parts of the spectrum `X_a` of the completed sub-block, `max L + 1`.
    x_re: Vec<f64>,
    /// Imaginary parts of `X_a`, `max L + 1`.
    x_im: Vec<f64>,
    /// FFT scratch.
    scratch: Vec<Complex<f64>>,
    /// The four partial sums of the in-block sums, `4 K_long` (partial sum major).
    partial: Vec<f64>,
    /// The in-block sums' tails, `K_long`.
    tail: Vec<f64>,
    /// `h_k[len]`, `K`.
    histories: Vec<f64>,
}

impl fmt::Debug for MultiConvolution<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("MultiConvolution")
            .field("plan", self.plan)
            .field("len", &self.len)
            .finish_non_exhaustive()
    }
}

impl<'a> MultiConvolution<'a> {
    /// Creates an engine (at `n = 0`) using `plan`; allocates all working memory.
    pub fn new(plan: &'a MultiConvolutionPlan) -> Self {
        let zero = Complex::new(0.0, 0.0);
        let n = plan.capacity;
        let nl = plan.long.len();
        let acc = || -> Vec<Vec<Vec<f64>>> {
            (0..plan.shape().len())
                .map(|li| {
                    plan.long
                        .iter()
                        .map(|&k| {
                            let l = &plan.plans[k].levels[li];
                            vec![0.0; l.live * (l.block + 1)]
                        })
                        .collect()
                })
                .collect()
        };
        let width = plan.max_block + usize::from(plan.max_block > 0);
        let mut engine = Self {
            plan,
            len: 0,
            q: vec![0.0; n],
            future: vec![0.0; nl * n],
            acc_re: acc(),
            acc_im: acc(),
            real_buf: vec![0.0; 2 * plan.max_block],
            out_buf: vec![0.0; 2 * plan.max_block],
            spec_buf: vec![zero; width],
            x_re: vec![0.0; width],
            x_im: vec![0.0; width],
            scratch: vec![zero; plan.scratch_len],
            partial: vec![0.0; 4 * nl],
            tail: vec![0.0; nl],
            histories: vec![0.0; plan.plans.len()],
        };
        engine.evaluate_histories();
        engine
    }

    /// The plan this engine uses.
    pub fn plan(&self) -> &'a MultiConvolutionPlan {
        self.plan
    }

    /// The maximum number of steps `N`.
    pub fn capacity(&self) -> usize {
        self.plan.capacity
    }

    /// Sub-block `a` (global index) of level `li` has just been completed (and
    /// `(a + 1) L < N`): transform it once, and per long kernel accumulate `X_a G_{l,d}` into
    /// the later siblings `b = a + d` of the same parent that start before `N` and move the
    /// finished accumulator of sub-block `a + 1` into its `future[(a+1)L .. (a+2)L)`.
    #[inline(always)]
    fn complete_sub_block(&mut self, li: usize, a: usize) -> Result<(), ConvolutionError> {
        let plan = self.plan;
        let shape = &plan.shape()[li];
        let (l, r, w) = (shape.block, shape.radix, shape.block + 1);
        let a_local = a % r;
        if a_local + 1 >= r {
            return Ok(()); // last sub-block of its parent: no later sibling at this level
        }
        let parent_start = (a - a_local) * l;
        // Siblings of this parent that start before N.
        let siblings = r.min((plan.capacity - parent_start).div_ceil(l));
        if a_local + 1 >= siblings || !plan.any_live[li] {
            // no later sibling, or kernels that all vanish at this level: nothing to add
            return Ok(());
        }
        let Self {
            q,
            future,
            acc_re,
            acc_im,
            real_buf,
            out_buf,
            spec_buf,
            x_re,
            x_im,
            scratch,
            ..
        } = self;
        let buf = &mut real_buf[..2 * l];
        let out = &mut out_buf[..2 * l];
        let spec = &mut spec_buf[..w];
        let (xr, xi) = (&mut x_re[..w], &mut x_im[..w]);
        sub_block_spectrum(
            shape.forward.as_ref(),
            &q[a * l..(a + 1) * l],
            buf,
            spec,
            scratch,
            xr,
            xi,
        )?;
        let b_local = a_local + 1;
        let start = parent_start + b_local * l;
        let end = (start + l).min(plan.capacity);
        let n = plan.capacity;
        for (j, &k) in plan.long.iter().enumerate() {
            let level = &plan.plans[k].levels[li];
            let live = level.live;
            if live == 0 {
                continue; // the kernel vanishes at this level
            }
            let (acc_re, acc_im) = (&mut acc_re[li][j], &mut acc_im[li][j]);
            // siblings beyond the kernel's support would add X_a 0
            for b in a_local + 1..siblings.min(a_local + 1 + live) {
                let d = b - a_local;
                let slot = (b - 1) % live;
                let range = slot * w..(slot + 1) * w;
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
            // Sub-block a + 1 starts now: its accumulator is complete.
            let slot = a_local % live;
            let range = slot * w..(slot + 1) * w;
            let (tr, ti) = (&mut acc_re[range.clone()], &mut acc_im[range]);
            accumulator_to_time(level.inverse.as_ref(), tr, ti, spec, scratch, out)?;
            let f = &mut future[j * n + start..j * n + end];
            for (f, y) in f.iter_mut().zip(&out[l..]) {
                *f += y;
            }
        }
        Ok(())
    }

    /// `h_k[n]` for `n = len`: the far field plus the in-block sums, those of the long kernels
    /// as one matrix-vector product (per kernel the four partial sums and the tail of
    /// [`dot`], in its order).
    #[inline(always)]
    fn evaluate_histories(&mut self) {
        let plan = self.plan;
        let n = self.len;
        if n >= plan.capacity {
            self.histories.fill(f64::NAN);
            return;
        }
        let nl = plan.long.len();
        if nl > 0 {
            let t = n % plan.base;
            let q = &self.q[n - t..n];
            let head = &plan.head;
            let (p01, p23) = self.partial.split_at_mut(2 * nl);
            let (p0, p1) = p01.split_at_mut(nl);
            let (p2, p3) = p23.split_at_mut(nl);
            let (p0, p1, p2, p3) = (&mut p0[..nl], &mut p1[..nl], &mut p2[..nl], &mut p3[..nl]);
            let tail = &mut self.tail[..nl];
            for s in [&mut *p0, &mut *p1, &mut *p2, &mut *p3, &mut *tail] {
                s.fill(0.0);
            }
            // q[n - t + i] pairs with the lag t - i, whose row starts at
            // (t - i - 1) K_long; four consecutive i at a time, one per
            // partial sum (dot's order)
            let full = t - t % 4;
            for (c, qc) in q[..full].chunks_exact(4).enumerate() {
                let i = 4 * c;
                let row = |u: usize| &head[(t - i - 1 - u) * nl..][..nl];
                let (r0, r1, r2, r3) = (row(0), row(1), row(2), row(3));
                for j in 0..nl {
                    p0[j] += r0[j] * qc[0];
                    p1[j] += r1[j] * qc[1];
                    p2[j] += r2[j] * qc[2];
                    p3[j] += r3[j] * qc[3];
                }
            }
            for (i, &qi) in q.iter().enumerate().skip(full) {
                let row = &head[(t - i - 1) * nl..][..nl];
                for (s, g) in tail.iter_mut().zip(row) {
                    *s += g * qi;
                }
            }
            let cap = plan.capacity;
            for (j, &k) in plan.long.iter().enumerate() {
                let near = (p0[j] + p1[j]) + (p2[j] + p3[j]) + tail[j];
                self.histories[k] = self.future[j * cap + n] + near;
            }
        }
        for &k in &plan.short {
            let p = &plan.plans[k];
            let t = n.min(p.base - 1);
            let near = dot(&p.head_rev[p.base - 1 - t..], &self.q[n - t..n]);
            // a short kernel's far field is zero (as in its own engine)
            self.histories[k] = 0.0 + near;
        }
    }
}

impl MultiCausalConvolution for MultiConvolution<'_> {
    fn kernels(&self) -> usize {
        self.plan.plans.len()
    }

    fn histories(&self) -> &[f64] {
        &self.histories
    }

    /// Stores `q[n]`, does the FFT work of the sub-blocks `n + 1` ends and evaluates the
    /// histories of step `n + 1`. No allocation. Runs compiled for the widest instruction set
    /// the CPU has ([`crate::math::simd::dispatch`]: the same results bit for bit).
    fn push(&mut self, q: f64) -> Result<(), ConvolutionError> {
        /// The arguments, run by [`crate::math::simd::dispatch`].
        struct Push<'e, 'p>(&'e mut MultiConvolution<'p>, f64);
        impl pulp::WithSimd for Push<'_, '_> {
            type Output = Result<(), ConvolutionError>;
            #[inline(always)]
            fn with_simd<S: pulp::Simd>(self, _: S) -> Self::Output {
                self.0.push_body(self.1)
            }
        }
        crate::math::simd::dispatch(Push(self, q))
    }

    fn len(&self) -> usize {
        self.len
    }

    fn reset(&mut self) {
        self.len = 0;
        self.q.fill(0.0);
        self.future.fill(0.0);
        for a in self.acc_re.iter_mut().chain(self.acc_im.iter_mut()) {
            for k in a {
                k.fill(0.0);
            }
        }
        self.evaluate_histories();
    }
}

impl MultiConvolution<'_> {
    /// [`MultiCausalConvolution::push`]'s work, inlined into its dispatch.
    #[inline(always)]
    fn push_body(&mut self, q: f64) -> Result<(), ConvolutionError> {
        let n = self.len;
        let capacity = self.plan.capacity;
        if n >= capacity {
            return Err(ConvolutionError::CapacityExceeded { capacity });
        }
        self.q[n] = q;
        self.len = n + 1;
        let count = n + 1;
        if count < capacity {
            for li in 0..self.plan.shape().len() {
                let l = self.plan.shape()[li].block;
                if !count.is_multiple_of(l) {
                    break; // L_{l+1} is a multiple of L_l
                }
                self.complete_sub_block(li, count / l - 1)?;
            }
        }
        self.evaluate_histories();
        Ok(())
    }
}
