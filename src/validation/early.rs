//! The part of a study's validation that runs beside its sweep
//! ([`validate_early`]): the evaluators of [`BESIDE_THE_SWEEP`] read the
//! system and the configuration only.

use std::time::Instant;

use rayon::prelude::*;

use super::{baselines, evaluator, judge, measure, study_cases, Case, CaseResult, Context};
use crate::config::Config;
use crate::error::Error;
use crate::system::System;

/// The part of a study's validation that reads neither the sweep nor its
/// runs, evaluated while the sweep runs ([`validate_early`]); its context
/// and results go on to the rest ([`Precomputed::early`]).
pub struct EarlyValidation {
    pub(super) ctx: Context,
    pub(super) cases: Vec<Case>,
    pub(super) done: Vec<Option<CaseResult>>,
    pub(super) wall_time_s: f64,
}

/// The evaluators a study runs beside its sweep ([`validate_early`]): they
/// read the system and the configuration only, neither the sweep, its
/// headline and points, nor any run of it (a test checks their source).
/// Any other evaluator runs after the sweep, as before.
pub const BESIDE_THE_SWEEP: &[&str] = &[
    "ballasted_continuity",
    "contact_stiffness",
    "discrete_harmonics_v0_limit",
    "discrete_pinned_pinned_euler_bernoulli",
    "discrete_pinned_pinned_timoshenko",
    "discrete_reciprocity",
    "discrete_vs_finite_element",
    "fast_vs_direct",
    "free_rail_green_function",
    "green_static_limit",
    "green_transform",
    "mean_force",
    "moving_load_time_domain",
    "residues_vs_quadrature",
    "slab_cut_on",
    "slab_stationary_closed_form",
    "time_step_order",
    "timoshenko_convergence",
    "track_conjugate_symmetry",
    "track_passivity",
    "wheelset_fe_vs_tmm",
    "wheelset_mass",
    "wheelset_mode",
    "winkler_critical_speed",
    "winkler_moving_load",
    "winkler_receptance_closed_form",
    "winkler_static_deflection",
    "zero_roughness",
];

/// True for the error of a case that asked for the sweep before it was
/// given (the helpers of `cases` that read its headline and points fail
/// with it on an empty sweep): a second guard beside [`BESIDE_THE_SWEEP`].
fn needs_the_sweep(e: &Error) -> bool {
    matches!(
        e,
        Error::Numerical(crate::error::NumericalError::CheckFailed {
            what: "validation context",
            ..
        })
    )
}

/// Evaluates, on `system` (of `config`) without a sweep, the cases of a
/// study's validation whose evaluator is one of [`BESIDE_THE_SWEEP`] and
/// declares no small-amplitude run, so that they can run beside the sweep;
/// the others are left to [`validate_precomputed`] (given as
/// [`Precomputed::early`]).
///
/// # Errors
/// [`Error`] if the registry is broken.
pub fn validate_early(
    config: &Config,
    system: System,
    quick: bool,
) -> Result<EarlyValidation, Error> {
    let start = Instant::now();
    let cases = study_cases(quick)?;
    let ctx = Context::with_system(config, system, quick);
    let mut candidates = Vec::new();
    for (i, c) in cases.iter().enumerate() {
        if (evaluator(&c.spec.evaluator)?.runs)(&c.spec).is_empty()
            && BESIDE_THE_SWEEP.contains(&c.spec.evaluator.as_str())
        {
            candidates.push(i);
        }
    }
    let base = baselines().unwrap_or_default();
    let found: Vec<(usize, Option<CaseResult>)> = candidates
        .par_iter()
        .map(|&i| {
            let (measured, skipped) = measure(&ctx, &cases[i]);
            match &measured {
                Err(e) if needs_the_sweep(e) => (i, None),
                _ => (i, Some(judge(&cases[i], measured, skipped, &base))),
            }
        })
        .collect();
    let mut done: Vec<Option<CaseResult>> = cases.iter().map(|_| None).collect();
    for (i, r) in found {
        done[i] = r;
    }
    Ok(EarlyValidation {
        ctx,
        cases,
        done,
        wall_time_s: start.elapsed().as_secs_f64(),
    })
}

#[cfg(test)]
mod tests {
    use super::super::registry;
    use super::*;

    /// The sources of the evaluators.
    const CASE_SOURCES: &[&str] = &[
        include_str!("cases.rs"),
        include_str!("cases/excitation.rs"),
        include_str!("cases/finite_track.rs"),
        include_str!("cases/pattern.rs"),
        include_str!("cases/periodic.rs"),
        include_str!("cases/track.rs"),
        include_str!("cases/wear.rs"),
    ];

    /// The body of `fn name(` in the evaluator sources (braces matched).
    fn body_of(name: &str) -> Option<&'static str> {
        let head = format!("fn {name}(");
        for src in CASE_SOURCES {
            if let Some(at) = src.find(&head) {
                let open = at + src[at..].find('{')?;
                let mut depth = 0usize;
                for (i, ch) in src[open..].char_indices() {
                    match ch {
                        '{' => depth += 1,
                        '}' => {
                            depth -= 1;
                            if depth == 0 {
                                return Some(&src[open..=open + i]);
                            }
                        }
                        _ => {}
                    }
                }
            }
        }
        None
    }

    /// Every evaluator the study runs beside its sweep exists, declares no
    /// small-amplitude run, and its body reads nothing of the sweep: no
    /// sweep, headline, critical point, point of the sweep or run of it, and
    /// it hands the context to no helper that could.
    #[test]
    fn cases_beside_the_sweep_read_nothing_of_it() {
        let specs = registry().unwrap();
        for name in BESIDE_THE_SWEEP {
            let e = evaluator(name).unwrap();
            for s in specs.iter().filter(|s| s.evaluator == *name) {
                assert!((e.runs)(s).is_empty(), "{name} declares runs");
            }
            let body = body_of(e.name).unwrap_or_else(|| panic!("no fn {name} in the sources"));
            for token in [
                "sweep",
                "headline",
                "critical(",
                "point_at(",
                "small",
                "critical_run",
                "(ctx)",
                "(ctx,",
                ", ctx",
            ] {
                assert!(!body.contains(token), "{name} reads `{token}`:\n{body}");
            }
        }
        // the guard notices a case that reads the sweep
        assert!(body_of("paper_asymmetry_above_one")
            .unwrap()
            .contains("sweep"));
    }
}
