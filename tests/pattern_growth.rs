//! The growth of patterns along the bay (docs/model.md §13,
//! `wheelrail::wear::PatternModel`): the pattern operator's `(0, 0)` entry
//! is the map's rate with sidebands, and no wear means no growth. The
//! pinned-pinned patterns and Nielsen's wavelengths are registry cases
//! (`wear_pattern_*`, `wear_nielsen_2003_pattern_wavelength`).

use wheelrail::config::Config;
use wheelrail::system::System;
use wheelrail::time_domain::settings::resolve_harmonics;
use wheelrail::wear::{DiscreteTransfer, GrowthModel, PatternModel};

/// The operator's `Re B_00` and the map's rate with sidebands solve the
/// same system (P = M) but the map evaluates its receptance harmonics as
/// one grid: they may differ by the harmonics' quadrature tolerance (1e-6
/// of `|alpha_0|`); as a fraction of the largest rate of the row (measured
/// at most 3e-8).
const UNIFORM_RATE_REL: f64 = 1e-6;

#[test]
fn the_operator_holds_the_map_rate() {
    let cfg = Config::preset("ballasted-discrete").unwrap();
    let system = System::from_config(&cfg).unwrap();
    let model = GrowthModel::new(&system, cfg.wear.law(&cfg.contact).unwrap())
        .with_discrete_transfer(DiscreteTransfer::sidebands());
    let pt = system.track().periodic().unwrap();
    let v = 40.0;
    let (m, _) = resolve_harmonics(pt, v, None, cfg.solver.track_harmonics_tolerance).unwrap();
    let patterns = PatternModel::new(&model, v, m, m).unwrap();
    let ls = [0.03, 0.036, 0.05, 0.07, 0.12];
    let row = model.velocity_row(v, &ls).unwrap();
    let largest = row
        .iter()
        .map(|p| p.growth_rate_per_passage.abs())
        .fold(0.0, f64::max);
    for (l, point) in ls.iter().zip(&row) {
        let b = patterns.operator(*l).unwrap();
        let e = (b[(m, m)].re - point.growth_rate_per_passage).abs() / largest;
        assert!(e <= UNIFORM_RATE_REL, "{l} m: {e:e} of the largest rate");
    }
}

#[test]
fn no_wear_no_pattern_growth() {
    let mut cfg = Config::preset("ballasted-discrete").unwrap();
    cfg.wear.creepage = 0.0;
    let system = System::from_config(&cfg).unwrap();
    let model = GrowthModel::new(&system, cfg.wear.law(&cfg.contact).unwrap());
    let patterns = PatternModel::new(&model, 40.0, 2, 2).unwrap();
    for l in [0.036, 0.08] {
        let b = patterns.operator(l).unwrap();
        assert!(b.iter().all(|z| z.norm() == 0.0), "{l} m");
    }
}

#[test]
fn patterns_need_a_discrete_track_and_a_sideband() {
    let cfg = Config::default();
    let system = System::from_config(&cfg).unwrap();
    let model = GrowthModel::new(&system, cfg.wear.law(&cfg.contact).unwrap());
    assert!(PatternModel::new(&model, 40.0, 2, 2).is_err());
    let cfg = Config::preset("ballasted-discrete").unwrap();
    let system = System::from_config(&cfg).unwrap();
    let model = GrowthModel::new(&system, cfg.wear.law(&cfg.contact).unwrap());
    assert!(PatternModel::new(&model, 40.0, 0, 2).is_err());
    assert!(PatternModel::new(&model, -1.0, 2, 2).is_err());
}
