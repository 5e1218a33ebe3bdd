//! Errors instead of panics, reset reproducibility, NaN past capacity, Send + Sync.

#[path = "conv_common/mod.rs"]
mod common;

use common::*;
use wheelrail::convolution::{
    CausalConvolution, ConvolutionError, DirectConvolution, FastConvolution, FastConvolutionPlan,
};

fn run(engine: &mut dyn CausalConvolution, q: &[f64]) -> Vec<u64> {
    q.iter()
        .map(|&v| {
            let h = engine.history();
            engine.push(v).expect("push");
            h.to_bits()
        })
        .collect()
}

#[test]
fn reset_rerun_is_bit_identical() {
    for &(n, b, r) in &[
        (1usize, 32usize, 8usize),
        (65, 64, 16),
        (5000, 64, 16),
        (5000, 32, 8),
        (3001, 4, 3),
    ] {
        let g = Rng::new(1).vec(n);
        let q = Rng::new(2).vec(n);
        let plan = FastConvolutionPlan::with_parameters(&g, n, b, r).expect("plan");
        let mut fast = FastConvolution::new(&plan);
        let first = run(&mut fast, &q);
        assert_eq!(fast.len(), n);
        fast.reset();
        assert!(fast.is_empty());
        assert_eq!(run(&mut fast, &q), first);
        // Interrupted run with other data, then reset.
        fast.reset();
        let other = Rng::new(3).vec(n / 2 + 1);
        let _ = run(&mut fast, &other[..(n / 2 + 1).min(n)]);
        fast.reset();
        assert_eq!(run(&mut fast, &q), first);
        // A fresh engine on the same plan agrees too.
        let mut fresh = FastConvolution::new(&plan);
        assert_eq!(run(&mut fresh, &q), first);

        let mut direct = DirectConvolution::new(&g, n).expect("direct");
        let d1 = run(&mut direct, &q);
        direct.reset();
        assert_eq!(direct.len(), 0);
        assert_eq!(run(&mut direct, &q), d1);
    }
}

#[test]
fn bad_inputs_are_errors() {
    let g = vec![1.0; 10];
    assert!(matches!(
        FastConvolutionPlan::new(&g, 0),
        Err(ConvolutionError::ZeroCapacity)
    ));
    assert!(matches!(
        DirectConvolution::new(&g, 0),
        Err(ConvolutionError::ZeroCapacity)
    ));
    assert!(matches!(
        FastConvolutionPlan::new(&g, 11),
        Err(ConvolutionError::KernelTooShort {
            len: 10,
            capacity: 11
        })
    ));
    assert!(matches!(
        DirectConvolution::new(&g, 11),
        Err(ConvolutionError::KernelTooShort {
            len: 10,
            capacity: 11
        })
    ));
    assert!(matches!(
        FastConvolutionPlan::new(&[], 1),
        Err(ConvolutionError::KernelTooShort {
            len: 0,
            capacity: 1
        })
    ));
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let mut gb = g.clone();
        gb[7] = bad;
        let e = FastConvolutionPlan::new(&gb, 10).expect_err("non-finite");
        assert!(matches!(
            e,
            ConvolutionError::NonFiniteKernel { index: 7, .. }
        ));
        assert!(e.to_string().contains("g[7]"), "{e}");
        assert!(matches!(
            DirectConvolution::new(&gb, 10),
            Err(ConvolutionError::NonFiniteKernel { index: 7, .. })
        ));
        // Beyond the capacity the value is never read.
        assert!(FastConvolutionPlan::new(&gb, 7).is_ok());
        // g[0] is ignored by the engines.
        let mut g0 = g.clone();
        g0[0] = bad;
        assert!(FastConvolutionPlan::new(&g0, 10).is_ok());
        assert!(DirectConvolution::new(&g0, 10).is_ok());
    }
    assert!(matches!(
        FastConvolutionPlan::with_parameters(&g, 10, 0, 16),
        Err(ConvolutionError::InvalidBaseBlock { base_block: 0 })
    ));
    for radix in [0, 1] {
        assert!(matches!(
            FastConvolutionPlan::with_parameters(&g, 10, 4, radix),
            Err(ConvolutionError::InvalidRadix { .. })
        ));
    }
    // Extreme but valid parameters.
    assert!(FastConvolutionPlan::with_parameters(&g, 10, usize::MAX, usize::MAX).is_ok());
    assert!(FastConvolutionPlan::with_parameters(&g, 10, 1, usize::MAX).is_ok());
}

#[test]
fn capacity_exceeded_is_an_error_and_history_is_nan() {
    let g = Rng::new(4).vec(200);
    for n in [1usize, 2, 64, 65, 200] {
        let plan = FastConvolutionPlan::with_parameters(&g, n, 8, 4).expect("plan");
        let mut fast = FastConvolution::new(&plan);
        let mut direct = DirectConvolution::new(&g, n).expect("direct");
        for i in 0..n {
            fast.push(i as f64).expect("push");
            direct.push(i as f64).expect("push");
        }
        for e in [&mut fast as &mut dyn CausalConvolution, &mut direct] {
            assert!(e.history().is_nan());
            assert!(matches!(
                e.push(1.0),
                Err(ConvolutionError::CapacityExceeded { capacity }) if capacity == n
            ));
            assert_eq!(e.len(), n); // unchanged
        }
        assert_eq!(fast.capacity(), n);
        assert_eq!(direct.capacity(), n);
    }
}

#[test]
fn non_finite_q_propagates_without_panic() {
    let n = 300;
    let g = Rng::new(8).vec(n);
    let plan = FastConvolutionPlan::with_parameters(&g, n, 4, 4).expect("plan");
    let mut fast = FastConvolution::new(&plan);
    for i in 0..n {
        let h = fast.history();
        if i <= 10 {
            assert!(h.is_finite());
        } else {
            assert!(h.is_nan());
        }
        fast.push(if i == 10 { f64::NAN } else { 1.0 })
            .expect("push");
    }
}

#[test]
fn plan_is_send_sync_and_shared_across_threads() {
    fn assert_send_sync<T: Send + Sync>() {}
    assert_send_sync::<FastConvolutionPlan>();
    assert_send_sync::<FastConvolution<'static>>();
    assert_send_sync::<DirectConvolution<'static>>();
    assert_send_sync::<ConvolutionError>();

    let n = 10_000;
    let g = Rng::new(5).vec(n);
    let q = Rng::new(6).vec(n);
    let plan = FastConvolutionPlan::new(&g, n).expect("plan");
    let serial = fast_history(&plan, &q);
    let results: Vec<Vec<f64>> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..2)
            .map(|_| s.spawn(|| fast_history(&plan, &q)))
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("thread"))
            .collect()
    });
    for r in results {
        assert_eq!(r, serial);
    }
    let _ = format!("{plan:?}");
}
