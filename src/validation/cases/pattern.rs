//! The evaluators of the patterns along the bay (docs/model.md §13,
//! [`crate::wear::PatternModel`]): on the ballasted discrete preset the
//! fastest-growing pattern sits at the pinned-pinned frequency, and at
//! 40 m/s at Nielsen's (2003) wavelengths.

use super::super::{CaseSpec, Context};
use super::{arg, m_detail, Measured};
use crate::config::Config;
use crate::error::{Error, NumericalError};
use crate::system::System;
use crate::time_domain::settings::resolve_harmonics;
use crate::wear::{GrowthModel, PatternGrowth, PatternModel};

/// Sidebands each side of a pattern family: the fastest pattern's rate and
/// wavelength on ballasted-discrete at 40..100 m/s agree with `P = 6` and
/// 9 within 4.1 % and 0.5 mm (examples/bloch_growth.rs).
const PATTERN_SIDEBANDS: usize = 4;
/// Base wavelengths of the families scanned, 20..200 mm, m.
const FAMILY_RANGE: (f64, f64) = (0.02, 0.2);
/// Step of the families' base wavelengths, m.
const FAMILY_STEP: f64 = 0.002;

/// The fastest-growing pattern over the families of 20..200 mm whose
/// dominant wavelength lies in that range, on the ballasted discrete
/// preset (the configuration's `[wear]`) at `v` (m/s), and `f_pp` (Hz).
fn fastest_pattern(ctx: &Context, v: f64) -> Result<(PatternGrowth, f64), Error> {
    let mut cfg = Config::preset("ballasted-discrete")?;
    cfg.wear = ctx.config.wear.clone();
    let system = System::from_config(&cfg)?;
    let model = GrowthModel::new(&system, cfg.wear.law(&cfg.contact)?);
    let pt = system
        .track()
        .periodic()
        .ok_or_else(|| NumericalError::CheckFailed {
            what: "discrete preset",
            detail: "ballasted-discrete is not a discrete track".into(),
        })?;
    let (m, _) = resolve_harmonics(pt, v, None, cfg.solver.track_harmonics_tolerance)?;
    let patterns = PatternModel::new(&model, v, PATTERN_SIDEBANDS, m)?;
    let n = ((FAMILY_RANGE.1 - FAMILY_RANGE.0) / FAMILY_STEP).round() as usize;
    let mut best: Option<PatternGrowth> = None;
    for i in 0..=n {
        let lambda = FAMILY_RANGE.0 + FAMILY_STEP * i as f64;
        if let Some(g) = patterns.fastest(lambda)? {
            let inside = (FAMILY_RANGE.0..=FAMILY_RANGE.1).contains(&g.dominant_wavelength_m);
            if inside
                && best
                    .as_ref()
                    .is_none_or(|b| g.growth_rate_per_passage > b.growth_rate_per_passage)
            {
                best = Some(g);
            }
        }
    }
    let best = best
        .filter(|b| b.growth_rate_per_passage > 0.0)
        .ok_or_else(|| NumericalError::CheckFailed {
            what: "fastest-growing pattern",
            detail: format!("no pattern grows at {v} m/s"),
        })?;
    Ok((best, pt.pinned_pinned_frequency_hz()))
}

/// The largest `|f / f_pp - 1|` of the fastest-growing pattern's dominant
/// frequency `V / lambda` over 40, 70 and 100 m/s on ballasted-discrete.
pub(super) fn wear_pattern_pinned_pinned(
    ctx: &Context,
    _spec: &CaseSpec,
) -> Result<Measured, Error> {
    let mut worst: f64 = 0.0;
    let mut parts = Vec::new();
    let mut f_pp = 0.0;
    for v in [40.0, 70.0, 100.0] {
        let (b, fpp) = fastest_pattern(ctx, v)?;
        f_pp = fpp;
        let f = v / b.dominant_wavelength_m;
        worst = worst.max((f / fpp - 1.0).abs());
        parts.push(format!(
            "{v} m/s: {:.1} mm, {f:.0} Hz, {:.2e}/passage ({:.0} % of the pattern; fastest single wavelength {:.2e})",
            b.dominant_wavelength_m * 1e3,
            b.growth_rate_per_passage,
            b.dominant_share * 1e2,
            b.uniform_rate_per_passage
        ));
    }
    m_detail(
        worst,
        format!(
            "ballasted-discrete, f_pp = {f_pp:.0} Hz: {}",
            parts.join("; ")
        ),
    )
}

/// The dominant wavelength (m) of the fastest-growing pattern on
/// ballasted-discrete at the case's velocity, to compare with Nielsen
/// (2003).
pub(super) fn wear_pattern_wavelength(ctx: &Context, spec: &CaseSpec) -> Result<Measured, Error> {
    let v = arg(spec, "velocity")?;
    let (b, f_pp) = fastest_pattern(ctx, v)?;
    m_detail(
        b.dominant_wavelength_m,
        format!(
            "ballasted-discrete at {v} m/s: fastest-growing pattern at {:.1} mm ({:.0} Hz; f_pp = {f_pp:.0} Hz), {:.2e}/passage",
            b.dominant_wavelength_m * 1e3,
            v / b.dominant_wavelength_m,
            b.growth_rate_per_passage
        ),
    )
}
