//! The direct `O(N^2)` reference engine.

use super::{validate_kernel, CausalConvolution, ConvolutionError};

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
