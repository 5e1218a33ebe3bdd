//! The growth of sleeper-periodic corrugation patterns on a discrete preset
//! (docs/model.md §13, "patterns along the bay"; docs/verification.md §10):
//! per speed, the fastest-growing wavelength of the map (a profile of one
//! wavenumber, its sidebands folded back) beside the fastest-growing
//! pattern of the families of 20..200 mm (a wavelength whose amplitude
//! varies along the bay, `wheelrail::wear::PatternModel`), reported at its
//! dominant wavelength.
//!
//! `cargo run --release --example bloch_growth -- [PRESET] [P]`
//! (default `ballasted-discrete`, `P = 4` sidebands each side).

use wheelrail::config::Config;
use wheelrail::system::System;
use wheelrail::wear::{GrowthModel, PatternModel};

/// Families scanned: base wavelengths 20..200 mm in 2 mm steps.
const FAMILIES: usize = 91;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let preset = args.next().unwrap_or_else(|| "ballasted-discrete".into());
    let p: usize = args.next().map(|x| x.parse()).transpose()?.unwrap_or(4);
    let cfg = Config::preset(&preset)?;
    let system = System::from_config(&cfg)?;
    let model = GrowthModel::new(&system, cfg.wear.law(&cfg.contact)?);
    let pt = system
        .track()
        .periodic()
        .ok_or("the preset is not a discretely supported track")?;
    println!(
        "{preset}: f_pp = {:.0} Hz, P = {p}",
        pt.pinned_pinned_frequency_hz()
    );
    for v in [20.0, 40.0, 60.0, 80.0, 100.0f64] {
        // the parametric state with the rail harmonics the time domain keeps
        let m = wheelrail::time_domain::settings::resolve_harmonics(pt, v, None, 1e-2)?.0;
        let patterns = PatternModel::new(&model, v, p, m)?;
        let mut uniform = (f64::NEG_INFINITY, 0.0);
        let mut best: Option<wheelrail::wear::PatternGrowth> = None;
        for i in 0..FAMILIES {
            let lambda = 0.02 + 0.18 * i as f64 / (FAMILIES - 1) as f64;
            let Some(g) = patterns.fastest(lambda)? else {
                continue;
            };
            if g.uniform_rate_per_passage > uniform.0 {
                uniform = (g.uniform_rate_per_passage, lambda);
            }
            let in_range = (0.02..=0.2).contains(&g.dominant_wavelength_m);
            if in_range
                && best
                    .as_ref()
                    .is_none_or(|b| g.growth_rate_per_passage > b.growth_rate_per_passage)
            {
                best = Some(g);
            }
        }
        let Some(b) = best else {
            println!("V {v:5.1} m/s: no resolved pattern");
            continue;
        };
        println!(
            "V {v:5.1} m/s (M = {m}): fastest wavelength {:.1} mm ({:.0} Hz), G = {:.3e}; \
             fastest pattern {:.1} mm ({:.0} Hz, {:.0} % of its weight), rate {:.3e}",
            uniform.1 * 1e3,
            v / uniform.1,
            uniform.0,
            b.dominant_wavelength_m * 1e3,
            v / b.dominant_wavelength_m,
            b.dominant_share * 1e2,
            b.growth_rate_per_passage
        );
    }
    Ok(())
}
