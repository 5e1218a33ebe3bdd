//! The multi-kernel engine: bit for bit the histories of one `FastConvolution` per kernel (the
//! same arithmetic), within the engines' stated accuracy of the direct sums, its errors, the
//! capacity edge cases and `reset`.

#[path = "conv_common/mod.rs"]
mod common;

use common::*;
use wheelrail::convolution::{
    CausalConvolution, ConvolutionError, DirectConvolution, FastConvolution, FastConvolutionPlan,
    MultiCausalConvolution, MultiConvolution, MultiConvolutionPlan, SeparateConvolutions,
};

/// Norm-wise accuracy of the fast engines against the direct sums, relative to
/// `sum_j |g[n-j]| |q[j]|` (the module's stated bound; FFT rounding is about 1e-15 there).
const FAST_REL: f64 = 1e-12;

/// Kernels with the supports `supports` (0: vanishing beyond `g[0]`; `n`: the whole capacity),
/// random values.
fn kernels_with_supports(n: usize, supports: &[usize], seed: u64) -> Vec<Vec<f64>> {
    let mut rng = Rng::new(seed);
    supports
        .iter()
        .map(|&s| {
            (0..n)
                .map(|k| if k < s { rng.uniform() } else { 0.0 })
                .collect()
        })
        .collect()
}

/// The histories of every step (bits), step major.
fn multi_bits(e: &mut dyn MultiCausalConvolution, q: &[f64]) -> Vec<Vec<u64>> {
    q.iter()
        .map(|&v| {
            let h = e.histories().iter().map(|x| x.to_bits()).collect();
            e.push(v).expect("push");
            h
        })
        .collect()
}

/// The plans of `kernels`: short ones direct (support below `short`), the others with `(b, r)`.
fn plans(
    kernels: &[Vec<f64>],
    n: usize,
    b: usize,
    r: usize,
    short: usize,
) -> Vec<FastConvolutionPlan> {
    kernels
        .iter()
        .map(|g| {
            let p = FastConvolutionPlan::with_short_direct(g, n, short).expect("plan");
            if p.is_short() {
                p
            } else {
                FastConvolutionPlan::with_parameters(g, n, b, r).expect("plan")
            }
        })
        .collect()
}

/// Every kernel's history is that of its own fast engine, bit for bit, at every step, for
/// capacities at and about the level boundaries, several base blocks and radices, kernels of
/// supports from none to the whole capacity (live segments 0, 1, 2, .. at each level), short
/// kernels summed directly; and again after a reset.
#[test]
fn bit_identical_to_one_fast_engine_per_kernel() {
    for &(n, b, r) in &[
        (1usize, 32usize, 8usize),
        (2, 32, 8),
        (31, 32, 8),
        (32, 32, 8),
        (33, 32, 8),
        (256, 32, 8),
        (257, 32, 8),
        (2049, 32, 8),
        (5000, 32, 8),
        (20_000, 32, 8),
        (3001, 4, 3),
        (4096, 1, 2),
        (1000, 7, 5),
    ] {
        let supports: Vec<usize> = [
            0, 1, 2, 3, 5, 33, 40, 64, 65, 200, 257, 513, 2048, 2049, 4097, n,
        ]
        .iter()
        .map(|&s| s.min(n))
        .collect();
        let kernels = kernels_with_supports(n, &supports, n as u64);
        let q = Rng::new(7 + n as u64).vec(n);
        let separate: Vec<Vec<u64>> = plans(&kernels, n, b, r, 64)
            .iter()
            .map(|p| {
                let mut e = FastConvolution::new(p);
                q.iter()
                    .map(|&v| {
                        let h = e.history().to_bits();
                        e.push(v).expect("push");
                        h
                    })
                    .collect()
            })
            .collect();
        let plan = MultiConvolutionPlan::from_plans(plans(&kernels, n, b, r, 64)).expect("plan");
        assert_eq!(plan.kernels(), kernels.len());
        let mut multi = MultiConvolution::new(&plan);
        for pass in 0..2 {
            let got = multi_bits(&mut multi, &q);
            for (step, h) in got.iter().enumerate() {
                for (k, bits) in h.iter().enumerate() {
                    assert_eq!(
                        *bits, separate[k][step],
                        "N = {n}, B = {b}, r = {r}, kernel {k} (support {}), step {step}, pass {pass}",
                        supports[k]
                    );
                }
            }
            assert!(
                multi.histories().iter().all(|h| h.is_nan()),
                "past capacity"
            );
            multi.reset();
            assert!(multi.is_empty());
        }
    }
}

/// Against the direct sums, within the engines' stated norm-wise accuracy, on kernels that
/// oscillate, decay or grow and inputs with spikes at the block edges; the separate engines
/// behind the same interface give the same histories as the multi engine.
#[test]
fn multi_engine_matches_direct_sums() {
    let n = 5000.min(MAX_N);
    let named = kernels(n, 3);
    let ks: Vec<&[f64]> = named.iter().map(|(_, g)| g.as_slice()).collect();
    let plan = MultiConvolutionPlan::new(&ks, n).expect("plan");
    let q = spiky_q(n, plan.plan(0).expect("kernel 0"), 11);
    let mut multi = MultiConvolution::new(&plan);
    let mut separate = SeparateConvolutions::new(
        ks.iter()
            .map(|g| DirectConvolution::new(g, n).expect("direct"))
            .collect(),
    );
    let mut got = vec![Vec::with_capacity(n); ks.len()];
    let mut reference = vec![Vec::with_capacity(n); ks.len()];
    for &v in &q {
        for k in 0..ks.len() {
            got[k].push(multi.histories()[k]);
            reference[k].push(separate.histories()[k]);
        }
        multi.push(v).expect("push");
        separate.push(v).expect("push");
    }
    for (k, (name, g)) in named.iter().enumerate() {
        assert_eq!(
            reference[k],
            direct_history(g, &q),
            "{name}: separate engines"
        );
        let s = abs_sums(g, &q, false);
        assert_close(&got[k], &reference[k], &s, FAST_REL, name);
    }
}

/// The typed errors of the plan and the engine, and NaN past capacity.
#[test]
fn errors_and_capacity() {
    let n = 300;
    let g = Rng::new(2).vec(n);
    assert!(matches!(
        MultiConvolutionPlan::from_plans(Vec::new()),
        Err(ConvolutionError::NoKernels)
    ));
    assert!(matches!(
        MultiConvolutionPlan::new(&[], n),
        Err(ConvolutionError::NoKernels)
    ));
    let mismatch = |plans: Vec<FastConvolutionPlan>| MultiConvolutionPlan::from_plans(plans).err();
    let p = |cap: usize, b: usize, r: usize| {
        FastConvolutionPlan::with_parameters(&g, cap, b, r).expect("plan")
    };
    assert!(matches!(
        mismatch(vec![p(n, 32, 8), p(n - 1, 32, 8)]),
        Some(ConvolutionError::MismatchedPlans {
            index: 1,
            parameter: "capacity",
            expected: 300,
            got: 299
        })
    ));
    assert!(matches!(
        mismatch(vec![p(n, 32, 8), p(n, 32, 8), p(n, 16, 8)]),
        Some(ConvolutionError::MismatchedPlans {
            index: 2,
            parameter: "base block",
            ..
        })
    ));
    assert!(matches!(
        mismatch(vec![p(n, 32, 8), p(n, 32, 4)]),
        Some(ConvolutionError::MismatchedPlans {
            parameter: "radix",
            ..
        })
    ));
    // a short plan has no levels: its base block and radix do not matter
    let mut short = vec![0.0; n];
    short[1] = 1.0;
    let s = FastConvolutionPlan::with_short_direct(&short, n, 8).expect("plan");
    assert!(s.is_short());
    assert!(MultiConvolutionPlan::from_plans(vec![p(n, 16, 4), s]).is_ok());
    // a bad kernel is named as by the single-kernel plan
    let mut bad = g.clone();
    bad[7] = f64::NAN;
    assert!(matches!(
        MultiConvolutionPlan::new(&[&g, &bad], n),
        Err(ConvolutionError::NonFiniteKernel { index: 7, .. })
    ));
    assert!(matches!(
        MultiConvolutionPlan::new(&[&g[..10]], n),
        Err(ConvolutionError::KernelTooShort {
            len: 10,
            capacity: 300
        })
    ));

    // past capacity: an error, nothing changes, NaN histories
    let plan = MultiConvolutionPlan::with_short_direct(&[&g, &short], n, 8).expect("plan");
    assert!(plan.plan(1).is_some_and(FastConvolutionPlan::is_short) && plan.plan(2).is_none());
    let mut e = MultiConvolution::new(&plan);
    assert_eq!(
        (e.kernels(), e.capacity(), e.histories()),
        (2, n, &[0.0, 0.0][..])
    );
    for i in 0..n {
        e.push(i as f64).expect("push");
    }
    assert!(matches!(
        e.push(1.0),
        Err(ConvolutionError::CapacityExceeded { capacity: 300 })
    ));
    assert_eq!(e.len(), n);
    assert!(e.histories().iter().all(|h| h.is_nan()));
    let mut sep = SeparateConvolutions::new(vec![DirectConvolution::new(&g, 1).expect("direct")]);
    sep.push(1.0).expect("push");
    assert!(sep.push(1.0).is_err() && sep.len() == 1 && sep.histories()[0].is_nan());
}

/// Plans and engines cross threads: the plan is shared, the engine sent.
#[test]
fn send_and_sync() {
    fn sync<T: Send + Sync>() {}
    fn send<T: Send>() {}
    sync::<MultiConvolutionPlan>();
    send::<MultiConvolution<'static>>();
}
