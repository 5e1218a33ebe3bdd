//! Diagnostics of the growth map's harmonics tables (issue 14): per
//! velocity the checked table of `alpha_j(Omega + n Omega_L, V)`, `|j| <=
//! 2P`, over the sideband frequencies of 20..200 mm with `P` sidebands
//! (the growth map's first level, 4): exact evaluations, panels,
//! noise-limited panels, the largest checked error, the time, and the
//! integrand evaluations of one quadrature at the range's middle.
//!
//! `cargo run --release --example table_stats -- [PRESET] [P] [V...]`
//!
//! Environment (for experiments): `QTOL` the quadrature's `rel_tol`
//! (default 1e-5), `DEGREE`, `PANELS`, `TTOL` the table's degree, initial
//! panels and tolerance. Measured with it before the quartering of failed
//! panels (ballasted-discrete, `P = 4`,
//! 40 and 100 m/s): `QTOL` 1e-7 and 1e-9 give the same 753 and 1449
//! evaluations as 1e-5 (the tables are not noise-limited: their panels
//! follow the harmonics' peaks), degree 17 or 23 and 8..64 initial panels
//! save at most 9 %.

use std::time::Instant;
use wheelrail::config::Config;
use wheelrail::track::discrete::table::{HarmonicsTable, TableOptions};
use wheelrail::track::discrete::{
    harmonics::harmonics_with_estimate, DiscreteTrack, HarmonicsOptions,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let preset = args.next().unwrap_or_else(|| "ballasted-discrete".into());
    let p: usize = args.next().map(|x| x.parse()).transpose()?.unwrap_or(4);
    let mut vs: Vec<f64> = args.map(|x| x.parse()).collect::<Result<_, _>>()?;
    if vs.is_empty() {
        vs = vec![10.0, 25.0, 40.0, 55.0, 70.0, 85.0, 100.0];
    }
    let cfg = Config::preset(&preset)?;
    let track = DiscreteTrack::new(&cfg.track.discrete_physics()?)?;
    let tp = 2.0 * std::f64::consts::PI;
    let m = 2 * p;
    let env = |k: &str| std::env::var(k).ok().and_then(|x| x.parse::<f64>().ok());
    let mut hopts = HarmonicsOptions::default();
    if let Some(t) = env("QTOL") {
        hopts.rel_tol = t;
        hopts.max_evaluations = 4_000_000;
    }
    let mut topts = TableOptions::default();
    if let Some(d) = env("DEGREE") {
        topts.degree = d as usize;
    }
    if let Some(d) = env("PANELS") {
        topts.initial_panels = d as usize;
    }
    if let Some(d) = env("TTOL") {
        topts.rel_tol = d;
    }
    for v in vs {
        let omega_l = tp * v / track.spacing_m();
        let lo = tp * v / 0.2 - p as f64 * omega_l;
        let hi = tp * v / 0.02 + p as f64 * omega_l;
        let t0 = Instant::now();
        let table = HarmonicsTable::new(lo, hi, 2 * m + 1, &topts, |w| {
            wheelrail::track::discrete::receptance_harmonics_grid(&track, w, v, m, &hopts)
        })?;
        let dt = t0.elapsed().as_secs_f64();
        let mid = harmonics_with_estimate(&track, 0.5 * (lo + hi), v, m, &hopts)?;
        println!(
            "V {v:5.1}: [{lo:8.1}, {hi:8.1}] rad/s, {} evaluations, {} panels, {} noise-limited, \
             checked {:.2e}, {dt:.2} s, {} integrand evaluations at the middle",
            table.evaluations(),
            table.panels(),
            table.noise_limited_panels(),
            table.max_checked_error(),
            mid.evaluations
        );
    }
    Ok(())
}
