//! Track receptances per frequency (docs/model.md §3, §11).
//!
//! - `discrete/stationary_point/{eb,timoshenko}`: the exact stationary point
//!   receptance of the discretely supported track (closed form) at mid-span,
//!   one frequency per iteration (frequencies cycle over 50..3000 Hz);
//! - `discrete/harmonics_m8/{eb,timoshenko}`: the receptance harmonics
//!   `alpha_p`, `p = -8..8`, at 30 m/s, one frequency per iteration
//!   (cycling over 100..2000 Hz);
//! - `discrete_grid/harmonics_m8_grid1000/{eb,timoshenko}`: the same
//!   harmonics at 1000 frequencies 5..5000 Hz in one call of
//!   `receptance_harmonics_grid` (parallel blocks, warm starts), one grid
//!   per iteration; `discrete_grid/harmonics_m8_loop1000/...`: the same
//!   grid as 1000 single-frequency calls (the reference for the grid API);
//! - `continuous/slab_moving`: today's slab track, `alpha_r(Omega, V)` at the
//!   default 84 m/s along a frequency sequence (the plan object), one
//!   frequency per iteration; `continuous/slab_stationary`: the same at V = 0.
//!
//! `cargo bench --bench track`; `cargo test --benches` runs each once.

use std::f64::consts::PI;
use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use wheelrail::config::Config;
use wheelrail::system::System;
use wheelrail::track::discrete::harmonics::{
    receptance_harmonics, receptance_harmonics_grid, HarmonicsOptions,
};
use wheelrail::track::{DiscreteTrack, DiscreteTrackParams, RailBeam, SupportMass};

fn track(timoshenko: bool) -> DiscreteTrack {
    let rail = if timoshenko {
        RailBeam::timoshenko(60.2, 6.3777e6, 2.435e8, 0.2387)
    } else {
        RailBeam::euler_bernoulli(60.2, 6.3777e6)
    }
    .expect("rail")
    .with_damping_time(3e-6)
    .expect("tau");
    DiscreteTrack::new(&DiscreteTrackParams {
        rail,
        spacing_m: 0.6,
        pad_stiffness_n_per_m: 200e6,
        pad_damping_n_s_per_m: 30e3,
        support_mass: Some(SupportMass {
            mass_kg: 150.0,
            foundation_stiffness_n_per_m: 60e6,
            foundation_damping_n_s_per_m: 80e3,
        }),
    })
    .expect("track")
}

fn frequencies(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| 2.0 * PI * (lo + (hi - lo) * i as f64 / (n - 1) as f64))
        .collect()
}

fn bench_discrete(c: &mut Criterion) {
    let mut g = c.benchmark_group("discrete");
    g.measurement_time(Duration::from_secs(4));
    for (name, timo) in [("eb", false), ("timoshenko", true)] {
        let t = track(timo);
        let ws = frequencies(50.0, 3000.0, 97);
        let mut i = 0;
        g.bench_function(format!("stationary_point/{name}"), |b| {
            b.iter(|| {
                i = (i + 1) % ws.len();
                black_box(t.receptance(0.3, 0.3, black_box(ws[i])))
            })
        });
        let ws = frequencies(100.0, 2000.0, 13);
        let mut j = 0;
        g.bench_function(format!("harmonics_m8/{name}"), |b| {
            b.iter(|| {
                j = (j + 1) % ws.len();
                black_box(
                    t.receptance_harmonics(black_box(ws[j]), 30.0, 8)
                        .expect("harmonics"),
                )
            })
        });
    }
    g.finish();
}

fn bench_discrete_grid(c: &mut Criterion) {
    let mut g = c.benchmark_group("discrete_grid");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(8));
    let opts = HarmonicsOptions::default();
    let ws = frequencies(5.0, 5000.0, 1000);
    for (name, timo) in [("eb", false), ("timoshenko", true)] {
        let t = track(timo);
        g.bench_function(format!("harmonics_m8_grid1000/{name}"), |b| {
            b.iter(|| {
                black_box(
                    receptance_harmonics_grid(&t, black_box(&ws), 30.0, 8, &opts)
                        .expect("harmonics"),
                )
            })
        });
        g.bench_function(format!("harmonics_m8_loop1000/{name}"), |b| {
            b.iter(|| {
                let h: Vec<_> = ws
                    .iter()
                    .map(|&w| receptance_harmonics(&t, black_box(w), 30.0, 8, &opts).expect("h"))
                    .collect();
                black_box(h)
            })
        });
    }
    g.finish();
}

fn bench_continuous(c: &mut Criterion) {
    let cfg = Config::default();
    let sys = System::from_config(&cfg).expect("system");
    let track = sys.track();
    let ws = frequencies(50.0, 3000.0, 97);
    let mut g = c.benchmark_group("continuous");
    g.measurement_time(Duration::from_secs(4));
    for (name, v) in [("slab_moving", 84.0), ("slab_stationary", 0.0)] {
        let mut plan = track.moving_receptance(v).expect("plan");
        let mut i = 0;
        g.bench_function(name, |b| {
            b.iter(|| {
                i = (i + 1) % ws.len();
                black_box(plan.evaluate(black_box(ws[i])).expect("alpha"))
            })
        });
    }
    g.finish();
}

criterion_group!(
    benches,
    bench_discrete,
    bench_discrete_grid,
    bench_continuous
);
criterion_main!(benches);
