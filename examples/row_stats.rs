//! Diagnostics of the growth map's rows (issue 14): per velocity the
//! sideband rule's `P` of `wheelrail growth` (181 wavelengths 20..200 mm,
//! the default sideband tolerance, harmonics tables), its last change,
//! whether a table gave the harmonics, and the time (rayon's threads).
//!
//! `cargo run --release --example row_stats -- [PRESET] [V...]`

use std::time::Instant;
use wheelrail::config::Config;
use wheelrail::system::System;
use wheelrail::track::discrete::table::TableOptions;
use wheelrail::wear::growth::DEFAULT_SIDEBAND_TOLERANCE;
use wheelrail::wear::GrowthModel;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let preset = args.next().unwrap_or_else(|| "ballasted-discrete".into());
    let mut vs: Vec<f64> = args.map(|x| x.parse()).collect::<Result<_, _>>()?;
    if vs.is_empty() {
        vs = (10..=100).step_by(5).map(f64::from).collect();
    }
    let cfg = Config::preset(&preset)?;
    let system = System::from_config(&cfg)?;
    let model = GrowthModel::new(&system, cfg.wear.law(&cfg.contact)?)
        .with_harmonics_table(Some(TableOptions::default()));
    let pt = system.track().periodic().ok_or("not discrete")?;
    let wl: Vec<f64> = (0..181).map(|i| 0.02 + 0.001 * i as f64).collect();
    for v in vs {
        let m = wheelrail::time_domain::settings::resolve_harmonics(
            pt,
            v,
            cfg.solver.track_harmonics.map(|m| m as usize),
            cfg.solver.track_harmonics_tolerance,
        )?
        .0;
        let t0 = Instant::now();
        let r = model.rows_within(pt, v, &wl, m, DEFAULT_SIDEBAND_TOLERANCE)?;
        println!(
            "V {v:5.1}: M = {m}, P = {}, change {:?}, tabled {}, {:.3} s",
            r.sidebands,
            r.change,
            r.tabled,
            t0.elapsed().as_secs_f64()
        );
    }
    Ok(())
}
