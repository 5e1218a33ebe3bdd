//! One-shot wall-clock timings (ignored by default; run with
//! `cargo test --release --test convolution_timing -- --ignored --nocapture`). The direct engine at 2^18
//! takes ~20 s, too long for criterion's 10 samples.

use std::time::Instant;

use wheelrail::convolution::{
    CausalConvolution, DirectConvolution, FastConvolution, FastConvolutionPlan,
};

fn online(engine: &mut dyn CausalConvolution, n: usize) -> f64 {
    let mut sum = 0.0;
    for i in 0..n {
        let h = engine.history();
        sum += h;
        engine
            .push(1.0 + (0.1 * i as f64).sin() - 0.1 * h)
            .expect("push");
    }
    sum
}

#[test]
#[ignore = "slow: ~20 s direct run at 2^18"]
fn time_direct_and_fast_2_18() {
    let n = 1usize << 18;
    let g: Vec<f64> = (0..n)
        .map(|m| {
            let t = m as f64 * 1e-3;
            1e-3 * (-t / 0.3).exp() * (40.0 * t).cos()
        })
        .collect();
    let t = Instant::now();
    let plan = FastConvolutionPlan::new(&g, n).expect("plan");
    let t_plan = t.elapsed();
    let mut fast = FastConvolution::new(&plan);
    let t = Instant::now();
    let f = online(&mut fast, n);
    let t_fast = t.elapsed();
    let mut direct = DirectConvolution::new(&g, n).expect("direct");
    let t = Instant::now();
    let d = online(&mut direct, n);
    let t_direct = t.elapsed();
    println!("N = 2^18: plan {t_plan:?}, fast run {t_fast:?}, direct run {t_direct:?}");
    println!("checksums: fast {f:.15e}, direct {d:.15e}");
    assert!((f - d).abs() <= 1e-9 * d.abs().max(1.0));
}
