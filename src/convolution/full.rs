//! The one-shot (non-online) causal convolution.

use realfft::num_complex::Complex;
use realfft::FftError;

use super::{real_fft_forward_after, real_fft_inverse_after};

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
pub(super) fn full_direct(g: &[f64], q: &[f64]) -> Vec<f64> {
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
pub(super) fn fft_size(n: usize) -> usize {
    let p = n.next_power_of_two();
    if p.is_multiple_of(4) && 3 * (p / 4) >= n {
        3 * (p / 4)
    } else {
        p
    }
}

/// FFT path of [`causal_convolution_full`] (`g.len() <= q.len()`, both non-empty).
pub(super) fn full_fft(g: &[f64], q: &[f64]) -> Result<Vec<f64>, FftError> {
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
