//! The contact response on the periodic (discretely supported) track
//! (docs/model.md §11.4): the combined kernel of the wheel and `g_0`, plus
//! the modulated harmonics `p = 1..M`,
//!
//! `z_r,n - z_w,n = sum_j (w_w + w^0)_{n-j} dq_j + 2 Re sum_{p>=1} e^{i p Omega_L t_n} sum_j w^p_{n-j} dq_j`,
//!
//! each harmonic as two real convolutions (its real and imaginary parts)
//! behind the same engine as the continuous track, so the compliance of a
//! step varies with the contact's position in the bay.

use num_complex::Complex64;

use super::march::ContactResponse;
use crate::convolution::{CausalConvolution, ConvolutionError};

/// The periodic-track response: `base` convolves the combined real kernel
/// `w_w + w^0`, `harmonics[p - 1]` the real and imaginary parts of `w^p`.
#[derive(Debug)]
pub struct PeriodicResponse<E: CausalConvolution> {
    base: E,
    base_g0: f64,
    harmonics: Vec<(E, E)>,
    /// `w^p_0`, `p = 1..M`.
    g0: Vec<Complex64>,
    /// `Omega_L dt`, rad.
    phase_step: f64,
}

impl<E: CausalConvolution> PeriodicResponse<E> {
    /// The response from the engines (built on the kernels named above),
    /// the first weights `base_g0` (m/N) and `g0[p - 1] = w^p_0` (m/N), and
    /// the support-passing phase per step `Omega_L dt` (rad).
    pub fn new(
        base: E,
        base_g0: f64,
        harmonics: Vec<(E, E)>,
        g0: Vec<Complex64>,
        phase_step: f64,
    ) -> Self {
        PeriodicResponse {
            base,
            base_g0,
            harmonics,
            g0,
            phase_step,
        }
    }

    /// `e^{i Omega_L t_n}`.
    #[inline]
    fn rotation(&self, n: usize) -> Complex64 {
        Complex64::from_polar(1.0, self.phase_step * n as f64)
    }
}

impl<E: CausalConvolution> ContactResponse for PeriodicResponse<E> {
    fn compliance(&self, n: usize) -> f64 {
        let z = self.rotation(n);
        let mut e = z;
        let mut s = self.base_g0;
        for w in &self.g0 {
            s += 2.0 * (e * w).re;
            e *= z;
        }
        s
    }

    fn history(&self) -> f64 {
        let z = self.rotation(self.base.len());
        let mut e = z;
        let mut s = self.base.history();
        for (re, im) in &self.harmonics {
            let h = Complex64::new(re.history(), im.history());
            s += 2.0 * (e * h).re;
            e *= z;
        }
        s
    }

    fn push(&mut self, dq: f64) -> Result<(), ConvolutionError> {
        self.base.push(dq)?;
        for (re, im) in &mut self.harmonics {
            re.push(dq)?;
            im.push(dq)?;
        }
        Ok(())
    }

    fn len(&self) -> usize {
        self.base.len()
    }

    fn reset(&mut self) {
        self.base.reset();
        for (re, im) in &mut self.harmonics {
            re.reset();
            im.reset();
        }
    }
}
