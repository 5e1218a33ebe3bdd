//! A time-domain run for any non-periodic excitation (docs/model.md §12):
//! the time step and duration follow the excitation, the analysis is the
//! transient/statistical one (force extrema, loss of contact, 1/3-octave
//! band spectra of the contact force and of the wheel and rail velocity at
//! the contact, [`crate::analysis::bands`]).
//!
//! Rules: the time step is the one of [`RunSettings::resolve_for`] (at
//! least 20 steps per shortest wavelength and 10 per period of the contact
//! resonance; by default 128 per shortest wavelength); with an analysis
//! window (a random profile: one period of the realisation) it is reduced
//! to hold a whole number of steps in the window, so that the lines of the
//! realisation fall on the FFT bins. The duration is the excitation's
//! extent at `V` plus [`DEFECT_TAIL_S`] (a discrete defect) or the end of
//! the window (a random profile); a duration set by the user is kept.

use serde::Serialize;

use super::run::{Solver, TimeHistory};
use super::settings::RunSettings;
use crate::analysis::bands::{loss_of_contact_intervals, td_bands, TdBands, AVERAGING};
use crate::analysis::transient_stats;
use crate::error::{Error, ParameterError};
use crate::excitation::Excitation;
use crate::system::System;

/// Time a defect's run goes on after the contact has passed it, s: the
/// P1 and P2 forces come within a few ms of the defect (the contact
/// resonance near 1 kHz, the P2 resonance near 50-100 Hz), the rest is the
/// rebound and the return to contact.
pub const DEFECT_TAIL_S: f64 = 0.05;

/// The summary of a transient run (`wheelrail run --json` for a
/// non-periodic excitation).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TransientSummary {
    /// Excitation kind (its TOML spelling, given by the caller).
    pub kind: String,
    /// Velocity, m/s.
    pub velocity_m_per_s: f64,
    /// Static load, N.
    pub q0_n: f64,
    /// Largest contact force in the analysis window, N.
    pub q_max_n: f64,
    /// Smallest contact force in the analysis window, N (0: loss of contact).
    pub q_min_n: f64,
    /// Time of the largest force, s.
    pub q_max_time_s: f64,
    /// Fraction of the window's steps without contact.
    pub loss_of_contact_fraction: f64,
    /// Longest interval without contact, s.
    pub longest_loss_of_contact_s: f64,
    /// The intervals without contact `[start, end]`, s.
    pub loss_of_contact_intervals_s: Vec<[f64; 2]>,
    /// Start of the analysis window, s.
    pub analysis_start_s: f64,
    /// End of the analysis window, s.
    pub analysis_end_s: f64,
    /// Shortest wavelength of the excitation, m.
    pub shortest_wavelength_m: f64,
    /// Time step, s.
    pub time_step_s: f64,
    /// Steps.
    pub steps: usize,
    /// Simulated time, s.
    pub duration_s: f64,
    /// Most Newton iterations in a step.
    pub max_newton_iterations: usize,
    /// |z_r recovered - the rail kernel's direct sum|, m.
    pub consistency_residual_m: f64,
    /// The band levels over the analysis window.
    pub bands: TdBands,
    /// How the bands are taken.
    pub band_averaging: String,
    /// The march, s.
    pub march_time_s: f64,
}

/// A finished transient run.
#[derive(Debug, Clone)]
pub struct ExcitedRun {
    /// Summary.
    pub summary: TransientSummary,
    /// Time history of the whole run.
    pub history: TimeHistory,
    /// The analysis window, sample indices `start..end`.
    pub window: std::ops::Range<usize>,
}

/// Runs the non-periodic `excitation` named `kind` with `settings` (its
/// velocity, time step, duration, engine) and analyses the window
/// `window_m` (rail positions, m; `None`: the whole run) in the bands of
/// centres `centres` (Hz).
///
/// # Errors
/// [`ParameterError`] for a periodic excitation (its steady state is
/// [`Solver::run_excitation`]) and as [`RunSettings::resolve_for`],
/// [`Solver::new`], [`Solver::run_transient`].
pub fn run_transient_excitation(
    system: &System,
    settings: &RunSettings,
    excitation: &dyn Excitation,
    kind: &str,
    window_m: Option<(f64, f64)>,
    centres: &[f64],
) -> Result<ExcitedRun, Error> {
    if excitation.spatial_period().is_some() {
        return Err(ParameterError::Inconsistent {
            parameter: "excitation".into(),
            reason: "a periodic excitation is analysed in its steady state".into(),
        }
        .into());
    }
    let v = settings.velocity;
    let extent = excitation.extent().unwrap_or(0.0);
    let mut s = settings.clone();
    if s.duration.is_none() {
        s.duration = Some(match window_m {
            Some((_, b)) => b.max(extent) / v,
            None => extent / v + DEFECT_TAIL_S,
        });
    }
    let mut resolved = s.resolve_for(system, excitation)?;
    if let (Some((a, b)), None) = (window_m, settings.time_step) {
        let tw = (b - a) / v;
        let n = (tw / resolved.dt).ceil();
        s.time_step = Some(tw / n);
        resolved = s.resolve_for(system, excitation)?;
    }
    let dt = resolved.dt;
    let solver = Solver::new(system, resolved)?;
    let t = solver.run_transient(excitation)?;
    let h = &t.history;
    let n = h.len();
    let window = match window_m {
        Some((a, b)) => {
            let i0 = ((a / (v * dt)).round() as usize).min(n);
            let nw = (((b - a) / (v * dt)).round() as usize).min(n - i0);
            i0..i0 + nw
        }
        None => 0..n,
    };
    let w = window.clone();
    let stats = transient_stats(&h.q[w.clone()], dt);
    let t0 = w.start as f64 * dt;
    let intervals = loss_of_contact_intervals(&h.q[w.clone()], dt)
        .into_iter()
        .map(|(a, b)| [a + t0, b + t0])
        .collect();
    let bands = td_bands(
        centres,
        dt,
        &h.roughness[w.clone()],
        &h.q[w.clone()],
        &h.z_wheel[w.clone()],
        &h.z_rail[w.clone()],
    );
    let summary = TransientSummary {
        kind: kind.to_string(),
        velocity_m_per_s: v,
        q0_n: system.contact().static_load(),
        q_max_n: stats.q_max,
        q_min_n: stats.q_min,
        q_max_time_s: stats.q_max_time_s + t0,
        loss_of_contact_fraction: stats.loss_of_contact_fraction,
        longest_loss_of_contact_s: stats.longest_loss_of_contact_s,
        loss_of_contact_intervals_s: intervals,
        analysis_start_s: t0,
        analysis_end_s: w.end as f64 * dt,
        shortest_wavelength_m: excitation.shortest_wavelength(),
        time_step_s: dt,
        steps: n,
        duration_s: (n.max(1) - 1) as f64 * dt,
        max_newton_iterations: t.march.max_newton_iterations,
        consistency_residual_m: t.consistency_residual_m,
        bands,
        band_averaging: AVERAGING.to_string(),
        march_time_s: t.march_time_s,
    };
    Ok(ExcitedRun {
        summary,
        history: t.history,
        window,
    })
}
