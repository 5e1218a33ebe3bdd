//! Runtime choice of the instruction set for the hot loops (the discrete
//! track's harmonics quadrature, the multi-kernel convolution's `push`, the
//! normal sums of the steady-state Fourier fit).
//!
//! [`dispatch`] runs a job (a [`pulp::WithSimd`]) compiled for x86-64-v3
//! (AVX2) when the CPU has it, else for the baseline the crate is built for
//! (pulp's runtime detection; other architectures take their own best
//! level or the baseline). The code inlined into the job is the same Rust
//! either way: the wider registers only change how independent operations
//! are packed, and Rust never contracts a multiply and an add into a fused
//! multiply-add, so every result is the same bit for bit on every CPU
//! (tests: `dispatch_is_bit_identical_to_the_baseline` here,
//! `dispatched_harmonics_are_bit_identical_to_the_baseline`,
//! `dispatched_normal_sums_are_bit_identical_to_the_baseline`, and
//! tests/convolution_multi.rs, where the dispatched multi-kernel engine
//! matches one baseline engine per kernel bit for bit).

/// Runs `op` (its [`pulp::WithSimd::with_simd`], which must be
/// `#[inline(always)]`, as must the hot functions it calls) compiled for the
/// widest instruction set the CPU offers (see the module docs). A closure
/// would not do: its body stays a function of its own, compiled for the
/// baseline.
#[inline(always)]
pub fn dispatch<Op: pulp::WithSimd>(op: Op) -> Op::Output {
    pulp::Arch::new().dispatch(op)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A loop of independent divisions, products and sums (as in the
    /// harmonics integrand): the dispatched path gives the baseline's bits.
    #[test]
    fn dispatch_is_bit_identical_to_the_baseline() {
        #[inline(always)]
        fn work(x: &[f64]) -> Vec<f64> {
            x.iter()
                .map(|&a| {
                    let s = a * a + 0.3;
                    (s * 1.7 + a) / (s * s + 2.0) - (a / 3.0).sqrt()
                })
                .collect()
        }
        struct Work<'a>(&'a [f64]);
        impl pulp::WithSimd for Work<'_> {
            type Output = Vec<f64>;
            #[inline(always)]
            fn with_simd<S: pulp::Simd>(self, _: S) -> Vec<f64> {
                work(self.0)
            }
        }
        let x: Vec<f64> = (0..1027).map(|i| 0.37 * i as f64 + 0.01).collect();
        let base = work(&x);
        let fast = dispatch(Work(&x));
        assert!(base
            .iter()
            .zip(&fast)
            .all(|(a, b)| a.to_bits() == b.to_bits()));
    }
}
