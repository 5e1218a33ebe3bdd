//! What a run gives: its time history, the summary of `run --json`, the
//! finished periodic and transient runs.

use serde::Serialize;

use super::march::MarchStats;
use super::periodic::ParametricRun;
use crate::analysis::{SteadyState, TransientStats};
use crate::green::GreenDiagnostics;

/// The time history of a run (docs/model.md sign conventions).
#[derive(Debug, Clone, Default)]
pub struct TimeHistory {
    /// Time step, s.
    pub dt: f64,
    /// Velocity, m/s.
    pub velocity: f64,
    /// Roughness under the contact `r(V t)`, m (upwards positive).
    pub roughness: Vec<f64>,
    /// Wheel displacement at the contact, m (downwards positive, from the static equilibrium).
    pub z_wheel: Vec<f64>,
    /// Rail displacement at the contact, m (downwards positive).
    pub z_rail: Vec<f64>,
    /// Contact force, N (compression positive).
    pub q: Vec<f64>,
    /// Contact compression, m (negative: loss of contact).
    pub delta: Vec<f64>,
}

impl TimeHistory {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.q.len()
    }
    /// True if empty.
    pub fn is_empty(&self) -> bool {
        self.q.is_empty()
    }
    /// Time of sample `i`, s.
    pub fn t(&self, i: usize) -> f64 {
        i as f64 * self.dt
    }
}

/// Summary of a run: the keys of `wheelrail run --json`.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct RunSummary {
    /// Velocity, m/s.
    pub velocity_m_per_s: f64,
    /// Corrugation amplitude, m.
    pub amplitude_m: f64,
    /// Corrugation wavelength, m.
    pub wavelength_m: f64,
    /// Corrugation frequency, Hz.
    pub excitation_frequency_hz: f64,
    /// Static load, N.
    pub q0_n: f64,
    /// Maximum contact force in steady state, N.
    pub q_max_n: f64,
    /// Minimum contact force in steady state, N.
    pub q_min_n: f64,
    /// `(Q_max - Q0) / (Q0 - Q_min)`.
    pub asymmetry: f64,
    /// Half the peak-to-peak of `Q` over a cycle, N.
    pub dynamic_force_amplitude_n: f64,
    /// Mean contact force in steady state, N.
    pub q_mean_n: f64,
    /// Fraction of time in loss of contact.
    pub loss_of_contact_fraction: f64,
    /// Mean wheel displacement, m.
    pub z_wheel_mean_m: f64,
    /// Wheel displacement amplitude (half peak-to-peak), m.
    pub z_wheel_amplitude_m: f64,
    /// Mean rail displacement, m.
    pub z_rail_mean_m: f64,
    /// Rail displacement amplitude (half peak-to-peak), m.
    pub z_rail_amplitude_m: f64,
    /// Amplitude of the fundamental of `Q - Q0`, N.
    pub force_fundamental_amplitude_n: f64,
    /// Phase of the fundamental of `Q - Q0` relative to the roughness `r`, degrees.
    pub force_fundamental_phase_deg: f64,
    /// Phase of the wheel relative to the rail displacement at the contact (fundamentals), degrees.
    pub wheel_rail_phase_deg: f64,
    /// The frequency-domain prediction of the force amplitude at this velocity, N.
    pub fd_force_amplitude_n: f64,
    /// `|F_TD - F_FD| / |F_FD|` of the force fundamentals (complex).
    pub fd_gap_relative: f64,
    /// Steady state from this time, s.
    pub steady_state_start_s: f64,
    /// Whole cycles in the steady window.
    pub steady_cycles: usize,
    /// Largest deviation of a steady cycle's force extrema from the last cycle's, N.
    pub steady_state_residual_n: f64,
    /// Steady-state tolerance (relative to the dynamic force amplitude).
    pub steady_state_tolerance: f64,
    /// Time step, s.
    pub time_step_s: f64,
    /// Steps.
    pub steps: usize,
    /// Simulated time, s.
    pub duration_s: f64,
    /// Convolution engine.
    pub engine: String,
    /// Most Newton iterations in a step.
    pub max_newton_iterations: usize,
    /// Contact resonance used for the time-step rule, Hz.
    pub contact_resonance_hz: f64,
    /// Consistency of the displacements with the march: the largest
    /// |z_r recovered from the march - the rail kernel's direct sum| over
    /// the spot-check steps, m.
    pub consistency_residual_m: f64,
    /// FFT period of the track Green's function, s.
    pub green_window_s: f64,
    /// Exact track receptance evaluations for the Green's function.
    pub green_receptance_evaluations: usize,
    /// Green's functions and plans, s.
    pub setup_time_s: f64,
    /// The march, s.
    pub march_time_s: f64,
    /// Displacement recovery and steady-state analysis, s.
    pub analysis_time_s: f64,
    /// Total, s.
    pub wall_time_s: f64,
    /// Periodic track: the largest contact force of the parametric steady
    /// state (the same case on a smooth rail, marched with the same plan), N;
    /// `null` on a continuous track.
    #[serde(default)]
    pub q_parametric_max_n: Option<f64>,
    /// Periodic track: the smallest contact force of the parametric steady
    /// state, N; `null` on a continuous track.
    #[serde(default)]
    pub q_parametric_min_n: Option<f64>,
    /// Periodic track: support-passing frequency `V / L`, Hz; `null` on a
    /// continuous track.
    #[serde(default)]
    pub support_passing_frequency_hz: Option<f64>,
    /// Periodic track: receptance harmonics `M` kept; `null` on a
    /// continuous track.
    #[serde(default)]
    pub track_harmonics: Option<usize>,
    /// Periodic track: the left-out harmonics relative to `|alpha_0|`;
    /// `null` on a continuous track.
    #[serde(default)]
    pub track_harmonics_truncation: Option<f64>,
    /// Periodic track: the amplitude of the frequency-domain force at the
    /// lower first sideband `Omega - Omega_L` (linear model with sidebands
    /// about the parametric state, at this run's amplitude), N; `null` on a
    /// continuous track.
    #[serde(default)]
    pub fd_lower_sideband_force_n: Option<f64>,
    /// Periodic track: the same at the upper first sideband
    /// `Omega + Omega_L`, N; `null` on a continuous track.
    #[serde(default)]
    pub fd_upper_sideband_force_n: Option<f64>,
}

/// A finished run.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// Summary.
    pub summary: RunSummary,
    /// The steady-state analysis.
    pub steady: SteadyState,
    /// Time history.
    pub history: TimeHistory,
    /// March statistics.
    pub stats: MarchStats,
    /// Track Green's function diagnostics.
    pub green: GreenDiagnostics,
    /// Periodic track: the parametric steady state and the frequency
    /// domain with sidebands about it; `None` on a continuous track.
    pub parametric: Option<ParametricRun>,
}

/// A finished transient run.
#[derive(Debug, Clone)]
pub struct TransientResult {
    /// Statistics of the whole record.
    pub stats: TransientStats,
    /// Time history.
    pub history: TimeHistory,
    /// March statistics.
    pub march: MarchStats,
    /// Largest |delta from the displacements - delta of the march|, m.
    pub consistency_residual_m: f64,
    /// The march, s.
    pub march_time_s: f64,
}
