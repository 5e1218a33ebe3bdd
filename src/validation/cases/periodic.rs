//! The evaluators of the time domain on the periodic track
//! (docs/model.md §11.4, §11.5): the corrugation response of the
//! non-linear march at a small amplitude (the run at `a` less the smooth
//! run, same settings) against the frequency domain with sidebands about
//! the parametric state, fundamental and the first two sidebands, on the
//! discrete presets.

use std::sync::Arc;

use num_complex::Complex64;

use super::super::{CaseSpec, Context, SMALL_AMPLITUDE_M};
use super::{arg, m_detail, Measured, TWO_PI};
use crate::analysis::phasor_at;
use crate::config::Config;
use crate::error::Error;
use crate::frequency::sidebands::parametric_harmonic_balance;
use crate::system::System;
use crate::time_domain::{ParametricState, RunSettings, Solver};

/// The discrete presets of the cross-validation.
pub(crate) const PRESETS: [&str; 2] = ["slab-discrete", "ballasted-discrete"];

/// One small-amplitude run on a discrete preset, reduced to what the cases
/// compare: `D_p` (N) of the time domain and of the frequency domain,
/// `p = -2..2` (index `p + 2`).
#[derive(Debug, Clone)]
pub struct PeriodicCheck {
    /// Time-domain corrugation response phasors, N.
    pub td: [Complex64; 5],
    /// Frequency-domain phasors with sidebands, N.
    pub fd: [Complex64; 5],
    /// Parametric force extrema of the smooth-rail march, N.
    pub parametric: (f64, f64),
    /// Harmonics kept.
    pub harmonics: usize,
    /// Phasors of the parametric force `Q - Q0` at `Omega_L` and
    /// `2 Omega_L`: the smooth-rail march, N.
    pub parametric_td: [Complex64; 2],
    /// The same by harmonic balance (`2 D_1`, `2 D_2`), N.
    pub parametric_hb: [Complex64; 2],
}

/// Force harmonics of the harmonic balance per rail harmonic kept (the
/// balance keeps the force harmonics up to this multiple of `M`, at least
/// [`BALANCE_MIN_HARMONICS`]: the march's force has them all).
const BALANCE_PER_HARMONIC: usize = 3;
/// Fewest force harmonics of the harmonic balance.
const BALANCE_MIN_HARMONICS: usize = 8;

/// The index of the configured case in the context's cache (after the
/// presets).
const CONFIGURED: usize = PRESETS.len();

/// Runs (or takes from the context's cache) the check on preset `which`
/// (index into [`PRESETS`], or [`CONFIGURED`]: the configuration under
/// test) at `v` (m/s).
pub(crate) fn periodic_check(
    ctx: &Context,
    which: usize,
    v: f64,
) -> Result<Arc<PeriodicCheck>, Error> {
    let key = (which, (v * 1e3).round() as u64);
    let cell = ctx
        .periodic
        .lock()
        .unwrap_or_else(|p| p.into_inner())
        .entry(key)
        .or_default()
        .clone();
    cell.get_or_init(|| {
        let cfg = match PRESETS.get(which) {
            Some(name) => Config::preset(name),
            None => Ok(ctx.config.clone()),
        };
        cfg.and_then(|c| compute_config(&c, v))
            .map(Arc::new)
            .map_err(|e| e.to_string())
    })
    .clone()
    .map_err(Error::Config)
}

/// The checks of the configured case the context has computed, by
/// velocity (m/s), in increasing order.
pub(crate) fn configured_checks(ctx: &Context) -> Vec<(f64, Arc<PeriodicCheck>)> {
    let map = ctx.periodic.lock().unwrap_or_else(|p| p.into_inner());
    map.iter()
        .filter(|((which, _), _)| *which == CONFIGURED)
        .filter_map(|((_, v), cell)| match cell.get() {
            Some(Ok(c)) => Some((*v as f64 / 1e3, c.clone())),
            _ => None,
        })
        .collect()
}

/// The check on preset `which` (index into [`PRESETS`]) at `v` (m/s),
/// outside a registry run.
///
/// # Errors
/// As the run; [`Error::Config`] for an index out of range.
pub(crate) fn compute(which: usize, v: f64) -> Result<PeriodicCheck, Error> {
    let name = PRESETS
        .get(which)
        .ok_or_else(|| Error::Config(format!("no discrete preset {which}")))?;
    compute_config(&Config::preset(name)?, v)
}

/// The check on configuration `cfg` (a discrete track) at `v` (m/s).
fn compute_config(cfg: &Config, v: f64) -> Result<PeriodicCheck, Error> {
    let system = System::from_config(cfg)?;
    let mut settings = RunSettings::from_config(cfg);
    settings.velocity = v;
    settings.amplitude = SMALL_AMPLITUDE_M;
    // the time-domain corrugation response is the run less the smooth-rail
    // march of the same plan (the definition)
    settings.parametric_state = ParametricState::SmoothMarch;
    let resolved = settings.resolve(&system)?;
    let solver = Solver::new(&system, resolved)?;
    let run = solver.run(SMALL_AMPLITUDE_M)?;
    let par = run.parametric.as_ref().ok_or_else(|| {
        Error::Config("a run on a discrete preset without its parametric state".into())
    })?;
    let smooth = par.smooth.as_ref().ok_or_else(|| {
        Error::Config("the smooth-rail march was asked for but not marched".into())
    })?;
    let dt = resolved.dt;
    let omega = TWO_PI * resolved.excitation_hz;
    let omega_l = par.sidebands.omega_l;
    let (a0, len) = smooth.window;
    // the same window length (one common period) at the end of the run
    let n = run.history.q.len();
    let a1 = n.saturating_sub(len + 1);
    let r_phasor = Complex64::new(0.0, -SMALL_AMPLITUDE_M); // a sin(w t)
    let mut td = [Complex64::new(0.0, 0.0); 5];
    let mut fd = [Complex64::new(0.0, 0.0); 5];
    for p in -2i64..=2 {
        let w = omega + p as f64 * omega_l;
        let i = (p + 2) as usize;
        td[i] = phasor_at(&run.history.q[a1..a1 + len], a1, dt, w)
            - phasor_at(&smooth.history.q[a0..a0 + len], a0, dt, w);
        fd[i] = par.sidebands.at(p) * r_phasor;
    }
    let m = resolved.track_harmonics.unwrap_or(0);
    let pt = system
        .track()
        .periodic()
        .ok_or_else(|| Error::Config("a discrete preset without a periodic track".into()))?;
    let q0 = system.contact().static_load();
    let hb = parametric_harmonic_balance(
        &system,
        pt,
        v,
        q0,
        (BALANCE_PER_HARMONIC * m).max(BALANCE_MIN_HARMONICS),
        m,
    )?;
    let pb = (hb.len() / 2) as i64;
    let dq: Vec<f64> = smooth.history.q[a0..a0 + len]
        .iter()
        .map(|q| q - q0)
        .collect();
    let mut parametric_td = [Complex64::new(0.0, 0.0); 2];
    let mut parametric_hb = [Complex64::new(0.0, 0.0); 2];
    for k in 1..=2i64 {
        parametric_td[(k - 1) as usize] = phasor_at(&dq, a0, dt, k as f64 * omega_l);
        parametric_hb[(k - 1) as usize] = 2.0 * hb[(pb + k) as usize];
    }
    Ok(PeriodicCheck {
        td,
        fd,
        parametric: (par.q_max, par.q_min),
        harmonics: m,
        parametric_td,
        parametric_hb,
    })
}

/// `|D_0^TD - D_0^FD| / |D_0^FD|` on preset `which`.
fn fundamental(ctx: &Context, spec: &CaseSpec, which: usize) -> Result<Measured, Error> {
    let v = arg(spec, "velocity")?;
    let c = periodic_check(ctx, which, v)?;
    let e = (c.td[2] - c.fd[2]).norm() / c.fd[2].norm();
    m_detail(
        e,
        format!(
            "|D_0| TD {:.6e} N, FD {:.6e} N; M = {}",
            c.td[2].norm(),
            c.fd[2].norm(),
            c.harmonics
        ),
    )
}

/// `max_{p = +-1, +-2} |D_p^TD - D_p^FD| / |D_0^FD|` on preset `which`.
fn sidebands(ctx: &Context, spec: &CaseSpec, which: usize) -> Result<Measured, Error> {
    let v = arg(spec, "velocity")?;
    let c = periodic_check(ctx, which, v)?;
    let d0 = c.fd[2].norm();
    let e = [0usize, 1, 3, 4]
        .iter()
        .map(|&i| (c.td[i] - c.fd[i]).norm() / d0)
        .fold(0.0, f64::max);
    m_detail(
        e,
        format!(
            "|D_-2..2| / |D_0| FD: {}; TD: {}",
            c.fd.iter()
                .map(|d| format!("{:.3e}", d.norm() / d0))
                .collect::<Vec<_>>()
                .join(" "),
            c.td.iter()
                .map(|d| format!("{:.3e}", d.norm() / d0))
                .collect::<Vec<_>>()
                .join(" ")
        ),
    )
}

pub(super) fn periodic_fundamental_slab(ctx: &Context, spec: &CaseSpec) -> Result<Measured, Error> {
    fundamental(ctx, spec, 0)
}

pub(super) fn periodic_sidebands_slab(ctx: &Context, spec: &CaseSpec) -> Result<Measured, Error> {
    sidebands(ctx, spec, 0)
}

pub(super) fn periodic_fundamental_ballasted(
    ctx: &Context,
    spec: &CaseSpec,
) -> Result<Measured, Error> {
    fundamental(ctx, spec, 1)
}

pub(super) fn periodic_sidebands_ballasted(
    ctx: &Context,
    spec: &CaseSpec,
) -> Result<Measured, Error> {
    sidebands(ctx, spec, 1)
}

/// `max_{k = 1, 2} |A_k^TD - A_k^HB| / |A_1^HB|`: the parametric force of
/// the smooth-rail march against the harmonic balance, on preset `which`.
fn balance(ctx: &Context, spec: &CaseSpec, which: usize) -> Result<Measured, Error> {
    let v = arg(spec, "velocity")?;
    let c = periodic_check(ctx, which, v)?;
    let a1 = c.parametric_hb[0].norm();
    let e = (0..2)
        .map(|k| (c.parametric_td[k] - c.parametric_hb[k]).norm() / a1)
        .fold(0.0, f64::max);
    m_detail(
        e,
        format!(
            "|A_1| HB {:.6e} N, TD {:.6e} N; |A_2| HB {:.4e} N, TD {:.4e} N; Q_p {:.1}..{:.1} N",
            a1,
            c.parametric_td[0].norm(),
            c.parametric_hb[1].norm(),
            c.parametric_td[1].norm(),
            c.parametric.1,
            c.parametric.0
        ),
    )
}

pub(super) fn periodic_balance_slab(ctx: &Context, spec: &CaseSpec) -> Result<Measured, Error> {
    balance(ctx, spec, 0)
}

pub(super) fn periodic_fundamental_configured(
    ctx: &Context,
    spec: &CaseSpec,
) -> Result<Measured, Error> {
    fundamental(ctx, spec, CONFIGURED)
}

pub(super) fn periodic_sidebands_configured(
    ctx: &Context,
    spec: &CaseSpec,
) -> Result<Measured, Error> {
    sidebands(ctx, spec, CONFIGURED)
}

pub(super) fn periodic_balance_configured(
    ctx: &Context,
    spec: &CaseSpec,
) -> Result<Measured, Error> {
    balance(ctx, spec, CONFIGURED)
}

pub(super) fn periodic_balance_ballasted(
    ctx: &Context,
    spec: &CaseSpec,
) -> Result<Measured, Error> {
    balance(ctx, spec, 1)
}

/// `|Q_max(2M) - Q_max(M)| / Q_max(2M)` of the non-linear run at the case's
/// velocity on preset `preset` (index into [`PRESETS`]) with `M` =
/// `harmonics` support-passing harmonics and twice as many, every other
/// setting the run's own; the detail gives the automatic `M` of
/// `solver.track_harmonics_tolerance` and its gap to the `2M` run, the
/// accuracy the default reaches.
pub(super) fn periodic_harmonics_doubling(
    _ctx: &Context,
    spec: &CaseSpec,
) -> Result<Measured, Error> {
    let v = arg(spec, "velocity")?;
    let m = arg(spec, "harmonics")? as usize;
    let name = PRESETS
        .get(arg(spec, "preset")? as usize)
        .ok_or_else(|| Error::Config("no such discrete preset".into()))?;
    let cfg = Config::preset(name)?;
    let system = System::from_config(&cfg)?;
    let q_max = |harmonics: Option<usize>| -> Result<(f64, usize), Error> {
        let mut s = RunSettings::from_config(&cfg);
        s.velocity = v;
        s.track_harmonics = harmonics;
        let kept = s.resolve(&system)?.track_harmonics.unwrap_or(0);
        let run = crate::time_domain::run(&system, &s)?;
        Ok((run.summary.q_max_n, kept))
    };
    let (q1, _) = q_max(Some(m))?;
    let (q2, _) = q_max(Some(2 * m))?;
    let (qa, ma) = q_max(None)?;
    m_detail(
        (q2 - q1).abs() / q2,
        format!(
            "{name} at {v} m/s: Q_max {q1:.4} N (M = {m}), {q2:.4} N (M = {}); the automatic M = {ma}: {qa:.4} N, {:.2e} of the M = {} value",
            2 * m,
            (qa - q2).abs() / q2,
            2 * m
        ),
    )
}
