//! `FastConvolution::push`/`history`/`reset` (and the direct engine's, and the multi-kernel
//! engine's) never allocate: checked with a counting global allocator (per thread, so other
//! test threads do not interfere).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use wheelrail::convolution::{
    CausalConvolution, DirectConvolution, FastConvolution, FastConvolutionPlan,
    MultiCausalConvolution, MultiConvolution, MultiConvolutionPlan,
};

struct Counting;

thread_local! {
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}

fn bump() {
    // try_with: never panics, even during thread teardown.
    let _ = ALLOCS.try_with(|c| c.set(c.get() + 1));
}

// SAFETY: forwards to the system allocator; only counts calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        bump();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        bump();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        bump();
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> usize {
    ALLOCS.with(Cell::get)
}

fn march(engine: &mut dyn CausalConvolution, n: usize) -> f64 {
    let mut acc = 0.0;
    for i in 0..n {
        let h = engine.history();
        acc += h;
        let q = (1.0 - 0.01 * h + (0.1 * i as f64).sin()).max(0.0).powf(1.5);
        if engine.push(q).is_err() {
            return f64::NAN;
        }
    }
    acc
}

#[test]
fn no_allocation_in_push_history_reset() {
    for &(n, b, r) in &[
        (70_000usize, 32usize, 8usize),
        (70_000, 64, 16),
        (5000, 4, 3),
        (4096, 1, 2),
        (1, 32, 8),
    ] {
        let g: Vec<f64> = (0..n).map(|m| (-(m as f64) / 500.0).exp() * 1e-3).collect();
        let plan = FastConvolutionPlan::with_parameters(&g, n, b, r).expect("plan");
        let mut fast = FastConvolution::new(&plan);
        let mut direct = DirectConvolution::new(&g, n).expect("direct");
        let before = allocations();
        let a = march(&mut fast, n);
        fast.reset();
        let b2 = march(&mut fast, n);
        // Past capacity: errors and NaN must not allocate either.
        let _ = fast.push(1.0);
        let _ = fast.history();
        let c = if n <= 5000 {
            march(&mut direct, n)
        } else {
            0.0
        };
        direct.reset();
        let after = allocations();
        assert_eq!(
            after - before,
            0,
            "allocations during march (N={n}, B={b}, r={r})"
        );
        assert_eq!(a.to_bits(), b2.to_bits());
        assert!(a.is_finite() && c.is_finite());
    }
    // Sanity: the counter does count.
    let before = allocations();
    let v = std::hint::black_box(vec![1u8; 100]);
    drop(v);
    assert!(allocations() > before);
}

/// The multi-kernel engine's `push`, `histories` and `reset`, long and short kernels.
#[test]
fn no_allocation_in_the_multi_engine() {
    for &(n, short) in &[(70_000usize, 256usize), (5000, 64), (1, 8)] {
        let kernels: Vec<Vec<f64>> = [n, 3000, 300, 100, 0]
            .iter()
            .map(|&s| {
                (0..n)
                    .map(|m| {
                        if m < s {
                            (-(m as f64) / 500.0).exp()
                        } else {
                            0.0
                        }
                    })
                    .collect()
            })
            .collect();
        let ks: Vec<&[f64]> = kernels.iter().map(Vec::as_slice).collect();
        let plan = MultiConvolutionPlan::with_short_direct(&ks, n, short).expect("plan");
        let mut e = MultiConvolution::new(&plan);
        let before = allocations();
        let mut sums = [0.0; 2];
        for s in &mut sums {
            for i in 0..n {
                *s += e.histories().iter().sum::<f64>();
                let _ = e.push((0.1 * i as f64).sin());
            }
            let _ = e.push(1.0); // past capacity
            e.reset();
        }
        assert_eq!(allocations() - before, 0, "allocations (N = {n})");
        assert_eq!(sums[0].to_bits(), sums[1].to_bits());
        assert!(sums[0].is_finite());
    }
}

/// The solver's march (Newton per step, the fast engine, output slices
/// allocated beforehand) does not allocate either.
#[test]
fn no_allocation_in_the_solver_march() {
    use wheelrail::config::Config;
    use wheelrail::system::System;
    use wheelrail::time_domain::{
        march as solver_march, KernelResponse, MarchContact, RunSettings, Solver,
    };
    let cfg = Config::default();
    let sys = System::from_config(&cfg).expect("system");
    let mut s = RunSettings::from_config(&cfg);
    s.duration = Some(0.05);
    let run = s.resolve(&sys).expect("settings");
    let solver = Solver::new(&sys, run).expect("solver");
    let g = solver.kernels().combined.clone();
    let n = run.steps;
    let c = sys.contact();
    let mc = MarchContact::about_static_load(c);
    let drive: Vec<f64> = (0..n).map(|i| 80e-6 * (0.05 * i as f64).sin()).collect();
    let plan = FastConvolutionPlan::new(&g, n).expect("plan");
    let mut fast = KernelResponse::new(FastConvolution::new(&plan), g[0]);
    let (mut q, mut d) = (vec![0.0; n], vec![0.0; n]);
    let before = allocations();
    let stats = solver_march(&mut fast, mc, &drive, run.dt, &mut q, &mut d).expect("march");
    assert_eq!(allocations() - before, 0, "allocations in the march");
    assert!(
        stats.steps_without_contact > 0,
        "the case loses contact: {stats:?}"
    );
}
