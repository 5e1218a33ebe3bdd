//! The time domain on the periodic (discretely supported) track
//! (docs/model.md §11.4), issue 12's performance target: the periodic-track
//! run at most 10 times the continuous run at the same time step and
//! duration, with `M = 8`.
//!
//! - `periodic/run_84/slab_discrete_m8`: a whole `slab-discrete` run at the
//!   default 84 m/s, 30 um / 80 mm, `solver.track_harmonics = 8` (kernels of
//!   every harmonic, plans, the march to its steady state, the smooth-rail
//!   march of the parametric state, the sideband model);
//! - `periodic/run_84/slab_discrete_m8_same_step`: the same run with its
//!   time step and its marched duration set (no staged automatic duration);
//! - `periodic/run_84/slab_same_step`: the continuous `slab` run at the
//!   discrete run's time step and duration (the ratio's denominator);
//! - `periodic/kernels_m8_84/{table,per_frequency,grid}`: the moving-contact
//!   kernels `PeriodicGreen` of the discrete run alone, the harmonics sampled
//!   from checked tables (the default), one quadrature per frequency or by
//!   the warm-started grid.
//!
//! `cargo bench --bench periodic`; `cargo test --benches` runs each once.

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use wheelrail::config::Config;
use wheelrail::green::periodic::HarmonicsEvaluation;
use wheelrail::green::{GreenOptions, PeriodicGreen};
use wheelrail::system::System;
use wheelrail::time_domain::RunSettings;

/// The harmonic count of the target.
const M: usize = 8;

fn bench_periodic(c: &mut Criterion) {
    let mut cfg = Config::preset("slab-discrete").expect("preset");
    cfg.solver.track_harmonics = Some(M as f64);
    let sys = System::from_config(&cfg).expect("system");
    let settings = RunSettings::from_config(&cfg);
    let discrete = wheelrail::time_domain::run(&sys, &settings).expect("run");
    let (dt, duration) = (discrete.summary.time_step_s, discrete.summary.duration_s);

    // the same run at its marched duration set explicitly (no staged first
    // stage: the target's "same time step and duration")
    let mut same = cfg.clone();
    same.solver.time_step_s = Some(dt);
    same.solver.duration_s = Some(duration);
    let same_settings = RunSettings::from_config(&same);

    let mut slab = Config::preset("slab").expect("preset");
    slab.solver.time_step_s = Some(dt);
    slab.solver.duration_s = Some(duration);
    let slab_sys = System::from_config(&slab).expect("system");
    let slab_settings = RunSettings::from_config(&slab);

    let mut group = c.benchmark_group("periodic");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(20));
    group.bench_function("run_84/slab_discrete_m8", |b| {
        b.iter(|| black_box(wheelrail::time_domain::run(&sys, &settings).expect("run")))
    });
    group.bench_function("run_84/slab_discrete_m8_same_step", |b| {
        b.iter(|| black_box(wheelrail::time_domain::run(&sys, &same_settings).expect("run")))
    });
    group.bench_function("run_84/slab_same_step", |b| {
        b.iter(|| black_box(wheelrail::time_domain::run(&slab_sys, &slab_settings).expect("run")))
    });
    let run = settings.resolve(&sys).expect("settings");
    for (name, how) in [
        ("table", HarmonicsEvaluation::Table),
        ("per_frequency", HarmonicsEvaluation::PerFrequency),
        ("grid", HarmonicsEvaluation::Grid),
    ] {
        group.bench_function(format!("kernels_m8_84/{name}"), |b| {
            b.iter(|| {
                black_box(
                    PeriodicGreen::with_evaluation(
                        sys.track(),
                        run.velocity,
                        run.dt,
                        run.steps,
                        M,
                        &GreenOptions::default(),
                        how,
                    )
                    .expect("kernels"),
                )
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_periodic);
criterion_main!(benches);
