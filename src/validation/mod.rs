//! The validation harness: a registry of named cases (`validation/registry.toml`,
//! embedded in the binary), each compared with its expected value under a
//! stated tolerance, in four categories kept apart — verification (closed
//! forms and identities), validation (the published results), cross-validation
//! (the frequency-domain model against the time-domain solver) and regression
//! (our own earlier output, `validation/baselines/regression.json`, changed
//! only by `wheelrail validate --rebaseline`).
//!
//! The evaluators are a table of functions keyed by name
//! ([`EVALUATORS`]); [`registry`] checks the registry against it.
//!
//! Expensive inputs shared by several cases are computed once: the
//! non-linear sweep (or the one the study already has, [`Context::set_sweep`],
//! with the small-amplitude runs and the Fig. 2 run its jobs computed on
//! their solvers, [`validate_precomputed`]), then, in one parallel pass
//! ([`run_cases`]), the small-amplitude runs still missing (one
//! solver per velocity for all its amplitudes), the Fig. 2 run at the
//! critical velocity and every case that reads none of those runs, and last
//! the cases that do. Every job is a pure function of its inputs and the
//! results are gathered in case order, so they do not depend on the number
//! of threads.

mod cases;
pub mod closed_forms;
mod early;
mod registry;

pub use cases::{evaluator, Evaluator, Measured, PeriodicCheck, EVALUATORS};
pub use early::{validate_early, EarlyValidation, BESIDE_THE_SWEEP};
pub use registry::{
    baselines, expand, reference_value, registry, Case, CaseSpec, Category, Comparison, Support,
    BASELINES, REFERENCE_FILES, REGISTRY,
};

/// The periodic-track cross-validations of the configured case (a discrete
/// track) that a validation run has computed: `(velocity m/s, check)`.
pub fn configured_periodic_checks(ctx: &Context) -> Vec<(f64, std::sync::Arc<PeriodicCheck>)> {
    cases::configured_checks(ctx)
}

/// The periodic-track cross-validation of preset `which` (0: slab-discrete,
/// 1: ballasted-discrete) at `v` (m/s), outside a registry run.
///
/// # Errors
/// As the run.
pub fn periodic_check_standalone(which: usize, v: f64) -> Result<PeriodicCheck, Error> {
    cases::periodic_compute(which, v)
}

use std::collections::BTreeMap;
use std::time::Instant;

use rayon::prelude::*;
use serde::Serialize;

use crate::config::{sweep_velocities, Config};
use crate::error::Error;
use crate::frequency::linear_response;
use crate::study::{headline, SweepHeadline, SweepPoint};
use crate::system::System;
use crate::time_domain::{ResolvedRun, RunResult, RunSettings, Solver};

/// Amplitude of the small-amplitude cross-validation runs, m.
pub const SMALL_AMPLITUDE_M: f64 = 0.1e-6;
/// Amplitude of the non-linear scaling check, m (with 0.1 um).
pub const SCALING_AMPLITUDE_M: f64 = 1e-6;
/// Velocity of the non-linear scaling check, m/s.
pub const SCALING_VELOCITY: f64 = 84.0;

/// Shared inputs of the cases and the report's figures.
pub struct Context {
    /// The configuration under test.
    pub config: Config,
    /// Its system.
    pub system: System,
    /// Quick subset.
    pub quick: bool,
    /// Is the configuration the built-in default (regression cases apply)?
    pub is_default: bool,
    /// The non-linear sweep at the configured corrugation (sorted by velocity).
    pub sweep: Vec<SweepPoint>,
    /// Failed velocities of the sweep.
    pub sweep_failures: Vec<(f64, String)>,
    /// Small-amplitude runs by (amplitude in nm, velocity in mm/s): the
    /// time-domain summary with the frequency-domain prediction at the same
    /// amplitude.
    pub small: BTreeMap<(u64, u64), SweepPoint>,
    /// The run at the critical velocity with its history (Fig. 2).
    pub critical_run: Option<RunResult>,
    /// Periodic-track cross-validation runs by (preset index, velocity in mm/s).
    pub periodic: std::sync::Mutex<BTreeMap<(usize, u64), PeriodicCell>>,
}

/// A periodic-track check computed once (the cases of one run share it).
pub type PeriodicCell =
    std::sync::Arc<std::sync::OnceLock<Result<std::sync::Arc<cases::PeriodicCheck>, String>>>;

fn key(amplitude: f64, v: f64) -> (u64, u64) {
    ((amplitude * 1e9).round() as u64, (v * 1e3).round() as u64)
}

impl Context {
    /// The system of `config` and empty caches.
    ///
    /// # Errors
    /// As [`System::new`].
    pub fn new(config: &Config, quick: bool) -> Result<Self, Error> {
        Ok(Self::with_system(
            config,
            System::from_config(config)?,
            quick,
        ))
    }

    /// The context of `config` with its already built `system` (its
    /// memoised contact resonances are reused) and empty caches.
    pub fn with_system(config: &Config, system: System, quick: bool) -> Self {
        Context {
            config: config.clone(),
            system,
            quick,
            is_default: *config == Config::default(),
            sweep: Vec::new(),
            sweep_failures: Vec::new(),
            small: BTreeMap::new(),
            critical_run: None,
            periodic: std::sync::Mutex::new(BTreeMap::new()),
        }
    }

    /// The velocities of the sweep: the `[study]` grid; in quick mode every
    /// 10 m/s plus the 1 m/s grid within 5 m/s of the frequency-domain
    /// critical velocity.
    ///
    /// # Errors
    /// As [`crate::frequency::sweep_peak`].
    pub fn sweep_velocities(&self) -> Result<Vec<f64>, Error> {
        let st = &self.config.study;
        let full = sweep_velocities(
            st.velocity_min_m_per_s,
            st.velocity_max_m_per_s,
            st.velocity_step_m_per_s,
        )?;
        if !self.quick {
            return Ok(full);
        }
        let peak = crate::frequency::sweep_peak(
            &self.system,
            self.config.excitation.wavelength_m,
            st.velocity_min_m_per_s,
            st.velocity_max_m_per_s,
        )?;
        let vc = peak.critical_velocity_m_per_s.round();
        let mut v: Vec<f64> = full
            .iter()
            .copied()
            .filter(|x| {
                ((x - st.velocity_min_m_per_s) / 10.0).fract().abs() < 1e-9 || (x - vc).abs() <= 5.0
            })
            .collect();
        if v.last() != full.last() {
            v.extend(full.last());
        }
        Ok(v)
    }

    /// Uses an already computed sweep (the study's) instead of running one.
    pub fn set_sweep(&mut self, points: Vec<SweepPoint>, failures: Vec<(f64, String)>) {
        self.sweep = points;
        self.sweep_failures = failures;
    }

    /// Runs the sweep, unless one was given ([`Context::set_sweep`]).
    ///
    /// # Errors
    /// [`Error`] if the sweep velocities cannot be formed; failed velocities
    /// are kept and make their cases fail.
    pub fn prepare_sweep(&mut self) -> Result<(), Error> {
        if !self.sweep.is_empty() {
            return Ok(());
        }
        let base = RunSettings::from_config(&self.config);
        let vs = self.sweep_velocities()?;
        let res = crate::study::run_sweep(&self.system, &base, &vs, |_, _| {});
        for (v, r) in vs.iter().zip(res) {
            match r {
                Ok(p) => self.sweep.push(p),
                Err(e) => self.sweep_failures.push((*v, e.to_string())),
            }
        }
        Ok(())
    }

    /// A small-amplitude run, if it was prepared.
    pub fn small_run(&self, amplitude: f64, v: f64) -> Option<&SweepPoint> {
        self.small.get(&key(amplitude, v))
    }

    /// Headline numbers of the sweep.
    pub fn headline(&self) -> Option<SweepHeadline> {
        headline(&self.sweep.iter().collect::<Vec<_>>())
    }

    /// The runs of one velocity the cases need: the small-amplitude ones the
    /// evaluators ask for, and at the critical velocity of the sweep the run
    /// at the configured corrugation with its history (Fig. 2).
    fn run_groups(&self, cases: &[Case]) -> Result<Vec<RunGroup>, Error> {
        let mut wanted: Vec<(f64, f64)> = Vec::new();
        let support = Support::of(&self.system);
        for c in cases
            .iter()
            .filter(|c| c.spec.applies_to.is_none_or(|a| a == support))
        {
            wanted.extend((evaluator(&c.spec.evaluator)?.runs)(&c.spec));
        }
        wanted.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
        wanted.dedup();
        // the runs given with the sweep are not run again
        wanted.retain(|&(a, v)| !self.small.contains_key(&key(a, v)));
        fn group_of(groups: &mut Vec<RunGroup>, v: f64) -> &mut RunGroup {
            let i = match groups.iter().position(|g| g.velocity == v) {
                Some(i) => i,
                None => {
                    groups.push(RunGroup {
                        velocity: v,
                        small: Vec::new(),
                        fig2: false,
                    });
                    groups.len() - 1
                }
            };
            &mut groups[i]
        }
        let mut groups: Vec<RunGroup> = Vec::new();
        for &(a, v) in &wanted {
            group_of(&mut groups, v).small.push(a);
        }
        if let Some(h) = self.headline() {
            let given = self
                .critical_run
                .as_ref()
                .is_some_and(|r| r.summary.velocity_m_per_s == h.critical_velocity_m_per_s);
            if !given {
                group_of(&mut groups, h.critical_velocity_m_per_s).fig2 = true;
            }
        }
        groups.sort_by(|a, b| a.velocity.total_cmp(&b.velocity));
        Ok(groups)
    }
}

/// The runs at one velocity, sharing one solver (its kernels and plan do
/// not depend on the amplitude).
struct RunGroup {
    /// Velocity, m/s.
    velocity: f64,
    /// Amplitudes of the small-amplitude runs, m.
    small: Vec<f64>,
    /// Also the run at the configured corrugation, with its history (Fig. 2).
    fig2: bool,
}

/// What a run group produced: the small-amplitude runs that finished and
/// the Fig. 2 run if it finished.
struct GroupRuns {
    small: Vec<((u64, u64), SweepPoint)>,
    fig2: Option<RunResult>,
}

impl RunGroup {
    /// Runs the group. Each run is what [`crate::study::run_point`] computes
    /// for its amplitude; a failed run is left out (its cases then fail).
    fn run(&self, system: &System, base: &RunSettings) -> GroupRuns {
        let mut solver: Option<(ResolvedRun, Solver)> = None;
        let mut one = |a: f64| -> Result<RunResult, Error> {
            let mut s = base.clone();
            s.velocity = self.velocity;
            s.amplitude = a;
            let resolved = s.resolve(system)?;
            let reuse = solver
                .as_ref()
                .is_some_and(|(r, _)| ResolvedRun { amplitude: a, ..*r } == resolved);
            let (_, sv) = match solver.take() {
                Some(built) if reuse => solver.insert(built),
                _ => solver.insert((resolved, Solver::new(system, resolved)?)),
            };
            sv.run(a)
        };
        let mut out = GroupRuns {
            small: Vec::new(),
            fig2: None,
        };
        for &a in &self.small {
            let point = one(a).and_then(|r| {
                Ok(SweepPoint {
                    linear: linear_response(system, self.velocity, a, base.wavelength)?,
                    summary: r.summary,
                })
            });
            if let Ok(p) = point {
                out.small.push((key(a, self.velocity), p));
            }
        }
        if self.fig2 {
            out.fig2 = one(base.amplitude).ok();
        }
        out
    }
}

/// The outcome of one case.
#[derive(Debug, Clone, Serialize)]
pub struct CaseResult {
    /// Name.
    pub name: String,
    /// Category.
    pub category: Category,
    /// Labels.
    pub labels: Vec<String>,
    /// Quantity.
    pub quantity: String,
    /// Unit.
    pub unit: String,
    /// Expected value (NaN if it could not be formed).
    pub expected: f64,
    /// Computed value (NaN if the computation failed).
    pub got: f64,
    /// Comparison.
    pub comparison: Comparison,
    /// Relative tolerance.
    pub rel_tol: Option<f64>,
    /// Absolute tolerance.
    pub abs_tol: Option<f64>,
    /// The tolerance actually applied (absolute, in the unit).
    pub tolerance: f64,
    /// `|got - expected| / |expected|` (or the absolute difference when expected is 0).
    pub distance: f64,
    /// Passed?
    pub pass: bool,
    /// Skipped (not applicable to this configuration)?
    pub skipped: bool,
    /// Source of the expected value.
    pub source: String,
    /// Reason for the tolerance.
    pub reason: String,
    /// Extra information from the evaluator, or the error.
    pub detail: String,
}

/// Compares `got` with `expected`.
pub fn compare(
    got: f64,
    expected: f64,
    cmp: Comparison,
    rel_tol: Option<f64>,
    abs_tol: Option<f64>,
) -> (bool, f64) {
    let tol = abs_tol
        .unwrap_or(0.0)
        .max(rel_tol.unwrap_or(0.0) * expected.abs());
    if !(got.is_finite() && expected.is_finite() && tol.is_finite()) {
        return (false, tol);
    }
    let pass = match cmp {
        Comparison::Equal => (got - expected).abs() <= tol,
        Comparison::AtLeast => got >= expected - tol,
        Comparison::AtMost => got <= expected + tol,
    };
    (pass, tol)
}

/// Runs the cases: the sweep unless given, then in one parallel pass the
/// runs at each velocity ([`Context::small_run`] and the Fig. 2 run) and every
/// case whose evaluator reads no small-amplitude run, then the cases that
/// do. The results are in the order of `cases`.
///
/// # Errors
/// [`Error`] if the sweep velocities cannot be formed or a case names an
/// unknown evaluator; failures of individual runs are kept and make their
/// cases fail.
pub fn run_cases(ctx: &mut Context, cases: &[Case]) -> Result<Vec<CaseResult>, Error> {
    run_cases_with(ctx, cases, cases.iter().map(|_| None).collect())
}

/// [`run_cases`] with the results of the cases `done` already holds (by
/// index into `cases`, [`validate_early`]) kept, not evaluated again.
fn run_cases_with(
    ctx: &mut Context,
    cases: &[Case],
    done: Vec<Option<CaseResult>>,
) -> Result<Vec<CaseResult>, Error> {
    ctx.prepare_sweep()?;
    let groups = ctx.run_groups(cases)?;
    let mut later = Vec::new();
    let mut now = Vec::new();
    for (i, c) in cases.iter().enumerate() {
        let reads_runs = !(evaluator(&c.spec.evaluator)?.runs)(&c.spec).is_empty();
        if done.get(i).is_some_and(Option::is_some) {
            continue;
        }
        if reads_runs {
            later.push(i);
        } else {
            now.push(i);
        }
    }
    let finished = |mut results: Vec<(usize, CaseResult)>| -> Vec<CaseResult> {
        results.extend(
            done.into_iter()
                .enumerate()
                .filter_map(|(i, r)| r.map(|r| (i, r))),
        );
        results.sort_by_key(|(i, _)| *i);
        results.into_iter().map(|(_, r)| r).collect()
    };
    let base = baselines().unwrap_or_default();
    if groups.is_empty() {
        // every run the cases read is given (a study's sweep computed them):
        // one parallel pass over the cases left, no barrier between the kinds
        let shared: &Context = ctx;
        let mut left = now;
        left.extend(later);
        let results: Vec<(usize, CaseResult)> = left
            .par_iter()
            .map(|&i| (i, evaluate_case(shared, &cases[i], &base)))
            .collect();
        return Ok(finished(results));
    }
    let settings = RunSettings::from_config(&ctx.config);
    let shared: &Context = ctx;
    let (runs, mut results): (Vec<GroupRuns>, Vec<(usize, CaseResult)>) = rayon::join(
        || {
            groups
                .par_iter()
                .map(|g| g.run(&shared.system, &settings))
                .collect()
        },
        || {
            now.par_iter()
                .map(|&i| (i, evaluate_case(shared, &cases[i], &base)))
                .collect()
        },
    );
    for r in runs {
        ctx.small.extend(r.small);
        if r.fig2.is_some() {
            ctx.critical_run = r.fig2;
        }
    }
    let shared: &Context = ctx;
    results.par_extend(
        later
            .par_iter()
            .map(|&i| (i, evaluate_case(shared, &cases[i], &base))),
    );
    Ok(finished(results))
}

/// Evaluates one case and compares it with its expected value.
fn evaluate_case(ctx: &Context, c: &Case, base: &BTreeMap<String, f64>) -> CaseResult {
    let (measured, skipped) = measure(ctx, c);
    judge(c, measured, skipped, base)
}

/// The measurement of one case (an error if skipped), and whether it is
/// skipped (not applicable to this configuration).
fn measure(ctx: &Context, c: &Case) -> (Result<Measured, Error>, bool) {
    let s = &c.spec;
    let support = Support::of(&ctx.system);
    let off_support = s.applies_to.filter(|a| *a != support);
    let skipped = (s.category == Category::Regression && !ctx.is_default) || off_support.is_some();
    let measured = if let Some(a) = off_support {
        Err(Error::Config(format!(
            "skipped: the case applies to a {} track, the configured track is {}",
            a.as_str(),
            support.as_str()
        )))
    } else if skipped {
        Err(Error::Config(
            "skipped: regression baselines apply to the built-in default configuration only".into(),
        ))
    } else {
        evaluator(&s.evaluator).and_then(|e| (e.eval)(ctx, s))
    };
    (measured, skipped)
}

/// The result of case `c` from its measurement: compared with its expected
/// value (given, a reference value, a baseline of `base`, or computed).
fn judge(
    c: &Case,
    measured: Result<Measured, Error>,
    skipped: bool,
    base: &BTreeMap<String, f64>,
) -> CaseResult {
    let s = &c.spec;
    let (got, computed_expected, detail) = match measured {
        Ok(m) => (m.got, m.expected, m.detail),
        Err(e) => (f64::NAN, None, e.to_string()),
    };
    let expected = if let Some(x) = s.expected {
        x
    } else if let Some(r) = &s.expected_ref {
        reference_value(r).unwrap_or(f64::NAN)
    } else if s.expected_baseline {
        base.get(&c.name).copied().unwrap_or(f64::NAN)
    } else {
        computed_expected.unwrap_or(f64::NAN)
    };
    let (pass, tolerance) = compare(got, expected, s.comparison, s.rel_tol, s.abs_tol);
    let distance = if expected != 0.0 {
        (got - expected).abs() / expected.abs()
    } else {
        (got - expected).abs()
    };
    CaseResult {
        name: c.name.clone(),
        category: s.category,
        labels: s.labels.clone(),
        quantity: s.quantity.clone(),
        unit: s.unit.clone(),
        expected,
        got,
        comparison: s.comparison,
        rel_tol: s.rel_tol,
        abs_tol: s.abs_tol,
        tolerance,
        distance,
        pass: pass || skipped,
        skipped,
        source: s.source.clone(),
        reason: s.reason.clone(),
        detail,
    }
}

/// A finished validation run.
#[derive(Debug, Clone, Serialize)]
pub struct Validation {
    /// Every case.
    pub cases: Vec<CaseResult>,
    /// Quick subset?
    pub quick: bool,
    /// Number passed (skipped included).
    pub passed: usize,
    /// Number failed.
    pub failed: usize,
    /// Wall time, s.
    pub wall_time_s: f64,
}

/// Label of the registry cases that check the model family on fixed
/// presets rather than the configured case: `wheelrail validate` runs them,
/// the study's validation does not.
pub const LIBRARY_LABEL: &str = "library";

/// An already computed sweep: the finished points and the failed velocities
/// with their errors.
pub type PrecomputedSweep = (Vec<SweepPoint>, Vec<(f64, String)>);

/// What a study brings to its validation: the sweep, the small-amplitude
/// runs its jobs computed on their solvers ([`study_small_runs`]), the run
/// with the largest `Q_max` with its history, and its system.
pub struct Precomputed {
    /// The sweep.
    pub sweep: PrecomputedSweep,
    /// `(amplitude m, velocity m/s, point)` of small-amplitude runs, each
    /// what the validation would compute for it.
    pub small: Vec<(f64, f64, SweepPoint)>,
    /// A run at the configured corrugation with its history; used for
    /// Fig. 2 if it is at the sweep's critical velocity.
    pub largest: Option<RunResult>,
    /// The system of the configuration, if already built.
    pub system: Option<System>,
    /// The cases evaluated beside the sweep ([`validate_early`], with the
    /// same `quick`); its system is used, `system` is then ignored.
    pub early: Option<EarlyValidation>,
}

/// The cases the validation of a study runs: every case (or the quick
/// subset) but those of the model family labelled [`LIBRARY_LABEL`].
fn study_cases(quick: bool) -> Result<Vec<Case>, Error> {
    Ok(expand(&registry()?, quick)
        .into_iter()
        .filter(|c| !c.spec.labels.iter().any(|l| l == LIBRARY_LABEL))
        .collect())
}

/// The small-amplitude runs `(amplitude m, velocity m/s)` the validation of
/// a study on `system` asks for (the full set, not the quick one), so that
/// the study's sweep can compute them at its points.
///
/// # Errors
/// [`Error`] if the registry is broken.
pub fn study_small_runs(system: &System) -> Result<Vec<(f64, f64)>, Error> {
    let support = Support::of(system);
    let mut wanted = Vec::new();
    for c in study_cases(false)?
        .iter()
        .filter(|c| c.spec.applies_to.is_none_or(|a| a == support))
    {
        wanted.extend((evaluator(&c.spec.evaluator)?.runs)(&c.spec));
    }
    wanted.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    wanted.dedup();
    Ok(wanted)
}

/// Runs the registry (all cases, or the quick subset) on a configuration;
/// `sweep` may supply an already computed sweep.
///
/// # Errors
/// [`Error`] if the registry is broken or the configuration invalid.
pub fn validate(
    config: &Config,
    quick: bool,
    sweep: Option<PrecomputedSweep>,
) -> Result<(Validation, Context), Error> {
    match sweep {
        Some(sweep) => validate_precomputed(
            config,
            quick,
            Precomputed {
                sweep,
                small: Vec::new(),
                largest: None,
                system: None,
                early: None,
            },
        ),
        None => {
            let start = Instant::now();
            let cases = expand(&registry()?, quick);
            let ctx = Context::new(config, quick)?;
            finish(start, ctx, &cases, quick)
        }
    }
}

/// The validation of a study: its case (the checks of the model family
/// labelled [`LIBRARY_LABEL`], fixed presets independent of the
/// configuration, run in `wheelrail validate` only) on what the study has
/// computed; only the runs it lacks are run.
///
/// # Errors
/// [`Error`] if the registry is broken or the configuration invalid.
pub fn validate_precomputed(
    config: &Config,
    quick: bool,
    pre: Precomputed,
) -> Result<(Validation, Context), Error> {
    let start = Instant::now();
    let (mut ctx, cases, done, early_s) = match (pre.early, pre.system) {
        (Some(e), _) => (e.ctx, e.cases, e.done, e.wall_time_s),
        (None, system) => {
            let cases = study_cases(quick)?;
            let ctx = match system {
                Some(system) => Context::with_system(config, system, quick),
                None => Context::new(config, quick)?,
            };
            let done = cases.iter().map(|_| None).collect();
            (ctx, cases, done, 0.0)
        }
    };
    let (p, f) = pre.sweep;
    ctx.set_sweep(p, f);
    ctx.small
        .extend(pre.small.into_iter().map(|(a, v, p)| (key(a, v), p)));
    // Fig. 2 is the run at the sweep's critical velocity
    let critical = ctx.headline().map(|h| h.critical_velocity_m_per_s);
    ctx.critical_run = pre
        .largest
        .filter(|r| Some(r.summary.velocity_m_per_s) == critical);
    finish_with(start, ctx, &cases, quick, done, early_s)
}

/// Runs `cases` on `ctx` and counts the results.
fn finish(
    start: Instant,
    ctx: Context,
    cases: &[Case],
    quick: bool,
) -> Result<(Validation, Context), Error> {
    finish_with(
        start,
        ctx,
        cases,
        quick,
        cases.iter().map(|_| None).collect(),
        0.0,
    )
}

/// [`finish`] with the results `done` already holds kept (computed in
/// `early_s` seconds of wall time beside the sweep, counted in the total).
fn finish_with(
    start: Instant,
    mut ctx: Context,
    cases: &[Case],
    quick: bool,
    done: Vec<Option<CaseResult>>,
    early_s: f64,
) -> Result<(Validation, Context), Error> {
    let results = run_cases_with(&mut ctx, cases, done)?;
    let failed = results.iter().filter(|r| !r.pass).count();
    Ok((
        Validation {
            passed: results.len() - failed,
            failed,
            cases: results,
            quick,
            wall_time_s: early_s + start.elapsed().as_secs_f64(),
        },
        ctx,
    ))
}

/// The regression values of a validation run, for `--rebaseline`.
pub fn rebaseline_values(v: &Validation) -> BTreeMap<String, f64> {
    v.cases
        .iter()
        .filter(|c| c.category == Category::Regression && c.got.is_finite())
        .map(|c| (c.name.clone(), c.got))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::registry::registry_from;
    use super::*;

    #[test]
    fn comparisons_and_non_finite_values() {
        assert!(compare(1.0, 1.0, Comparison::Equal, Some(1e-9), None).0);
        assert!(!compare(1.1, 1.0, Comparison::Equal, Some(1e-2), None).0);
        assert!(compare(0.9995, 1.0, Comparison::AtLeast, None, Some(1e-3)).0);
        assert!(!compare(0.99, 1.0, Comparison::AtLeast, None, Some(1e-3)).0);
        assert!(compare(-1.0, 0.0, Comparison::AtMost, None, Some(0.0)).0);
        assert!(!compare(f64::NAN, 1.0, Comparison::Equal, Some(1.0), None).0);
        assert!(!compare(1.0, f64::INFINITY, Comparison::AtMost, Some(1.0), None).0);
        assert!(!compare(f64::INFINITY, 1.0, Comparison::AtLeast, None, Some(1.0)).0);
    }

    /// The registry text without the case `name`.
    fn without_case(name: &str) -> String {
        REGISTRY
            .split("[[case]]")
            .filter(|block| !block.contains(&format!("name = \"{name}\"\n")))
            .collect::<Vec<_>>()
            .join("[[case]]")
    }

    #[test]
    fn the_registry_matches_the_evaluator_table() {
        let specs = registry_from(REGISTRY, EVALUATORS).unwrap();
        for e in EVALUATORS {
            assert!(specs.iter().any(|c| c.evaluator == e.name), "{}", e.name);
        }
        for c in &specs {
            assert!(evaluator(&c.evaluator).is_ok(), "{}", c.name);
        }
    }

    #[test]
    fn a_case_with_an_unknown_evaluator_is_refused() {
        let text = REGISTRY.replace(
            "evaluator = \"wheelset_mass\"",
            "evaluator = \"wheelset_weight\"",
        );
        assert_ne!(text, REGISTRY);
        let e = registry_from(&text, EVALUATORS).unwrap_err().to_string();
        assert_eq!(
            e,
            "validation/registry.toml: case wheelset_mass: unknown evaluator wheelset_weight \
             (not in the table of src/validation/cases.rs)"
        );
    }

    #[test]
    fn an_evaluator_without_a_case_is_refused() {
        // wheelset_mass is the only case of its evaluator
        let text = without_case("wheelset_mass");
        assert_eq!(
            text.matches("[[case]]").count() + 1,
            REGISTRY.matches("[[case]]").count()
        );
        let e = registry_from(&text, EVALUATORS).unwrap_err().to_string();
        assert_eq!(
            e,
            "validation/registry.toml: no case uses the evaluator wheelset_mass of \
             src/validation/cases.rs"
        );
        // a shared evaluator keeps its other case: dropping one of the two
        // slab_cut_on cases is fine
        assert!(registry_from(&without_case("slab_cut_on_low"), EVALUATORS).is_ok());
    }

    #[test]
    fn an_evaluator_twice_in_the_table_is_refused() {
        let mut table: Vec<Evaluator> = EVALUATORS
            .iter()
            .map(|e| Evaluator {
                name: e.name,
                runs: e.runs,
                eval: e.eval,
            })
            .collect();
        table.push(Evaluator {
            name: "wheelset_mass",
            runs: EVALUATORS[0].runs,
            eval: EVALUATORS[0].eval,
        });
        let e = registry_from(REGISTRY, &table).unwrap_err().to_string();
        assert!(
            e.contains("evaluator wheelset_mass is in the table twice"),
            "{e}"
        );
    }

    #[test]
    fn references_resolve() {
        assert_eq!(
            reference_value("paper_mazilu_2014.toml:results.critical_velocity_m_per_s").unwrap(),
            84.0
        );
        assert_eq!(
            reference_value("closed_forms.toml:winkler_beam.static.deflection_m[1]").unwrap(),
            3.433739e-4
        );
        assert!(reference_value("closed_forms.toml:nope").is_err());
        assert!(reference_value("missing.toml:a").is_err());
    }
}
