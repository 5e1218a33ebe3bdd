//! The independent check of the time domain on the periodic track
//! (docs/verification.md §11): a long finite-element track marched by
//! Newmark's rule against the moving-contact kernels, in the middle of the
//! track, on preset slab-discrete: a moving constant load, and the full
//! non-linear run at one velocity.

use num_complex::Complex64;

use super::super::{CaseSpec, Context};
use super::{arg, m_detail, Measured, TWO_PI};
use crate::config::Config;
use crate::error::Error;
use crate::excitation::HarmonicCorrugation;
use crate::system::System;
use crate::time_domain::finite_track::{finite_track_run, FiniteTrackSettings};
use crate::time_domain::{RunSettings, Solver};
use crate::track::fe_march::FiniteElementMarch;
use crate::track::finite_element::FiniteElementTrack;
use crate::track::DiscreteTrack;

/// The preset of the check.
const PRESET: &str = "slab-discrete";
/// Supports on each side of the middle one: the rail is 2 x 40 + 1 bays.
const HALF_BAYS: usize = 40;
/// Hermite elements per bay (even: a node at mid-span); the mesh error of
/// the stationary receptance is below 1e-4 at 12 per bay up to 2.5 kHz
/// (case discrete_vs_finite_element) and bending waves below 3 kHz are
/// longer than 8 elements of 8 cm.
const ELEMENTS_PER_BAY: usize = 8;
/// Bays between the rail's left end and the start of the contact.
const START_MARGIN_BAYS: f64 = 6.0;
/// Bays marched before the compared window (the start transient of the
/// wheelset and of the rail decays over them).
const LEAD_BAYS: f64 = 30.0;
/// Length over which the roughness is switched on, m.
const RAMP_M: f64 = 2.0;
/// Newmark steps per step of the periodic run (the period error of
/// Newmark's rule is `(w dt)^2 / 12`, 1e-4 at the contact resonance).
const STEP_DIVISOR: usize = 2;
/// Sideband harmonics compared for the moving constant load.
const LOAD_HARMONICS: usize = 3;

fn preset_track() -> Result<(Config, FiniteElementTrack), Error> {
    let cfg = Config::preset(PRESET)?;
    let params = cfg.track.discrete_physics()?;
    let fe = FiniteElementTrack::new(&params, HALF_BAYS, ELEMENTS_PER_BAY)?;
    Ok((cfg, fe))
}

/// The moving constant load `Q0` on the finite-element track against the
/// steady state of the periodic solution `Q0 sum_p alpha_p(0, V) e^{i p
/// Omega_L t}`: the largest difference of the rail deflection under the
/// load over one bay in the middle of the track, relative to its mean.
pub(super) fn finite_element_moving_load(
    _ctx: &Context,
    spec: &CaseSpec,
) -> Result<Measured, Error> {
    let v = arg(spec, "velocity")?;
    let (cfg, fe) = preset_track()?;
    let params = cfg.track.discrete_physics()?;
    let l = params.spacing_m;
    let q0 = System::from_config(&cfg)?.contact().static_load();
    let alpha = DiscreteTrack::new(&params)?.receptance_harmonics(0.0, v, LOAD_HARMONICS)?;
    let dt = l / v / 400.0;
    let mut march = FiniteElementMarch::new(&fe, dt)?;
    let x0 = -(HALF_BAYS as f64 - START_MARGIN_BAYS) * l;
    march.start_static(x0, q0)?;
    // to support 0 (the middle), then one bay
    let lead = (-x0 / (v * dt)).round() as usize;
    let per_bay = (l / (v * dt)).round() as usize;
    let (mut worst, mut mean) = (0.0f64, 0.0);
    for n in 1..=(lead + per_bay) {
        let x = x0 + v * dt * n as f64;
        march.predict(x)?;
        march.commit(q0);
        if n > lead {
            let z = march.deflection(x)?;
            let m = LOAD_HARMONICS as i64;
            let z_p: f64 = (-m..=m)
                .map(|p| {
                    (q0 * alpha[(p + m) as usize]
                        * Complex64::from_polar(1.0, TWO_PI * p as f64 * x / l))
                    .re
                })
                .sum();
            worst = worst.max((z - z_p).abs());
            mean += z_p / per_bay as f64;
        }
    }
    m_detail(
        worst / mean.abs(),
        format!(
            "mean deflection {mean:.6e} m; alpha_1 / alpha_0 = {:.3e}; {} DOF, dt = {dt:.3e} s",
            (alpha[LOAD_HARMONICS + 1] / alpha[LOAD_HARMONICS]).norm(),
            fe.dofs()
        ),
    )
}

/// The full non-linear run (the preset's corrugation) on the
/// finite-element track against the periodic Green's-function run: the
/// largest difference of the contact force over one common period of
/// corrugation and support passing in the middle of the track, relative to
/// the periodic run's peak-to-peak force.
pub(super) fn finite_element_nonlinear(_ctx: &Context, spec: &CaseSpec) -> Result<Measured, Error> {
    let v = arg(spec, "velocity")?;
    let (cfg, fe) = preset_track()?;
    let system = System::from_config(&cfg)?;
    let l = cfg.track.support_spacing_m;
    let mut settings = RunSettings::from_config(&cfg);
    settings.velocity = v;
    let resolved = settings.resolve(&system)?;
    let periodic = Solver::new(&system, resolved)?.run(settings.amplitude)?;
    let repeat = resolved.repeat_hz.ok_or_else(|| {
        Error::Config("the periodic run of the check has no common period".into())
    })?;
    let period_m = v / repeat;
    let q = &periodic.history.q;
    let dtp = resolved.dt;
    let x_last = v * dtp * (q.len() - 1) as f64;
    // the periodic force at x, from its last common period
    let q_periodic = |x: f64| {
        let shift = ((x_last - x) / period_m).floor();
        let s = (x + shift * period_m) / (v * dtp);
        let i = (s.floor() as usize).min(q.len() - 2);
        let f = s - i as f64;
        q[i] * (1.0 - f) + q[i + 1] * f
    };
    let dt = dtp / STEP_DIVISOR as f64;
    let x0 = -(HALF_BAYS as f64 - START_MARGIN_BAYS) * l;
    let window_start = x0 + LEAD_BAYS * l;
    let steps = ((LEAD_BAYS * l + period_m) / (v * dt)).ceil() as usize + 1;
    let corrugation = HarmonicCorrugation::new(settings.amplitude, settings.wavelength)?;
    let run = finite_track_run(
        &system,
        &fe,
        &corrugation,
        &FiniteTrackSettings {
            velocity: v,
            dt,
            start_m: x0,
            steps,
            ramp_m: RAMP_M,
        },
    )?;
    let (mut worst, mut prev_worst) = (0.0f64, 0.0f64);
    let (mut hi, mut lo) = (f64::NEG_INFINITY, f64::INFINITY);
    let (mut hi_fe, mut lo_fe) = (f64::NEG_INFINITY, f64::INFINITY);
    let per_period = (period_m / (v * dt)).round() as usize;
    for (n, (&x, &qf)) in run.x_m.iter().zip(&run.q).enumerate() {
        if x < window_start {
            continue;
        }
        let qp = q_periodic(x);
        worst = worst.max((qf - qp).abs());
        // the FE run against itself one common period earlier: its own
        // transient residue
        if n >= per_period {
            prev_worst = prev_worst.max((qf - run.q[n - per_period]).abs());
        }
        hi = hi.max(qp);
        lo = lo.min(qp);
        hi_fe = hi_fe.max(qf);
        lo_fe = lo_fe.min(qf);
    }
    let range = hi - lo;
    m_detail(
        worst / range,
        format!(
            "Q over {:.2} m from x = {window_start:.2} m: periodic {:.1}..{:.1} N, finite element {:.1}..{:.1} N; FE change over the previous common period {:.2e} of the range; {} DOF, {} Newmark steps of {dt:.3e} s",
            period_m,
            lo,
            hi,
            lo_fe,
            hi_fe,
            prev_worst / range,
            fe.dofs(),
            steps
        ),
    )
}
